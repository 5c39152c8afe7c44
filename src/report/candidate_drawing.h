// Pictures of one candidate of a mechanism run: its configurations at the tasks, its continuous
// motion (src/analysis/motion.h), the curves it traces and a legend of its Grashof type,
// transmission range and defects, ready for src/io/linkage_svg.h.
//
// What differs between mechanisms (joint names, links, how tasks are read, how the motion is
// found) is described by a MechanismDrawing, which each mechanism gives (mechanism.h).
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

// The drawings of the four-bar (path and motion generation: joints A, B, C, D and the coupler
// point P) and of the Watt I six-bar, for their mechanisms' Drawing() (mechanism.h).
MechanismDrawing FourBarDrawing(std::string name = "fourbar");
MechanismDrawing Watt1Drawing();

// The picture of one candidate of the run.
Expected<CandidatePicture> DrawCandidate(const RunDirectory& run, const CandidateRow& candidate);

}  // namespace synth
