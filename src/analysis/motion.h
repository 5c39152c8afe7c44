// Continuous motion of a linkage driven by its input link, sampled finely enough to draw its
// curves and to animate it (60 or more frames), with the frames nearest to the task
// configurations marked.
//
// Four-bar (notation of linkage_analysis.h): the crank AC is driven through every feasible
// crank angle. A circuit is one closed curve: over an interval that ends in toggles the
// assembly of configuration 0 is driven from one toggle to the other and the other assembly back
// again (the two meet at the toggles); over a full turn without toggles each assembly sign is a
// circuit of its own; over a full turn with toggles (change point) both signs are driven a full
// turn each, one after the other. Frames hold the joints A, B, C, D, P.
//
// Watt I six-bar (notation of src/mechanisms/watt1.h): the crank (link 1, A C E) is turned from
// pose 1 on the assembly of pose 1. When it turns fully without losing the assembly, a full
// turn is sampled; otherwise the range of crank angles that covers the task poses (their
// smallest covering arc, widened by a margin and clipped to where the linkage assembles). Frames
// hold A, B, C, D, E, F, G and the end-effector point: the task frame's origin carried on
// link 5 (rigidly with F and G), so the path is the end effector's.
#pragma once

#include "src/core/types.h"
#include "src/mechanisms/fourbar.h"
#include "src/mechanisms/watt1.h"

#include <Eigen/Core>

#include <array>
#include <string>
#include <vector>

namespace synth {

struct MotionOptions {
  // Frames per circuit (per sampled range for a Watt I); at least 60.
  int frames_per_circuit = 180;
  // Watt I only: the covering range is widened by this fraction of its width on each side.
  double margin_fraction = 0.1;

  bool Validate(std::string* why) const;
};

// One sampled configuration.
struct MotionFrame {
  std::vector<Eigen::Vector2d> joints;  // in the order of LinkageMotion::joint_names
  double input_angle = 0;   // crank angle from configuration 0 / pose 1, unwrapped (radians)
  double output_angle = 0;  // coupler (four-bar) or link 5 (Watt I) rotation, radians
  int assembly_sign = 1;    // four-bar: σ of linkage_analysis.h; Watt I: +1
};

struct MotionCircuit {
  std::vector<MotionFrame> frames;
  std::vector<Eigen::Vector2d> path;  // coupler point / end-effector point of every frame
  bool closed = false;                // the last frame is followed by the first
  bool holds_tasks = false;  // the task configurations lie on this circuit (task 0's circuit)
};

// Per task: the frame nearest to its configuration.
struct TaskFrameMatch {
  int circuit = 0;
  int frame = 0;
  double distance = 0;  // largest joint distance between that frame and the task configuration
  // The motion passes the task: distance is at most the circuit's largest joint step between
  // consecutive frames. False when the task's configuration is another assembly than the one
  // the motion carries along (a Watt I whose dyad is assembled otherwise at that pose).
  bool reached = false;
};

struct LinkageMotion {
  std::vector<std::string> joint_names;
  int path_joint = 0;  // index of the coupler / end-effector point in joint_names
  // circuits[0] holds task 0; others follow in the order of DescribeCrankMotion.
  std::vector<MotionCircuit> circuits;
  std::vector<TaskFrameMatch> tasks;
};

// The motion of a four-bar through task points (tasks[0] is its coupler point P0 in
// configuration 0). Aborts on invalid lengths or options, as linkage_analysis.h does.
LinkageMotion SampleFourBarMotion(const MadeUpFourBar& linkage,
                                  const std::vector<Eigen::Vector2d>& tasks,
                                  const MotionOptions& options = {});

// The motion of a Watt I given its joints at every task pose (joints_at_tasks[0] is pose 1) and
// the task poses (frames on link 5). One circuit: the crank's range from pose 1. Aborts when
// the options are invalid or fewer than one pose is given.
LinkageMotion SampleWatt1Motion(
    const std::vector<std::array<Eigen::Vector2d, kWatt1NumJoints>>& joints_at_tasks,
    const std::vector<Pose2>& tasks, const MotionOptions& options = {});

// The joints of a Watt I at every pose from its joints at pose 1 and the rotation angles of
// links 1–4 from pose 1 (radians; watt1.h's rotation_angles): C, E turn about A by link 1's
// angle, D about B by link 2's, F about C by link 3's and G about E by link 4's.
std::vector<std::array<Eigen::Vector2d, kWatt1NumJoints>> Watt1JointsAtRotations(
    const std::array<Eigen::Vector2d, kWatt1NumJoints>& joints,
    const std::vector<std::array<double, 4>>& rotation_angles);

}  // namespace synth
