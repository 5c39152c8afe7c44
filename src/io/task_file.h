// Task files of the mechanism commands (`synth fourbar`):
//
//   mechanism: fourbar
//   units: mm              # optional; reported in summary.json
//   points:                # coupler point path, in order; the first is the reference P0
//     - [0.0, 0.0]
//     - [12.5, 3.1]
//     # 9 points; or 7 with fixed_pivots {A}; or 5 with fixed_pivots {A, B}
//   fixed_pivots:          # optional
//     A: [-20.0, -5.0]
//
// Every problem is reported in one pass with file:line:column and the key path.
#pragma once

#include "src/core/error.h"

#include <Eigen/Core>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct FourBarTask {
  std::string path;
  std::string units;  // empty when not given
  std::vector<Eigen::Vector2d> points;
  std::optional<Eigen::Vector2d> pivot_a;
  std::optional<Eigen::Vector2d> pivot_b;
};

Expected<FourBarTask> ReadFourBarTask(const std::string& path);
Expected<FourBarTask> ParseFourBarTask(std::string_view yaml_text, const std::string& path);

}  // namespace synth
