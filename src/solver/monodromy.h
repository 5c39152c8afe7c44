// Monodromy solving: from one solution of F(x; p*) = 0, find the others by tracking known
// solutions around random loops p* → p1 → p2 → p* in parameter space (Duff et al. 2019,
// "Solving polynomial systems via homotopy continuation and monodromy"; the loop statistics
// follow Hauenstein & Sherman 2020, "Using monodromy to statistically estimate the number of
// solutions").
//
// Loop k is created with the classes known at that moment as its marked set S; its first (and
// only) pass tracks one representative of each class of S around the loop. E is the set of
// distinct end classes of successful paths and R = #(S ∩ E). Every loop's random points come
// from RandomStream(seed, loop index), all paths of a pass are independent, and results are
// merged in start order after the pass: the outcome is a function of the seed alone, not of
// the number of threads or their scheduling.
//
// Jump detection: a loop permutes the classes, so two starts that end in one class reveal a
// path jump; both are re-tracked with stricter step control, and if they still collide all
// but the first are counted as failed (excluded from E).
#pragma once

#include "src/core/types.h"
#include "src/solver/evaluator.h"
#include "src/solver/solution_set.h"
#include "src/solver/system.h"
#include "src/solver/tracker.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace synth {

enum class MonodromyTermination {
  kNotRun,
  kStaleLoops,     // stale_loops loops in a row found nothing new
  kTargetCount,    // target_count points known
  kStoppedByRule,  // the loop callback asked to stop (e.g. the coverage rule)
  kTimeLimit,
  kInterrupted,  // the interrupt flag was raised (SIGINT)
  kMaxLoops,
  kFailed,  // no usable start solution
};

std::string_view ToString(MonodromyTermination termination);
bool MonodromyTerminationFromString(std::string_view text, MonodromyTermination* termination);

struct MonodromyOptions {
  std::uint64_t seed = 1;
  // Worker threads; 0 means all hardware threads.
  int threads = 0;
  // Stop after this many consecutive loops that found nothing new (see stale_miss_bound).
  int stale_loops = 5;
  // With b > 0, the trailing stale loops stop the run only once they make a missed class
  // unlikely. Under the model of a loop as a random permutation of the classes (the model of
  // the capture-recapture estimates), a loop that tracks S of the K known classes, f of its
  // paths failing, finds nothing while one class is still missing with probability
  // (f + K − S + 1)/(K + 1) (the missing class's preimage is untracked, failed, or itself), and
  // less when more are missing. The run stops when the product of these over the trailing
  // stale loops is at most b (and at least stale_loops of them ran). 0 = stale_loops alone.
  double stale_miss_bound = 0;
  // Stop once this many points (classes × orbits) are known; 0 = no target.
  std::int64_t target_count = 0;
  // Wall-clock limit in seconds; 0 = none.
  double time_limit_seconds = 0;
  int max_loops = 10000;
  // Relative radius for identifying two solutions.
  double tolerance = 1e-8;
  // Endpoints with a larger Jacobian condition estimate are rejected as singular. Regular
  // solutions with large coordinates reach 1e11: the seven-pose Watt I problem at a random
  // complex instance has two with estimates 6.5e10 and 2.5e11 (coordinates up to 7e6), which
  // a cap of 1e10 rejected in every loop (docs/watt1-runs.md).
  double max_condition = 1e12;
  // Random loop points are |p*_i|·(complex normal), with |p*_i| floored at this fraction of
  // the root-mean-square of p* (so that parameters that are 0 at p* still move).
  double loop_scale_floor = 0.1;
  // Seconds between progress/checkpoint callbacks during a pass.
  double callback_interval_seconds = 1.0;
  TrackerOptions tracker;

  bool Validate(std::string* why) const;
};

struct LoopRecord {
  int loop = 0;                  // 1-based
  std::int64_t started = 0;      // #S (classes)
  std::int64_t ended = 0;        // #E (distinct end classes of successful paths)
  std::int64_t recaptured = 0;   // R = #(S ∩ E)
  std::int64_t new_classes = 0;  // classes first found by this loop
  std::int64_t failed = 0;       // paths that failed or were excluded as jumps/singular
  std::int64_t known_after = 0;  // classes known after the loop
  std::int64_t jumps = 0;        // collisions found and re-tracked
  double seconds = 0;
};

// Completed paths of an interrupted pass, so that a resumed run reproduces the loop exactly.
struct PendingPath {
  int start = 0;  // index into the loop's S
  PathStatus status = PathStatus::kNotRun;
  VectorXc x;
  int accepted_steps = 0;
  int rejected_steps = 0;
};

// Everything needed to continue a run: written by the caller at checkpoints.
struct MonodromyState {
  VectorXc base_parameters;
  std::vector<VectorXc> representatives;  // one per class, in class order
  std::vector<LoopRecord> loops;
  int stale = 0;
  std::int64_t paths_tracked = 0;
  std::int64_t path_failures = 0;
  double elapsed_seconds = 0;  // wall time of earlier sessions
  int pending_loop = 0;        // loop of `pending` (0 = none)
  std::vector<PendingPath> pending;
};

// A pass's finished path as a checkpoint sees it, pointing into the pass's results.
struct PendingPathRef {
  int start = 0;
  PathStatus status = PathStatus::kNotRun;
  const VectorXc* x = nullptr;
  int accepted_steps = 0;
  int rejected_steps = 0;
};

// A MonodromyState read in place: the representatives come from the solution set and a pass's
// finished paths from its result array, so that saving the state of a run with a million
// solutions copies none of them (a checkpoint writer streams them to the file one by one).
// Valid while the solver (or the state it views) is alive and not changing.
struct MonodromyStateView {
  const VectorXc* base_parameters = nullptr;
  std::int64_t num_representatives = 0;
  std::function<const VectorXc&(std::int64_t)> representative;
  const std::vector<LoopRecord>* loops = nullptr;
  int stale = 0;
  std::int64_t paths_tracked = 0;
  std::int64_t path_failures = 0;
  double elapsed_seconds = 0;
  int pending_loop = 0;
  std::int64_t num_pending = 0;
  std::function<PendingPathRef(std::int64_t)> pending;

  // An owned copy (for tests and small states).
  MonodromyState ToState() const;
};

// The view of an owned state.
MonodromyStateView ViewOf(const MonodromyState& state);

struct MonodromySummary {
  MonodromyTermination termination = MonodromyTermination::kNotRun;
  std::string message;
  std::vector<LoopRecord> loops;
  std::int64_t classes = 0;
  std::int64_t points = 0;
  int orbit_size = 1;
  std::int64_t paths_tracked = 0;
  std::int64_t path_failures = 0;
  std::uint64_t seed = 0;
  int threads = 0;
  double wall_seconds = 0;
  std::string BriefReport() const;
};

struct PassProgress {
  int loop = 0;
  std::int64_t paths_done = 0;
  std::int64_t paths_total = 0;
  std::int64_t failures = 0;
  std::int64_t known = 0;
  double seconds_in_pass = 0;
};

struct MonodromyCallbacks {
  // After each loop; return false to stop with kStoppedByRule.
  std::function<bool(const LoopRecord&, const SolutionSet&)> on_loop;
  // Periodically during a pass (from the calling thread).
  std::function<void(const PassProgress&)> on_progress;
  // Periodically and at every loop end: the state to checkpoint (pending_loop = 0 at loop
  // ends). The view is only valid during the call.
  std::function<void(const MonodromyStateView&)> on_checkpoint;
};

// One pass of a loop, as the solver hands it to trackers outside this process.
struct LoopPass {
  int loop = 0;
  const VectorXc* base = nullptr;
  const VectorXc* p1 = nullptr;
  const VectorXc* p2 = nullptr;
  std::function<const VectorXc&(int)> start;
  // Claims up to `max` paths nobody has taken yet and writes their indices; 0 when the pass is
  // finished or being stopped. Thread-safe.
  std::function<int(int max, int* indices)> claim;
  // Stores the result of a claimed path (each index once). Thread-safe.
  std::function<void(int index, PathResult&& result)> finish;
};

// Trackers in other processes (e.g. MPI ranks). During each pass the solver calls TrackPass on
// a thread of its own, beside its local tracking threads; it must track what it claims with
// the solver's tracker options and return once claim gives nothing and every claimed path is
// finished. Results must not depend on where a path was tracked (same binary, same
// arithmetic), which keeps a run's outcome a function of its seed.
class RemoteTrackers {
 public:
  virtual ~RemoteTrackers() = default;
  virtual void TrackPass(const LoopPass& pass) = 0;
};

class MonodromySolver {
 public:
  MonodromySolver(const PolynomialSystem& system, std::vector<SymmetryMap> symmetries,
                  MonodromyOptions options);

  // Starts from solutions at base parameters p*. Starts that are not regular solutions are
  // dropped (refined by Newton first).
  MonodromySummary Solve(const VectorXc& base_parameters, const std::vector<VectorXc>& starts,
                         const MonodromyCallbacks& callbacks,
                         const std::atomic<bool>* interrupt = nullptr);
  // Continues from a checkpointed state.
  MonodromySummary Resume(const MonodromyState& state, const MonodromyCallbacks& callbacks,
                          const std::atomic<bool>* interrupt = nullptr);

  const SolutionSet& solutions() const { return *solutions_; }
  const VectorXc& base_parameters() const { return base_; }
  const Evaluator& evaluator() const { return evaluator_; }
  const PolynomialSystem& system() const { return system_; }
  const std::vector<SymmetryMap>& symmetries() const { return symmetries_; }
  MonodromyState State() const;
  // The state between passes, in place (see MonodromyStateView).
  MonodromyStateView View() const;
  // What every path of a pass is tracked with (remote trackers must use the same).
  const TrackerOptions& tracker_options() const { return options_.tracker; }
  // Paths are also handed to `remote` (not owned; null = local threads only).
  void SetRemoteTrackers(RemoteTrackers* remote) { remote_ = remote; }

 private:
  struct Loop {
    VectorXc p1, p2;
  };
  Loop MakeLoop(int loop_index) const;
  // The trailing stale loops are enough to stop (stale_loops and stale_miss_bound).
  bool StaleLoopsSuffice() const;
  MonodromySummary Run(const MonodromyCallbacks& callbacks, const std::atomic<bool>* interrupt);

  PolynomialSystem system_;
  std::vector<SymmetryMap> symmetries_;
  MonodromyOptions options_;
  Evaluator evaluator_;
  VectorXc base_;
  std::optional<SolutionSet> solutions_;
  std::vector<LoopRecord> loops_;
  int stale_ = 0;
  std::int64_t paths_tracked_ = 0;
  std::int64_t path_failures_ = 0;
  double elapsed_before_ = 0;
  int pending_loop_ = 0;
  std::vector<PendingPath> pending_;
  RemoteTrackers* remote_ = nullptr;
};

// The scale of each parameter for random points near p* (monodromy's loop points, the trace
// test's and the cache's random point): |p*_i|, floored at floor_fraction times the
// root-mean-square of p* (so that parameters that are 0 at p* still move), and at 1e-12.
Eigen::VectorXd RandomPointScales(const VectorXc& base, double floor_fraction);

// Tracks x around the loop p* → p1 → p2 → p* with `tracker`; the result's x is the endpoint.
void TrackLoop(Tracker& tracker, const VectorXc& start, const VectorXc& base, const VectorXc& p1,
               const VectorXc& p2, PathResult& result);

}  // namespace synth
