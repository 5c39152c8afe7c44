// Pictures of planar linkages as standalone SVG documents, for any mechanism.
//
// A drawing is a set of named joints, their positions at every task (one configuration of the
// linkage per task), the links (lists of joints: two joints make a bar, three or more a rigid
// plate drawn as a filled polygon), the ground joints (drawn with a hatched ground symbol), the
// task markers (points for path synthesis, frames = position + angle for motion synthesis) and
// optional curves such as the coupler curve.
//
// Coordinates. User units are the linkage's own units. SVG's y axis points down, so a world
// point (x, y) is drawn at the user coordinate (x, −y); the viewBox is fitted around every joint,
// marker and curve point with margins for the title, the axes (world x and y with tick labels)
// and the legend, and keeps the aspect ratio (one unit is one unit in both directions).
//
// RenderLinkageSvg draws every task configuration in one picture: the first task opaque with
// its joint labels, the others faded, each task marker numbered 1..N. RenderLinkageAnimationSvg
// draws one configuration that steps through the tasks with SMIL <animate> elements
// (calcMode="discrete", one value per task, `seconds_per_task` each, looping forever) and a ring
// that moves to the marker of the current task. Every link at every drawn configuration is one
// element with class "link" (class "link ground" for a link of ground joints only). All text
// is XML-escaped (EscapeXml of src/io/svg_plot.h).
#pragma once

#include <Eigen/Core>

#include <string>
#include <vector>

namespace synth {

// A task frame of motion synthesis: a position and the angle of its x axis (radians,
// counter-clockwise from the world x axis).
struct TaskFrame {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double angle = 0.0;
};

struct LinkageDrawing {
  std::string title;  // heads the picture; may be empty
  std::string units;  // names the axes ("x [mm]"); may be empty

  std::vector<std::string> joint_names;
  // joints_per_task[t][j]: joint j in the configuration of task t (world frame). Every task has
  // joint_names.size() joints.
  std::vector<std::vector<Eigen::Vector2d>> joints_per_task;
  // Each link lists indices into joint_names (at least two).
  std::vector<std::vector<int>> links;
  // Indices of the joints fixed to the ground.
  std::vector<int> ground_joints;

  // Task markers: task_points[t] and/or task_frames[t] belong to task t. Either may be empty.
  std::vector<Eigen::Vector2d> task_points;
  std::vector<TaskFrame> task_frames;

  // Polylines drawn under the linkage (for a four-bar: the coupler curve). May be empty.
  std::vector<std::vector<Eigen::Vector2d>> curves;
  std::string curve_label = "curve";  // the curves' name in the legend

  // Animation: how long each task configuration is shown.
  double seconds_per_task = 1.0;

  // False, with the reason naming the field in *why (when not null), when a task has the wrong
  // number of joints, a link or ground index is out of range, a link has fewer than two joints,
  // markers are given for a different number of tasks, a coordinate is not finite, or
  // seconds_per_task is not positive. Rendering an invalid drawing skips what it cannot draw.
  bool Validate(std::string* why) const;
};

// The static picture described above.
std::string RenderLinkageSvg(const LinkageDrawing& drawing);

// The animated picture described above.
std::string RenderLinkageAnimationSvg(const LinkageDrawing& drawing);

}  // namespace synth
