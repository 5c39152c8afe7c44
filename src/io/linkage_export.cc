#include "src/io/linkage_export.h"

#include "src/analysis/motion.h"
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/io/task_file.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <map>
#include <numbers>

namespace synth {

bool ExportFormatFromString(std::string_view name, ExportFormat* format) {
  if (name == "json") {
    *format = ExportFormat::kJson;
  } else if (name == "dxf") {
    *format = ExportFormat::kDxf;
  } else if (name == "csv") {
    *format = ExportFormat::kCsv;
  } else {
    return false;
  }
  return true;
}

std::string_view ExportExtension(ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson:
      return "json";
    case ExportFormat::kDxf:
      return "dxf";
    case ExportFormat::kCsv:
      return "csv";
  }
  return "";
}

namespace {

namespace fs = std::filesystem;

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

Error FileError(const std::string& file, int line, const std::string& message) {
  Error error;
  error.file = file;
  error.line = line;
  error.message = message;
  return error;
}

// The joints of a CSV row: every pair of columns X_x, X_y whose X is one capital letter (so
// not cognate_B_x), in header order.
std::vector<NamedPoint> JointsOfRow(const CsvTable& table, const std::vector<std::string>& row,
                                    const std::string& file, int line, ErrorList* errors) {
  std::vector<NamedPoint> joints;
  for (std::size_t k = 0; k < table.header.size(); ++k) {
    const std::string& name = table.header[k];
    if (name.size() != 3 || name.compare(1, 2, "_x") != 0 || !std::isupper(name[0])) continue;
    const int y = table.Column(std::string(1, name[0]) + "_y");
    const std::optional<double> x_value = ParseNumber(row[k]);
    const std::optional<double> y_value =
        y < 0 ? std::nullopt : ParseNumber(row[static_cast<std::size_t>(y)]);
    if (!x_value || !y_value) {
      errors->push_back(FileError(file, line, "joint " + name.substr(0, 1) + " is not a number"));
      continue;
    }
    joints.push_back({name.substr(0, 1), {*x_value, *y_value}});
  }
  return joints;
}

// Rows of `table` whose `candidate` column equals `candidate`.
std::vector<std::size_t> RowsOf(const CsvTable& table, int candidate) {
  std::vector<std::size_t> rows;
  const int column = table.Column("candidate");
  if (column < 0) return rows;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    const std::optional<double> id = ParseNumber(table.rows[r][static_cast<std::size_t>(column)]);
    if (id && *id == candidate) rows.push_back(r);
  }
  return rows;
}

int LineOf(const CsvTable& table, std::size_t row) {
  return row < table.row_lines.size() ? table.row_lines[row] : 0;
}

const NamedPoint* FindJoint(const std::vector<NamedPoint>& joints, const std::string& name) {
  for (const NamedPoint& joint : joints) {
    if (joint.name == name) return &joint;
  }
  return nullptr;
}

double DirectionDeg(const Eigen::Vector2d& from, const Eigen::Vector2d& to) {
  const Eigen::Vector2d d = to - from;
  return std::atan2(d.y(), d.x()) * kDegreesPerRadian;
}

// linkages.csv's row of the candidate: joints and the len_XY link lengths.
bool ReadCandidateRow(const std::string& path, int candidate, LinkageExport* out,
                      ErrorList* errors) {
  Expected<CsvTable> table = ReadCsvFile(path);
  if (!table) {
    errors->insert(errors->end(), table.error().begin(), table.error().end());
    return false;
  }
  const std::vector<std::size_t> rows = RowsOf(*table, candidate);
  if (rows.empty()) {
    errors->push_back(FileError(path, 0,
                                "no candidate " + std::to_string(candidate) + " (the file has " +
                                    std::to_string(table->rows.size()) + " rows)"));
    return false;
  }
  const std::vector<std::string>& row = table->rows[rows.front()];
  const int line = LineOf(*table, rows.front());
  out->joints = JointsOfRow(*table, row, path, line, errors);
  for (std::size_t k = 0; k < table->header.size(); ++k) {
    const std::string& name = table->header[k];
    if (name.rfind("len_", 0) != 0) continue;
    const std::optional<double> length = ParseNumber(row[k]);
    if (!length) {
      errors->push_back(FileError(path, line, name + " is not a number"));
      continue;
    }
    out->links.push_back({name.substr(4), *length});
  }
  return errors->empty();
}

// configurations.csv's rows of the candidate, by their `task` column.
bool ReadCandidateTasks(const std::string& path, int candidate, LinkageExport* out,
                        ErrorList* errors) {
  Expected<CsvTable> table = ReadCsvFile(path);
  if (!table) {
    errors->insert(errors->end(), table.error().begin(), table.error().end());
    return false;
  }
  const int task_column = table->Column("task");
  std::map<int, ExportedTask> by_task;
  for (std::size_t r : RowsOf(*table, candidate)) {
    const std::optional<double> task =
        task_column < 0 ? std::nullopt
                        : ParseNumber(table->rows[r][static_cast<std::size_t>(task_column)]);
    if (!task || *task < 0 || *task != std::floor(*task)) {
      errors->push_back(FileError(path, LineOf(*table, r), "no task index"));
      continue;
    }
    by_task[static_cast<int>(*task)].joints =
        JointsOfRow(*table, table->rows[r], path, LineOf(*table, r), errors);
  }
  if (by_task.empty()) {
    errors->push_back(
        FileError(path, 0, "no configuration of candidate " + std::to_string(candidate)));
  }
  for (auto& [task, configuration] : by_task) out->tasks.push_back(std::move(configuration));
  return errors->empty();
}

Eigen::Vector2d JointAt(const ExportedTask& task, const std::string& name) {
  const NamedPoint* joint = FindJoint(task.joints, name);
  return joint ? joint->at : Eigen::Vector2d(std::nan(""), std::nan(""));
}

void AddCurve(const LinkageMotion& motion, LinkageExport* out) {
  for (const MotionCircuit& circuit : motion.circuits) {
    out->curve.push_back({circuit.closed, circuit.holds_tasks, circuit.path});
  }
}

// The four-bar's own part: the coupler point P (from configurations.csv, linkages.csv has no
// P columns) and its coupler curve over every circuit.
void AddFourBarPart(const MotionOptions& motion, LinkageExport* out) {
  const ExportedTask& first = out->tasks.front();
  if (!FindJoint(out->joints, "P")) out->joints.push_back({"P", JointAt(first, "P")});
  const MadeUpFourBar linkage{FindJoint(out->joints, "A")->at, FindJoint(out->joints, "B")->at,
                              FindJoint(out->joints, "C")->at, FindJoint(out->joints, "D")->at,
                              FindJoint(out->joints, "P")->at};
  std::vector<Eigen::Vector2d> points;
  for (ExportedTask& t : out->tasks) {
    t.curve_point = JointAt(t, "P");
    points.push_back(t.curve_point);
  }
  out->curve_point = "P";
  AddCurve(SampleFourBarMotion(linkage, points, motion), out);
}

// The Watt I's own part: the task frame's offset on link 5 (F, G) and the end-effector curve
// (the frame's origin carried on link 5) over the crank range that covers the poses.
void AddWatt1Part(const Watt1Task& task, const MotionOptions& motion, LinkageExport* out) {
  const Pose2& pose = task.poses.front();
  const ExportedTask& first = out->tasks.front();
  const Eigen::Vector2d f = JointAt(first, "F");
  const double axis = std::atan2((JointAt(first, "G") - f).y(), (JointAt(first, "G") - f).x());
  const Eigen::Vector2d d = pose.position - f;
  FrameOffset offset;
  offset.origin = {std::cos(axis) * d.x() + std::sin(axis) * d.y(),
                   -std::sin(axis) * d.x() + std::cos(axis) * d.y()};
  offset.angle_deg = std::remainder(pose.angle - axis, 2 * std::numbers::pi) * kDegreesPerRadian;
  out->frame_on_link5 = offset;
  std::vector<std::array<Eigen::Vector2d, kWatt1NumJoints>> at_tasks;
  static constexpr const char* kNames[kWatt1NumJoints] = {"A", "B", "C", "D", "E", "F", "G"};
  for (const ExportedTask& t : out->tasks) {
    std::array<Eigen::Vector2d, kWatt1NumJoints> joints;
    for (int j = 0; j < kWatt1NumJoints; ++j)
      joints[static_cast<std::size_t>(j)] = JointAt(t, kNames[j]);
    at_tasks.push_back(joints);
  }
  std::vector<Pose2> poses(task.poses.begin(),
                           task.poses.begin() + std::min(task.poses.size(), at_tasks.size()));
  for (std::size_t k = 0; k < poses.size(); ++k) out->tasks[k].curve_point = poses[k].position;
  out->curve_point = "end_effector";
  AddCurve(SampleWatt1Motion(at_tasks, poses, motion), out);
}

bool HasJoints(const LinkageExport& out, const std::string& names) {
  for (char name : names) {
    if (!FindJoint(out.joints, std::string(1, name))) return false;
    for (const ExportedTask& task : out.tasks) {
      if (!FindJoint(task.joints, std::string(1, name))) return false;
    }
  }
  return true;
}

// Everything that depends on the mechanism: which task file it has, which joints it needs, its
// curve and (Watt I) the frame on link 5. A new mechanism is one more branch here.
}  // namespace

bool AddFourBarExport(const MotionOptions& motion, LinkageExport* out, ErrorList* errors) {
  if (!HasJoints(*out, "ABCD") || !FindJoint(out->tasks.front().joints, "P")) {
    errors->push_back(FileError("", 0, "a four-bar needs joints A, B, C, D and P"));
    return false;
  }
  AddFourBarPart(motion, out);
  return true;
}

bool FourBarExportPart(const std::string& tasks_path, const MotionOptions& motion,
                       LinkageExport* out, ErrorList* errors) {
  Expected<FourBarTask> task = ReadFourBarTask(tasks_path);
  if (!task) return errors->insert(errors->end(), task.error().begin(), task.error().end()), false;
  out->units = task->units;
  return AddFourBarExport(motion, out, errors);
}

bool Watt1ExportPart(const std::string& tasks_path, const MotionOptions& motion, LinkageExport* out,
                     ErrorList* errors) {
  Expected<Watt1Task> task = ReadWatt1Task(tasks_path);
  if (!task) return errors->insert(errors->end(), task.error().begin(), task.error().end()), false;
  if (!HasJoints(*out, "ABCDEFG") || task->poses.empty()) {
    errors->push_back(FileError("", 0, "a Watt I needs joints A to G and its poses"));
    return false;
  }
  out->units = task->units;
  AddWatt1Part(*task, motion, out);
  return true;
}

namespace {

// The mechanism's part through `parts`, or an error naming a run that has none.
bool AddMechanismPart(const ExportPartLookup& parts, const std::string& tasks_path,
                      const MotionOptions& motion, LinkageExport* out, ErrorList* errors) {
  const std::optional<ExportPart> part = parts ? parts(out->mechanism) : std::nullopt;
  if (!part) {
    errors->push_back(FileError(
        "", 0, "run.json: command '" + out->mechanism + "' is not a mechanism run that exports"));
    return false;
  }
  return (*part)(tasks_path, motion, out, errors);
}

}  // namespace

Expected<LinkageExport> LoadLinkageExport(const ExportOptions& options) {
  const fs::path dir(options.directory);
  LinkageExport out;
  out.candidate = options.candidate;
  const std::string run_path = (dir / "run.json").string();
  Expected<std::string> run_text = ReadTextFile(run_path);
  if (!run_text) return Fail(run_text.error());
  const nlohmann::json run = nlohmann::json::parse(*run_text, nullptr, /*allow_exceptions=*/false);
  if (!run.is_object() || !run.contains("command") || !run["command"].is_string()) {
    return Fail(FileError(run_path, 0, "no \"command\" string"));
  }
  out.mechanism = run["command"].get<std::string>();
  MotionOptions motion;
  motion.frames_per_circuit = options.frames_per_circuit;
  std::string why;
  if (!motion.Validate(&why)) return Fail(FileError("", 0, "frames per circuit: " + why));
  ErrorList errors;
  if (!ReadCandidateRow((dir / "linkages.csv").string(), options.candidate, &out, &errors) ||
      !ReadCandidateTasks((dir / "configurations.csv").string(), options.candidate, &out,
                          &errors) ||
      !AddMechanismPart(options.parts, (dir / "tasks.yaml").string(), motion, &out, &errors)) {
    return Fail(errors);
  }
  for (ExportedTask& task : out.tasks) {
    task.input_angle_deg = DirectionDeg(JointAt(task, "A"), JointAt(task, "C"));
  }
  return out;
}

}  // namespace synth
