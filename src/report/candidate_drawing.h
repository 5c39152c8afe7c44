// Pictures of one candidate of a mechanism run: its configurations at the tasks, its continuous
// motion (src/analysis/motion.h), the curves it traces and a legend of its Grashof type,
// transmission range and defects, ready for src/io/linkage_svg.h.
//
// What differs between mechanisms (joint names, links, how tasks are read, how the motion is
// found) is described by a MechanismDrawing; DrawingFor is the one place that maps a
// mechanism's name to it.
//
// Four-bar: ground A–B, crank A–C, rocker B–D, coupler plate C–D–P. The configurations at the
// tasks come from configurations.csv when it has the candidate, else from SolveFourBarPoses.
// The coupler curve is the circuit that holds the tasks (its branches joined at the toggles);
// the other circuit, when there is one, is dashed and labelled.
// Watt I: ground A–B, plate A–C–E, bar B–D, plate C–D–F, bar E–G, end effector plate F–G–P with
// P the task frame's origin, so the task frames ride on link 5; configurations.csv is required.
// The curve is the end effector's path over the crank range that covers the tasks.
#pragma once

#include "src/analysis/motion.h"
#include "src/core/error.h"
#include "src/io/linkage_svg.h"
#include "src/report/run_directory.h"

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct CandidatePicture {
  // The task configurations, curves, notes and the motion's frames (motion_frames: one cycle,
  // an open range played forth and back).
  LinkageDrawing drawing;
  LinkageMotion motion;
  std::vector<std::string> defects;  // names of the candidate's defects ("circuit", ...)
  // The input angle (radians, from configuration 0 / pose 1) of each drawing.motion_frames entry.
  std::vector<double> input_angles;
};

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

// The drawing of `mechanism` ("fourbar", "watt1"), or nullopt when it cannot be drawn.
std::optional<MechanismDrawing> DrawingFor(std::string_view mechanism);

// The names DrawingFor knows, for messages ("fourbar or watt1").
std::string DrawableMechanisms();

// The picture of one candidate of the run.
Expected<CandidatePicture> DrawCandidate(const RunDirectory& run, const CandidateRow& candidate);

}  // namespace synth
