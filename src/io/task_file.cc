#include "src/io/task_file.h"

#include "src/io/file_util.h"

#include <yaml-cpp/yaml.h>

#include <cmath>

namespace synth {
namespace {

class FourBarTaskReader {
 public:
  FourBarTaskReader(std::string_view text, const std::string& path) : text_(text) {
    task_.path = path;
  }

  Expected<FourBarTask> Read() {
    YAML::Node root;
    try {
      root = YAML::Load(std::string(text_));
    } catch (const YAML::ParserException& e) {
      errors_.push_back({task_.path, e.mark.line + 1, e.mark.column + 1, "",
                         "YAML syntax error: " + e.msg});
      return Fail(errors_);
    }
    if (!root.IsMap()) {
      errors_.push_back({task_.path, 1, 1, "", "expected a map with keys mechanism and points"});
      return Fail(errors_);
    }
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>("");
      if (key != "mechanism" && key != "units" && key != "points" && key != "fixed_pivots") {
        AddError(entry.first, key,
                 "unknown key (expected mechanism, units, points, fixed_pivots; more points "
                 "than the exact problem takes need approximate synthesis, which this build "
                 "does not provide)");
      }
    }
    const YAML::Node mechanism = root["mechanism"];
    if (!mechanism) {
      errors_.push_back({task_.path, 1, 1, "mechanism", "missing (expected: mechanism: fourbar)"});
    } else if (!mechanism.IsScalar() || mechanism.as<std::string>() != "fourbar") {
      AddError(mechanism, "mechanism",
               "this task is for '" + (mechanism.IsScalar() ? mechanism.as<std::string>() : "?") +
                   "', but the command is 'synth fourbar' (expected: mechanism: fourbar)");
    }
    if (const YAML::Node units = root["units"]) {
      if (!units.IsScalar()) {
        AddError(units, "units", "expected a word such as mm");
      } else {
        task_.units = units.as<std::string>();
      }
    }
    ReadPoints(root["points"]);
    ReadPivots(root["fixed_pivots"]);
    CheckCounts(root);
    if (!errors_.empty()) return Fail(errors_);
    return task_;
  }

 private:
  void AddError(const YAML::Node& node, std::string key, std::string message) {
    const YAML::Mark mark = node.Mark();
    errors_.push_back({task_.path, mark.line + 1, mark.column + 1, std::move(key),
                       std::move(message)});
  }

  std::optional<Eigen::Vector2d> ReadPoint(const YAML::Node& node, const std::string& key) {
    if (!node.IsSequence() || node.size() != 2) {
      AddError(node, key, "expected a point [x, y] of two numbers");
      return std::nullopt;
    }
    Eigen::Vector2d point;
    for (std::size_t k = 0; k < 2; ++k) {
      const YAML::Node c = node[k];
      double value = 0;
      if (!c.IsScalar() || !YAML::convert<double>::decode(c, value) || !std::isfinite(value)) {
        AddError(c, key + "[" + std::to_string(k) + "]", "expected a finite number");
        return std::nullopt;
      }
      point[static_cast<int>(k)] = value;
    }
    return point;
  }

  void ReadPoints(const YAML::Node& node) {
    if (!node) {
      errors_.push_back({task_.path, 1, 1, "points", "missing (expected a list of [x, y])"});
      return;
    }
    if (!node.IsSequence()) {
      AddError(node, "points", "expected a list of points [x, y]");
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
      for (const Eigen::Vector2d& q : task_.points) scale = std::max(scale, q.cwiseAbs().maxCoeff());
      for (std::size_t j = 0; j < task_.points.size(); ++j) {
        if ((task_.points[j] - *point).cwiseAbs().maxCoeff() <= 1e-12 * scale) {
          AddError(node[i], key, "duplicate of points[" + std::to_string(j) + "]");
        }
      }
      task_.points.push_back(*point);
    }
  }

  void ReadPivots(const YAML::Node& node) {
    if (!node) return;
    if (!node.IsMap()) {
      AddError(node, "fixed_pivots", "expected a map such as {A: [x, y], B: [x, y]}");
      return;
    }
    for (const auto& entry : node) {
      const std::string name = entry.first.as<std::string>("");
      const std::string key = "fixed_pivots." + name;
      if (name != "A" && name != "B") {
        AddError(entry.first, key, "unknown pivot (expected A or B)");
        continue;
      }
      std::optional<Eigen::Vector2d> point = ReadPoint(entry.second, key);
      if (!point) continue;
      (name == "A" ? task_.pivot_a : task_.pivot_b) = *point;
    }
  }

  void CheckCounts(const YAML::Node& root) {
    if (!points_ok_ || !root["points"] || !root["points"].IsSequence()) return;
    const std::size_t n = task_.points.size();
    const bool a = task_.pivot_a.has_value();
    const bool b = task_.pivot_b.has_value();
    const bool valid = (n == 9 && !a && !b) || (n == 7 && a && !b) || (n == 5 && a && b);
    if (valid) return;
    std::string message = std::to_string(n) + " points";
    message += a && b ? " with pivots A and B" : a ? " with pivot A" : b ? " with pivot B" : "";
    message +=
        " is not an exact problem; valid: 9 points without fixed_pivots, 7 points with "
        "fixed_pivots {A}, 5 points with fixed_pivots {A, B}";
    if (b && !a) message += " (name a single fixed pivot A)";
    AddError(root["points"], "points", message);
  }

  std::string_view text_;
  FourBarTask task_;
  ErrorList errors_;
  bool points_ok_ = true;
};

}  // namespace

Expected<FourBarTask> ParseFourBarTask(std::string_view yaml_text, const std::string& path) {
  return FourBarTaskReader(yaml_text, path).Read();
}

Expected<FourBarTask> ReadFourBarTask(const std::string& path) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(text.error());
  return ParseFourBarTask(*text, path);
}

}  // namespace synth
