// The ranking every mechanism's candidates share (docs/outputs.md) and the canonical order
// that makes a run's tables independent of the order in which monodromy found the solutions.
#pragma once

#include "src/analysis/linkage_analysis.h"
#include "src/core/angles.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <vector>

namespace synth {

// The transmission angle's closest approach to 0° or 180°, min(μ_min, 180° − μ_max).
double TransmissionMarginDeg(const TransmissionAngleRange& range);

// Where a task lies: the centroid of its points and their largest distance from it.
struct TaskExtent {
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double radius = 0;
};

TaskExtent ExtentOf(const std::vector<Eigen::Vector2d>& points);

// The area of the bounding box of every joint of every frame of a circuit: the room the
// linkage sweeps as it moves (0 without frames).
double FootprintOf(const std::vector<std::vector<Eigen::Vector2d>>& frames);

// a before b by x, then y, compared after rounding to 1e-9 relative to their size.
bool CoordinatesBefore(const Eigen::Vector2d& a, const Eigen::Vector2d& b);

// The canonical second refinement of a mechanism's candidates starts from the first one
// rounded to a multiple of a step of the task's extent, and runs with PolishingOptions
// (src/refine/refine.h): every run then refines from the same point and gets the same bits.
// `value` rounded to a multiple of `quantum`.
inline double RoundedTo(double value, double quantum) {
  return std::round(value / quantum) * quantum;
}

// A linkage is compact when its longest link is at most this many times the task's span
// (the task points' diameter): such linkages rank before larger ones.
inline constexpr double kCompactSizeRatio = 5.0;

// What the ranking compares, in this order: defect-free first; compact first; the smaller
// fit error (fits) or the larger transmission margin (exact tasks); the shorter longest
// link; then the joint coordinates, so that no two distinct linkages tie.
struct RankingKey {
  bool defect_free = false;
  double transmission_margin_deg = 0;
  double longest_link = 0;
  double task_span = 1;
  std::optional<double> fit_rms_error;
  std::vector<double> coordinates;

  bool compact() const { return longest_link <= kCompactSizeRatio * task_span; }
};

// Compares rounded values (margins to 1e-3°, lengths and coordinates to 1e-9 of the task
// span), so that two runs whose refined linkages differ in the last bits rank them alike.
bool RankedBefore(const RankingKey& a, const RankingKey& b);

// Sorts `items` by RankedBefore and returns each item's cognate class renumbered in the order
// of its first item (classes are otherwise numbered in the order monodromy found them).
template <typename Item, typename KeyOf, typename ClassOf>
std::vector<int> RankCanonically(std::vector<Item>& items, KeyOf key_of, ClassOf class_of) {
  std::vector<std::pair<RankingKey, std::size_t>> keys;
  keys.reserve(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) keys.emplace_back(key_of(items[i]), i);
  std::stable_sort(keys.begin(), keys.end(),
                   [](const auto& u, const auto& v) { return RankedBefore(u.first, v.first); });
  std::vector<Item> sorted;
  sorted.reserve(items.size());
  std::vector<int> classes;
  std::map<int, int> renumbered;
  for (const auto& [key, i] : keys) {
    const auto [it, added] =
        renumbered.emplace(class_of(items[i]), static_cast<int>(renumbered.size()));
    classes.push_back(it->second);
    sorted.push_back(std::move(items[i]));
  }
  items = std::move(sorted);
  return classes;
}

}  // namespace synth
