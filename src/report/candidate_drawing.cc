#include "src/report/candidate_drawing.h"

#include "src/analysis/linkage_analysis.h"
#include "src/io/file_util.h"
#include "src/io/task_file.h"
#include "src/mechanisms/fourbar.h"
#include "src/mechanisms/watt1.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include <yaml-cpp/yaml.h>

namespace synth {
namespace {

double Degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

std::string OneDecimal(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.1f", value);
  return buffer;
}

// The parts every candidate's drawing shares.
LinkageDrawing BaseDrawing(const RunDirectory& run, const CandidateRow& candidate,
                           const MechanismDrawing& mechanism) {
  LinkageDrawing drawing;
  drawing.joint_names = mechanism.joint_names;
  drawing.links = mechanism.links;
  drawing.ground_joints = mechanism.ground_joints;
  drawing.units = run.units;
  drawing.id = "candidate-" + std::to_string(candidate.id);
  drawing.title =
      run.name + ": " + mechanism.display_name + " candidate " + std::to_string(candidate.id) +
      (candidate.cognate_class.empty() ? std::string()
                                       : " (cognate class " + candidate.cognate_class + ")");
  return drawing;
}

// Legend lines for a four-bar loop (the whole four-bar, or a Watt I's loop A-C-D-B).
std::vector<std::string> LoopNotes(const std::string& loop, GrashofType type,
                                   const TransmissionAngleRange& transmission,
                                   const std::vector<std::string>& defects) {
  std::string defect_text = defects.empty() ? "none" : "";
  for (const std::string& d : defects) defect_text += (defect_text.empty() ? "" : ", ") + d;
  const double low = Degrees(transmission.min_angle), high = Degrees(transmission.max_angle);
  return {"Grashof type" + loop + ": " + std::string(ToString(type)),
          "transmission angle " + OneDecimal(low) + "-" + OneDecimal(high) + " deg (margin " +
              OneDecimal(std::min(low, 180.0 - high)) + " deg)",
          "defects: " + defect_text};
}

std::vector<std::string> DefectNames(const FourBarDefects& defects) {
  std::vector<std::string> names;
  if (defects.circuit) {
    names.push_back("circuit (task " + std::to_string(defects.first_circuit_task + 1) +
                    " on another circuit)");
  }
  if (defects.branch) {
    names.push_back("branch (toggle after task " + std::to_string(defects.first_branch_task + 1) +
                    ")");
  }
  if (defects.order) names.push_back("order");
  return names;
}

std::vector<Eigen::Vector2d> ClosedPath(const MotionCircuit& circuit) {
  std::vector<Eigen::Vector2d> path = circuit.path;
  if (circuit.closed && !path.empty()) path.push_back(path.front());
  return path;
}

// The motion of circuit 0 as animation frames: a closed circuit once round, an open range
// forth and back; the tasks on other circuits are not passed (−1).
void SetMotionFrames(CandidatePicture* picture) {
  const LinkageMotion& motion = picture->motion;
  if (motion.circuits.empty() || motion.circuits[0].frames.size() < 2) return;
  const MotionCircuit& circuit = motion.circuits[0];
  LinkageDrawing& drawing = picture->drawing;
  auto add = [&](const MotionFrame& frame) {
    drawing.motion_frames.push_back(frame.joints);
    picture->input_angles.push_back(frame.input_angle);
  };
  for (const MotionFrame& frame : circuit.frames) add(frame);
  if (!circuit.closed) {
    for (std::size_t k = circuit.frames.size() - 2; k >= 1; --k) add(circuit.frames[k]);
  }
  for (const TaskFrameMatch& match : motion.tasks) {
    drawing.motion_task_frames.push_back(match.circuit == 0 && match.reached ? match.frame : -1);
  }
}

Expected<bool> ReadFourBarTasks(const std::string& path, RunDirectory* run) {
  Expected<FourBarTask> task = ReadFourBarTask(path);
  if (!task) return Fail(task.error());
  run->task_points = task->points;
  if (!task->units.empty()) run->units = task->units;
  return true;
}

// Watt I task frames: `poses:` of {x, y, theta}, `angles: deg | rad` (default deg). Any number of
// poses is drawn, so this reads more leniently than ReadWatt1Task (which wants a square problem).
Expected<std::vector<Pose2>> ReadPoses(const std::string& path, std::string* units) {
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(text.error());
  YAML::Node root;
  try {
    root = YAML::Load(*text);
  } catch (const YAML::ParserException& e) {
    return Fail(Error{path, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg});
  }
  ErrorList errors;
  auto add = [&errors, &path](const YAML::Node& node, const std::string& key,
                              const std::string& message) {
    const YAML::Mark mark = node.Mark();
    errors.push_back({path, mark.line + 1, mark.column + 1, key, message});
  };
  if (!root.IsMap()) return Fail(Error{path, 1, 1, "", "expected a map with the key poses"});
  double to_radians = std::numbers::pi / 180.0;
  if (const YAML::Node angles = root["angles"]) {
    const std::string value = angles.IsScalar() ? angles.as<std::string>() : "";
    if (value == "rad") {
      to_radians = 1.0;
    } else if (value != "deg") {
      add(angles, "angles", "expected deg or rad");
    }
  }
  if (const YAML::Node u = root["units"]; u && u.IsScalar()) *units = u.as<std::string>();
  const YAML::Node poses = root["poses"];
  std::vector<Pose2> frames;
  if (!poses || !poses.IsSequence() || poses.size() == 0) {
    if (poses) {
      add(poses, "poses", "expected a list of {x, y, theta}");
    } else {
      errors.push_back({path, 1, 1, "poses", "missing (expected a list of {x, y, theta})"});
    }
    return Fail(errors);
  }
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const YAML::Node pose = poses[i];
    const std::string key = "poses[" + std::to_string(i) + "]";
    if (!pose.IsMap()) {
      add(pose, key, "expected {x, y, theta}");
      continue;
    }
    std::array<double, 3> values{};
    const std::array<const char*, 3> names = {"x", "y", "theta"};
    bool ok = true;
    for (std::size_t k = 0; k < names.size(); ++k) {
      const YAML::Node value = pose[names[k]];
      if (!value || !value.IsScalar() || !YAML::convert<double>::decode(value, values[k]) ||
          !std::isfinite(values[k])) {
        add(value ? value : pose, key + "." + names[k], "expected a finite number");
        ok = false;
      }
    }
    if (ok) frames.push_back({Eigen::Vector2d(values[0], values[1]), values[2] * to_radians});
  }
  if (!errors.empty()) return Fail(errors);
  return frames;
}

Expected<bool> ReadWatt1Tasks(const std::string& path, RunDirectory* run) {
  std::string units;
  Expected<std::vector<Pose2>> poses = ReadPoses(path, &units);
  if (!poses) return Fail(poses.error());
  run->task_poses = std::move(*poses);
  if (!units.empty()) run->units = units;
  return true;
}

// The four-bar's configurations at the tasks: configurations.csv's, else the nearest
// assemblies of the analysis (an error when one misses its task point).
Expected<std::vector<std::vector<Eigen::Vector2d>>> FourBarConfigurations(
    const RunDirectory& run, const CandidateRow& candidate, const FourBarDefects& defects) {
  const int tasks = run.NumTasks();
  if (run.configurations && run.configurations->joints.contains(candidate.id)) {
    Expected<std::vector<std::vector<Eigen::Vector2d>>> joints =
        ConfigurationsOf(*run.configurations, candidate.id, tasks);
    if (!joints) return Fail(joints.error());
    if (!run.configurations->has_optional) {
      for (int t = 0; t < tasks; ++t) (*joints)[t].push_back(run.task_points[t]);
    }
    return joints;
  }
  std::vector<std::vector<Eigen::Vector2d>> joints;
  double size = 0.0;
  for (const Eigen::Vector2d& p : run.task_points) {
    size = std::max(size, (p - run.task_points.front()).norm());
  }
  for (std::size_t t = 0; t < defects.poses.size(); ++t) {
    const FourBarPose& pose = defects.poses[t];
    if (pose.residual > 1e-6 * (1.0 + size)) {
      return Fail(Error{run.linkages_path, 0, 0, "candidate",
                        "candidate " + std::to_string(candidate.id) +
                            " cannot put its coupler point on task point " + std::to_string(t + 1) +
                            " of tasks.yaml (is it from this run?)"});
    }
    joints.push_back({pose.A, pose.B, pose.C, pose.D, pose.P});
  }
  return joints;
}

Expected<CandidatePicture> DrawFourBar(const RunDirectory& run, const CandidateRow& candidate,
                                       const MechanismDrawing& mechanism) {
  const std::vector<Eigen::Vector2d>& j = candidate.joints;
  const MadeUpFourBar linkage{j[0], j[1], j[2], j[3], run.task_points.front()};
  if (ClassifyGrashof(linkage) == GrashofType::kInvalid) {
    return Fail(Error{run.linkages_path, 0, 0, "candidate",
                      "candidate " + std::to_string(candidate.id) +
                          " has a zero-length link or cannot be assembled"});
  }
  CandidatePicture picture;
  picture.drawing = BaseDrawing(run, candidate, mechanism);
  LinkageDrawing& drawing = picture.drawing;
  drawing.task_points = run.task_points;
  const FourBarDefects defects = FindFourBarDefects(linkage, run.task_points);
  Expected<std::vector<std::vector<Eigen::Vector2d>>> joints =
      FourBarConfigurations(run, candidate, defects);
  if (!joints) return Fail(joints.error());
  drawing.joints_per_task = std::move(*joints);
  picture.motion = SampleFourBarMotion(linkage, run.task_points);
  for (const MotionCircuit& circuit : picture.motion.circuits) {
    (circuit.holds_tasks ? drawing.curves : drawing.other_curves).push_back(ClosedPath(circuit));
  }
  drawing.curve_label = "coupler curve";
  drawing.other_curve_label = "other circuit (not reachable from task 1)";
  SetMotionFrames(&picture);
  picture.defects = DefectNames(defects);
  drawing.notes =
      LoopNotes("", ClassifyGrashof(linkage), FindTransmissionAngleRange(linkage), picture.defects);
  return picture;
}

// Tasks whose configuration the motion from pose 1 does not pass (another assembly of the
// dyad or the loop there), as a defect and a legend line.
void AddUnreachedTasks(CandidatePicture* picture) {
  std::string unreached;
  for (std::size_t t = 0; t < picture->motion.tasks.size(); ++t) {
    if (picture->motion.tasks[t].reached) continue;
    unreached += (unreached.empty() ? "" : ", ") + std::to_string(t + 1);
  }
  if (unreached.empty()) return;
  picture->defects.push_back("assembly (tasks " + unreached + " not reached from pose 1)");
  picture->drawing.notes.push_back("not reached by the motion from pose 1 (another assembly): " +
                                   std::string("tasks ") + unreached);
}

Expected<CandidatePicture> DrawWatt1(const RunDirectory& run, const CandidateRow& candidate,
                                     const MechanismDrawing& mechanism) {
  if (!run.configurations || !run.configurations->joints.contains(candidate.id)) {
    return Fail(Error{(std::filesystem::path(run.dir) / "configurations.csv").string(), 0, 0, "",
                      run.configurations
                          ? "has no rows for candidate " + std::to_string(candidate.id)
                          : "missing: a Watt I drawing needs the joint positions at every "
                            "task (columns candidate, task, A_x, A_y, ..., G_x, G_y)"});
  }
  Expected<std::vector<std::vector<Eigen::Vector2d>>> joints =
      ConfigurationsOf(*run.configurations, candidate.id, run.NumTasks());
  if (!joints) return Fail(joints.error());
  CandidatePicture picture;
  picture.drawing = BaseDrawing(run, candidate, mechanism);
  LinkageDrawing& drawing = picture.drawing;
  std::vector<std::array<Eigen::Vector2d, kWatt1NumJoints>> at_tasks;
  std::vector<Eigen::Vector2d> f_points;
  for (std::size_t t = 0; t < joints->size(); ++t) {
    std::array<Eigen::Vector2d, kWatt1NumJoints> at;
    std::copy((*joints)[t].begin(), (*joints)[t].end(), at.begin());
    at_tasks.push_back(at);
    f_points.push_back(at[kJointF]);
    (*joints)[t].push_back(run.task_poses[t].position);  // P rides on link 5
    drawing.task_frames.push_back({run.task_poses[t].position, run.task_poses[t].angle});
  }
  drawing.joints_per_task = std::move(*joints);
  picture.motion = SampleWatt1Motion(at_tasks, run.task_poses);
  if (!picture.motion.circuits.empty()) {
    drawing.curves.push_back(ClosedPath(picture.motion.circuits[0]));
  }
  drawing.curve_label = "end-effector path";
  SetMotionFrames(&picture);
  const auto& a = at_tasks[0];
  const MadeUpFourBar loop{a[kJointA], a[kJointB], a[kJointC], a[kJointD], a[kJointF]};
  const GrashofType type = ClassifyGrashof(loop);
  if (type != GrashofType::kInvalid) {
    picture.defects = DefectNames(FindFourBarDefects(loop, f_points));
    drawing.notes =
        LoopNotes(" of A-C-D-B", type, FindTransmissionAngleRange(loop), picture.defects);
  }
  AddUnreachedTasks(&picture);
  return picture;
}

std::map<std::string, std::string> FourBarColumns() {
  return {
      {"A_x", "Ground pivot A (crank), x"},
      {"A_y", "Ground pivot A (crank), y"},
      {"B_x", "Ground pivot B (rocker), x"},
      {"B_y", "Ground pivot B (rocker), y"},
      {"C_x", "Moving pivot C (crank end) in configuration 0, x"},
      {"C_y", "Moving pivot C (crank end) in configuration 0, y"},
      {"D_x", "Moving pivot D (rocker end) in configuration 0, x"},
      {"D_y", "Moving pivot D (rocker end) in configuration 0, y"},
      {"len_AC", "Crank length |AC| (the input)"},
      {"len_BD", "Rocker length |BD| (the output)"},
      {"len_CD", "Coupler length |CD|"},
      {"len_CP", "Coupler triangle side |CP| to the coupler point"},
      {"len_DP", "Coupler triangle side |DP| to the coupler point"},
      {"len_AB", "Ground length |AB|"},
      {"grashof",
       "Grashof type with AC as input: crank_rocker (crank turns fully), double_crank, "
       "rocker_crank, double_rocker, change_point, non_grashof (no link turns fully)"},
  };
}

std::map<std::string, std::string> Watt1Columns() {
  return {
      {"grashof_ACDB", "Grashof type of the four-bar loop A-C-D-B with AC as input"},
      {"len_AB", "Ground length |AB|"},
      {"len_AC", "Crank triangle side |AC|"},
      {"len_AE", "Crank triangle side |AE|"},
      {"len_CE", "Crank triangle side |CE|"},
      {"len_BD", "Rocker length |BD|"},
      {"len_CD", "Coupler triangle side |CD|"},
      {"len_CF", "Coupler triangle side |CF|"},
      {"len_DF", "Coupler triangle side |DF|"},
      {"len_EG", "Dyad link length |EG|"},
      {"len_FG", "End-effector link length |FG| (link 5 carries the task frame)"},
      {"cognate_B_x", "Pivot B of the Watt I cognate with the same motion of link 5, x"},
      {"cognate_B_y", "Pivot B of the Watt I cognate with the same motion of link 5, y"},
  };
}

// linkages.csv's joint columns of a Watt I.
std::map<std::string, std::string> Watt1JointColumns() {
  std::map<std::string, std::string> columns;
  for (const char* joint : {"A", "B", "C", "D", "E", "F", "G"}) {
    for (const char* axis : {"x", "y"}) {
      columns[std::string(joint) + "_" + axis] =
          std::string("Joint ") + joint + " at pose 1, " + axis;
    }
  }
  return columns;
}

// Every mechanism that can be drawn (a mechanism registry will take this over).
}  // namespace

MechanismDrawing FourBarDrawing(std::string name) {
  MechanismDrawing fourbar;
  fourbar.name = std::move(name);
  fourbar.display_name = "four-bar";
  fourbar.joint_names = {"A", "B", "C", "D", "P"};
  fourbar.links = {{0, 1}, {0, 2}, {1, 3}, {2, 3, 4}};
  fourbar.ground_joints = {0, 1};
  fourbar.stored_joints = {"A", "B", "C", "D"};
  fourbar.configuration_joints = {"A", "B", "C", "D"};
  fourbar.optional_configuration_joints = {"P"};
  fourbar.read_tasks = ReadFourBarTasks;
  fourbar.draw = DrawFourBar;
  fourbar.column_help = FourBarColumns();
  return fourbar;
}

MechanismDrawing Watt1Drawing() {
  MechanismDrawing watt1;
  watt1.name = "watt1";
  watt1.display_name = "Watt I";
  watt1.joint_names = {"A", "B", "C", "D", "E", "F", "G", "P"};
  watt1.links = {{0, 1}, {0, 2, 4}, {1, 3}, {2, 3, 5}, {4, 6}, {5, 6, 7}};
  watt1.ground_joints = {0, 1};
  watt1.stored_joints = {"A", "B", "C", "D", "E", "F", "G"};
  watt1.configuration_joints = watt1.stored_joints;
  watt1.read_tasks = ReadWatt1Tasks;
  watt1.draw = DrawWatt1;
  watt1.column_help = Watt1JointColumns();
  watt1.column_help.merge(Watt1Columns());
  return watt1;
}

namespace {}  // namespace

Expected<CandidatePicture> DrawCandidate(const RunDirectory& run, const CandidateRow& candidate) {
  if (!run.drawing.draw) {
    return Fail(Error{run.dir, 0, 0, "mechanism", "'" + run.mechanism + "' cannot be drawn"});
  }
  if (run.NumTasks() == 0) return Fail(Error{run.dir, 0, 0, "tasks.yaml", "has no tasks"});
  return run.drawing.draw(run, candidate, run.drawing);
}

}  // namespace synth
