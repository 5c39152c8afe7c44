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

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct RunDirectory;
struct CandidateRow;
struct CandidatePicture;  // src/report/candidate_drawing.h

// How a mechanism's runs are drawn: what differs between mechanisms (joint names, links, how
// tasks are read, how the motion is found). Each mechanism gives its own (mechanism.h).
struct MechanismDrawing {
  std::string name;                      // summary.json's "mechanism"
  std::string display_name;              // for titles: "four-bar"
  std::vector<std::string> joint_names;  // of the drawing, in order
  std::vector<std::vector<int>> links;
  std::vector<int> ground_joints;
  std::vector<std::string> stored_joints;                  // linkages.csv columns <J>_x, <J>_y
  std::vector<std::string> configuration_joints;           // required in configurations.csv
  std::vector<std::string> optional_configuration_joints;  // read when all are there
  // What the mechanism's own columns of linkages.csv mean (docs/outputs.md).
  std::map<std::string, std::string> column_help;
  // Reads tasks.yaml into run->task_points or run->task_poses (and run->units when given).
  Expected<bool> (*read_tasks)(const std::string& path, RunDirectory* run) = nullptr;
  Expected<CandidatePicture> (*draw)(const RunDirectory& run, const CandidateRow& candidate,
                                     const MechanismDrawing& mechanism) = nullptr;
};

// The drawing of the mechanism called `name`, or nullopt when it has none (the registry's,
// for the command line).
using DrawingLookup = std::function<std::optional<MechanismDrawing>(std::string_view name)>;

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
  MechanismDrawing drawing;  // of `mechanism`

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
Expected<RunDirectory> ReadRunDirectory(const std::string& dir, const DrawingLookup& drawings);

// The candidates `wanted` (linkages.csv ids), or the first `top` rows when wanted is empty.
Expected<std::vector<CandidateRow>> SelectCandidates(const RunDirectory& run,
                                                     const std::vector<int>& wanted, int top);

// The configurations of one candidate at tasks 0..tasks−1, or an error naming what is missing.
Expected<std::vector<std::vector<Eigen::Vector2d>>> ConfigurationsOf(
    const RunConfigurations& configurations, int candidate, int tasks);

}  // namespace synth
