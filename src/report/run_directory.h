// The files of a finished mechanism run (`synth fourbar`, `synth watt1`) that pictures and the
// report are made from: summary.json ("mechanism", "units"), tasks.yaml, linkages.csv (joints
// of each candidate in configuration 0 / at pose 1) and, when present, configurations.csv
// (joints of each candidate at each task: columns candidate, task, <J>_x, <J>_y; task = 0-based
// index into the task list). docs/outputs.md describes the files.
#pragma once

#include "src/core/error.h"
#include "src/core/types.h"
#include "src/io/csv.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace synth {

// Joints per candidate and task (candidate → task → joints, in the order asked for).
struct RunConfigurations {
  std::string path;
  std::map<int, std::map<int, std::vector<Eigen::Vector2d>>> joints;
  bool has_optional = true;  // the optional joints' columns were there and were read
};

struct RunDirectory {
  std::string dir;
  std::string name;       // the directory's own name, for titles
  std::string mechanism;  // summary.json's "mechanism"
  std::string units;      // the task file's units, else summary.json's; may be empty
  nlohmann::json summary;
  std::vector<Eigen::Vector2d> task_points;  // path synthesis (four-bar)
  std::vector<Pose2> task_poses;             // motion synthesis (Watt I), angles in radians
  CsvTable linkages;
  std::string linkages_path;
  std::optional<RunConfigurations> configurations;

  int NumTasks() const;
};

// One row of linkages.csv.
struct CandidateRow {
  int id = 0;
  std::size_t row = 0;  // index into RunDirectory::linkages.rows
  std::string cognate_class;
  std::vector<Eigen::Vector2d> joints;  // the mechanism's stored joints, configuration 0
};

// Reads the run; errors name the file and what is wrong (an unknown mechanism, a missing
// column, a malformed number, a configuration row given twice).
Expected<RunDirectory> ReadRunDirectory(const std::string& dir);

// The candidates `wanted` (linkages.csv ids), or the first `top` rows when wanted is empty.
Expected<std::vector<CandidateRow>> SelectCandidates(const RunDirectory& run,
                                                     const std::vector<int>& wanted, int top);

// The configurations of one candidate at tasks 0..tasks−1, or an error naming what is missing.
Expected<std::vector<std::vector<Eigen::Vector2d>>> ConfigurationsOf(
    const RunConfigurations& configurations, int candidate, int tasks);

}  // namespace synth
