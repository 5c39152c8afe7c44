// Checkpoint files: the MonodromyState of a run, saved so that an interrupted run can resume
// and reproduce the uninterrupted one exactly.
//
// The format is line-oriented text, one record per line, fields separated by single spaces,
// lines ended by LF (CRLF is accepted when reading):
//
//   synth-checkpoint 2                  version header
//   fingerprint TEXT                    opaque; identifies the system/seed the state belongs to
//   stale INT
//   paths_tracked INT
//   path_failures INT
//   elapsed_seconds NUMBER
//   pending_loop INT
//   segments_tracked INT
//   handover_loop INT
//   base_parameters N                   then N lines "re im"
//   representatives COUNT DIM           then COUNT lines of 2·DIM numbers "re0 im0 re1 im1 ..."
//   loops COUNT                         then COUNT lines "loop started ended recaptured
//                                       new_classes failed known_after jumps seconds"
//   pending COUNT                       then COUNT lines "start status accepted_steps
//                                       rejected_steps DIM re0 im0 ... DIM2 re0 im0 ..." (the
//                                       path's x, then its point at q2, DIM2 = 0 if none;
//                                       status by name, e.g. "success"; see
//                                       ToString(PathStatus))
//   handover COUNT                      then COUNT lines "DIM re0 im0 ...", one per class
//                                       (DIM = 0: none)
//   end                                 so that a file cut at any byte is recognised as truncated
//
// Every double is written in the shortest form that reads back to the identical value
// (std::to_chars, as FormatNumber in csv.h), so a state survives a write/read cycle bit for
// bit; this is what makes a resumed run repeat the uninterrupted one. In the fingerprint,
// backslash, LF and CR are escaped as \\, \n and \r, so any string round-trips.
//
// WriteCheckpoint streams the text to the file in chunks of about 1 MiB straight from a
// MonodromyStateView (the live solution set), so that saving a state of millions of
// representatives needs neither a copy of them nor the whole text in memory; parsing scans
// string_views of the input. Both run at the speed of to_chars/from_chars.
// All representatives must have the same dimension (a broken invariant aborts).
//
// Version 1 (no segments_tracked, handover_loop, handover, nor the points at q2) is still
// read: its pending paths were tracked around loops with other random points, so they are
// dropped and the pending loop is tracked again; everything else carries over.
#pragma once

#include "src/core/error.h"
#include "src/solver/monodromy.h"

#include <string>
#include <string_view>

namespace synth {

// The first line of every checkpoint is "synth-checkpoint <kCheckpointVersion>".
inline constexpr int kCheckpointVersion = 2;

// The checkpoint text for `state` (see the format above).
std::string FormatCheckpoint(const MonodromyState& state, std::string_view fingerprint);

// Parses checkpoint text. `path` goes into Error::file; a truncated or malformed text gives an
// Error with the line (and column, where it points at one field), the section as key, and what
// was expected. When `fingerprint` is not null it receives the stored fingerprint.
Expected<MonodromyState> ParseCheckpoint(std::string_view text, const std::string& path,
                                         std::string* fingerprint);

// Writes the checkpoint atomically (WriteFileAtomically: a crash leaves the old file or the new
// one). On failure returns false and, when `error` is not null, stores the reason.
bool WriteCheckpoint(const std::string& path, const MonodromyStateView& view,
                     std::string_view fingerprint, std::string* error);
bool WriteCheckpoint(const std::string& path, const MonodromyState& state,
                     std::string_view fingerprint, std::string* error);

// Reads and parses a checkpoint file.
Expected<MonodromyState> ReadCheckpoint(const std::string& path, std::string* fingerprint);

}  // namespace synth
