// Capture–mark–recapture estimates of the number of solutions from monodromy loops, following
// Hauenstein & Sherman, "Using monodromy to statistically estimate the number of solutions"
// (2020, arXiv:2005.00327, §3) and docs/algorithms.md §4.
//
// A monodromy loop k tracks its start points S (the solutions known when the loop was created,
// the *marked* set) around a random loop in parameter space to its endpoints E. With
// S = #S, E = #E (E < S when paths fail) and R = #(S ∩ E) (the recaptures), and z the normal
// quantile of the interval (1.96 for 95%):
//
//   Lincoln–Petersen   β = S·E / R,
//                      Var(β) = (S+1)(E+1)(S−R)(E−R) / ((R+1)²(R+2)),
//                      interval β ± z·√Var(β).  Not available when R = 0 (β would be infinite).
//   Chapman (1951)     β = (S+1)(E+1)/(R+1) − 1, with the same Var(β) and interval. Less biased
//                      for small samples and finite at R = 0: always available.
//                      (D. G. Chapman, "Some properties of the hypergeometric distribution with
//                      applications to zoological sample censuses", Univ. Calif. Publ. Stat. 1,
//                      131–160, 1951.)
//   Schnabel           over a window of loops k:  β = Σ S_k·E_k / Σ R_k,
//                      Var(1/β) = Σ R_k / (Σ S_k·E_k)²,
//                      low = 1/(1/β + z·√Var(1/β)), high = 1/(1/β − z·√Var(1/β)),
//                      high = +∞ when 1/β − z·√Var(1/β) ≤ 0. Not available when Σ R_k = 0.
//   likelihood ratio   the hypergeometric model itself, not a normal approximation to it: when
//                      the loop's #E end classes are a uniformly random #E-subset of the N,
//                      P(R | N) = C(S, R)·C(N − S, E − R) / C(N, E). Over a window of loops
//                      (independent given their S and E) ℓ(N) = Σ log P(R_k | N); β = N̂, the
//                      integer maximising ℓ over N ≥ K (K: the classes known, a hard floor),
//                      and the interval is every integer N ≥ K with 2·(ℓ(N̂) − ℓ(N)) ≤ q, q the
//                      χ²₁ quantile (3.841 = 1.96² for 95%). For one loop N̂ = ⌊S·E/R⌋. Not
//                      available when Σ R_k = 0 (ℓ then grows towards its supremum as N → ∞).
//                      Real loops spread their recaptures more than this model on some
//                      problems (cyclic-6, dense quartics), less on others, so EstimateLoops
//                      scales q by the dispersion φ the run's earlier loops show
//                      (RecaptureDispersion): the quasi-likelihood interval
//                      2·(ℓ(N̂) − ℓ(N)) ≤ φ·q. On real runs at R ≥ 5 it covered N in
//                      93.5–96.3% of the loops of four problems, where the plain interval
//                      (φ = 1) covered 88.6–95.9% and the normal intervals 77–91%
//                      (docs/estimator-calibration.md).
//
// The paper uses a rolling window of the last w = 3 loops; the first loops use the min(w, k)
// loops there are. Lincoln–Petersen and Chapman intervals collapse to a point whenever S = E = R
// (their variance is 0), which also happens in early loops: never stop on a collapsed interval.
// All arithmetic is in double (S·E reaches 1e12 for millions of solutions, exact in double).
//
// The functions are pure. Counts must satisfy 0 ≤ R ≤ min(S, E); anything else is a broken
// invariant of the caller and aborts with a message.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace synth {

// The counts of one loop's first pass.
struct LoopCounts {
  std::int64_t started = 0;     // #S: start points (the marked set)
  std::int64_t ended = 0;       // #E: distinct endpoints of the paths that succeeded
  std::int64_t recaptured = 0;  // R = #(S ∩ E)
  // K: classes known after the loop, a hard lower bound on N (at least #S + #E − R; 0 when not
  // recorded, then #S + #E − R is used).
  std::int64_t known_after = 0;
};

// A point estimate with its confidence interval [low, high].
struct Estimate {
  bool available = false;  // false: "no estimate yet" (report an empty field, not a number)
  double value = 0;        // the point estimate β (EstimateLoops: never below the known)
  double low = 0;          // lower end of the interval (EstimateLoops: never below the known)
  double high = 0;         // upper end of the interval; may be +infinity (Schnabel)
  // Null when the interval can be trusted at its nominal level; otherwise why not (for
  // example "R < 5"): then a report shows the estimate without its interval.
  const char* interval_caveat = nullptr;
};

// The estimates after one loop.
struct LoopEstimates {
  Estimate lincoln_petersen;  // from this loop alone
  Estimate chapman;           // from this loop alone
  Estimate schnabel;          // from the rolling window ending at this loop
  Estimate likelihood;        // likelihood ratio from this loop alone: the one to read
  // The dispersion φ its interval was computed with (RecaptureDispersion of the earlier loops
  // at its estimate); 1 when it has no estimate or no earlier loop qualifies.
  double likelihood_dispersion = 1;
};

struct EstimatorOptions {
  // Number of loops in the Schnabel rolling window (the paper uses 3). Must be ≥ 1.
  int window = 3;
  // Normal quantile of the intervals: 1.96 gives 95% intervals. Must be finite and > 0.
  double z = 1.96;
  // Scale the likelihood-ratio interval by RecaptureDispersion of the earlier loops (false:
  // the hypergeometric model's own interval, dispersion 1; for comparisons).
  bool scale_by_dispersion = true;

  // True when the options are usable; otherwise false with the bad field named in *why.
  bool Validate(std::string* why) const;
};

// Lincoln–Petersen estimate from one loop; not available when R = 0.
Estimate LincolnPetersen(const LoopCounts& loop, double z = 1.96);

// Chapman's bias-corrected estimate from one loop; always available.
Estimate Chapman(const LoopCounts& loop, double z = 1.96);

// Schnabel estimate over the given loops (the whole span is the window); not available when
// the span is empty or Σ R = 0.
Estimate Schnabel(std::span<const LoopCounts> window, double z = 1.96);

// Likelihood-ratio estimate and interval over the given loops (the whole span is the window),
// with the floor K = the largest known_after (or #S + #E − R) among them, and q = z²·dispersion
// (dispersion finite and > 0). Not available when the span is empty or Σ R = 0.
Estimate LikelihoodRatio(std::span<const LoopCounts> window, double z = 1.96,
                         double dispersion = 1);

// The dispersion of these loops' recaptures about the hypergeometric model at N = population:
// the mean over the loops with R ≥ 1 and S, E < N of the Pearson statistic
// (R − S·E/N)² / Var(R), Var(R) = E·(S/N)·(1 − S/N)·(N − E)/(N − 1), which is about 1 when the
// loops act as random permutations. Floored at kDispersionFloor; 1 when no loop qualifies.
// On recorded runs its median was 1.4 on cyclic-6 and dense quartics and 1.0 on four-bars.
double RecaptureDispersion(std::span<const LoopCounts> earlier, double population);
// A run whose few earlier loops happen to agree closely with an estimate must not shrink the
// interval to nothing: below this the dispersion is not believed. 0.8 was chosen on 100
// recorded runs per problem and checked on 100 others (docs/estimator-calibration.md).
inline constexpr double kDispersionFloor = 0.8;

// Below this many recaptures in a loop the single-loop intervals (Lincoln–Petersen, Chapman
// and the likelihood ratio) are not trusted: on real runs they covered N in 19–93% of such
// loops. Schnabel's kept 97–100% there on four problems and carries no caveat
// (docs/estimator-calibration.md).
inline constexpr std::int64_t kMinTrustedRecaptures = 5;
// The interval_caveat of such an interval; it must say the same number.
inline constexpr const char* kFewRecapturesCaveat = "R < 5";

// The estimates after each loop k = 0, 1, ...: Lincoln–Petersen, Chapman and the likelihood
// ratio from loop k (its interval scaled by RecaptureDispersion of loops 0 .. k − 1 at its
// estimate), Schnabel over loops max(0, k − window + 1) .. k. Every lower end (and
// every estimate) is raised to the classes known after the loop (known_after, or
// #S + #E − R), which N cannot be below,
// and the single-loop intervals of a loop with fewer than kMinTrustedRecaptures recaptures
// carry a caveat.
// The options must pass Validate().
std::vector<LoopEstimates> EstimateLoops(std::span<const LoopCounts> loops,
                                         const EstimatorOptions& options);

// The Cramér–Rao bound on estimating the number N of classes from these loops: the smallest
// standard deviation any unbiased estimate from their counts can have, when each loop's R is
// hypergeometric (its #E distinct end classes a uniformly random #E-subset of the N classes,
// #S of which were marked), evaluated at N = `population` (≥ the largest #S and #E). It says
// how close to N an estimate at a given loop can be expected to come, whatever the estimator:
// Alt's problem at its first half-known loop allows no better than about 5% (docs/estimates.md).
// Element k is the bound from loops 0..k (the loops' information adds up; +infinity while it
// is 0).
std::vector<double> CramerRaoStandardDeviations(std::span<const LoopCounts> loops,
                                                std::int64_t population);
// The bound from all the loops (+infinity for none).
double CramerRaoStandardDeviation(std::span<const LoopCounts> loops, std::int64_t population);

}  // namespace synth
