// Live progress of a monodromy run on stderr: on a terminal one status line, rewritten at every
// progress callback of the solver (about once a second during a pass), with the elapsed time,
// the paths done in the current loop and an ETA; otherwise (a log file, a pipe) one plain line
// per loop.
#pragma once

#include "src/estimate/capture_recapture.h"
#include "src/solver/monodromy.h"

#include <chrono>
#include <cstdint>
#include <string>

namespace synth::cli {

// "42s", "12m05s", "3h02m"; "?" for a negative or non-finite duration.
std::string FormatDuration(double seconds);

// What the ETA of a monodromy run is computed from.
struct EtaInputs {
  std::int64_t retracks_done = 0;   // collided paths re-tracked after the pass
  std::int64_t retracks_total = 0;  // 0: not re-tracking
  std::int64_t known = 0;           // classes known
  double estimate = 0;              // estimated total classes; NaN or <= 0: no estimate yet
  std::int64_t paths_left_in_loop = 0;
  int stale_loops = 2;               // loops with nothing new that end the run
  std::int64_t stale_min_paths = 0;  // ...and the paths they must track together
  double paths_per_second = 0;
};

// The seconds monodromy needs still, under the random-permutation model of the estimates: each
// loop tracks one path per known class, and a path ends in a class not yet known with
// probability 1 − K/N; once about N classes are known, the stale loops that end the run track
// N paths each (and at least stale_min_paths together). NaN without an estimate or a rate.
double RemainingMonodromySeconds(const EtaInputs& inputs);

// One status line (without the leading carriage return).
struct ProgressStatus {
  double elapsed_seconds = 0;
  int loop = 0;
  std::int64_t paths_done = 0;
  std::int64_t paths_total = 0;
  std::int64_t retracks_done = 0;   // collided paths re-tracked after the pass
  std::int64_t retracks_total = 0;  // 0: not re-tracking
  std::int64_t known = 0;           // classes
  int orbit_size = 1;               // points per class
  Estimate estimate;                // of the classes (the likelihood ratio; else Schnabel)
  double paths_per_second = 0;
  std::int64_t failures = 0;
  double eta_seconds = 0;  // NaN: not known yet
};

// "[1m05s] loop 12: 340/1442 paths (24%), known 1442 classes (8652 points), estimate 1450
// [1442, 1467], 850 paths/s, 3 failures, ETA 35s". Interval ends below the known count are
// shown at it.
std::string FormatProgressStatus(const ProgressStatus& status);

// "1450 [1442, 1467]", "1450 (no interval: R < 5)", "n/a"; a lower end below `known` is shown as
// `known` (N cannot be less than what is known).
std::string FormatEstimate(const Estimate& estimate, std::int64_t known);

struct ProgressOptions {
  bool quiet = false;
  int stale_loops = 2;               // for the ETA (MonodromyOptions::stale_loops)
  std::int64_t stale_min_paths = 0;  // likewise
};

class ProgressReporter {
 public:
  explicit ProgressReporter(const ProgressOptions& options);
  void OnPass(const PassProgress& progress);
  void OnLoop(const LoopRecord& record, const LoopEstimates& estimates, int orbit_size);
  void Finish();

 private:
  double Elapsed() const;

  ProgressOptions options_;
  bool terminal_;
  bool line_open_ = false;
  std::chrono::steady_clock::time_point start_;
  std::int64_t total_paths_ = 0;
  std::int64_t failures_ = 0;
  int orbit_size_ = 1;
  Estimate last_estimate_;  // after the last finished loop
};

}  // namespace synth::cli
