// Task files of the mechanism commands (`synth fourbar`, `synth watt1`):
//
//   mechanism: fourbar
//   units: mm              # optional; reported in summary.json
//   points:                # coupler point path, in order; the first is the reference P0
//     - [0.0, 0.0]
//     - [12.5, 3.1]
//     # 9 points; or 7 with fixed_pivots {A}; or 5 with fixed_pivots {A, B}; or more
//   fixed_pivots:          # optional
//     A: [-20.0, -5.0]
//   fit: least_squares     # required with more points than the exact problem takes
//   exact_subset: [0, 3, 6, 8, 11]   # optional with fit: the points of the exact solve
//   filters:               # optional design filters on the refined four-bars
//     ground_pivot_region: {x: [-50, 50], y: [-10, 10]}   # both ground pivots inside
//     link_length: [5, 80]                                # every link length
//     grashof: [crank_rocker, double_crank]               # allowed Grashof types
//     min_transmission_deg: 30   # transmission angle within [30°, 150°] over the motion
//     defect_free: true          # no circuit, branch or order defect
//
// Every problem is reported in one pass with file:line:column and the key path.
#pragma once

#include "src/core/error.h"
#include "src/core/types.h"

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

// A closed interval [min, max] of a task file (min ≤ max).
struct ClosedRange {
  double min = 0;
  double max = 0;
  bool Contains(double value) const { return min <= value && value <= max; }
};

// The Grashof type names a `grashof` filter accepts: those of ToString(GrashofType) in
// src/analysis/linkage_analysis.h except "invalid" (such linkages are discarded before the
// filters run).
inline constexpr std::array<std::string_view, 6> kGrashofFilterNames = {
    "crank_rocker", "double_crank", "rocker_crank", "double_rocker", "change_point", "non_grashof"};

// Design filters (`filters:`); a four-bar is kept when it meets every filter that is given.
// Lengths and coordinates are in the task's frame and units.
struct FourBarFilters {
  // Both ground pivots A and B with x in pivot_x and y in pivot_y (an axis not given is free).
  std::optional<ClosedRange> pivot_x;
  std::optional<ClosedRange> pivot_y;
  // Every link length |AC|, |BD|, |CD|, |CP|, |DP|, |AB| in this range (min ≥ 0).
  std::optional<ClosedRange> link_length;
  // Allowed Grashof types (names from kGrashofFilterNames, no repeats); empty: any.
  std::vector<std::string> grashof;
  // The transmission angle stays within [v, 180° − v] over the motion, v in [0, 90].
  std::optional<double> min_transmission_deg;
  // Only four-bars without circuit, branch and order defects over the task.
  bool defect_free = false;

  // No filter is given.
  bool empty() const {
    return !pivot_x && !pivot_y && !link_length && grashof.empty() && !min_transmission_deg &&
           !defect_free;
  }
};

// How a four-bar task is solved: exactly (as many points as the problem takes), or by
// least squares through more points (approximate path synthesis).
enum class FourBarFit {
  kExact,
  kLeastSquares,  // `fit: least_squares`
};

// "exact", "least_squares".
std::string_view ToString(FourBarFit fit);

// The number of points the exact problem takes with these given pivots: 9 with none, 7 with A,
// 5 with A and B; 0 for B alone (not a problem synth solves).
int FourBarExactPointCount(bool pivot_a, bool pivot_b);

// The default `exact_subset`: `count` indices spread evenly over 0..num_points−1, the first and
// the last point included, i_k = round(k·(num_points − 1)/(count − 1)) for k = 0..count−1.
// Needs 2 ≤ count ≤ num_points.
std::vector<int> DefaultExactSubset(int num_points, int count);

struct FourBarTask {
  std::string path;
  std::string units;  // empty when not given
  std::vector<Eigen::Vector2d> points;
  std::optional<Eigen::Vector2d> pivot_a;
  std::optional<Eigen::Vector2d> pivot_b;
  FourBarFilters filters;
  FourBarFit fit = FourBarFit::kExact;
  // kLeastSquares only: indices into `points` of the FourBarExactPointCount points whose exact
  // solutions start the fits (distinct; the first is the exact problem's reference point), as
  // given or DefaultExactSubset. Empty for kExact.
  std::vector<int> exact_subset;

  // The task of the exact solve: the points of exact_subset in its order (kLeastSquares), or
  // this task itself (kExact).
  FourBarTask ExactTask() const;
};

Expected<FourBarTask> ReadFourBarTask(const std::string& path);
Expected<FourBarTask> ParseFourBarTask(std::string_view yaml_text, const std::string& path);

// `synth watt1` task files:
//
//   mechanism: watt1
//   units: mm
//   angles: deg            # deg (default) | rad
//   poses:                 # task-frame origin and orientation; 6, 7 or 8 of them
//     - {x: 0.0, y: 0.0, theta: 0}
//   fixed_pivots:          # 6 poses: A and B; 7: A or B; 8: none
//     A: [-40.0, -10.0]
//   filters:               # optional: COLUMN OP VALUE over linkages.csv, as --filter
//     - longest_link < 200
//     - grashof_ACDB = crank_rocker
struct Watt1Task {
  std::string path;
  std::string units;
  bool angles_in_degrees = true;
  std::vector<Pose2> poses;  // angles in radians, whatever the file's unit
  std::optional<Eigen::Vector2d> pivot_a;
  std::optional<Eigen::Vector2d> pivot_b;
  // `filters:` entries (src/io/candidate_filter.h syntax, checked), with where they stand so
  // that an unknown column can be named at its line.
  struct Filter {
    std::string expression;
    int line = 0;
    int column = 0;
  };
  std::vector<Filter> filters;
};

Expected<Watt1Task> ReadWatt1Task(const std::string& path);
Expected<Watt1Task> ParseWatt1Task(std::string_view yaml_text, const std::string& path);

}  // namespace synth
