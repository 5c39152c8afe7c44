#include "src/estimate/capture_recapture.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace synth {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Relative tolerance for hand-computed values: far below any formula slip, far above rounding.
void ExpectClose(double actual, double expected) {
  EXPECT_NEAR(actual, expected, 1e-12 * std::max(1.0, std::abs(expected)))
      << "actual " << actual << " expected " << expected;
}

void ExpectEstimate(const Estimate& estimate, double value, double low, double high) {
  ASSERT_TRUE(estimate.available);
  ExpectClose(estimate.value, value);
  ExpectClose(estimate.low, low);
  if (std::isinf(high)) {
    EXPECT_EQ(estimate.high, high);
  } else {
    ExpectClose(estimate.high, high);
  }
}

TEST(LincolnPetersen, MatchesTheHandComputedEstimateAndInterval) {
  // S = E = 10, R = 5: β = 10·10/5 = 20.
  // Var = 11·11·(10−5)·(10−5) / (6²·7) = 3025/252 = 12.003968253968...
  // √Var = 3.464675..., 1.96·√Var = 6.790761698..., interval (13.209238302, 26.790761698).
  ExpectEstimate(LincolnPetersen({.started = 10, .ended = 10, .recaptured = 5}), 20.0,
                 13.209238301600884, 26.790761698399116);
}

TEST(LincolnPetersen, UsesBothUnrecapturedSetsWhenPathsFail) {
  // S = 20, E = 18 (two paths failed), R = 6: β = 20·18/6 = 60.
  // Var = 21·19·14·12 / (7²·8) = 67032/392 = 171 exactly; 1.96·√171 = 25.630325788...
  ExpectEstimate(LincolnPetersen({.started = 20, .ended = 18, .recaptured = 6}), 60.0,
                 60.0 - 1.96 * std::sqrt(171.0), 60.0 + 1.96 * std::sqrt(171.0));
  ExpectEstimate(LincolnPetersen({.started = 20, .ended = 18, .recaptured = 6}), 60.0,
                 34.369674211980836, 85.63032578801916);
}

TEST(LincolnPetersen, ScalesTheIntervalWithZ) {
  // S = E = 10, R = 5 with z = 1: 20 ± √(3025/252) = 20 ± 3.464674335917916.
  ExpectEstimate(LincolnPetersen({.started = 10, .ended = 10, .recaptured = 5}, 1.0), 20.0,
                 16.535325664082084, 23.464674335917916);
}

TEST(LincolnPetersen, IsNotAvailableWithoutRecaptures) {
  EXPECT_FALSE(LincolnPetersen({.started = 10, .ended = 10, .recaptured = 0}).available);
  EXPECT_FALSE(LincolnPetersen({.started = 1, .ended = 1, .recaptured = 0}).available);
  EXPECT_FALSE(LincolnPetersen({.started = 0, .ended = 0, .recaptured = 0}).available);
}

TEST(LincolnPetersen, CollapsesToAPointWhenEveryStartIsRecaptured) {
  // S = E = R = 7: β = 49/7 = 7 and Var = 0 because S − R = 0.
  ExpectEstimate(LincolnPetersen({.started = 7, .ended = 7, .recaptured = 7}), 7.0, 7.0, 7.0);
}

TEST(LincolnPetersen, HandlesMillionsOfSolutionsInDouble) {
  // S = E = 1e6, R = 2000: β = 1e12/2000 = 5e8.
  // Var = (1e6+1)²·(998000)² / (2001²·2002) = 124252089475997.64...
  ExpectEstimate(LincolnPetersen({.started = 1000000, .ended = 1000000, .recaptured = 2000}), 5e8,
                 478152189.4247732, 521847810.5752268);
}

TEST(Chapman, MatchesTheHandComputedEstimateAndInterval) {
  // S = E = 10, R = 5: β = 11·11/6 − 1 = 115/6 = 19.1666...; Var = 3025/252 as for
  // Lincoln–Petersen, so the interval is 115/6 ± 6.790761698...
  ExpectEstimate(Chapman({.started = 10, .ended = 10, .recaptured = 5}), 115.0 / 6.0,
                 12.375904968267552, 25.957428365065784);
  // S = 20, E = 18, R = 6: β = 21·19/7 − 1 = 57 − 1 = 56; Var = 171.
  ExpectEstimate(Chapman({.started = 20, .ended = 18, .recaptured = 6}), 56.0, 30.36967421198084,
                 81.63032578801916);
}

TEST(Chapman, IsFiniteWithoutRecaptures) {
  // S = E = 10, R = 0: β = 11·11/1 − 1 = 120; Var = 11·11·10·10/(1²·2) = 6050;
  // 1.96·√6050 = 152.452222..., interval (−32.452222, 272.452222).
  ExpectEstimate(Chapman({.started = 10, .ended = 10, .recaptured = 0}), 120.0, -32.452222023819644,
                 272.4522220238197);
  // S = E = 1, R = 0 (the first loop moved the only known solution): β = 2·2/1 − 1 = 3;
  // Var = 2·2·1·1/2 = 2.
  ExpectEstimate(Chapman({.started = 1, .ended = 1, .recaptured = 0}), 3.0,
                 3.0 - 1.96 * std::sqrt(2.0), 3.0 + 1.96 * std::sqrt(2.0));
}

TEST(Chapman, CollapsesToTheCountWhenEveryStartIsRecaptured) {
  // S = E = R = 7: β = 8·8/8 − 1 = 7, Var = 0.
  ExpectEstimate(Chapman({.started = 7, .ended = 7, .recaptured = 7}), 7.0, 7.0, 7.0);
  // Also for the very first loop when it returns the one start: S = E = R = 1 gives 1.
  ExpectEstimate(Chapman({.started = 1, .ended = 1, .recaptured = 1}), 1.0, 1.0, 1.0);
}

TEST(Schnabel, MatchesTheHandComputedEstimateOverAWindow) {
  // Loops (10,10,5), (20,18,6), (30,30,15): ΣS·E = 100 + 360 + 900 = 1360, ΣR = 26.
  // β = 1360/26 = 52.307692...; 1/β = 0.019117647; √Var(1/β) = √26/1360 = 0.0037492790;
  // 1.96·√Var = 0.0073485869; low = 1/0.0264662340 = 37.78399...,
  // high = 1/0.0117690602 = 84.96855...
  const std::vector<LoopCounts> window = {{.started = 10, .ended = 10, .recaptured = 5},
                                          {.started = 20, .ended = 18, .recaptured = 6},
                                          {.started = 30, .ended = 30, .recaptured = 15}};
  ExpectEstimate(Schnabel(window), 1360.0 / 26.0, 37.78399298575965, 84.96855232437103);
}

TEST(Schnabel, EqualsTheInverseFormulaOnOneLoop) {
  // S = E = 10, R = 4: β = 25; 1/β = 0.04, √Var = 2/100 = 0.02, 1.96·0.02 = 0.0392:
  // low = 1/0.0792 = 12.6262..., high = 1/0.0008 = 1250.
  const std::vector<LoopCounts> window = {{.started = 10, .ended = 10, .recaptured = 4}};
  ExpectEstimate(Schnabel(window), 25.0, 1.0 / 0.0792, 1250.0);
}

TEST(Schnabel, HasAnInfiniteUpperEndWhenTheInverseIntervalReachesZero) {
  // S = E = 10, R = 3: 1/β = 0.03 < 1.96·√3/100 = 0.033948..., so high = +∞;
  // low = 100/(3 + 1.96·√3) = 15.637657...
  const std::vector<LoopCounts> three = {{.started = 10, .ended = 10, .recaptured = 3}};
  ExpectEstimate(Schnabel(three), 100.0 / 3.0, 15.63765774853452, kInf);
  // Exactly zero counts as infinite: R = 4, z = 2 gives 1/β = 0.04 = 2·(2/100).
  const std::vector<LoopCounts> four = {{.started = 10, .ended = 10, .recaptured = 4}};
  ExpectEstimate(Schnabel(four, 2.0), 25.0, 12.5, kInf);
  // A single recapture: ΣR = 1 ≤ 1.96² always gives an open interval.
  const std::vector<LoopCounts> one = {{.started = 1000, .ended = 1000, .recaptured = 1}};
  EXPECT_EQ(Schnabel(one).high, kInf);
}

TEST(Schnabel, IsNotAvailableUntilSomethingIsRecaptured) {
  const std::vector<LoopCounts> none = {{.started = 1, .ended = 1, .recaptured = 0},
                                        {.started = 2, .ended = 2, .recaptured = 0}};
  EXPECT_FALSE(Schnabel(none).available);
  EXPECT_FALSE(Schnabel(std::span<const LoopCounts>()).available);
  // One loop without recaptures in a window that has some still counts its S·E:
  // ΣS·E = 100 + 360 = 460, ΣR = 6, β = 76.666...
  const std::vector<LoopCounts> some = {{.started = 10, .ended = 10, .recaptured = 0},
                                        {.started = 20, .ended = 18, .recaptured = 6}};
  ExpectEstimate(Schnabel(some), 460.0 / 6.0, 42.58864960979481, 383.6530108794563);
}

TEST(Schnabel, CollapsesOnlyInTheLimitWhenEveryStartIsRecaptured) {
  // S = E = R = 7: β = 7 but Var(1/β) = 7/49² > 0, so unlike Lincoln–Petersen the interval
  // stays open: low = 49/(7 + 1.96·√7), high = 49/(7 − 1.96·√7).
  const std::vector<LoopCounts> window = {{.started = 7, .ended = 7, .recaptured = 7}};
  ExpectEstimate(Schnabel(window), 7.0, 49.0 / (7.0 + 1.96 * std::sqrt(7.0)),
                 49.0 / (7.0 - 1.96 * std::sqrt(7.0)));
}

TEST(EstimateLoops, UsesARollingWindowThatStartsShort) {
  const std::vector<LoopCounts> loops = {{.started = 1, .ended = 1, .recaptured = 0},
                                         {.started = 2, .ended = 2, .recaptured = 1},
                                         {.started = 3, .ended = 3, .recaptured = 1},
                                         {.started = 5, .ended = 4, .recaptured = 2},
                                         {.started = 7, .ended = 7, .recaptured = 3}};
  const std::vector<LoopEstimates> estimates = EstimateLoops(loops, EstimatorOptions{});
  ASSERT_EQ(estimates.size(), loops.size());
  // k = 0: window {0}, ΣR = 0, so no Schnabel and no Lincoln–Petersen; Chapman 2·2/1 − 1 = 3.
  EXPECT_FALSE(estimates[0].schnabel.available);
  EXPECT_FALSE(estimates[0].lincoln_petersen.available);
  ExpectClose(estimates[0].chapman.value, 3.0);
  // k = 1: window {0, 1}: ΣS·E = 1 + 4 = 5, ΣR = 1, β = 5.
  ExpectClose(estimates[1].schnabel.value, 5.0);
  // k = 2: window {0, 1, 2}: ΣS·E = 1 + 4 + 9 = 14, ΣR = 2, β = 7.
  ExpectClose(estimates[2].schnabel.value, 7.0);
  // k = 3: window {1, 2, 3} (loop 0 drops out): ΣS·E = 4 + 9 + 20 = 33, ΣR = 4, β = 8.25.
  ExpectClose(estimates[3].schnabel.value, 8.25);
  // k = 4: window {2, 3, 4}: ΣS·E = 9 + 20 + 49 = 78, ΣR = 6, β = 13.
  ExpectClose(estimates[4].schnabel.value, 13.0);
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const std::size_t first = k >= 2 ? k - 2 : 0;
    const Estimate schnabel = Schnabel(std::span(loops).subspan(first, k + 1 - first));
    // Lower ends are raised to the classes known after the loop, S + E − R here.
    const double known =
        static_cast<double>(loops[k].started + loops[k].ended - loops[k].recaptured);
    EXPECT_EQ(estimates[k].schnabel.available, schnabel.available) << "k = " << k;
    if (schnabel.available) {
      EXPECT_EQ(estimates[k].schnabel.low, std::max(schnabel.low, known)) << "k = " << k;
      EXPECT_EQ(estimates[k].schnabel.high, std::max(schnabel.high, known)) << "k = " << k;
    }
    EXPECT_EQ(estimates[k].lincoln_petersen.value, LincolnPetersen(loops[k]).value);
    EXPECT_EQ(estimates[k].chapman.low, std::max(Chapman(loops[k]).low, known));
    // Every loop here recaptures fewer than 5: no single-loop interval is trusted, while
    // Schnabel's (wide, often unbounded) is.
    EXPECT_STREQ(estimates[k].chapman.interval_caveat, "R < 5") << "k = " << k;
    EXPECT_EQ(estimates[k].schnabel.interval_caveat, nullptr) << "k = " << k;
  }
}

TEST(EstimateLoops, PassesWindowAndZThrough) {
  const std::vector<LoopCounts> loops = {{.started = 10, .ended = 10, .recaptured = 5},
                                         {.started = 20, .ended = 18, .recaptured = 6}};
  const std::vector<LoopEstimates> estimates =
      EstimateLoops(loops, EstimatorOptions{.window = 1, .z = 1.0});
  ASSERT_EQ(estimates.size(), 2u);
  // Window 1 at k = 1 is loop 1 alone: β = 360/6 = 60.
  ExpectClose(estimates[1].schnabel.value, 60.0);
  // z = 1: Lincoln–Petersen at k = 0 is 20 ± √(3025/252).
  ExpectClose(estimates[0].lincoln_petersen.high, 23.464674335917916);
  EXPECT_TRUE(EstimateLoops({}, EstimatorOptions{}).empty());
}

// The likelihood-ratio cases below were computed independently by brute force: the exact
// hypergeometric probabilities C(S, R)·C(N − S, E − R)/C(N, E) as rationals for every N from
// the floor K to 3000, N̂ the (largest) maximiser, the interval every N whose log-probability is
// at least the maximum minus 1.96²/2 = 1.9208.
TEST(LikelihoodRatio, IsNotAvailableWithoutRecaptures) {
  // R = 0: P(0 | N) = C(N − S, E)/C(N, E) rises towards 1 as N → ∞; no finite estimate.
  const LoopCounts none{.started = 10, .ended = 10, .recaptured = 0, .known_after = 20};
  EXPECT_FALSE(LikelihoodRatio({&none, 1}).available);
  EXPECT_FALSE(LikelihoodRatio({}).available);
}

TEST(LikelihoodRatio, MatchesHandComputedCasesWithOneAndTwoRecaptures) {
  // S = E = R = 1, K = 1: P(1 | N) = 1/N, N̂ = 1; log N ≤ 1.9208 ⇔ N ≤ 6.83.
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{1, 1, 1, 1}}), 1, 1, 6);
  // S = E = 2, R = 1, K = 3: P = 4(N − 2)/(N(N − 1)): 2/3 at N = 3 and 4 (the tie goes to
  // ⌊S·E/R⌋ = 4), 0.09986 at 39, 0.09744 at 40, below (2/3)·e^(−1.9208) = 0.09768.
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{2, 2, 1, 3}}), 4, 3, 39);
  // S = E = 10, R = 1, K = 19: N̂ = 100.
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{10, 10, 1, 19}}), 100, 31, 1589);
  // S = E = 10, R = 2, K = 18: N̂ = 50; the interval is skewed far to the right of it (the
  // normal interval of Lincoln–Petersen would be 50 ± 60).
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{10, 10, 2, 18}}), 50, 23, 251);
}

TEST(LikelihoodRatio, MatchesHandComputedCasesWithManyRecapturesAndFailedPaths) {
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{10, 10, 5, 15}}), 20, 15, 38);
  // E < S (two paths failed): N̂ = ⌊20·18/6⌋ = 60.
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{20, 18, 6, 32}}), 60, 40, 122);
}

TEST(LikelihoodRatio, NeverGoesBelowTheKnownCount) {
  // S = E = 10, R = 8: ⌊100/8⌋ = 12 = K, so N̂ and the lower end sit on K.
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{10, 10, 8, 12}}), 12, 12, 15);
  // known_after = 0 (not recorded) falls back to S + E − R.
  ExpectEstimate(LikelihoodRatio(std::vector<LoopCounts>{{10, 10, 8, 0}}), 12, 12, 15);
  // A known count above N̂ lifts N̂ and the whole interval.
  const Estimate lifted = LikelihoodRatio(std::vector<LoopCounts>{{10, 10, 5, 25}});
  ASSERT_TRUE(lifted.available);
  EXPECT_EQ(lifted.value, 25);
  EXPECT_EQ(lifted.low, 25);
  EXPECT_GE(lifted.high, 25);
}

TEST(LikelihoodRatio, AddsTheLoglikelihoodsOfAWindow) {
  // Loops (10, 10, 2) and (20, 20, 5) with K = 35: N̂ = 73, interval [48, 146].
  const std::vector<LoopCounts> window = {{10, 10, 2, 18}, {20, 20, 5, 35}};
  ExpectEstimate(LikelihoodRatio(window), 73, 48, 146);
}

TEST(LikelihoodRatio, StaysFiniteForMillionsOfSolutions) {
  // One loop of a 10⁶-class problem: N̂ = ⌊500000²/250000⌋ = 10⁶, and with a quarter of a
  // million recaptures the interval is close to the normal one of Lincoln–Petersen,
  // 10⁶ ± 1.96·√Var with Var ≈ S²(S − R)²/R³ = 10⁶ (± 1960).
  const LoopCounts loop{
      .started = 500000, .ended = 500000, .recaptured = 250000, .known_after = 750000};
  const Estimate e = LikelihoodRatio({&loop, 1});
  ASSERT_TRUE(e.available);
  EXPECT_EQ(e.value, 1e6);
  const double normal = LincolnPetersen(loop).high - 1e6;
  EXPECT_NEAR(normal, 1960, 5);
  EXPECT_NEAR(e.high - 1e6, normal, 0.1 * normal);
  EXPECT_NEAR(1e6 - e.low, normal, 0.1 * normal);
}

TEST(EstimateLoops, CarriesTheLikelihoodIntervalAndItsCaveat) {
  const std::vector<LoopCounts> loops = {{2, 2, 1, 3}, {20, 18, 6, 32}};
  const std::vector<LoopEstimates> estimates = EstimateLoops(loops, EstimatorOptions{});
  ASSERT_EQ(estimates.size(), 2u);
  ExpectEstimate(estimates[0].likelihood, 4, 3, 39);
  EXPECT_STREQ(estimates[0].likelihood.interval_caveat, "R < 5");
  // Loop 1's own interval is [40, 122] (MatchesHandComputedCasesWithManyRecapturesAndFailedPaths),
  // but loop 0 recaptured its 1 of 2 where N̂ = 60 expects 4/60: Pearson
  // (1 − 1/15)²/(2·(1/30)·(29/30)·(58/59)) = 13.7503, so q = 13.7503·3.8416 and the interval
  // is [32, 9290] (a brute-force scan over N).
  ExpectEstimate(estimates[1].likelihood, 60, 32, 9290);
  EXPECT_NEAR(estimates[1].likelihood_dispersion, 13.750297265160524, 1e-9);
  EXPECT_EQ(estimates[1].likelihood.interval_caveat, nullptr);
  EXPECT_EQ(estimates[1].chapman.interval_caveat, nullptr);
  // Schnabel carries no caveat, even over the single recapture of loop 0. Its lower end at
  // loop 1 is raised to K = 32.
  EXPECT_EQ(estimates[0].schnabel.interval_caveat, nullptr);
  EXPECT_EQ(estimates[1].schnabel.interval_caveat, nullptr);
  EXPECT_GE(estimates[1].schnabel.low, 32);
  // Lincoln–Petersen at loop 0 is 4 ± 1.96·√(3·3·1·1/(2²·3)) = [2.30, 5.70]: its lower end is
  // raised to the 3 classes known.
  EXPECT_EQ(estimates[0].lincoln_petersen.low, 3);
}

TEST(RecaptureDispersion, MatchesHandComputedPearsonStatistics) {
  // At N = 20: S = E = 10, R = 7 has mean 5 and variance 10·(1/2)·(1/2)·10/19 = 25/19, so
  // (7 − 5)²·19/25 = 3.04; R = 5 gives 0. Their mean is 1.52.
  const std::vector<LoopCounts> two = {{10, 10, 7, 13}, {10, 10, 5, 15}};
  EXPECT_NEAR(RecaptureDispersion(two, 20), 1.52, 1e-12);
  // A loop without recaptures and one with S = N are left out; alone, R = 5 at its own N̂
  // gives 0, raised to the floor.
  const std::vector<LoopCounts> skipped = {{4, 4, 0, 8}, {20, 20, 20, 20}, {10, 10, 5, 15}};
  EXPECT_EQ(RecaptureDispersion(skipped, 20), kDispersionFloor);
  // No qualifying loop: the model's dispersion, 1.
  EXPECT_EQ(RecaptureDispersion({}, 20), 1.0);
  EXPECT_EQ(RecaptureDispersion(std::span(skipped).first(2), 20), 1.0);
}

TEST(LikelihoodRatio, ScalesTheThresholdByTheDispersion) {
  // S = E = 10, R = 5: [15, 38] at q = 3.8416, wider at 2q, narrower at q/2 (brute force
  // over N of 2·(ℓ(20) − ℓ(N)) ≤ φ·3.8416).
  const LoopCounts loop{10, 10, 5, 15};
  ExpectEstimate(LikelihoodRatio({&loop, 1}, 1.96, 1.0), 20, 15, 38);
  const Estimate wide = LikelihoodRatio({&loop, 1}, 1.96, 2.0);
  const Estimate narrow = LikelihoodRatio({&loop, 1}, 1.96, 0.5);
  EXPECT_EQ(wide.value, 20);
  EXPECT_GT(wide.high, 38);
  EXPECT_LT(narrow.high, 38);
  EXPECT_LE(wide.low, narrow.low);
  // With a dispersion so large that the interval reaches 2^40, there is no upper end yet.
  const LoopCounts one{6, 6, 1, 11};
  EXPECT_EQ(LikelihoodRatio({&one, 1}, 1.96, 50.0).high, kInf);
}

TEST(EstimateLoops, DispersionMatchesHandComputedCasesWithZeroOneAndTwoRecaptures) {
  // Values from a brute-force scan over N of the same formulas (hypergeometric log-likelihood,
  // Pearson statistics of the earlier loops with R ≥ 1 at this loop's N̂, floor 0.8).
  {
    // Loops that agree with the model: the dispersion sits at its floor or near 1.
    const std::vector<LoopCounts> loops = {{1, 1, 0, 2},  {2, 2, 0, 4},    {4, 4, 1, 7},
                                           {7, 7, 2, 12}, {12, 12, 4, 20}, {20, 20, 9, 31}};
    const std::vector<LoopEstimates> e = EstimateLoops(loops, EstimatorOptions{});
    EXPECT_FALSE(e[0].likelihood.available);  // R = 0
    EXPECT_FALSE(e[1].likelihood.available);
    EXPECT_EQ(e[0].likelihood_dispersion, 1.0);
    ExpectEstimate(e[2].likelihood, 16, 7, 216);  // R = 1, only R = 0 loops before: φ = 1
    EXPECT_EQ(e[2].likelihood_dispersion, 1.0);
    // R = 2: loop 2 at N̂ = 24 has Pearson (1 − 16/24)²/(4·(1/6)·(5/6)·(20/23)) = 0.23 → 0.8.
    ExpectEstimate(e[3].likelihood, 24, 14, 90);
    EXPECT_EQ(e[3].likelihood_dispersion, kDispersionFloor);
    ExpectEstimate(e[4].likelihood, 36, 24, 79);
    ExpectEstimate(e[5].likelihood, 44, 35, 68);
    EXPECT_NEAR(e[5].likelihood_dispersion, 0.8634905254813555, 1e-12);
  }
  {
    // An early loop that recaptured 2 of 4 where the later estimates expect far fewer: the
    // run recaptures more than the model allows, and the intervals widen.
    const std::vector<LoopCounts> loops = {{1, 1, 0, 2},  {2, 2, 0, 4},    {4, 4, 2, 6},
                                           {6, 6, 1, 11}, {11, 11, 2, 20}, {20, 20, 9, 31}};
    const std::vector<LoopEstimates> e = EstimateLoops(loops, EstimatorOptions{});
    ExpectEstimate(e[2].likelihood, 8, 6, 29);
    // R = 1 at N̂ = 36: (2 − 16/36)²/(4·(4/36)·(32/36)·(32/35)) = 6.69922.
    EXPECT_NEAR(e[3].likelihood_dispersion, 6.699218750000001, 1e-12);
    EXPECT_EQ(e[3].likelihood.value, 36);
    EXPECT_EQ(e[3].likelihood.low, 11);  // the classes known
    EXPECT_GT(e[3].likelihood.high, 2e6);
    // R = 2 at N̂ = 60: the mean of 12.7181 (loop 2) and 0.3237 (loop 3).
    EXPECT_NEAR(e[4].likelihood_dispersion, 6.5209216917219575, 1e-12);
    ExpectEstimate(e[4].likelihood, 60, 20, 71025);
    EXPECT_NEAR(e[5].likelihood_dispersion, 3.038603755595067, 1e-12);
    ExpectEstimate(e[5].likelihood, 44, 31, 122);
  }
}

TEST(EstimatorOptions, RejectsABadWindowOrZAndNamesTheField) {
  std::string why;
  EXPECT_TRUE(EstimatorOptions{}.Validate(&why));
  EXPECT_FALSE(EstimatorOptions{.window = 0}.Validate(&why));
  EXPECT_NE(why.find("window"), std::string::npos) << why;
  EXPECT_FALSE(EstimatorOptions{.z = 0}.Validate(&why));
  EXPECT_NE(why.find("z must"), std::string::npos) << why;
  EXPECT_FALSE(EstimatorOptions{.z = std::nan("")}.Validate(&why));
  EXPECT_FALSE(EstimatorOptions{.z = kInf}.Validate(nullptr));
}

TEST(CaptureRecaptureDeathTest, AbortsOnCountsNoLoopCanProduce) {
  EXPECT_DEATH(LincolnPetersen({.started = 3, .ended = 5, .recaptured = 4}), "inconsistent");
  EXPECT_DEATH(Chapman({.started = -1, .ended = 0, .recaptured = 0}), "inconsistent");
  const std::vector<LoopCounts> bad = {{.started = 2, .ended = 2, .recaptured = 3}};
  EXPECT_DEATH(Schnabel(bad), "inconsistent");
  EXPECT_DEATH(EstimateLoops(bad, EstimatorOptions{.window = 0}), "window");
}

TEST(CramerRao, MatchesTheLargeSampleVarianceOfLincolnPetersenForOneLoop) {
  // For one loop the Lincoln–Petersen estimate is efficient for large counts, so the bound is
  // its delta-method standard deviation: Var(KC/R) ≈ (KC)² Var(R) / E[R]⁴, R hypergeometric.
  const double n = 1442, k = 439, c = 439;
  const double mean_r = k * c / n;
  const double var_r = c * (k / n) * (1 - k / n) * (n - c) / (n - 1);
  const double delta_sd = k * c * std::sqrt(var_r) / (mean_r * mean_r);
  const LoopCounts loop{.started = 439, .ended = 439, .recaptured = 0};
  const double bound = CramerRaoStandardDeviation({&loop, 1}, 1442);
  EXPECT_NEAR(bound / delta_sd, 1.0, 0.03) << bound << " vs " << delta_sd;
}

TEST(CramerRao, FallsWithEveryLoopAndAllowsAboutFivePercentAtHalfOfAlt) {
  // Alt's problem, seed 1: the loops up to the first one that ends with half of 1442 known.
  std::vector<LoopCounts> loops;
  for (const std::int64_t s : {1, 2, 4, 8, 16, 32, 63, 123, 238, 439}) {
    loops.push_back({.started = s, .ended = s, .recaptured = 0});
  }
  // One pass gives the bound after every loop, the same as the prefixes one by one.
  const std::vector<double> bounds = CramerRaoStandardDeviations(loops, 1442);
  ASSERT_EQ(bounds.size(), loops.size());
  double previous = std::numeric_limits<double>::infinity();
  for (std::size_t k = 1; k <= loops.size(); ++k) {
    const double bound = CramerRaoStandardDeviation({loops.data(), k}, 1442);
    EXPECT_DOUBLE_EQ(bounds[k - 1], bound) << "after loop " << k;
    EXPECT_LT(bound, previous) << "after loop " << k;
    previous = bound;
  }
  EXPECT_NEAR(previous / 1442, 0.0535, 0.001);
  // A loop that marks nothing carries no information about N.
  const LoopCounts empty{.started = 0, .ended = 5, .recaptured = 0};
  EXPECT_TRUE(std::isinf(CramerRaoStandardDeviation({&empty, 1}, 100)));
}

}  // namespace
}  // namespace synth

namespace synth {
namespace {

TEST(EstimateLoops, NoEstimateOrLowerEndBelowTheKnownCount) {
  // A loop of 40 of 1442 classes with 1 recapture: Chapman's normal interval alone reaches far
  // below zero (β ≈ 840, ±1.96·√Var ≈ ±1160); with 1442 known nothing may go below 1442.
  const std::vector<LoopCounts> loops = {{40, 40, 1, 1442}};
  const LoopEstimates e = EstimateLoops(loops, {}).front();
  const Estimate raw = Chapman(loops.front());
  ASSERT_LT(raw.low, 0);  // the unclipped interval the issue saw
  for (const Estimate* estimate : {&e.lincoln_petersen, &e.chapman, &e.likelihood, &e.schnabel}) {
    ASSERT_TRUE(estimate->available);
    EXPECT_GE(estimate->value, 1442);
    EXPECT_GE(estimate->low, 1442);
    EXPECT_GE(estimate->high, estimate->low);
  }
}

}  // namespace
}  // namespace synth
