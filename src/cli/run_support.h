// Shared pieces of the synth commands: output directories, progress reporting, the summary
// JSON and the SIGINT flag. Only the CLI prints; algorithms report through callbacks.
#pragma once

#include "src/cli/progress.h"
#include "src/core/error.h"
#include "src/estimate/capture_recapture.h"
#include "src/solver/monodromy.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <atomic>
#include <chrono>
#include <span>
#include <string>

namespace synth::cli {

// Exit codes (STYLE.md rule 9).
inline constexpr int kExitOk = 0;
inline constexpr int kExitRuntimeFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNotCertified = 3;
inline constexpr int kExitInterrupted = 130;

// The flag raised by SIGINT and SIGTERM. Signal handlers can only reach static storage, so this one
// process-wide flag is the exception to "no global state"; it is installed by
// InstallInterruptHandler and read by the running command.
std::atomic<bool>& InterruptFlag();
void InstallInterruptHandler();

// The flag checks every command shares, so that one value is accepted or refused (exit 2,
// with the flag named) alike by every command. Limits: src/core/input_limits.h.
// An integer thread count 0..kMaxThreads (0 = all cores).
CLI::Validator ThreadCountCheck();
// A seed: an unsigned integer (no sign, at most 2^64 - 1).
CLI::Validator SeedCheck();
// A duration in seconds: a finite number >= 0 (not nan, not inf).
CLI::Validator SecondsCheck();
// An integer count 1..`max`.
CLI::Validator CountCheck(std::int64_t max);
// A non-empty path.
CLI::Validator NonEmptyPathCheck();
// A candidate id of linkages.csv: an integer from 0.
CLI::Validator CandidateIdCheck();
// Whether `dir` is a directory; otherwise says on stderr that there is no such run directory
// (or that it is not a directory).
bool IsRunDirectory(const std::string& dir);
// A --filter expression (src/io/candidate_filter.h).
CLI::Validator RowFilterCheck();

// Prints every error as "file:line:col: key: message" on stderr.
void PrintErrors(const ErrorList& errors);

// synth-out/<stem of input> unless `out` is given. Creates the directory; refuses an existing
// one unless `force`, which removes the earlier run's synth files (and only those) first.
// Returns false (after printing why) on failure.
bool PrepareOutputDirectory(const std::string& input_path, const std::string& out, bool force,
                            std::string* directory);

// Removes the temporary files of atomic writes (.NAME.tmp.PID.K) whose process is gone: what a
// kill -9 during a write leaves behind.
void RemoveStaleTemporaryFiles(const std::string& dir);

// Writes `contents` to dir/name atomically; prints (naming the file) and returns false on
// failure, and counts the failure in OutputWriteFailures().
bool WriteOutput(const std::string& directory, const std::string& name, std::string_view contents);

// How many output writes failed in this process. Like the interrupt flag, process-wide on
// purpose: a write that fails anywhere (a full disk) must end the command with exit 1, never 0,
// and main() applies that to every command's exit code in one place.
std::atomic<int>& OutputWriteFailures();
// Counts a failed write that did not go through WriteOutput (a checkpoint).
void NoteOutputWriteFailure();

// JSON number, or null when not finite (JSON has no infinity).
nlohmann::json JsonNumber(double value);
nlohmann::json EstimateJson(const Estimate& estimate);

// estimates.svg of a monodromy run: one panel per estimator (likelihood ratio, Lincoln–Petersen,
// Chapman, Schnabel over `window` loops) against the classes known. An interval that carries a
// caveat is not drawn, and a note under its panel says at how many loops. The y axis says
// "solutions" when each class is one solution (orbit_size 1), else "solution classes".
std::string RenderRunEstimatesSvg(std::span<const LoopRecord> loops,
                                  std::span<const LoopEstimates> estimates, int window,
                                  int orbit_size = 1);

}  // namespace synth::cli
