#include "src/mechanisms/ranking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

namespace synth {

double Degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

double TransmissionMarginDeg(const TransmissionAngleRange& range) {
  return std::min(Degrees(range.min_angle), 180.0 - Degrees(range.max_angle));
}

TaskExtent ExtentOf(const std::vector<Eigen::Vector2d>& points) {
  TaskExtent extent;
  if (points.empty()) return extent;
  for (const Eigen::Vector2d& p : points) extent.centroid += p;
  extent.centroid /= static_cast<double>(points.size());
  for (const Eigen::Vector2d& p : points) {
    extent.radius = std::max(extent.radius, (p - extent.centroid).norm());
  }
  return extent;
}

namespace {

// `value` in units of `quantum`, rounded; non-finite values sort last.
long long Quantized(double value, double quantum) {
  if (!std::isfinite(value / quantum)) return std::numeric_limits<long long>::max();
  const double q = std::round(value / quantum);
  constexpr double kLimit = 9e18;
  return static_cast<long long>(std::clamp(q, -kLimit, kLimit));
}

}  // namespace

bool CoordinatesBefore(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double quantum = 1e-9 * std::max({1.0, a.norm(), b.norm()});
  return std::tuple(Quantized(a.x(), quantum), Quantized(a.y(), quantum)) <
         std::tuple(Quantized(b.x(), quantum), Quantized(b.y(), quantum));
}

bool RankedBefore(const RankingKey& a, const RankingKey& b) {
  if (a.defect_free != b.defect_free) return a.defect_free;
  if (a.compact() != b.compact()) return a.compact();
  const double length_quantum = 1e-9 * std::max(a.task_span, 1e-300);
  if (a.fit_rms_error && b.fit_rms_error) {
    const long long ea = Quantized(*a.fit_rms_error, length_quantum);
    const long long eb = Quantized(*b.fit_rms_error, length_quantum);
    if (ea != eb) return ea < eb;
  } else {
    const long long ma = Quantized(a.transmission_margin_deg, 1e-3);
    const long long mb = Quantized(b.transmission_margin_deg, 1e-3);
    if (ma != mb) return ma > mb;
  }
  const long long la = Quantized(a.longest_link, length_quantum);
  const long long lb = Quantized(b.longest_link, length_quantum);
  if (la != lb) return la < lb;
  const std::size_t n = std::min(a.coordinates.size(), b.coordinates.size());
  for (std::size_t i = 0; i < n; ++i) {
    const long long ca = Quantized(a.coordinates[i], length_quantum);
    const long long cb = Quantized(b.coordinates[i], length_quantum);
    if (ca != cb) return ca < cb;
  }
  return false;
}

}  // namespace synth
