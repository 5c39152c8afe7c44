#include "src/estimate/capture_recapture.h"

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
  std::fprintf(stderr,
               "synth::%s: inconsistent loop counts S=%lld E=%lld R=%lld "
               "(need 0 <= R <= min(S, E))\n",
               function, static_cast<long long>(loop.started), static_cast<long long>(loop.ended),
               static_cast<long long>(loop.recaptured));
  std::abort();
}

void CheckZ(double z, const char* function) {
  if (std::isfinite(z) && z > 0) return;
  std::fprintf(stderr, "synth::%s: z = %g must be finite and > 0\n", function, z);
  std::abort();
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

std::vector<LoopEstimates> EstimateLoops(std::span<const LoopCounts> loops,
                                         const EstimatorOptions& options) {
  std::string why;
  if (!options.Validate(&why)) {
    std::fprintf(stderr, "synth::EstimateLoops: invalid EstimatorOptions: %s\n", why.c_str());
    std::abort();
  }
  const std::size_t window = static_cast<std::size_t>(options.window);
  std::vector<LoopEstimates> estimates;
  estimates.reserve(loops.size());
  for (std::size_t k = 0; k < loops.size(); ++k) {
    const std::size_t first = k + 1 >= window ? k + 1 - window : 0;
    estimates.push_back(LoopEstimates{
        .lincoln_petersen = LincolnPetersen(loops[k], options.z),
        .chapman = Chapman(loops[k], options.z),
        .schnabel = Schnabel(loops.subspan(first, k + 1 - first), options.z),
    });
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
    if (marked > n || drawn > n) {
      std::fprintf(stderr,
                   "synth::CramerRaoStandardDeviations: a loop with S=%lld E=%lld cannot come "
                   "from %lld classes\n",
                   static_cast<long long>(marked), static_cast<long long>(drawn),
                   static_cast<long long>(n));
      std::abort();
    }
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
