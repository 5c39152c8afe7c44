#include "src/io/task_file.h"

#include "src/io/candidate_filter.h"

#include "src/core/check.h"

#include "src/core/input_limits.h"
#include "src/io/file_util.h"

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <numbers>

namespace synth {
namespace {

// What every task reader shares: YAML loading, positioned errors, the mechanism and units
// keys, and points [x, y].
class TaskReader {
 protected:
  TaskReader(std::string_view text, std::string path) : text_(text), path_(std::move(path)) {}

  // Loads the document; false (with the error recorded) when it is not a YAML map.
  bool Load(const char* expected_keys) {
    try {
      root_ = YAML::Load(std::string(text_));
    } catch (const YAML::DeepRecursion& e) {
      errors_.push_back({path_, e.mark.line + 1, e.mark.column + 1, "",
                         "YAML nested too deep: lists or maps nested beyond the reader's limit "
                         "of about 1000 levels"});
      return false;
    } catch (const YAML::ParserException& e) {
      errors_.push_back(
          {path_, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg});
      return false;
    }
    if (!root_.IsMap()) {
      errors_.push_back(
          {path_, 1, 1, "", std::string("expected a map with keys ") + expected_keys});
      return false;
    }
    return true;
  }

  void CheckKeys(const YAML::Node& map, const std::string& prefix,
                 std::initializer_list<std::string_view> allowed, const std::string& hint) {
    std::vector<std::string> seen;
    for (const auto& entry : map) {
      const std::string key = entry.first.as<std::string>("");
      if (std::find(allowed.begin(), allowed.end(), key) == allowed.end()) {
        AddError(entry.first, prefix + key, "unknown key (expected " + hint + ")");
      }
      CheckUnique(entry.first, prefix + key, key, &seen);
    }
  }

  // YAML maps take one value per key; a repeated key is refused rather than letting one of
  // the values win silently.
  void CheckUnique(const YAML::Node& key_node, const std::string& key, const std::string& name,
                   std::vector<std::string>* seen) {
    if (std::find(seen->begin(), seen->end(), name) != seen->end()) {
      AddError(key_node, key, "duplicate key '" + name + "' (each key may appear once)");
    }
    seen->push_back(name);
  }

  void CheckMechanism(const std::string& name) {
    const YAML::Node mechanism = root_["mechanism"];
    if (!mechanism) {
      errors_.push_back({path_, 1, 1, "mechanism", "missing (expected: mechanism: " + name + ")"});
    } else if (!mechanism.IsScalar() || mechanism.as<std::string>() != name) {
      AddError(mechanism, "mechanism",
               "this task is for '" + (mechanism.IsScalar() ? mechanism.as<std::string>() : "?") +
                   "', but the command is 'synth " + name + "' (expected: mechanism: " + name +
                   ")");
    }
  }

  std::string ReadUnits() {
    const YAML::Node units = root_["units"];
    if (!units) return "";
    if (!units.IsScalar()) {
      AddError(units, "units", "expected a word such as mm");
      return "";
    }
    return units.as<std::string>();
  }

  void AddError(const YAML::Node& node, std::string key, std::string message) {
    const YAML::Mark mark = node.Mark();
    errors_.push_back({path_, mark.line + 1, mark.column + 1, std::move(key), std::move(message)});
  }

  std::optional<double> ReadNumber(const YAML::Node& node, const std::string& key) {
    double value = 0;
    if (!node.IsScalar() || !YAML::convert<double>::decode(node, value) || !std::isfinite(value)) {
      AddError(node, key, "expected a finite number");
      return std::nullopt;
    }
    return value;
  }

  std::optional<Eigen::Vector2d> ReadPoint(const YAML::Node& node, const std::string& key) {
    if (!node.IsSequence() || node.size() != 2) {
      AddError(node, key, "expected a point [x, y] of two numbers");
      return std::nullopt;
    }
    Eigen::Vector2d point;
    for (std::size_t k = 0; k < 2; ++k) {
      const std::string coordinate_key = key + "[" + std::to_string(k) + "]";
      const std::optional<double> value = ReadCoordinate(node[k], coordinate_key);
      if (!value) return std::nullopt;
      point[static_cast<int>(k)] = *value;
    }
    return point;
  }

  // A coordinate: a finite number of magnitude at most kMaxCoordinate (beyond it, squared
  // lengths overflow or lose every digit of the task's shape).
  std::optional<double> ReadCoordinate(const YAML::Node& node, const std::string& key) {
    const std::optional<double> value = ReadNumber(node, key);
    if (value && std::abs(*value) > kMaxCoordinate) {
      AddError(node, key,
               "coordinate of magnitude above " + FormatLimit(kMaxCoordinate) +
                   " (the limit; choose a smaller unit)");
      return std::nullopt;
    }
    return value;
  }

  static std::string FormatLimit(double limit) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", limit);
    return text;
  }

  // Both pivots given and at the same place: no four-bar or six-bar has a zero ground link.
  void CheckPivotsDistinct(const std::optional<Eigen::Vector2d>& a,
                           const std::optional<Eigen::Vector2d>& b) {
    if (!a || !b) return;
    const double scale = std::max({1.0, a->cwiseAbs().maxCoeff(), b->cwiseAbs().maxCoeff()});
    if ((*a - *b).cwiseAbs().maxCoeff() <= 1e-12 * scale) {
      AddError(root_["fixed_pivots"], "fixed_pivots",
               "pivots A and B coincide (the ground link would have length zero)");
    }
  }

  // fixed_pivots: {A: [x, y], B: [x, y]}, either optional.
  void ReadPivots(std::optional<Eigen::Vector2d>* a, std::optional<Eigen::Vector2d>* b) {
    const YAML::Node node = root_["fixed_pivots"];
    if (!node) return;
    if (!node.IsMap()) {
      AddError(node, "fixed_pivots", "expected a map such as {A: [x, y], B: [x, y]}");
      return;
    }
    std::vector<std::string> seen;
    for (const auto& entry : node) {
      const std::string name = entry.first.as<std::string>("");
      const std::string key = "fixed_pivots." + name;
      if (name != "A" && name != "B") {
        AddError(entry.first, key, "unknown pivot (expected A or B)");
        continue;
      }
      CheckUnique(entry.first, key, name, &seen);
      std::optional<Eigen::Vector2d> point = ReadPoint(entry.second, key);
      if (!point) continue;
      *(name == "A" ? a : b) = *point;
    }
  }

  std::string_view text_;
  std::string path_;
  YAML::Node root_;
  ErrorList errors_;
};

class FourBarTaskReader : TaskReader {
 public:
  FourBarTaskReader(std::string_view text, const std::string& path) : TaskReader(text, path) {
    task_.path = path;
  }

  Expected<FourBarTask> Read() {
    if (!Load("mechanism and points")) return Fail(errors_);
    CheckKeys(root_, "",
              {"mechanism", "units", "points", "fixed_pivots", "fit", "exact_subset", "filters"},
              "mechanism, units, points, fixed_pivots, fit, exact_subset, filters");
    CheckMechanism("fourbar");
    task_.units = ReadUnits();
    ReadPoints(root_["points"]);
    ReadPivots(&task_.pivot_a, &task_.pivot_b);
    CheckPivotsDistinct(task_.pivot_a, task_.pivot_b);
    ReadFit(root_["fit"]);
    CheckCounts(root_);
    ReadFilters(root_["filters"]);
    if (!errors_.empty()) return Fail(errors_);
    return task_;
  }

 private:
  void ReadPoints(const YAML::Node& node) {
    if (!node) {
      errors_.push_back({path_, 1, 1, "points", "missing (expected a list of [x, y])"});
      return;
    }
    if (!node.IsSequence()) {
      AddError(node, "points", "expected a list of points [x, y]");
      return;
    }
    if (node.size() > static_cast<std::size_t>(kMaxFitPoints)) {
      AddError(
          node, "points",
          std::to_string(node.size()) + " points; the limit is " + std::to_string(kMaxFitPoints));
      points_ok_ = false;
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string key = "points[" + std::to_string(i) + "]";
      std::optional<Eigen::Vector2d> point = ReadPoint(node[i], key);
      if (!point) {
        points_ok_ = false;
        continue;
      }
      double scale = 1.0;
      for (const Eigen::Vector2d& q : task_.points)
        scale = std::max(scale, q.cwiseAbs().maxCoeff());
      for (std::size_t j = 0; j < task_.points.size(); ++j) {
        if ((task_.points[j] - *point).cwiseAbs().maxCoeff() <= 1e-12 * scale) {
          AddError(node[i], key, "duplicate of points[" + std::to_string(j) + "]");
        }
      }
      task_.points.push_back(*point);
    }
  }

  // fit: least_squares (the only method); its count checks are in CheckCounts.
  void ReadFit(const YAML::Node& node) {
    if (!node) return;
    fit_given_ = true;
    if (!node.IsScalar() || node.as<std::string>() != "least_squares") {
      AddError(node, "fit", "expected least_squares (the fitting method synth provides)");
      return;
    }
    task_.fit = FourBarFit::kLeastSquares;
  }

  // The point count against the exact problem of the given pivots, `fit` against the count,
  // and `exact_subset`.
  void CheckCounts(const YAML::Node& root) {
    const YAML::Node subset = root["exact_subset"];
    if (subset && !fit_given_) {
      AddError(subset, "exact_subset",
               "needs fit: least_squares (and more points than the "
               "exact problem takes)");
    }
    if (!points_ok_ || !root["points"] || !root["points"].IsSequence()) return;
    const int n = static_cast<int>(task_.points.size());
    const bool a = task_.pivot_a.has_value();
    const bool b = task_.pivot_b.has_value();
    const int exact = FourBarExactPointCount(a, b);
    std::string given = std::to_string(n) + " points";
    given += a && b ? " with pivots A and B" : a ? " with pivot A" : b ? " with pivot B" : "";
    if (exact == 0 || n < exact) {
      std::string message =
          given +
          " is not an exact problem; valid: 9 points without fixed_pivots, 7 points with "
          "fixed_pivots {A}, 5 points with fixed_pivots {A, B}, or more points with fit: "
          "least_squares";
      if (exact == 0) message += " (name a single fixed pivot A)";
      AddError(root["points"], "points", message);
      return;
    }
    const std::string problem = "the exact problem " +
                                std::string(a && b ? "with fixed_pivots {A, B}"
                                            : a    ? "with fixed_pivots {A}"
                                                   : "without fixed_pivots") +
                                " takes " + std::to_string(exact) + " points";
    if (n == exact) {
      if (fit_given_) {
        AddError(root["fit"], "fit",
                 "fit needs more points than " + problem + "; this task has " + std::to_string(n) +
                     " (remove fit to solve it exactly)");
      }
      return;
    }
    if (!fit_given_) {
      AddError(root["points"], "points",
               given + " is more than " + problem +
                   "; add fit: least_squares for approximate synthesis");
      return;
    }
    if (task_.fit != FourBarFit::kLeastSquares) return;  // a bad fit value is reported
    if (!subset) {
      task_.exact_subset = DefaultExactSubset(n, exact);
      return;
    }
    ReadExactSubset(subset, n, exact, problem);
  }

  // exact_subset: [i0, i1, ...]: `exact` distinct indices in [0, n).
  void ReadExactSubset(const YAML::Node& node, int n, int exact, const std::string& problem) {
    if (!node.IsSequence()) {
      AddError(node, "exact_subset",
               "expected a list of " + std::to_string(exact) + " point indices, such as " +
                   FormatIndices(DefaultExactSubset(n, exact)));
      return;
    }
    bool ok = true;
    if (static_cast<int>(node.size()) != exact) {
      AddError(node, "exact_subset",
               "expected " + std::to_string(exact) + " indices (" + problem + "), got " +
                   std::to_string(node.size()));
      ok = false;
    }
    std::vector<int> indices;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string key = "exact_subset[" + std::to_string(i) + "]";
      int index = -1;
      if (!node[i].IsScalar() || !YAML::convert<int>::decode(node[i], index)) {
        AddError(node[i], key, "expected a point index (an integer)");
        ok = false;
        continue;
      }
      if (index < 0 || index >= n) {
        AddError(node[i], key,
                 "point index " + std::to_string(index) + " out of range: the task has " +
                     std::to_string(n) + " points, 0.." + std::to_string(n - 1));
        ok = false;
        continue;
      }
      const auto seen = std::find(indices.begin(), indices.end(), index);
      if (seen != indices.end()) {
        AddError(node[i], key,
                 "duplicate of exact_subset[" + std::to_string(seen - indices.begin()) + "]");
        ok = false;
      }
      indices.push_back(index);
    }
    if (ok) task_.exact_subset = indices;
  }

  static std::string FormatIndices(const std::vector<int>& indices) {
    std::string text;
    for (int index : indices) text += (text.empty() ? "[" : ", ") + std::to_string(index);
    return text + "]";
  }

  // [min, max] of finite numbers with min ≤ max (and min ≥ 0 when `lengths`).
  std::optional<ClosedRange> ReadRange(const YAML::Node& node, const std::string& key,
                                       bool lengths) {
    if (!node.IsSequence() || node.size() != 2) {
      AddError(node, key, "expected a range [min, max] of two numbers");
      return std::nullopt;
    }
    const std::optional<double> low = ReadNumber(node[0], key + "[0]");
    const std::optional<double> high = ReadNumber(node[1], key + "[1]");
    if (!low || !high) return std::nullopt;
    if (lengths && *low < 0) {
      AddError(node[0], key + "[0]", "a length must be >= 0");
      return std::nullopt;
    }
    if (*low > *high) {
      AddError(node, key, "min must not exceed max");
      return std::nullopt;
    }
    return ClosedRange{*low, *high};
  }

  void ReadFilters(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) {
      AddError(node, "filters",
               "expected a map of ground_pivot_region, link_length, grashof, "
               "min_transmission_deg, defect_free");
      return;
    }
    CheckKeys(
        node, "filters.",
        {"ground_pivot_region", "link_length", "grashof", "min_transmission_deg", "defect_free"},
        "ground_pivot_region, link_length, grashof, min_transmission_deg, defect_free");
    FourBarFilters& filters = task_.filters;
    if (const YAML::Node region = node["ground_pivot_region"]) {
      const std::string key = "filters.ground_pivot_region";
      if (!region.IsMap() || region.size() == 0) {
        AddError(region, key, "expected a map such as {x: [min, max], y: [min, max]}");
      } else {
        CheckKeys(region, key + ".", {"x", "y"}, "x, y");
        if (const YAML::Node x = region["x"]) filters.pivot_x = ReadRange(x, key + ".x", false);
        if (const YAML::Node y = region["y"]) filters.pivot_y = ReadRange(y, key + ".y", false);
      }
    }
    if (const YAML::Node lengths = node["link_length"]) {
      filters.link_length = ReadRange(lengths, "filters.link_length", true);
    }
    if (const YAML::Node types = node["grashof"]) ReadGrashofTypes(types);
    if (const YAML::Node angle = node["min_transmission_deg"]) {
      const std::string key = "filters.min_transmission_deg";
      const std::optional<double> value = ReadNumber(angle, key);
      if (value && !(*value >= 0 && *value <= 90)) {
        AddError(angle, key, "expected an angle in degrees in [0, 90]");
      } else {
        filters.min_transmission_deg = value;
      }
    }
    if (const YAML::Node flag = node["defect_free"]) {
      bool value = false;
      if (!flag.IsScalar() || !YAML::convert<bool>::decode(flag, value)) {
        AddError(flag, "filters.defect_free", "expected true or false");
      } else {
        filters.defect_free = value;
      }
    }
  }

  void ReadGrashofTypes(const YAML::Node& node) {
    std::string names;
    for (std::string_view name : kGrashofFilterNames) {
      names += (names.empty() ? "" : ", ") + std::string(name);
    }
    if (!node.IsSequence() || node.size() == 0) {
      AddError(node, "filters.grashof", "expected a list of Grashof types out of " + names);
      return;
    }
    std::vector<std::string>& allowed = task_.filters.grashof;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string key = "filters.grashof[" + std::to_string(i) + "]";
      const std::string name = node[i].IsScalar() ? node[i].as<std::string>() : "";
      if (std::find(kGrashofFilterNames.begin(), kGrashofFilterNames.end(), name) ==
          kGrashofFilterNames.end()) {
        AddError(node[i], key, "unknown Grashof type (expected one of " + names + ")");
      } else if (std::find(allowed.begin(), allowed.end(), name) != allowed.end()) {
        AddError(node[i], key, "'" + name + "' is listed twice");
      } else {
        allowed.push_back(name);
      }
    }
  }

  FourBarTask task_;
  bool points_ok_ = true;
  bool fit_given_ = false;
};

class Watt1TaskReader : TaskReader {
 public:
  Watt1TaskReader(std::string_view text, const std::string& path) : TaskReader(text, path) {
    task_.path = path;
  }

  Expected<Watt1Task> Read() {
    if (!Load("mechanism and poses")) return Fail(errors_);
    CheckKeys(root_, "", {"mechanism", "units", "angles", "poses", "fixed_pivots", "filters"},
              "mechanism, units, angles, poses, fixed_pivots, filters");
    CheckMechanism("watt1");
    task_.units = ReadUnits();
    if (const YAML::Node angles = root_["angles"]) {
      const std::string unit = angles.IsScalar() ? angles.as<std::string>() : "";
      if (unit == "rad") {
        task_.angles_in_degrees = false;
      } else if (unit != "deg") {
        AddError(angles, "angles", "expected deg or rad");
      }
    }
    ReadPoses(root_["poses"]);
    ReadPivots(&task_.pivot_a, &task_.pivot_b);
    CheckPivotsDistinct(task_.pivot_a, task_.pivot_b);
    CheckCounts();
    ReadFilters(root_["filters"]);
    if (!errors_.empty()) return Fail(errors_);
    return task_;
  }

 private:
  void ReadFilters(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsSequence()) {
      AddError(node, "filters", "expected a list of COLUMN OP VALUE (e.g. longest_link < 200)");
      return;
    }
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string key = "filters[" + std::to_string(i) + "]";
      const YAML::Node entry = node[i];
      const Expected<RowFilter> filter = entry.IsScalar()
                                             ? ParseRowFilter(entry.as<std::string>())
                                             : Expected<RowFilter>(std::unexpected(ErrorList{{}}));
      if (!filter) {
        AddError(entry, key,
                 "expected COLUMN OP VALUE with OP one of < <= > >= = != (e.g. "
                 "longest_link < 200)");
        continue;
      }
      const YAML::Mark mark = entry.Mark();
      task_.filters.push_back({entry.as<std::string>(), mark.line + 1, mark.column + 1});
    }
  }

  void ReadPoses(const YAML::Node& node) {
    if (!node) {
      errors_.push_back({path_, 1, 1, "poses", "missing (expected a list of {x, y, theta})"});
      poses_ok_ = false;
      return;
    }
    if (!node.IsSequence()) {
      AddError(node, "poses", "expected a list of poses {x: .., y: .., theta: ..}");
      poses_ok_ = false;
      return;
    }
    const double to_radians = task_.angles_in_degrees ? std::numbers::pi / 180.0 : 1.0;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string key = "poses[" + std::to_string(i) + "]";
      const YAML::Node entry = node[i];
      if (!entry.IsMap()) {
        AddError(entry, key, "expected a pose {x: .., y: .., theta: ..}");
        poses_ok_ = false;
        continue;
      }
      CheckKeys(entry, key + ".", {"x", "y", "theta"}, "x, y, theta");
      std::optional<double> values[3];
      const char* names[3] = {"x", "y", "theta"};
      bool ok = true;
      for (int k = 0; k < 3; ++k) {
        const YAML::Node value = entry[names[k]];
        if (!value) {
          AddError(entry, key + "." + names[k], "missing");
          ok = false;
          continue;
        }
        values[k] = k < 2 ? ReadCoordinate(value, key + "." + names[k])
                          : ReadNumber(value, key + "." + names[k]);
        if (k == 2 && values[k] && std::abs(*values[k]) > kMaxPoseAngle) {
          AddError(value, key + ".theta",
                   "angle of magnitude above " + FormatLimit(kMaxPoseAngle) +
                       " (the limit; write the angle within a few turns)");
          values[k].reset();
        }
        ok = ok && values[k].has_value();
      }
      if (!ok) {
        poses_ok_ = false;
        continue;
      }
      Pose2 pose;
      pose.position = {*values[0], *values[1]};
      pose.angle = *values[2] * to_radians;
      double scale = 1.0;
      for (const Pose2& q : task_.poses) {
        scale = std::max(scale, q.position.cwiseAbs().maxCoeff());
      }
      for (std::size_t j = 0; j < task_.poses.size(); ++j) {
        const Pose2& q = task_.poses[j];
        const double turn = std::remainder(q.angle - pose.angle, 2.0 * std::numbers::pi);
        if ((q.position - pose.position).cwiseAbs().maxCoeff() <= 1e-12 * scale &&
            std::abs(turn) <= 1e-12) {
          AddError(entry, key, "duplicate of poses[" + std::to_string(j) + "]");
        }
      }
      task_.poses.push_back(pose);
    }
  }

  void CheckCounts() {
    if (!poses_ok_) return;
    const int n = static_cast<int>(task_.poses.size());
    const bool a = task_.pivot_a.has_value(), b = task_.pivot_b.has_value();
    const bool valid = (n == 6 && a && b) || (n == 7 && a != b) || (n == 8 && !a && !b);
    if (valid) return;
    std::string message = std::to_string(n) + " poses";
    message += a && b ? " with pivots A and B" : a ? " with pivot A" : b ? " with pivot B" : "";
    message +=
        " is not an exact problem; valid: 6 poses with fixed_pivots {A, B}, 7 poses with "
        "fixed_pivots {A} (or {B}), 8 poses without fixed_pivots";
    AddError(root_["poses"], "poses", message);
  }

  Watt1Task task_;
  bool poses_ok_ = true;
};

}  // namespace

std::string_view ToString(FourBarFit fit) {
  switch (fit) {
    case FourBarFit::kExact:
      return "exact";
    case FourBarFit::kLeastSquares:
      return "least_squares";
  }
  return "exact";
}

int FourBarExactPointCount(bool pivot_a, bool pivot_b) {
  if (pivot_a && pivot_b) return 5;
  if (pivot_a) return 7;
  return pivot_b ? 0 : 9;
}

std::vector<int> DefaultExactSubset(int num_points, int count) {
  SYNTH_CHECK(count >= 2 && count <= num_points, "DefaultExactSubset",
              std::to_string(count) + " of " + std::to_string(num_points) + " points");
  std::vector<int> indices;
  for (int k = 0; k < count; ++k) {
    // round(k·(n − 1)/(count − 1)) in integers; the steps are ≥ 1, so the indices are distinct.
    indices.push_back((2 * k * (num_points - 1) + (count - 1)) / (2 * (count - 1)));
  }
  return indices;
}

FourBarTask FourBarTask::ExactTask() const {
  FourBarTask exact = *this;
  if (fit == FourBarFit::kExact) return exact;
  exact.points.clear();
  for (int index : exact_subset) exact.points.push_back(points[static_cast<std::size_t>(index)]);
  exact.fit = FourBarFit::kExact;
  exact.exact_subset.clear();
  return exact;
}

Expected<FourBarTask> ParseFourBarTask(std::string_view yaml_text, const std::string& path) {
  return FourBarTaskReader(yaml_text, path).Read();
}

Expected<FourBarTask> ReadFourBarTask(const std::string& path) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(text.error());
  return ParseFourBarTask(*text, path);
}

Expected<Watt1Task> ParseWatt1Task(std::string_view yaml_text, const std::string& path) {
  return Watt1TaskReader(yaml_text, path).Read();
}

Expected<Watt1Task> ReadWatt1Task(const std::string& path) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(text.error());
  return ParseWatt1Task(*text, path);
}

}  // namespace synth
