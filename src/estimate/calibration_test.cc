#include "src/estimate/calibration.h"

#include "src/core/random.h"
#include "src/estimate/capture_recapture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

namespace synth {
namespace {

TEST(SimulateMonodromyRun, GrowsTheKnownSetFromOneSolutionUntilItIsComplete) {
  const std::int64_t n = 500;
  for (std::uint64_t run = 0; run < 20; ++run) {
    RandomStream stream(0, run);
    const std::vector<LoopCounts> loops = SimulateMonodromyRun(n, 2, &stream);
    ASSERT_GE(loops.size(), 3u);
    EXPECT_EQ(loops.front().started, 1);
    std::int64_t known = 1;
    for (std::size_t k = 0; k < loops.size(); ++k) {
      const LoopCounts& loop = loops[k];
      EXPECT_EQ(loop.started, known) << "run " << run << " loop " << k;
      EXPECT_EQ(loop.ended, loop.started);  // no path fails in the simulation
      EXPECT_GE(loop.recaptured, 0);
      EXPECT_LE(loop.recaptured, loop.started);
      // Everything not recaptured is new, and R ≥ 2S − N because π(S) has S elements.
      EXPECT_GE(loop.recaptured, 2 * loop.started - n);
      known += loop.started - loop.recaptured;
    }
    EXPECT_EQ(known, n);
    // The last two loops start from the complete set; the one before them does not.
    const std::size_t last = loops.size() - 1;
    for (std::size_t k : {last - 1, last}) {
      EXPECT_EQ(loops[k].started, n);
      EXPECT_EQ(loops[k].recaptured, n);
    }
    EXPECT_LT(loops[last - 2].started, n);
  }
}

TEST(SimulateMonodromyRun, DependsOnTheStreamAlone) {
  RandomStream a(0, 7), b(0, 7), c(0, 8);
  const std::vector<LoopCounts> first = SimulateMonodromyRun(300, 1, &a);
  const std::vector<LoopCounts> again = SimulateMonodromyRun(300, 1, &b);
  const std::vector<LoopCounts> other = SimulateMonodromyRun(300, 1, &c);
  ASSERT_EQ(first.size(), again.size());
  bool differs = first.size() != other.size();
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].recaptured, again[k].recaptured);
    if (k < other.size() && first[k].recaptured != other[k].recaptured) differs = true;
  }
  EXPECT_TRUE(differs);
}

TEST(SimulateMonodromyRun, RecapturesAtTheHypergeometricRate) {
  // A loop from S known solutions sends them to a uniformly random S-subset, so
  // E[R] = S·S/N. Pool the loops whose S is in [100, 400) for N = 500 and compare Σ R with
  // Σ S²/N; the relative standard error of the sum is about 1%, so 5% can only fail on a bug.
  double recaptured = 0, expected = 0;
  for (std::uint64_t run = 0; run < 200; ++run) {
    RandomStream stream(3, run);
    for (const LoopCounts& loop : SimulateMonodromyRun(500, 0, &stream)) {
      if (loop.started < 100 || loop.started >= 400) continue;
      recaptured += static_cast<double>(loop.recaptured);
      expected += static_cast<double>(loop.started * loop.started) / 500.0;
    }
  }
  ASSERT_GT(expected, 1000.0);
  EXPECT_NEAR(recaptured / expected, 1.0, 0.05);
}

TEST(SimulateMonodromyRun, HandlesAPopulationOfOne) {
  RandomStream stream(0, 0);
  const std::vector<LoopCounts> loops = SimulateMonodromyRun(1, 2, &stream);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_EQ(loops[0].started, 1);
  EXPECT_EQ(loops[0].recaptured, 1);
}

TEST(Calibration, ChapmanIntervalsCoverTheTrueCountOnceRecapturesAreFrequent) {
  // The acceptance test of docs/algorithms.md §4: over 1000 simulated runs with N = 500,
  // the Chapman 95% interval covers N in at least 90% of the loops with R ≥ 20.
  CalibrationOptions options;
  options.population = 500;
  options.runs = 1000;
  options.extra_loops = 2;
  const std::vector<SimulatedLoop> loops = SimulateCalibration(options);
  const std::vector<std::int64_t> edges = {20};
  const std::vector<CoverageRow> rows = TabulateCoverage(loops, 500.0, edges);
  ASSERT_EQ(rows.size(), 1u);
  ASSERT_GT(rows[0].loops, 1000);
  EXPECT_EQ(rows[0].chapman.available, rows[0].loops);
  EXPECT_GE(rows[0].chapman.Rate(), 0.90) << rows[0].chapman.covered << " of " << rows[0].loops;

  // The same holds without the loops that start from the complete set (whose S = E = R = N
  // make the interval the single point N): those are not what makes the test pass.
  std::vector<SimulatedLoop> incomplete;
  for (const SimulatedLoop& loop : loops) {
    if (loop.counts.started < options.population) incomplete.push_back(loop);
  }
  const std::vector<CoverageRow> open_rows = TabulateCoverage(incomplete, 500.0, edges);
  ASSERT_GT(open_rows[0].loops, 1000);
  EXPECT_GE(open_rows[0].chapman.Rate(), 0.90)
      << open_rows[0].chapman.covered << " of " << open_rows[0].loops;
}

TEST(CramerRao, NoEstimateAtTheFirstHalfKnownLoopBeatsTheBound) {
  // Simulated runs on 1442 classes: the Schnabel estimate (window 3) at the first loop that
  // ends with half known scatters at least as much as the bound computed from those loops.
  const std::int64_t n = 1442;
  double sum_sq = 0;
  double sum_bound = 0;
  const int runs = 300;
  for (int run = 0; run < runs; ++run) {
    RandomStream stream(77, static_cast<std::uint64_t>(run));
    const std::vector<LoopCounts> loops = SimulateMonodromyRun(n, 0, &stream);
    std::size_t half = 0;
    for (std::int64_t known = 1; half < loops.size(); ++half) {
      known += loops[half].ended - loops[half].recaptured;
      if (2 * known >= n) break;
    }
    ASSERT_LT(half, loops.size());
    const std::size_t first = half >= 2 ? half - 2 : 0;
    const Estimate schnabel = Schnabel({loops.data() + first, half - first + 1});
    ASSERT_TRUE(schnabel.available);
    sum_sq += (schnabel.value - n) * (schnabel.value - n);
    sum_bound += CramerRaoStandardDeviation({loops.data(), half + 1}, n);
  }
  const double scatter = std::sqrt(sum_sq / runs);
  const double bound = sum_bound / runs;
  std::printf("half-known loop: Schnabel rms error %.1f, Cramer-Rao bound %.1f (of %lld)\n",
              scatter, bound, static_cast<long long>(n));
  EXPECT_GT(scatter, 0.85 * bound);
  EXPECT_GT(bound / n, 0.04) << "3% at half is within one standard deviation, not a guarantee";
}

TEST(Calibration, RecordsEveryLoopOfEveryRunInOrder) {
  CalibrationOptions options;
  options.population = 50;
  options.runs = 5;
  options.extra_loops = 1;
  options.seed = 9;
  const std::vector<SimulatedLoop> loops = SimulateCalibration(options);
  ASSERT_FALSE(loops.empty());
  int run = 0, loop = 0;
  for (const SimulatedLoop& record : loops) {
    if (record.run != run) {
      EXPECT_EQ(record.run, run + 1);
      run = record.run;
      loop = 0;
    }
    EXPECT_EQ(record.loop, loop++);
  }
  EXPECT_EQ(run, 4);
  // Run 2's records are SimulateMonodromyRun on RandomStream(seed, 2) with EstimateLoops on top.
  RandomStream stream(9, 2);
  const std::vector<LoopCounts> counts = SimulateMonodromyRun(50, 1, &stream);
  const std::vector<LoopEstimates> estimates = EstimateLoops(counts, EstimatorOptions{});
  std::size_t k = 0;
  for (const SimulatedLoop& record : loops) {
    if (record.run != 2) continue;
    ASSERT_LT(k, counts.size());
    EXPECT_EQ(record.counts.recaptured, counts[k].recaptured);
    EXPECT_EQ(record.estimates.chapman.value, estimates[k].chapman.value);
    EXPECT_EQ(record.estimates.schnabel.high, estimates[k].schnabel.high);
    ++k;
  }
  EXPECT_EQ(k, counts.size());
}

TEST(TabulateCoverage, BucketsLoopsByRecapturesAndCountsCoveredIntervals) {
  auto make = [](std::int64_t r, bool lp_covers, bool schnabel_available) {
    SimulatedLoop loop;
    loop.counts = {.started = 100, .ended = 100, .recaptured = r};
    loop.estimates.lincoln_petersen = {
        .available = r > 0, .value = 10, .low = lp_covers ? 5.0 : 11.0, .high = 20};
    loop.estimates.chapman = {
        .available = true, .value = 10, .low = 9, .high = r == 70 ? 9.5 : 10.0};
    loop.estimates.schnabel = {.available = schnabel_available,
                               .value = 10,
                               .low = 0,
                               .high = std::numeric_limits<double>::infinity()};
    return loop;
  };
  const std::vector<SimulatedLoop> loops = {make(0, false, false), make(1, true, true),
                                            make(4, false, true), make(5, true, false),
                                            make(70, true, true)};
  const std::vector<std::int64_t> edges = {1, 5, 50};
  const std::vector<CoverageRow> rows = TabulateCoverage(loops, 10.0, edges);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].min, 1);
  EXPECT_EQ(rows[0].max, 5);
  EXPECT_EQ(rows[2].max, kNoUpperBound);
  // [1, 5): R = 1 and R = 4.
  EXPECT_EQ(rows[0].loops, 2);
  EXPECT_EQ(rows[0].lincoln_petersen.available, 2);
  EXPECT_EQ(rows[0].lincoln_petersen.covered, 1);
  EXPECT_EQ(rows[0].lincoln_petersen.below, 0);  // the miss [11, 20] lies above the truth
  EXPECT_DOUBLE_EQ(rows[0].lincoln_petersen.Rate(), 0.5);
  EXPECT_EQ(rows[0].chapman.covered, 2);  // the truth 10 is the upper end: covered
  // [5, 50): R = 5 only, Schnabel unavailable there.
  EXPECT_EQ(rows[1].loops, 1);
  EXPECT_EQ(rows[1].schnabel.available, 0);
  EXPECT_TRUE(std::isnan(rows[1].schnabel.Rate()));
  // [50, ∞): R = 70, an infinite upper end covers.
  EXPECT_EQ(rows[2].loops, 1);
  EXPECT_EQ(rows[2].schnabel.covered, 1);
  EXPECT_EQ(rows[2].chapman.covered, 0);  // [9, 9.5] lies below the truth
  EXPECT_EQ(rows[2].chapman.below, 1);
}

TEST(TabulateCoverage, CanGroupByTheKnownCountInstead) {
  std::vector<SimulatedLoop> loops(3);
  loops[0].counts = {.started = 10, .ended = 10, .recaptured = 9};
  loops[1].counts = {.started = 40, .ended = 40, .recaptured = 1};
  loops[2].counts = {.started = 50, .ended = 50, .recaptured = 50};
  for (SimulatedLoop& loop : loops) {
    loop.estimates.chapman = {.available = true, .value = 50, .low = 45, .high = 55};
  }
  const std::vector<std::int64_t> edges = {0, 25, 50};
  const std::vector<CoverageRow> rows = TabulateCoverage(loops, 50.0, edges, CoverageKey::kStarted);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].loops, 1);  // S = 10
  EXPECT_EQ(rows[1].loops, 1);  // S = 40
  EXPECT_EQ(rows[2].loops, 1);  // S = 50
  EXPECT_EQ(rows[2].chapman.covered, 1);
  EXPECT_EQ(rows[2].lincoln_petersen.available, 0);
}

TEST(CalibrationOptions, RejectsBadFieldsAndNamesThem) {
  auto expect_rejected = [](CalibrationOptions options, const std::string& field) {
    std::string why;
    EXPECT_FALSE(options.Validate(&why)) << field;
    EXPECT_NE(why.find(field), std::string::npos) << why;
  };
  std::string why;
  EXPECT_TRUE(CalibrationOptions{}.Validate(&why));
  CalibrationOptions options;
  options.population = 0;
  expect_rejected(options, "population");
  options = CalibrationOptions{};
  options.runs = 0;
  expect_rejected(options, "runs");
  options = CalibrationOptions{};
  options.extra_loops = -1;
  expect_rejected(options, "extra_loops");
  options = CalibrationOptions{};
  options.estimator.window = 0;
  expect_rejected(options, "estimator.window");
}

}  // namespace
}  // namespace synth
