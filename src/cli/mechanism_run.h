// The part of a mechanism command (`synth fourbar`, `synth watt1`) that does not depend on the
// mechanism: output directory, a first solution at the user's task, monodromy with checkpoints,
// resume, the summary lines every mechanism writes, the warm start from the solution cache
// (docs/warm-start.md) and the drawings of --svg.
//
// Warm start: when the cache (src/io/solution_cache.h) holds a certified set of the same
// problem shape, stored at a random complex point p_c, one parameter homotopy p_c → p* replaces
// monodromy; its endpoints must all be distinct regular solutions, else the run falls back to
// monodromy. After a certified run (trace test passed) the set is moved p* → p_c' (a fresh
// random complex point) and written to the cache.
#pragma once

#include "src/cli/monodromy_run.h"
#include "src/core/random.h"
#include "src/solver/start_pair.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace synth::cli {

// What a mechanism supplies.
struct MechanismSetup {
  std::string command;  // "fourbar", "watt1": recorded in run.json for `synth resume`
  PolynomialSystem system;
  std::vector<SymmetryMap> symmetries;
  VectorXc target;  // parameters of the user's task (empty when resuming)
  // A random start pair (x0, p0) of the family; tracked from p0 to `target`.
  std::function<StartPair(RandomStream&)> make_start_pair;
};

// Writes the mechanism's own files and summary fields into `summary` after monodromy (and the
// certificate, when asked for) and returns a one-line report of what was written.
using MechanismFinish = std::function<std::string(
    const std::string& directory, const MonodromySolver& solver, nlohmann::json& summary)>;

// Where the solution cache lives and whether it is used (--cache DIR, --no-cache).
struct CacheFlags {
  std::string directory;  // empty: $XDG_CACHE_HOME/synth, else ~/.cache/synth
  bool disabled = false;

  nlohmann::json ToJson() const;
  static CacheFlags FromJson(const nlohmann::json& json);
};

struct MechanismCommandArgs {
  std::string task_path;
  std::string task_text;  // copied into the run directory as tasks.yaml
  std::string out;
  bool force = false;
  MonodromyFlags flags;
  CertifyFlags certify;
  CacheFlags cache;
  int svg = 0;  // draw the first N candidates after the run (0 = none)
  // --filter and --sort (src/io/candidate_filter.h), applied to the candidate tables.
  std::vector<std::string> filters;
  std::vector<std::string> sort;
};

// Adds --cache, --no-cache, --svg, --filter and --sort to a mechanism subcommand.
void AddMechanismOutputFlags(CLI::App& app, MechanismCommandArgs& args);

// A new run: prepares the directory, reaches a regular solution at the task by tracking up to
// 20 random start pairs, writes system.yaml and run.json, runs monodromy, then finishes.
int RunMechanism(const MechanismCommandArgs& args, const MechanismSetup& setup,
                 const MechanismFinish& finish);

// Continues the run in `directory` from its checkpoint, then finishes (with the cache and
// --svg settings recorded in its run.json).
int ResumeMechanism(const std::string& directory, const MonodromyFlags& flags,
                    const CertifyFlags& certify, const MechanismSetup& setup,
                    const MechanismFinish& finish);

}  // namespace synth::cli
