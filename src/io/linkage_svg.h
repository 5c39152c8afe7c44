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
// draws one configuration that moves with SMIL <animate> elements, looping forever: through
// motion_frames continuously when they are given (calcMode="linear"), with a ring lighting up
// each task marker as it is passed; otherwise stepping through the tasks (calcMode="discrete",
// one value per task, `seconds_per_task` each) with a ring that moves to the current task. Every
// link at every drawn configuration is one element with class "link" (class "link ground" for a
// link of ground joints only). All text is XML-escaped (EscapeXml of src/io/svg_plot.h).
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

  // Polylines of another circuit than the tasks' (for a four-bar: the other assembly's coupler
  // curve), drawn dashed and labelled with other_curve_label. May be empty.
  std::vector<std::vector<Eigen::Vector2d>> other_curves;
  std::string other_curve_label = "other circuit";

  // Lines printed under the legend (Grashof type, transmission range, defects, ...).
  std::vector<std::string> notes;

  // Animation: how long each task configuration is shown (without motion_frames).
  double seconds_per_task = 1.0;
  // Continuous motion: the joints (as in joints_per_task) at every frame of one cycle. When
  // given, the animation plays these frames (linear interpolation between them, looping back to
  // frame 0) in seconds_per_cycle, and the marker of task t lights up while the frames near
  // motion_task_frames[t] are shown (one entry per task, −1 for a task the motion does not pass,
  // or none).
  std::vector<std::vector<Eigen::Vector2d>> motion_frames;
  std::vector<int> motion_task_frames;
  double seconds_per_cycle = 6.0;

  // Scaling: when the joints, curves and motion span more than max_zoom_out times the extent of
  // the task markers, the view is fitted to the markers' box widened to that many times their
  // extent (kept on the side of the linkage); what lies outside is clipped, and joints outside
  // are marked by arrows at the frame's edge (class "off-canvas"). 0 disables it.
  double max_zoom_out = 12.0;
  // Prefix of the ids inside the SVG (its clip path), unique per picture of an HTML page.
  std::string id = "linkage";

  // False, with the reason naming the field in *why (when not null), when a task has the wrong
  // number of joints, a link or ground index is out of range, a link has fewer than two joints,
  // markers are given for a different number of tasks, a coordinate is not finite, a motion
  // frame has the wrong number of joints, motion_task_frames does not match the tasks or the
  // frames, or seconds_per_task or seconds_per_cycle is not positive. Rendering an invalid drawing
  // skips what it cannot draw.
  bool Validate(std::string* why) const;

 private:
  bool ValidateMotion(std::string* why) const;
};

// The static picture described above.
std::string RenderLinkageSvg(const LinkageDrawing& drawing);

// The animated picture described above.
std::string RenderLinkageAnimationSvg(const LinkageDrawing& drawing);

}  // namespace synth
