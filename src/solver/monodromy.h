// Monodromy solving: from one solution of F(x; p*) = 0, find the others by tracking known
// solutions around random loops in parameter space (Duff et al. 2019, "Solving polynomial
// systems via homotopy continuation and monodromy"; the loop statistics follow Hauenstein &
// Sherman 2020, "Using monodromy to statistically estimate the number of solutions").
//
// Loop k is the triangle p* → q_k → q_{k+1} → p*, with random points q_1, q_2, ... drawn from
// RandomStream(seed, 1000 + j). Consecutive loops share the segment between p* and q_{k+1}:
// loop k tracks it from q_{k+1} to p*, loop k+1 from p* to q_{k+1}. The solution curve over a
// segment is the same in both directions, so for every class that loop k's last segment
// reached, loop k+1 starts at that segment's point at q_{k+1} (the "handover") instead of
// tracking p* → q_{k+1} again. Each loop is still a fresh triangle (its point q_{k+2} is new),
// so its permutation of the classes is as random as before, at about two segments per path
// instead of three.
//
// Loop k is created with the classes known at that moment as its marked set S; its first (and
// only) pass tracks one point of each class of S around the loop (the representative, or the
// handed-over point of the class). E is the set of distinct end classes of successful paths
// and R = #(S ∩ E). All paths of a pass are independent, and results are merged in start order
// after the pass: the outcome is a function of the seed alone, not of the number of threads or
// their scheduling.
//
// Jump detection: a loop permutes the classes, so two starts that end in one class reveal a
// path jump; both are re-tracked around the whole triangle from their representatives with
// stricter step control, and if they still collide all but the first are counted as failed
// (excluded from E).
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
  // Stop after at least this many consecutive loops that found nothing new, once they also
  // make a missed class unlikely (stale_miss_bound).
  int stale_loops = 2;
  // With b > 0, the trailing stale loops stop the run only once they make a missed class
  // unlikely. Under the model of a loop as a random permutation of the classes (the model of
  // the capture-recapture estimates), a loop that tracks S of the K known classes, f of its
  // paths failing, finds nothing while one class is still missing with probability
  // 1 − (S − f)/(K + 1) (the missing class's preimage is untracked, failed, or itself), and
  // less when more are missing. Some classes are harder to reach than the model says (late
  // loops find fewer new classes than it predicts), so (S − f)/(K + 1) is multiplied by the
  // catch rate the run itself showed (ObservedCatchRate). The run stops when the product of
  // these over the trailing stale loops is at most b. 0 = stale_loops alone.
  double stale_miss_bound = 1e-3;
  // ...and only once the trailing stale loops together tracked at least this many successful
  // paths. The random-permutation model above fails for small problems: a loop's permutation
  // is the product of the local monodromies of the few branch points its triangle winds
  // around, so a particular move (in an imprimitive or product group: exchanging two blocks)
  // happens in a fixed fraction of the loops whatever the number K of known classes, not in
  // the (K+1)/(K+2) the model says. The quadratic of tasks/quadratic.yaml has 4 solutions and
  // stopped at 2 after 7 stale loops for 3 of 20 seeds; x² = p₁, y² = p₂ flips each sign in
  // about one loop of four. With this floor, the number of stale loops is at least
  // stale_min_paths / K: hundreds of cheap loops for a handful of solutions, unchanged (the
  // stale_loops minimum) for K above stale_min_paths / stale_loops. 0 = no floor.
  std::int64_t stale_min_paths = 256;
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
  VectorXc at_q2;  // the path's point at the loop's second point (empty if it failed before)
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
  std::int64_t segments_tracked = 0;
  // handover[c]: the point at the first point of loop `handover_loop` from which the straight
  // segment to p* reaches class c (empty: none, the class is tracked from p*).
  int handover_loop = 0;
  std::vector<VectorXc> handover;
};

// A pass's finished path as a checkpoint sees it, pointing into the pass's results.
struct PendingPathRef {
  int start = 0;
  PathStatus status = PathStatus::kNotRun;
  const VectorXc* x = nullptr;
  int accepted_steps = 0;
  int rejected_steps = 0;
  const VectorXc* at_q2 = nullptr;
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
  std::int64_t segments_tracked = 0;
  int handover_loop = 0;
  std::int64_t num_handover = 0;
  std::function<const VectorXc&(std::int64_t)> handover;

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
  // Classes with fewer points than orbit_size (SolutionSet::num_short_classes): the point count
  // is short by at least this many.
  std::int64_t short_orbits = 0;
  std::int64_t paths_tracked = 0;     // paths around whole loops
  std::int64_t segments_tracked = 0;  // straight segments tracked (handovers save one each)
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
  // After the pass: the paths that ended in one class, re-tracked one by one with stricter
  // steps (jump detection), done so far of the total (0 of 0 during the pass).
  std::int64_t retracks_done = 0;
  std::int64_t retracks_total = 0;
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

// Where a path of a pass starts: at p* (x is a class representative) or, with a handover, at
// the loop's first point q1.
struct LoopStart {
  const VectorXc* x = nullptr;
  bool at_q1 = false;
};

// One pass of a loop, as the solver hands it to trackers outside this process.
struct LoopPass {
  int loop = 0;
  const VectorXc* base = nullptr;
  const VectorXc* q1 = nullptr;
  const VectorXc* q2 = nullptr;
  std::function<LoopStart(int)> start;
  // Claims up to `max` paths nobody has taken yet and writes their indices; 0 when the pass is
  // finished or being stopped. Thread-safe.
  std::function<int(int max, int* indices)> claim;
  // Stores the result of a claimed path, its point at q2 and the number of segments TrackLoop
  // tracked (each index once). Thread-safe.
  std::function<void(int index, PathResult&& result, VectorXc&& at_q2, int segments)> finish;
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

  // Where the last loop's final segments started: the random loop point q of the next loop and,
  // for each class, the solution there from which the straight segment to p* reached it (empty
  // where no path of the last loop did). `points` is null when there is no such set (no loop
  // run yet, a state resumed without it, or a point on the widened scale of long runs). Valid
  // until the solver runs again.
  struct Handover {
    VectorXc parameters;
    const std::vector<VectorXc>* points = nullptr;
  };
  Handover LastHandover() const;

 private:
  struct Loop {
    VectorXc q1, q2;
  };
  // The random point q_j; loop k is p* → q_k → q_{k+1} → p*.
  VectorXc LoopPoint(int j) const;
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
  std::int64_t segments_tracked_ = 0;
  int handover_loop_ = 0;
  std::vector<VectorXc> handover_;
  RemoteTrackers* remote_ = nullptr;
};

// How catchable the last classes were, relative to the random-permutation model: over the loops
// that started with at least half of the classes known at the end, the classes they found
// divided by the m·(S − f)/N the model expects (m = N − K missing before the loop, N = known at
// the end), at most 1; 1 when no loop qualifies. Alt's problem gives about 0.97-1 (late loops
// find what the model predicts); the five-point four-bar's W′ 0.93-0.99, because a few of its
// points are reached by few loops.
double ObservedCatchRate(const std::vector<LoopRecord>& loops);

// The scale of each parameter for random points near p* (monodromy's loop points, the trace
// test's and the cache's random point): |p*_i|, floored at floor_fraction times the
// root-mean-square of p* (so that parameters that are 0 at p* still move), and at 1e-12.
Eigen::VectorXd RandomPointScales(const VectorXc& base, double floor_fraction);

// Tracks a path around the loop p* → q1 → q2 → p* with `tracker`, from start.x at p* or, when
// start.at_q1, from start.x at q1 (skipping the first segment). The result's x is the
// endpoint; at_q2 receives the path's point at q2 (left empty if it failed before). Returns
// the number of segments tracked.
int TrackLoop(Tracker& tracker, const LoopStart& start, const VectorXc& base, const VectorXc& q1,
              const VectorXc& q2, PathResult& result, VectorXc& at_q2);

}  // namespace synth
