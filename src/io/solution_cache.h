// The solution cache of the mechanism commands (docs/warm-start.md): one file per problem
// shape, holding a certified solution set moved to a random complex parameter point p_c, from
// which a later task of the same shape is reached by one parameter homotopy.
//
// Where: `--cache DIR` when given, else $XDG_CACHE_HOME/synth (when XDG_CACHE_HOME is set to an
// absolute path, as the XDG base directory specification asks), else $HOME/.cache/synth. The
// file of a shape is DIR/<command>-<identity>.txt, where the identity is a 64-bit FNV-1a
// digest (16 hex digits) of the system in the system-file format (variables, parameters,
// equations, symmetry maps), so that another variant or a changed formulation never reads
// another shape's entry.
//
// The format is line-oriented text, fields separated by single spaces, lines ended by LF (CRLF
// is accepted when reading):
//
//   synth-solution-cache 1          version header
//   command NAME                    e.g. fourbar
//   identity HEX                    SystemIdentity of the system
//   points INT                      points of the whole set (the classes' orbits together)
//   parameters M                    then M lines "re im": p_c
//   representatives COUNT DIM       then COUNT lines of 2·DIM numbers, one point per class
//   checksum HEX                    FNV-1a digest of every byte before this line (CR skipped)
//   end
//
// The classes are the orbits of the representatives under the system's symmetry maps, so the
// points of the set are the orbit closure of the representatives (not stored). Numbers are
// written in the shortest form that reads back to the identical double. The checksum makes a
// file edited or damaged by hand an error rather than a set of wrong start points.
#pragma once

#include "src/core/error.h"
#include "src/core/types.h"
#include "src/solver/system.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

inline constexpr int kSolutionCacheVersion = 1;

struct SolutionCacheEntry {
  std::string command;                    // the mechanism command that wrote it
  std::string identity;                   // SystemIdentity of its system
  VectorXc parameters;                    // the random complex point p_c the set is stored at
  std::vector<VectorXc> representatives;  // one solution per class, at p_c
  std::int64_t points = 0;                // points of the orbit closure
};

// 16 hex digits identifying the system and its symmetry maps (see above).
std::string SystemIdentity(const PolynomialSystem& system,
                           const std::vector<SymmetryMap>& symmetries);

// The cache directory: `chosen` when not empty, else the XDG rule above; empty when neither
// XDG_CACHE_HOME nor HOME gives one.
std::string SolutionCacheDirectory(const std::string& chosen);

// DIR/<command>-<identity>.txt.
std::string SolutionCachePath(const std::string& directory, const std::string& command,
                              const std::string& identity);

std::string FormatSolutionCache(const SolutionCacheEntry& entry);

// Parses cache text; errors carry `path`, the line (and column) and the section as key. All
// representatives must have the dimension given on the representatives line.
Expected<SolutionCacheEntry> ParseSolutionCache(std::string_view text, const std::string& path);

// Creates the directory of `path` when needed and writes the entry atomically
// (WriteFileAtomically). On failure returns false with the reason in *error when not null.
bool WriteSolutionCache(const std::string& path, const SolutionCacheEntry& entry,
                        std::string* error);

// Reads and parses a cache file.
Expected<SolutionCacheEntry> ReadSolutionCache(const std::string& path);

}  // namespace synth
