#include "src/solver/monodromy.h"

#include "src/core/random.h"
#include "src/solver/expression.h"
#include "src/solver/start_pair.h"
#include "src/solver/test_systems.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>

namespace synth {
namespace {

struct SolveRun {
  MonodromySummary summary;
  std::vector<VectorXc> points;
  double worst_residual = 0;
};

SolveRun SolveFromAutomaticStart(const PolynomialSystem& system, std::uint64_t seed, int threads,
                                 std::vector<SymmetryMap> symmetries = {}) {
  const Evaluator evaluator(system);
  RandomStream rng(seed, 99);
  StartPair pair;
  std::string why;
  EXPECT_TRUE(MakeAffineStartPair(system, evaluator, rng, &pair, &why)) << why;
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  MonodromySolver solver(system, std::move(symmetries), options);
  SolveRun run;
  run.summary = solver.Solve(pair.p, {pair.x}, {});
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  VectorXc f(system.num_equations());
  for (int i = 0; i < solver.solutions().num_points(); ++i) {
    run.points.push_back(solver.solutions().point(i));
    evaluator.Evaluate(run.points.back().data(), pair.p.data(), f.data(), ws);
    run.worst_residual = std::max(run.worst_residual, f.cwiseAbs().maxCoeff());
  }
  return run;
}

TEST(Monodromy, FindsAllSolutionsOfDenseQuadratics) {
  for (int n : {6, 8}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const SolveRun run = SolveFromAutomaticStart(DenseQuadraticFamily(n), seed, 2);
      EXPECT_EQ(run.summary.points, 1 << n) << "n=" << n << " seed=" << seed;
      EXPECT_EQ(run.summary.termination, MonodromyTermination::kStaleLoops);
      EXPECT_LT(run.worst_residual, 1e-10);
    }
  }
}

TEST(Monodromy, FindsAllSixtyFourSolutionsOfParameterizedKatsuraSix) {
  const SolveRun run = SolveFromAutomaticStart(KatsuraFamily(6), 3, 2);
  EXPECT_EQ(run.summary.points, 64);
  EXPECT_LT(run.worst_residual, 1e-10);
}

TEST(Monodromy, FindsTheMixedVolumeOfCyclicFive) {
  const SolveRun run = SolveFromAutomaticStart(CyclicFamily(5), 2, 2);
  EXPECT_EQ(run.summary.points, 70);
  EXPECT_LT(run.worst_residual, 1e-10);
}

std::vector<VectorXc> Sorted(std::vector<VectorXc> points) {
  std::sort(points.begin(), points.end(), [](const VectorXc& a, const VectorXc& b) {
    for (int i = 0; i < a.size(); ++i) {
      if (a[i].real() != b[i].real()) return a[i].real() < b[i].real();
      if (a[i].imag() != b[i].imag()) return a[i].imag() < b[i].imag();
    }
    return false;
  });
  return points;
}

TEST(Monodromy, ResultsDependOnTheSeedAloneNotOnThreads) {
  const SolveRun one = SolveFromAutomaticStart(DenseQuadraticFamily(6), 4, 1);
  const SolveRun two = SolveFromAutomaticStart(DenseQuadraticFamily(6), 4, 2);
  ASSERT_EQ(one.summary.loops.size(), two.summary.loops.size());
  for (std::size_t k = 0; k < one.summary.loops.size(); ++k) {
    EXPECT_EQ(one.summary.loops[k].started, two.summary.loops[k].started);
    EXPECT_EQ(one.summary.loops[k].ended, two.summary.loops[k].ended);
    EXPECT_EQ(one.summary.loops[k].recaptured, two.summary.loops[k].recaptured);
  }
  EXPECT_EQ(Sorted(one.points), Sorted(two.points));
}

TEST(Monodromy, WorksModuloASymmetry) {
  // x_i -> -x_i is a symmetry of the dense quadratic family with all linear terms zero; use
  // a system with only even monomials: x_i^2 and x_j x_k and constants, parameterized.
  const PolynomialSystem system = EvenQuadraticFamily(4);
  const SymmetryMap negate = NegationSymmetry(system);
  const SolveRun run = SolveFromAutomaticStart(system, 5, 2, {negate});
  EXPECT_EQ(run.summary.points, 16);
  EXPECT_EQ(run.summary.classes, 8);
  EXPECT_EQ(run.summary.orbit_size, 2);
  for (const LoopRecord& loop : run.summary.loops) EXPECT_LE(loop.started, 8);
}

StartPair AffineStartPairOf(const PolynomialSystem& system, std::uint64_t seed) {
  const Evaluator evaluator(system);
  RandomStream rng(seed, 99);
  StartPair pair;
  EXPECT_TRUE(MakeAffineStartPair(system, evaluator, rng, &pair, nullptr));
  return pair;
}

MonodromyOptions OptionsWith(std::uint64_t seed, int threads) {
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  return options;
}

// Two runs that must be one: the same loops, segments and points in the same order.
void ExpectSameRun(const MonodromySummary& a, const SolutionSet& a_set, const MonodromySummary& b,
                   const SolutionSet& b_set) {
  ASSERT_EQ(a.loops.size(), b.loops.size());
  for (std::size_t k = 0; k < a.loops.size(); ++k) {
    EXPECT_EQ(a.loops[k].started, b.loops[k].started) << k;
    EXPECT_EQ(a.loops[k].recaptured, b.loops[k].recaptured) << k;
    EXPECT_EQ(a.loops[k].known_after, b.loops[k].known_after) << k;
    EXPECT_EQ(a.loops[k].jumps, b.loops[k].jumps) << k;
    EXPECT_EQ(a.loops[k].failed, b.loops[k].failed) << k;
  }
  EXPECT_EQ(a.segments_tracked, b.segments_tracked);
  ASSERT_EQ(a_set.num_points(), b_set.num_points());
  for (int i = 0; i < a_set.num_points(); ++i) {
    EXPECT_EQ(a_set.point(i), b_set.point(i)) << "point " << i;
  }
}

TEST(Monodromy, ResumingFromACheckpointReproducesTheRun) {
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = AffineStartPairOf(system, 7);
  const MonodromyOptions options = OptionsWith(7, 2);
  MonodromySolver full(system, {}, options);
  const MonodromySummary full_summary = full.Solve(pair.p, {pair.x}, {});

  // Stop after three loops, then resume from the state saved at that point.
  MonodromySolver first(system, {}, options);
  MonodromyState saved;
  MonodromyCallbacks callbacks;
  callbacks.on_checkpoint = [&saved](const MonodromyStateView& s) { saved = s.ToState(); };
  callbacks.on_loop = [](const LoopRecord& record, const SolutionSet&) { return record.loop < 3; };
  first.Solve(pair.p, {pair.x}, callbacks);
  ASSERT_EQ(saved.loops.size(), 3u);
  MonodromySolver second(system, {}, options);
  const MonodromySummary resumed = second.Resume(saved, {});
  ASSERT_EQ(resumed.loops.size(), full_summary.loops.size());
  for (std::size_t k = 0; k < resumed.loops.size(); ++k) {
    EXPECT_EQ(resumed.loops[k].started, full_summary.loops[k].started);
    EXPECT_EQ(resumed.loops[k].recaptured, full_summary.loops[k].recaptured);
  }
  EXPECT_EQ(resumed.points, 64);
  EXPECT_EQ(resumed.segments_tracked, full_summary.segments_tracked);
  for (int i = 0; i < full.solutions().num_points(); ++i) {
    EXPECT_EQ(second.solutions().point(i), full.solutions().point(i)) << "point " << i;
  }
}

// Solves with `options` twice: once to the end, and once stopped by an interrupt that
// `interrupt_when` raises on a progress report, then resumed from the state saved last; the
// two must be one run. Returns the saved state, and in *classes_when_stopped the classes the
// interrupted solver held.
MonodromyState InterruptResumeAndCompare(
    const PolynomialSystem& system, const StartPair& pair, const MonodromyOptions& options,
    const std::function<bool(const PassProgress&)>& interrupt_when, int* classes_when_stopped) {
  MonodromySolver full(system, {}, options);
  const MonodromySummary full_summary = full.Solve(pair.p, {pair.x}, {});
  MonodromySolver first(system, {}, options);
  std::atomic<bool> interrupt{false};
  MonodromyState saved;
  MonodromyCallbacks callbacks;
  callbacks.on_checkpoint = [&saved](const MonodromyStateView& s) { saved = s.ToState(); };
  callbacks.on_progress = [&](const PassProgress& progress) {
    if (interrupt_when(progress)) interrupt.store(true);
  };
  const MonodromySummary stopped = first.Solve(pair.p, {pair.x}, callbacks, &interrupt);
  EXPECT_EQ(stopped.termination, MonodromyTermination::kInterrupted);
  *classes_when_stopped = first.solutions().num_classes();
  MonodromySolver second(system, {}, options);
  const MonodromySummary resumed = second.Resume(saved, {});
  ExpectSameRun(resumed, second.solutions(), full_summary, full.solutions());
  return saved;
}

TEST(Monodromy, MergesDuringAPassAndAnInterruptMidPassResumesToTheSameRun) {
  const PolynomialSystem system = DenseQuadraticFamily(8);
  const StartPair pair = AffineStartPairOf(system, 3);
  MonodromyOptions options = OptionsWith(3, 2);
  options.callback_interval_seconds = 1e-3;
  // Interrupt a pass of at least 64 paths once half of it is done; by then the merge has
  // added some of its new classes (known > the pass's starts).
  bool merged_mid_pass = false;
  int classes_when_stopped = 0;
  const MonodromyState saved = InterruptResumeAndCompare(
      system, pair, options,
      [&](const PassProgress& progress) {
        if (progress.paths_total >= 64 && progress.retracks_total == 0 &&
            progress.known > progress.paths_total) {
          merged_mid_pass = true;
        }
        return progress.paths_total >= 64 && 2 * progress.paths_done >= progress.paths_total;
      },
      &classes_when_stopped);
  EXPECT_TRUE(merged_mid_pass);
  EXPECT_GT(saved.pending_loop, 0);
  EXPECT_FALSE(saved.pending.empty());
  // The interrupted solver is back at the classes of the pass's start, as saved.
  EXPECT_EQ(classes_when_stopped, static_cast<int>(saved.representatives.size()));
}

// A loose tracker (large steps, a weak corrector): paths jump onto each other.
MonodromyOptions LooseTrackerOptions(std::uint64_t seed, int threads) {
  MonodromyOptions options = OptionsWith(seed, threads);
  options.tracker.initial_step = 0.5;
  options.tracker.max_step_growth = 100.0;
  options.tracker.contraction_bound = 0.9;
  options.tracker.max_predictor_error = 1.0;
  options.tracker.corrector_tolerance = 1e-3;
  return options;
}

TEST(Monodromy, PathsThatMeetAreRetrackedOnEveryThreadWithTheResultOfOne) {
  // The re-tracking of the colliding paths, spread over the threads, must not depend on them.
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = AffineStartPairOf(system, 5);
  MonodromySolver one(system, {}, LooseTrackerOptions(5, 1));
  const MonodromySummary one_summary = one.Solve(pair.p, {pair.x}, {});
  MonodromySolver three(system, {}, LooseTrackerOptions(5, 3));
  const MonodromySummary three_summary = three.Solve(pair.p, {pair.x}, {});
  std::int64_t jumps = 0;
  for (const LoopRecord& r : one_summary.loops) jumps += r.jumps;
  EXPECT_GT(jumps, 0);
  ExpectSameRun(one_summary, one.solutions(), three_summary, three.solutions());
}

TEST(Monodromy, AnInterruptWhilePathsThatMetAreRetrackedResumesToTheSameRun) {
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = AffineStartPairOf(system, 5);
  MonodromyOptions options = LooseTrackerOptions(5, 2);
  options.callback_interval_seconds = 1e-4;
  int classes_when_stopped = 0;
  const MonodromyState saved = InterruptResumeAndCompare(
      system, pair, options,
      [](const PassProgress& progress) { return progress.retracks_total > 0; },
      &classes_when_stopped);
  EXPECT_GT(saved.pending_loop, 0);
  // The whole pass was tracked before the re-tracking began.
  EXPECT_EQ(saved.pending.size(), static_cast<std::size_t>(saved.representatives.size()));
  EXPECT_EQ(classes_when_stopped, static_cast<int>(saved.representatives.size()));
}

TEST(Monodromy, ConsecutiveLoopsShareASegment) {
  // Loop k+1 starts where loop k's last segment began, for every class that segment reached:
  // about two segments per path instead of three. A handover point that belonged to another
  // class, or to no solution, would show as failed paths, collisions or a short count.
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = AffineStartPairOf(system, 3);
  MonodromySolver solver(system, {}, OptionsWith(3, 2));
  const MonodromySummary summary = solver.Solve(pair.p, {pair.x}, {});
  EXPECT_EQ(summary.points, 64);
  std::int64_t jumps = 0;
  std::int64_t reached_before = 0;  // classes the previous loop's last segment reached
  std::int64_t fresh_starts = 0;    // paths that start at p*
  for (const LoopRecord& r : summary.loops) {
    jumps += r.jumps;
    fresh_starts += r.started - reached_before;
    reached_before = r.ended;
  }
  EXPECT_EQ(summary.path_failures, 0);
  EXPECT_EQ(jumps, 0);
  // Every path tracks q1 → q2 → p*, and those that start at p* also p* → q1.
  EXPECT_EQ(summary.segments_tracked, 2 * summary.paths_tracked + fresh_starts);
  EXPECT_LT(summary.segments_tracked, 5 * summary.paths_tracked / 2);
}

TEST(Monodromy, TheLastHandoverIsASetOfDistinctSolutionsAtTheNextLoopPoint) {
  // The trace test runs on these points instead of moving the set from p*: each must solve
  // F(x; q) = 0 at the handover's q, no two may coincide, and every class the last loop's final
  // segments reached has one.
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = AffineStartPairOf(system, 3);
  MonodromySolver solver(system, {}, OptionsWith(3, 2));
  EXPECT_EQ(solver.LastHandover().points, nullptr);  // before any loop
  const MonodromySummary summary = solver.Solve(pair.p, {pair.x}, {});
  ASSERT_EQ(summary.points, 64);
  const MonodromySolver::Handover handover = solver.LastHandover();
  ASSERT_NE(handover.points, nullptr);
  ASSERT_EQ(handover.points->size(), 64u);
  EXPECT_GT((handover.parameters - pair.p).norm(), 1e-3 * pair.p.norm());
  const Evaluator evaluator(system);
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  VectorXc f(system.num_equations());
  SolutionSet distinct(system, {}, 1e-8, 1);
  int with_point = 0;
  for (const VectorXc& x : *handover.points) {
    if (x.size() == 0) continue;
    ++with_point;
    evaluator.Evaluate(x.data(), handover.parameters.data(), f.data(), ws);
    EXPECT_LT(f.cwiseAbs().maxCoeff(), 1e-8 * std::max(1.0, x.cwiseAbs().maxCoeff()));
    EXPECT_LT(distinct.FindClass(x), 0) << "two handover points coincide";
    distinct.InsertClass(x, handover.parameters);
  }
  EXPECT_EQ(with_point, summary.loops.back().ended);
}

LoopRecord Loop(int loop, std::int64_t started, std::int64_t new_classes, std::int64_t failed) {
  LoopRecord r;
  r.loop = loop;
  r.started = started;
  r.new_classes = new_classes;
  r.failed = failed;
  r.known_after = started + new_classes;
  r.ended = started - failed;
  r.recaptured = r.ended - new_classes;
  return r;
}

TEST(ObservedCatchRate, ComparesTheLateLoopsWithTheRandomPermutationModel) {
  EXPECT_EQ(ObservedCatchRate({}), 1.0);
  // The end of Alt's seed-1 log: loops that start from at least 721 of 1442 classes.
  const std::vector<LoopRecord> alt = {Loop(10, 439, 300, 1),  Loop(11, 739, 348, 1),
                                       Loop(12, 1087, 258, 0), Loop(13, 1345, 90, 0),
                                       Loop(14, 1435, 7, 0),   Loop(15, 1442, 0, 0)};
  // Expected 703·738/1442 + 355·1087/1442 + 97·1345/1442 + 7·1435/1442 = 724.8; found 703.
  const double alt_expected = (703 * 738.0 + 355 * 1087.0 + 97 * 1345.0 + 7 * 1435.0) / 1442.0;
  EXPECT_NEAR(ObservedCatchRate(alt), 703.0 / alt_expected, 1e-12);
  EXPECT_NEAR(ObservedCatchRate(alt), 0.970, 1e-3);
  // A tail that finds few of the last points: 945 → 952 in four loops of 945..951 starts.
  const std::vector<LoopRecord> uneven = {Loop(15, 945, 3, 0), Loop(16, 948, 1, 0),
                                          Loop(17, 949, 1, 0), Loop(18, 950, 2, 0)};
  const double expected = (7 * 945.0 + 4 * 948.0 + 3 * 949.0 + 2 * 950.0) / 952.0;
  EXPECT_NEAR(ObservedCatchRate(uneven), 7.0 / expected, 1e-12);
  // More found than expected is capped at the model.
  EXPECT_EQ(ObservedCatchRate({Loop(1, 10, 10, 0)}), 1.0);
}

TEST(Monodromy, StopsLaterWhenTheLastClassesWereHardToCatch) {
  // Three stale loops on 100 classes, after a late loop that found all it could, and after late
  // loops that found 50 of the 74.2 classes the model expects (catch rate 0.67, so each stale
  // loop counts as a miss with probability 0.34): the bound 1e-3 is met by the first log only.
  MonodromyOptions options;
  options.stale_loops = 1;
  options.stale_miss_bound = 1e-3;
  options.threads = 1;
  auto stops = [&](std::vector<LoopRecord> loops) {
    MonodromyState state;
    state.base_parameters = VectorXc::Zero(1);
    for (int i = 0; i < 3; ++i)
      loops.push_back(Loop(static_cast<int>(loops.size()) + 1, 100, 0, 0));
    state.loops = loops;
    state.stale = 3;
    PolynomialSystem system;
    system.variables = {"x"};
    system.parameters = {"a"};
    system.equations.push_back(
        *ParseExpression("x^2 - a", system.variables, system.parameters, *system.pool));
    state.base_parameters[0] = Complex(4, 0);
    state.representatives = {VectorXc::Constant(1, Complex(2, 0))};
    MonodromySolver solver(system, {}, options);
    return solver.Resume(state, {}).loops.size() == loops.size();
  };
  EXPECT_TRUE(stops({Loop(1, 50, 50, 0)}));
  EXPECT_FALSE(stops({Loop(1, 50, 4, 0), Loop(2, 54, 4, 0), Loop(3, 58, 42, 0)}));
}

TEST(Monodromy, SmallImprimitiveFamiliesAreSolvedCompletelyForEverySeed) {
  // Small monodromy groups break the stopping rule's random-permutation model: in a product of
  // Z/2's a loop flips a given sign in a fixed fraction of the loops, whatever the number of
  // known classes, so a few stale loops prove little. The stale_min_paths floor makes small
  // problems run many cheap confirming loops; with it every seed finds every solution.
  struct Family {
    const char* name;
    PolynomialSystem system;
    int count;
  };
  const std::vector<Family> families = {{"quadratic", QuadraticExampleFamily(), 4},
                                        {"squares2", DecoupledSquaresFamily(2), 4},
                                        {"squares3", DecoupledSquaresFamily(3), 8},
                                        {"tower3", SquareRootTowerFamily(3), 8}};
  for (const Family& family : families) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const SolveRun run = SolveFromAutomaticStart(family.system, seed, 1);
      EXPECT_EQ(run.summary.points, family.count)
          << family.name << " seed=" << seed << ": " << run.summary.BriefReport();
      EXPECT_EQ(run.summary.termination, MonodromyTermination::kStaleLoops)
          << family.name << " seed=" << seed;
      EXPECT_LT(run.worst_residual, 1e-10) << family.name << " seed=" << seed;
    }
  }
}

// Remote trackers stand-in: tracks what it claims on its own thread, in batches, as an MPI
// leader does with its workers, and counts the paths it took.
class InProcessRemote : public RemoteTrackers {
 public:
  InProcessRemote(const Evaluator& evaluator, const TrackerOptions& options)
      : tracker_(evaluator, options) {}
  void TrackPass(const LoopPass& pass) override {
    int indices[4];
    for (int count = pass.claim(4, indices); count > 0; count = pass.claim(4, indices)) {
      for (int k = 0; k < count; ++k) {
        PathResult result;
        VectorXc at_q2;
        const int segments = TrackLoop(tracker_, pass.start(indices[k]), *pass.base, *pass.q1,
                                       *pass.q2, result, at_q2);
        pass.finish(indices[k], std::move(result), std::move(at_q2), segments);
        ++paths_;
      }
    }
  }
  long paths() const { return paths_; }

 private:
  Tracker tracker_;
  long paths_ = 0;
};

TEST(Monodromy, RemoteTrackersShareThePassesAndTheResultIsTheSame) {
  const PolynomialSystem system = DenseQuadraticFamily(6);
  const StartPair pair = AffineStartPairOf(system, 5);
  const MonodromyOptions options = OptionsWith(5, 1);
  MonodromySolver local(system, {}, options);
  const MonodromySummary local_summary = local.Solve(pair.p, {pair.x}, {});
  MonodromySolver shared(system, {}, options);
  InProcessRemote remote(shared.evaluator(), shared.tracker_options());
  shared.SetRemoteTrackers(&remote);
  const MonodromySummary shared_summary = shared.Solve(pair.p, {pair.x}, {});

  EXPECT_EQ(shared_summary.points, 64);
  EXPECT_GT(remote.paths(), 0) << "the remote trackers took part";
  EXPECT_LT(remote.paths(), shared_summary.paths_tracked) << "and so did the local thread";
  ASSERT_EQ(shared_summary.loops.size(), local_summary.loops.size());
  for (std::size_t k = 0; k < local_summary.loops.size(); ++k) {
    EXPECT_EQ(shared_summary.loops[k].ended, local_summary.loops[k].ended);
    EXPECT_EQ(shared_summary.loops[k].recaptured, local_summary.loops[k].recaptured);
    EXPECT_EQ(shared_summary.loops[k].known_after, local_summary.loops[k].known_after);
  }
  ASSERT_EQ(shared.solutions().num_points(), local.solutions().num_points());
  for (int i = 0; i < local.solutions().num_points(); ++i) {
    EXPECT_EQ(shared.solutions().point(i), local.solutions().point(i)) << "point " << i;
  }
}

// Monodromy (one thread, one stale loop) on the system of two equations in x, y with
// parameters a, b, from one start.
MonodromySummary SolveTwoEquations(const char* first, const char* second, const VectorXc& p,
                                   const VectorXc& start, std::uint64_t seed) {
  PolynomialSystem system;
  system.variables = {"x", "y"};
  system.parameters = {"a", "b"};
  for (const char* text : {first, second}) {
    system.equations.push_back(
        *ParseExpression(text, system.variables, system.parameters, *system.pool));
  }
  MonodromyOptions options;
  options.seed = seed;
  options.threads = 1;
  options.stale_loops = 1;
  MonodromySolver solver(system, {}, options);
  return solver.Solve(p, {start}, {});
}

TEST(Monodromy, AcceptsAStartThatNewtonRefinesOnlyToItsConditioning) {
  // Two nearly parallel lines: condition about 1e7, so Newton's updates stall near 1e-9,
  // far above the 1e-13 a well-conditioned start reaches, yet the start is a regular solution.
  VectorXc p(2);
  p << Complex(3.0, 1.0), Complex(3.0 + 1e-6, 1.0 - 2e-7);
  VectorXc start(2);
  start[1] = (p[1] - p[0]) / 1e-7;
  start[0] = p[0] - start[1];
  const MonodromySummary summary =
      SolveTwoEquations("x + y - a", "x + (1 + 1e-7)*y - b", p, start, 4);
  EXPECT_NE(summary.termination, MonodromyTermination::kFailed) << summary.message;
  EXPECT_EQ(summary.points, 1);
}

TEST(Monodromy, KeepsARegularSolutionWithAConditionEstimateAboveTenToTheTen) {
  // Two nearly parallel equations (their x-derivatives agree, their y-derivatives differ by
  // 1e-10): the solution x² = a − b, y = b is regular with a condition estimate of about 7e10.
  // The seven-pose Watt I problem has such solutions (estimates 6.5e10 and 2.5e11), which a
  // cap of 1e10 rejected in every loop.
  VectorXc p(2);
  p << Complex(0.6, 0.8), Complex(0.3, -0.2);
  VectorXc start(2);
  start[0] = std::sqrt(p[0] - p[1]);
  start[1] = p[1];
  const MonodromySummary summary =
      SolveTwoEquations("x^2 + y - a", "x^2 + (1 + 1e-10)*y - a - 1e-10*b", p, start, 2);
  ASSERT_NE(summary.termination, MonodromyTermination::kFailed) << summary.message;
  EXPECT_GE(summary.points, 1);
}

TEST(SolutionSet, MergesTwoComputationsOfAnIllConditionedPointWithinTheirAccuracy) {
  PolynomialSystem system;
  system.variables = {"x", "y"};
  system.equations = {system.pool->Variable(0), system.pool->Variable(1)};
  SolutionSet set(system, {}, 1e-8, 1);
  VectorXc x(2);
  x << Complex(6e5, 1.0), Complex(-2.0, 3e5);
  VectorXc y = x;
  y[0] += Complex(0.0, 6e5 * 2e-7);  // 2e-7 relative: outside the tolerance of 1e-8
  const VectorXc p(0);
  EXPECT_EQ(set.InsertClass(x, p), 0);
  EXPECT_EQ(set.FindPoint(y), -1);
  // A point whose condition estimate is 1e9 is known to about 1e-6 relative.
  const double accuracy = AccuracyFromCondition(1e9);
  EXPECT_GT(accuracy, 1e-6);
  EXPECT_LT(accuracy, 1e-5);
  EXPECT_EQ(set.FindPoint(y, accuracy), 0);
  // A stored inaccurate point is matched even when the query claims full accuracy.
  SolutionSet loose(system, {}, 1e-8, 1);
  loose.InsertClass(x, p, accuracy);
  EXPECT_EQ(loose.FindPoint(y), 0);
  VectorXc far = x;
  far[1] += Complex(3.0, 0.0);  // 5e-6 of the largest coordinate: beyond both
  EXPECT_EQ(loose.FindPoint(far), -1);
}

TEST(SolutionSet, FindsIndexedAndLoosePointsAmongManyAndNothingElse) {
  // Points known to 1e-3 are kept outside the spatial index; lookups must still find them
  // (from either side) and must still find and separate the indexed points.
  PolynomialSystem system;
  system.variables = {"x", "y", "z"};
  system.equations = {system.pool->Variable(0), system.pool->Variable(1), system.pool->Variable(2)};
  SolutionSet set(system, {}, 1e-8, 3);
  RandomStream rng(8, 1);
  const VectorXc p(0);
  std::vector<VectorXc> points;
  for (int k = 0; k < 2000; ++k) {
    points.push_back(10.0 * rng.ComplexNormalVector(3));
    const bool loose = k % 500 == 7;
    ASSERT_EQ(set.InsertClass(points.back(), p, loose ? 1e-3 : 0.0), k);
  }
  for (int k = 0; k < 2000; ++k) {
    const double scale = std::max(1.0, points[static_cast<std::size_t>(k)].cwiseAbs().maxCoeff());
    VectorXc near = points[static_cast<std::size_t>(k)];
    near[1] += Complex(0.0, 0.5e-8 * scale);
    EXPECT_EQ(set.FindPoint(near), k);
    VectorXc off = points[static_cast<std::size_t>(k)];
    const bool loose = k % 500 == 7;
    off[2] += Complex((loose ? 2e-3 : 2e-8) * scale, 0.0);
    EXPECT_EQ(set.FindPoint(off), -1) << "point " << k;
    if (loose) {
      VectorXc within = points[static_cast<std::size_t>(k)];
      within[0] += Complex(0.5e-3 * scale, 0.0);
      EXPECT_EQ(set.FindPoint(within), k);
      EXPECT_EQ(set.FindPoint(within, 1e-3), k);
    }
  }
}

TEST(SolutionSet, FindsPointsOfEveryScaleWithinTheirToleranceAndNoOthers) {
  // Scales from 1 to 1e6 in one set (the keys are divided by the scale, and the window must
  // still cover the tolerance of each pair), 1% of the points known only to 1e-4.
  PolynomialSystem system;
  system.variables = {"x", "y", "z", "w"};
  for (int i = 0; i < 4; ++i) system.equations.push_back(system.pool->Variable(i));
  SolutionSet set(system, {}, 1e-8, 4);
  RandomStream rng(10, 1);
  const VectorXc p(0);
  std::vector<VectorXc> points;
  std::vector<double> accuracies;
  for (int k = 0; k < 3000; ++k) {
    points.push_back(std::pow(10.0, 6 * rng.Uniform()) * rng.ComplexNormalVector(4));
    accuracies.push_back(k % 100 == 1 ? 1e-4 : 0.0);
    ASSERT_EQ(set.InsertClass(points.back(), p, accuracies.back()), k);
  }
  for (int k = 0; k < 3000; ++k) {
    const VectorXc& x = points[static_cast<std::size_t>(k)];
    const double radius = std::max(1e-8, accuracies[static_cast<std::size_t>(k)]) *
                          std::max(1.0, x.cwiseAbs().maxCoeff());
    for (int i = 0; i < 4; ++i) {
      VectorXc near = x;
      near[i] += Complex(0.0, 0.9 * radius);
      EXPECT_EQ(set.FindPoint(near), k) << k << " " << i;
      VectorXc off = x;
      off[i] += Complex(1.1 * radius, 0.0);
      EXPECT_EQ(set.FindPoint(off), -1) << k << " " << i;
    }
  }
}

TEST(SolutionSet, TruncatingClassesRestoresTheEarlierSetWithItsPointsInPlace) {
  // Orbits of size 2 under x ↦ −x (both coordinates), with indexed and loose points.
  PolynomialSystem system;
  system.variables = {"x", "y"};
  system.equations = {system.pool->Variable(0), system.pool->Variable(1)};
  SymmetryMap negate;
  negate.images = {system.pool->Neg(system.pool->Variable(0)),
                   system.pool->Neg(system.pool->Variable(1))};
  const std::vector<SymmetryMap> negation = {negate};
  SolutionSet set(system, negation, 1e-8, 2);
  RandomStream rng(9, 1);
  const VectorXc p(0);
  std::vector<VectorXc> points;
  for (int k = 0; k < 300; ++k) {
    points.push_back(rng.ComplexNormalVector(2));
    ASSERT_EQ(set.InsertClass(points.back(), p, k % 50 == 3 ? 1e-3 : 0.0), k);
  }
  const VectorXc* kept = &set.representative(99);
  set.TruncateClasses(100);
  EXPECT_EQ(set.num_classes(), 100);
  EXPECT_EQ(set.num_points(), 200);
  EXPECT_EQ(set.orbit_size(), 2);
  EXPECT_EQ(&set.representative(99), kept);
  for (int k = 0; k < 300; ++k) {
    const int expected = k < 100 ? k : -1;
    EXPECT_EQ(set.FindClass(points[static_cast<std::size_t>(k)]), expected) << k;
    EXPECT_EQ(set.FindClass(-points[static_cast<std::size_t>(k)]), expected) << k;
  }
  // The removed classes come back under their old indices.
  for (int k = 100; k < 300; ++k) {
    ASSERT_EQ(set.InsertClass(points[static_cast<std::size_t>(k)], p, k % 50 == 3 ? 1e-3 : 0.0), k);
  }
  EXPECT_EQ(set.num_points(), 600);
  set.TruncateClasses(300);  // nothing to remove
  EXPECT_EQ(set.num_classes(), 300);
}

TEST(StartPair, RefusesSystemsNotAffineInTheParameters) {
  PolynomialSystem system;
  system.variables = {"x"};
  system.parameters = {"a"};
  system.equations = {
      *ParseExpression("x^2 - a^2", system.variables, system.parameters, *system.pool)};
  const Evaluator evaluator(system);
  RandomStream rng(1, 1);
  StartPair pair;
  std::string why;
  EXPECT_FALSE(MakeAffineStartPair(system, evaluator, rng, &pair, &why));
  EXPECT_NE(why.find("affine"), std::string::npos);
}

}  // namespace
}  // namespace synth
