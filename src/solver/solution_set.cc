#include "src/solver/solution_set.h"

#include "src/core/random.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>

namespace synth {

SolutionSet::SolutionSet(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                         double tolerance, std::uint64_t seed)
    : n_(system.num_variables()), tolerance_(tolerance) {
  RandomStream rng(seed, 0x5e7);
  direction_.resize(n_);
  for (int i = 0; i < n_; ++i) {
    direction_[i] = Complex(rng.StandardNormal(), rng.StandardNormal());
    direction_l1_ += std::abs(direction_[i].real()) + std::abs(direction_[i].imag());
  }
  for (const SymmetryMap& map : symmetries) {
    maps_.push_back(Program::Compile(*system.pool, map.images, system.num_variables(),
                                     system.num_parameters()));
  }
}

double SolutionSet::Key(const VectorXc& x) const {
  // Re(Σ c_i x_i) / s(x), with c of independent real and imaginary parts, l1 = Σ (|Re c_i| +
  // |Im c_i|) and s(x) = max(1, max_i max(|Re x_i|, |Im x_i|)), which is within √2 of the
  // max(1, ‖x‖∞) of the equality test. Two points equal within r·max(1, ‖x‖∞) have keys within
  // 2·√2·l1·r: |Re Σ c_i (x_i − y_i)| ≤ l1·‖x − y‖∞, |s(x) − s(y)| ≤ ‖x − y‖∞ and
  // |Re Σ c_i y_i| ≤ l1·s(y). Dividing by the scale keeps the key window relative: without it,
  // a lookup of a point with coordinates of 1e5 scanned a window 1e5 times wider, which in the
  // eight-pose Watt I system covered much of the index.
  double key = 0;
  double scale = 1.0;
  for (int i = 0; i < n_; ++i) {
    key += direction_[i].real() * x[i].real() - direction_[i].imag() * x[i].imag();
    scale = std::max({scale, std::abs(x[i].real()), std::abs(x[i].imag())});
  }
  return key / scale;
}

namespace {

// Slack of the key window for the rounding of the keys themselves.
constexpr double kKeyWindowSlack = 1.01;

}  // namespace

// Points are indexed by accuracy level: level 0 holds those known to the tolerance, level k
// those known to within 10^k times it. The key window of a lookup in a level must cover the
// loosest point of that level, so one index for all would make every lookup as wide as the
// loosest point allows: with 1% of 1.7 million points known to 1e-6, a hundred candidates per
// lookup (and a point known to 1e-4 stalled a pass of the seven-pose Watt I run for minutes).
SolutionSet::IndexLevel& SolutionSet::LevelFor(double accuracy) {
  std::size_t level = 0;
  for (double bound = tolerance_; accuracy > bound && level + 1 < levels_.size(); bound *= 10) {
    ++level;
  }
  return levels_[level];
}

int SolutionSet::FindPoint(const VectorXc& x, double accuracy) const {
  const double scale = std::max(1.0, x.cwiseAbs().maxCoeff());
  const double own = std::max(tolerance_, accuracy);
  auto same = [&](int id) {
    const double radius = std::max(own, accuracy_[static_cast<std::size_t>(id)]) * scale;
    return (x - points_[static_cast<std::size_t>(id)]).cwiseAbs().maxCoeff() <= radius;
  };
  // The key range covers the loosest point of each index; each candidate is then tested with
  // the radius of its own pair.
  const double key = Key(x);
  auto search = [&](const std::multimap<double, int>& index, double loosest) {
    const double key_radius =
        kKeyWindowSlack * 2.0 * std::numbers::sqrt2 * direction_l1_ * std::max(own, loosest) +
        1e-300;
    for (auto it = index.lower_bound(key - key_radius);
         it != index.end() && it->first <= key + key_radius; ++it) {
      if (same(it->second)) return it->second;
    }
    return -1;
  };
  for (const IndexLevel& level : levels_) {
    if (level.index.empty()) continue;
    const int found = search(level.index, level.max_accuracy);
    if (found >= 0) return found;
  }
  return -1;
}

int SolutionSet::FindClass(const VectorXc& x, double accuracy) const {
  const int point = FindPoint(x, accuracy);
  return point < 0 ? -1 : class_of(point);
}

void SolutionSet::AddPoint(const VectorXc& x, int cls, double accuracy) {
  const int id = static_cast<int>(points_.size());
  points_.push_back(x);
  class_of_.push_back(cls);
  accuracy_.push_back(accuracy);
  classes_[static_cast<std::size_t>(cls)].push_back(id);
  IndexLevel& level = LevelFor(accuracy);
  level.max_accuracy = std::max(level.max_accuracy, accuracy);
  level.index.emplace(Key(x), id);
}

void SolutionSet::TruncateClasses(int count) {
  if (count < 0 || count >= num_classes()) return;
  // InsertClass appends a class's points after every earlier point, so the points of the
  // removed classes are the last ones.
  const int first = classes_[static_cast<std::size_t>(count)].front();
  for (int id = num_points() - 1; id >= first; --id) {
    const std::size_t sid = static_cast<std::size_t>(id);
    std::multimap<double, int>& index = LevelFor(accuracy_[sid]).index;
    auto [begin, end] = index.equal_range(Key(points_[sid]));
    for (auto it = begin; it != end; ++it) {
      if (it->second == id) {
        index.erase(it);
        break;
      }
    }
  }
  points_.resize(static_cast<std::size_t>(first));
  class_of_.resize(static_cast<std::size_t>(first));
  accuracy_.resize(static_cast<std::size_t>(first));
  classes_.resize(static_cast<std::size_t>(count));
  orbit_size_ = 1;
  for (const std::vector<int>& members : classes_) {
    orbit_size_ = std::max(orbit_size_, static_cast<int>(members.size()));
  }
}

int SolutionSet::num_short_classes() const {
  int count = 0;
  for (const std::vector<int>& members : classes_) {
    if (static_cast<int>(members.size()) < orbit_size_) ++count;
  }
  return count;
}

int SolutionSet::InsertClass(const VectorXc& x, const VectorXc& p, double accuracy) {
  const int cls = static_cast<int>(classes_.size());
  classes_.emplace_back();
  AddPoint(x, cls, accuracy);
  if (!maps_.empty()) {
    // Breadth-first closure of the orbit under the generators.
    std::vector<Complex> registers;
    VectorXc image(n_);
    std::deque<int> queue = {static_cast<int>(points_.size()) - 1};
    while (!queue.empty()) {
      const int source = queue.front();
      queue.pop_front();
      for (const Program& map : maps_) {
        registers.assign(static_cast<std::size_t>(map.num_registers()), Complex(0.0));
        map.InitializeRegisters(std::span<Complex>(registers));
        const VectorXc from = points_[static_cast<std::size_t>(source)];
        map.Run(from.data(), p.data(), registers.data());
        const auto out = map.output_registers();
        for (int i = 0; i < n_; ++i)
          image[i] = registers[static_cast<std::size_t>(out[static_cast<std::size_t>(i)])];
        if (!image.allFinite()) continue;
        if (FindPoint(image, accuracy) >= 0) continue;
        AddPoint(image, cls, accuracy);
        queue.push_back(static_cast<int>(points_.size()) - 1);
        if (classes_[static_cast<std::size_t>(cls)].size() > 10000) break;  // runaway guard
      }
    }
  }
  orbit_size_ =
      std::max(orbit_size_, static_cast<int>(classes_[static_cast<std::size_t>(cls)].size()));
  return cls;
}

}  // namespace synth
