#include "src/estimate/capture_recapture.h"

#include "src/core/check.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <vector>

namespace synth {
namespace {

// Aborts with context when the counts cannot come from a loop (a caller's bug, not user input).
void CheckCounts(const LoopCounts& loop, const char* function) {
  if (loop.started >= 0 && loop.ended >= 0 && loop.recaptured >= 0 &&
      loop.recaptured <= std::min(loop.started, loop.ended)) {
    return;
  }
  Fatal(function, "inconsistent loop counts S=" + std::to_string(loop.started) +
                      " E=" + std::to_string(loop.ended) + " R=" + std::to_string(loop.recaptured) +
                      " (need 0 <= R <= min(S, E))");
}

void CheckZ(double z, const char* function) {
  SYNTH_CHECK(std::isfinite(z) && z > 0, function,
              "z = " + std::to_string(z) + " must be finite and > 0");
}

// The Lincoln–Petersen variance (S+1)(E+1)(S−R)(E−R) / ((R+1)²(R+2)), shared with Chapman.
double PetersenVariance(const LoopCounts& loop) {
  const double s = static_cast<double>(loop.started);
  const double e = static_cast<double>(loop.ended);
  const double r = static_cast<double>(loop.recaptured);
  return (s + 1) * (e + 1) * (s - r) * (e - r) / ((r + 1) * (r + 1) * (r + 2));
}

Estimate SymmetricInterval(double value, double variance, double z) {
  const double half_width = z * std::sqrt(variance);
  return Estimate{
      .available = true, .value = value, .low = value - half_width, .high = value + half_width};
}

// The classes known after the loop: N is at least this.
double KnownFloor(const LoopCounts& loop) {
  return static_cast<double>(
      std::max(loop.known_after, loop.started + loop.ended - loop.recaptured));
}

// Σ_k log C(N − S_k, E_k − R_k) − log C(N, E_k): the hypergeometric log-likelihood of the
// loops' recaptures up to terms free of N. Every term tends to 0 as N → ∞ when its R_k = 0.
double RecaptureLogLikelihood(std::span<const LoopCounts> loops, double n) {
  double sum = 0;
  for (const LoopCounts& loop : loops) {
    const double s = static_cast<double>(loop.started);
    const double e = static_cast<double>(loop.ended);
    const double r = static_cast<double>(loop.recaptured);
    sum += std::lgamma(n - s + 1) - std::lgamma(n - s - e + r + 1) - std::lgamma(n + 1) +
           std::lgamma(n - e + 1);
  }
  return sum;
}

// ℓ(N + 1) − ℓ(N) = Σ_k log((N+1−S)(N+1−E) / ((N+1)(N+1−S−E+R))), as log1p of
// (S·E − (N+1)·R) / ((N+1)(N+1−S−E+R)) so that it keeps its sign for large N. Each term
// decreases in N (it is positive exactly while N + 1 < S·E/R), so ℓ is unimodal.
double LogLikelihoodStep(std::span<const LoopCounts> loops, double n) {
  double sum = 0;
  for (const LoopCounts& loop : loops) {
    const double s = static_cast<double>(loop.started);
    const double e = static_cast<double>(loop.ended);
    const double r = static_cast<double>(loop.recaptured);
    const double m = n + 1;
    sum += std::log1p((s * e - m * r) / (m * (m - s - e + r)));
  }
  return sum;
}

// The smallest integer N in [low, ∞) with predicate(N) true, for a predicate that is false
// and then true; `low` must satisfy !predicate(low) or be the answer. Gallops then bisects.
template <typename Predicate>
double FirstTrue(double low, Predicate predicate) {
  if (predicate(low)) return low;
  double step = std::max(1.0, low);
  double high = low + step;
  while (!predicate(high)) {
    low = high;
    step *= 2;
    high = low + step;
  }
  while (high - low > 1) {  // predicate(low) false, predicate(high) true
    const double middle = std::floor(low + (high - low) / 2);
    (predicate(middle) ? high : low) = middle;
  }
  return high;
}

}  // namespace

bool EstimatorOptions::Validate(std::string* why) const {
  if (window < 1) {
    if (why != nullptr) *why = "window must be >= 1, got " + std::to_string(window);
    return false;
  }
  if (!std::isfinite(z) || z <= 0) {
    if (why != nullptr) *why = "z must be finite and > 0, got " + std::to_string(z);
    return false;
  }
  return true;
}

Estimate LincolnPetersen(const LoopCounts& loop, double z) {
  CheckCounts(loop, "LincolnPetersen");
  CheckZ(z, "LincolnPetersen");
  if (loop.recaptured == 0) return Estimate{};
  const double value = static_cast<double>(loop.started) * static_cast<double>(loop.ended) /
                       static_cast<double>(loop.recaptured);
  return SymmetricInterval(value, PetersenVariance(loop), z);
}

Estimate Chapman(const LoopCounts& loop, double z) {
  CheckCounts(loop, "Chapman");
  CheckZ(z, "Chapman");
  const double value = (static_cast<double>(loop.started) + 1) *
                           (static_cast<double>(loop.ended) + 1) /
                           (static_cast<double>(loop.recaptured) + 1) -
                       1;
  return SymmetricInterval(value, PetersenVariance(loop), z);
}

Estimate Schnabel(std::span<const LoopCounts> window, double z) {
  CheckZ(z, "Schnabel");
  double sum_se = 0;  // Σ S_k·E_k
  double sum_r = 0;   // Σ R_k
  for (const LoopCounts& loop : window) {
    CheckCounts(loop, "Schnabel");
    sum_se += static_cast<double>(loop.started) * static_cast<double>(loop.ended);
    sum_r += static_cast<double>(loop.recaptured);
  }
  if (sum_r == 0) return Estimate{};
  const double inverse = sum_r / sum_se;                      // 1/β
  const double inverse_sd = std::sqrt(sum_r) / sum_se;        // √Var(1/β) = √ΣR / ΣSE
  const double upper_denominator = inverse - z * inverse_sd;  // 1/high
  return Estimate{.available = true,
                  .value = sum_se / sum_r,
                  .low = 1 / (inverse + z * inverse_sd),
                  .high = upper_denominator <= 0 ? std::numeric_limits<double>::infinity()
                                                 : 1 / upper_denominator};
}

double RecaptureDispersion(std::span<const LoopCounts> earlier, double population) {
  const double n = population;
  double sum = 0;
  int terms = 0;
  for (const LoopCounts& loop : earlier) {
    CheckCounts(loop, "RecaptureDispersion");
    const double s = static_cast<double>(loop.started);
    const double e = static_cast<double>(loop.ended);
    const double r = static_cast<double>(loop.recaptured);
    // A loop without recaptures is one of the run's first doublings, which every N fits; one
    // with S or E at N has no spread to compare with.
    if (loop.recaptured == 0 || !(n > s) || !(n > e)) continue;
    const double mean = s * e / n;
    const double variance = e * (s / n) * (1 - s / n) * (n - e) / (n - 1);
    sum += (r - mean) * (r - mean) / variance;
    ++terms;
  }
  if (terms == 0) return 1.0;
  return std::max(kDispersionFloor, sum / terms);
}

namespace {

// LikelihoodRatio with the dispersion taken at the estimate, dispersion_at(N̂), which is also
// stored in *dispersion (the estimate does not depend on it, so it is found once).
template <typename DispersionAt>
Estimate ScaledLikelihoodRatio(std::span<const LoopCounts> window, double z,
                               DispersionAt dispersion_at, double* dispersion) {
  CheckZ(z, "LikelihoodRatio");
  double floor = 0;
  std::int64_t sum_r = 0;
  for (const LoopCounts& loop : window) {
    CheckCounts(loop, "LikelihoodRatio");
    floor = std::max(floor, KnownFloor(loop));
    sum_r += loop.recaptured;
  }
  if (sum_r == 0) return Estimate{};
  // N̂: the first N ≥ floor from which ℓ decreases. On a tie ℓ(N) = ℓ(N + 1) the larger N is
  // taken, which for one loop gives the textbook ⌊S·E/R⌋.
  const double best = FirstTrue(floor, [&](double n) { return LogLikelihoodStep(window, n) < 0; });
  *dispersion = dispersion_at(best);
  SYNTH_CHECK(std::isfinite(*dispersion) && *dispersion > 0, "LikelihoodRatio",
              "dispersion = " + std::to_string(*dispersion) + " must be finite and > 0");
  const double threshold = RecaptureLogLikelihood(window, best) - z * z * *dispersion / 2;
  auto inside = [&](double n) { return RecaptureLogLikelihood(window, n) >= threshold; };
  // Below N̂: the first N inside (ℓ increases up to N̂). Above: the last N inside.
  double low = best;
  if (best > floor) {
    double below = floor;  // !inside(below) or below is the answer
    double above = best;   // inside
    if (inside(below)) {
      low = below;
    } else {
      while (above - below > 1) {
        const double middle = std::floor(below + (above - below) / 2);
        (inside(middle) ? above : below) = middle;
      }
      low = above;
    }
  }
  // Far beyond any solution count, and where lgamma's rounding (about 1e-2 at 2^40) still
  // leaves the threshold test meaningful: an interval reaching it has no upper end yet.
  constexpr double kNoUpperEnd = 1099511627776.0;  // 2^40
  const double high = inside(std::max(kNoUpperEnd, best))
                          ? std::numeric_limits<double>::infinity()
                          : FirstTrue(best, [&](double n) { return !inside(n); }) - 1;
  return Estimate{.available = true, .value = best, .low = low, .high = high};
}

}  // namespace

Estimate LikelihoodRatio(std::span<const LoopCounts> window, double z, double dispersion) {
  double used = 0;
  return ScaledLikelihoodRatio(
      window, z, [dispersion](double) { return dispersion; }, &used);
}

std::vector<LoopEstimates> EstimateLoops(std::span<const LoopCounts> loops,
                                         const EstimatorOptions& options) {
  std::string why;
  SYNTH_CHECK(options.Validate(&why), "EstimateLoops", "invalid EstimatorOptions: " + why);
  const std::size_t window = static_cast<std::size_t>(options.window);
  std::vector<LoopEstimates> estimates;
  estimates.reserve(loops.size());
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const std::size_t first = k + 1 >= window ? k + 1 - window : 0;
    const std::span<const LoopCounts> rolling = loops.subspan(first, k + 1 - first);
    // The run's earlier loops, against this loop's estimate, say how far real loops spread
    // beyond the hypergeometric model; the interval widens (or narrows) by that much.
    auto dispersion_at = [&](double estimate) {
      return options.scale_by_dispersion ? RecaptureDispersion(loops.first(k), estimate) : 1.0;
    };
    double dispersion = 1;
    LoopEstimates e{
        .lincoln_petersen = LincolnPetersen(loops[k], options.z),
        .chapman = Chapman(loops[k], options.z),
        .schnabel = Schnabel(rolling, options.z),
        .likelihood =
            ScaledLikelihoodRatio(loops.subspan(k, 1), options.z, dispersion_at, &dispersion),
    };
    e.likelihood_dispersion = e.likelihood.available ? dispersion : 1;
    const double known = KnownFloor(loops[k]);
    const bool few = loops[k].recaptured < kMinTrustedRecaptures;
    for (Estimate* estimate : {&e.lincoln_petersen, &e.chapman, &e.likelihood, &e.schnabel}) {
      if (!estimate->available) continue;
      // N is at least the classes known: neither the estimate nor its lower end goes below.
      estimate->value = std::max(estimate->value, known);
      estimate->low = std::max(estimate->low, known);
      estimate->high = std::max(estimate->high, estimate->low);
      // Schnabel's interval keeps its level at few recaptures (it is wide, often unbounded).
      if (few && estimate != &e.schnabel) estimate->interval_caveat = kFewRecapturesCaveat;
    }
    estimates.push_back(e);
  }
  return estimates;
}

std::vector<double> CramerRaoStandardDeviations(std::span<const LoopCounts> loops,
                                                std::int64_t population) {
  const std::int64_t n = population;
  // harmonic[j] = 1 + 1/2 + ... + 1/j: differences of digamma at integers.
  std::vector<double> harmonic(static_cast<std::size_t>(std::max<std::int64_t>(n, 0)) + 1, 0.0);
  for (std::int64_t j = 1; j <= n; ++j) {
    harmonic[static_cast<std::size_t>(j)] =
        harmonic[static_cast<std::size_t>(j - 1)] + 1.0 / static_cast<double>(j);
  }
  auto h = [&](std::int64_t j) { return harmonic[static_cast<std::size_t>(j)]; };
  auto log_choose = [](double a, double b) {
    return std::lgamma(a + 1) - std::lgamma(b + 1) - std::lgamma(a - b + 1);
  };
  std::vector<double> bounds;
  bounds.reserve(loops.size());
  double information = 0;
  for (const LoopCounts& loop : loops) {
    CheckCounts(loop, "CramerRaoStandardDeviations");
    const std::int64_t marked = loop.started;
    const std::int64_t drawn = loop.ended;
    SYNTH_CHECK(marked <= n && drawn <= n, "CramerRaoStandardDeviations",
                "a loop with S=" + std::to_string(marked) + " E=" + std::to_string(drawn) +
                    " cannot come from " + std::to_string(n) + " classes");
    // log P(r) = log C(K, r) + log C(N − K, E − r) − log C(N, E); its N-derivative is
    // ψ(N − K + 1) − ψ(N − K − E + r + 1) − ψ(N + 1) + ψ(N − E + 1).
    const double log_total = log_choose(static_cast<double>(n), static_cast<double>(drawn));
    const std::int64_t r_min = std::max<std::int64_t>(0, drawn - (n - marked));
    const std::int64_t r_max = std::min(marked, drawn);
    const double fixed = h(n) - h(n - drawn);
    for (std::int64_t r = r_min; r <= r_max; ++r) {
      const double log_p =
          log_choose(static_cast<double>(marked), static_cast<double>(r)) +
          log_choose(static_cast<double>(n - marked), static_cast<double>(drawn - r)) - log_total;
      const double score = (h(n - marked) - h(n - marked - drawn + r)) - fixed;
      information += std::exp(log_p) * score * score;
    }
    bounds.push_back(information > 0 ? 1.0 / std::sqrt(information)
                                     : std::numeric_limits<double>::infinity());
  }
  return bounds;
}

double CramerRaoStandardDeviation(std::span<const LoopCounts> loops, std::int64_t population) {
  if (loops.empty()) return std::numeric_limits<double>::infinity();
  return CramerRaoStandardDeviations(loops, population).back();
}

}  // namespace synth
