// Solutions of F(x; p*) = 0 found so far, grouped into classes (orbits under the declared
// group actions). Lookups use a spatial index: points are keyed by a random real projection
// divided by the point's scale max(1, ‖x‖∞), and kept in ordered maps, one per decade of
// accuracy, so finding whether a point is known costs O(log N) plus the few
// candidates whose key lies within the search radius (never O(N) comparisons).
// Two points are the same when ‖x − y‖∞ ≤ r·max(1, ‖x‖∞) with r the largest of the tolerance
// and the relative accuracies of the two points. An ill-conditioned solution (condition κ) is
// only known to about κ·ε relative, so two computations of it may differ by more than the
// tolerance; callers pass that accuracy (AccuracyFromCondition) so they are still one point.
#pragma once

#include "src/core/types.h"
#include "src/solver/program.h"
#include "src/solver/system.h"
#include "src/solver/tracker.h"  // AccuracyFromCondition

#include <deque>
#include <map>
#include <vector>

namespace synth {

class SolutionSet {
 public:
  // `symmetries` are compiled for fast orbit construction; they may be empty.
  SolutionSet(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
              double tolerance, std::uint64_t seed);

  // Index of the point equal to x (known to relative `accuracy`), or -1.
  int FindPoint(const VectorXc& x, double accuracy = 0.0) const;
  // Class of the point equal to x, or -1.
  int FindClass(const VectorXc& x, double accuracy = 0.0) const;

  // Inserts x and its whole orbit at parameters p as a new class (x becomes its
  // representative) and returns the class index. x must not be known yet.
  int InsertClass(const VectorXc& x, const VectorXc& p, double accuracy = 0.0);

  int num_classes() const { return static_cast<int>(classes_.size()); }
  int num_points() const { return static_cast<int>(points_.size()); }
  const VectorXc& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  int class_of(int point) const { return class_of_[static_cast<std::size_t>(point)]; }
  const std::vector<int>& class_points(int c) const {
    return classes_[static_cast<std::size_t>(c)];
  }
  const VectorXc& representative(int c) const { return point(class_points(c).front()); }
  // Removes the classes count, count + 1, … (the most recently inserted) and their points, so
  // that the set is as it was when it held `count` classes (the accuracy bound of the index
  // may stay wider, which only widens lookups). References to the remaining points stay valid.
  void TruncateClasses(int count);
  // Size of the largest orbit (the generic orbit size).
  int orbit_size() const { return orbit_size_; }
  // Classes with fewer points than orbit_size(). A generic orbit is free, so a short class
  // means that the orbit's images met a known point: two distinct solutions closer than the
  // identification radius, or two classes that are one orbit. Its count is not to be trusted.
  int num_short_classes() const;
  double tolerance() const { return tolerance_; }

 private:
  double Key(const VectorXc& x) const;
  void AddPoint(const VectorXc& x, int cls, double accuracy);

  int n_;
  double tolerance_;
  VectorXc direction_;
  double direction_l1_ = 0;
  std::vector<Program> maps_;
  // A deque: inserting keeps every point at its address, so a monodromy pass can read its
  // starts in place while its endpoints are merged.
  std::deque<VectorXc> points_;
  std::vector<int> class_of_;
  std::vector<double> accuracy_;  // relative accuracy of each point (0 = the tolerance)
  // The spatial index, one ordered map per accuracy level (solution_set.cc): level k holds
  // the points known to within 10^k times the tolerance (the last level, all looser ones).
  struct IndexLevel {
    std::multimap<double, int> index;
    double max_accuracy = 0.0;
  };
  std::vector<IndexLevel> levels_ = std::vector<IndexLevel>(10);
  IndexLevel& LevelFor(double accuracy);
  std::vector<std::vector<int>> classes_;
  int orbit_size_ = 1;
};

}  // namespace synth
