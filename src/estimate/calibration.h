// Simulated monodromy runs on a population of known size, to measure how often the
// capture–recapture intervals of capture_recapture.h cover the true count
// (docs/algorithms.md §4, last item; docs/estimator-calibration.md gives the results).
//
// The model is the one the estimators assume (Hauenstein & Sherman 2020, arXiv:2005.00327, §3):
// every loop acts on the N solutions as a fresh uniformly random permutation π. One run starts
// with one known solution and repeats
//   S = the known set,  E = π(S),  R = #(S ∩ E),  known ∪= E
// until all N are known, then runs `extra_loops` more loops (those have S = E = R = N).
// No path fails in the simulation, so #E = #S.
#pragma once

#include "src/core/random.h"
#include "src/estimate/capture_recapture.h"

#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

namespace synth {

struct CalibrationOptions {
  // N, the true number of solutions. Must be ≥ 1.
  std::int64_t population = 500;
  // Number of independent simulated runs. Must be ≥ 1.
  int runs = 1000;
  // Loops run after every solution is known (their S = E = R = N). Must be ≥ 0.
  int extra_loops = 2;
  // Run r draws its permutations from RandomStream(seed, r): the stream id is the run index.
  std::uint64_t seed = 0;
  // Window and z of the estimates.
  EstimatorOptions estimator;

  // True when the options are usable; otherwise false with the bad field named in *why.
  bool Validate(std::string* why) const;
};

// One loop of one simulated run.
struct SimulatedLoop {
  int run = 0;   // 0-based run index
  int loop = 0;  // 0-based loop index within the run
  LoopCounts counts;
  LoopEstimates estimates;
};

// The counts of one simulated run with `population` ≥ 1 solutions, drawing from *stream.
std::vector<LoopCounts> SimulateMonodromyRun(std::int64_t population, int extra_loops,
                                             RandomStream* stream);

// Every loop of every run, in run order then loop order. The options must pass Validate().
std::vector<SimulatedLoop> SimulateCalibration(const CalibrationOptions& options);

// True when the estimate is available and low ≤ truth ≤ high.
bool Covers(const Estimate& estimate, double truth);

// How often one estimator's interval covered the truth.
struct CoverageCount {
  std::int64_t available = 0;  // loops where the estimate was available
  std::int64_t covered = 0;    // of those, loops whose interval contained the truth
  std::int64_t below = 0;      // of those, loops whose interval lay below it (high < truth)
  // covered / available, or NaN when nothing was available.
  double Rate() const;
};

inline constexpr std::int64_t kNoUpperBound = std::numeric_limits<std::int64_t>::max();

// What TabulateCoverage groups loops by.
enum class CoverageKey {
  kRecaptured,  // R, what a user sees in every loop
  kStarted,     // S, the known count when the loop started (S/N is the fraction known)
};

// Coverage of the loops whose key (R or S) lies in [min, max).
struct CoverageRow {
  std::int64_t min = 0;
  std::int64_t max = kNoUpperBound;  // kNoUpperBound: the bucket is [min, ∞)
  std::int64_t loops = 0;            // loops in the bucket
  CoverageCount lincoln_petersen, chapman, schnabel, likelihood;
};

// Buckets loops by the key with the increasing edges e_0 < e_1 < ...: rows [e_0, e_1), ...,
// [e_last, ∞). Loops whose key is below e_0 are left out.
std::vector<CoverageRow> TabulateCoverage(std::span<const SimulatedLoop> loops, double truth,
                                          std::span<const std::int64_t> edges,
                                          CoverageKey key = CoverageKey::kRecaptured);

}  // namespace synth
