// `synth export`: one candidate of a mechanism run directory, in a form other tools read.
//
// A run directory (of `synth fourbar` or `synth watt1`) holds run.json ("command"), tasks.yaml,
// linkages.csv (one row per candidate: joints at task 0 and link lengths) and
// configurations.csv (the joints at every task). LoadLinkageExport gathers one candidate's
// joints, link lengths, joints and input-crank angle at every task, the Watt I task frame's
// offset on link 5, and its sampled coupler (end-effector) curve; the Format* functions write
// it as JSON, as one flat CSV table, or as an R12 ASCII DXF drawing. Lengths are in the task
// file's units, angles in degrees. Columns and entities: docs/export.md.
#pragma once

#include "src/core/error.h"

#include <Eigen/Core>

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

enum class ExportFormat { kJson, kDxf, kCsv };

// "json", "dxf", "csv"; false for any other name.
bool ExportFormatFromString(std::string_view name, ExportFormat* format);
// The file extension of a format (without the dot).
std::string_view ExportExtension(ExportFormat format);

struct NamedPoint {
  std::string name;
  Eigen::Vector2d at = Eigen::Vector2d::Zero();
};

// A link between two joints, named by them ("AC"), with its length.
struct ExportedLink {
  std::string name;
  double length = 0;
};

struct ExportedTask {
  std::vector<NamedPoint> joints;  // the joints at this task, as configurations.csv has them
  double input_angle_deg = 0;      // the crank's direction (A→C) from the x axis, in (-180, 180]
  // Where the curve point is at this task: the four-bar's P, the Watt I's task frame origin.
  Eigen::Vector2d curve_point = Eigen::Vector2d::Zero();
};

// Watt I: where the task frame sits on link 5, in link 5's own frame (origin F, x axis from F
// towards G): the frame's origin (u, v) and its angle from that axis. The same at every pose,
// since link 5 carries the frame rigidly.
struct FrameOffset {
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double angle_deg = 0;
};

struct CurveCircuit {
  bool closed = false;       // the last point is followed by the first
  bool holds_tasks = false;  // the circuit the task configurations lie on
  std::vector<Eigen::Vector2d> points;
};

struct LinkageExport {
  std::string mechanism;  // run.json's "command": "fourbar" or "watt1"
  std::string units;      // the task file's `units` (may be empty)
  int candidate = 0;
  std::string input_link = "AC";    // the driven crank
  std::vector<NamedPoint> joints;   // at task 0; linkages.csv's values where it has them
  std::vector<ExportedLink> links;  // linkages.csv's len_XY columns
  std::vector<ExportedTask> tasks;  // in task order
  std::optional<FrameOffset> frame_on_link5;
  std::string curve_point;          // "P" (four-bar coupler point) or "end_effector"
  std::vector<CurveCircuit> curve;  // the coupler / end-effector curve, circuit by circuit
};

struct MotionOptions;  // src/analysis/motion.h

// The part of an export that depends on the mechanism: reads the run's tasks.yaml, checks
// the joints read from the run and adds the mechanism's curve (and, for a Watt I, the frame
// offset on link 5); false with `errors` filled.
using ExportPart = bool (*)(const std::string& tasks_path, const MotionOptions& motion,
                            LinkageExport* out, ErrorList* errors);
// The export part of the mechanism called `name` (the registry's, for the command line).
using ExportPartLookup = std::function<std::optional<ExportPart>(std::string_view name)>;

// The parts of the four-bar path generator and the Watt I six-bar.
bool FourBarExportPart(const std::string& tasks_path, const MotionOptions& motion,
                       LinkageExport* out, ErrorList* errors);
bool Watt1ExportPart(const std::string& tasks_path, const MotionOptions& motion, LinkageExport* out,
                     ErrorList* errors);
// A four-bar's joints check and coupler curve, for four-bar mechanisms whose task files differ.
bool AddFourBarExport(const MotionOptions& motion, LinkageExport* out, ErrorList* errors);

struct ExportOptions {
  std::string directory;         // the run directory
  int candidate = 0;             // linkages.csv's `candidate`
  int frames_per_circuit = 180;  // curve samples per circuit (at least 60)
  ExportPartLookup parts;        // by run.json's "command"
};

// Reads the run directory; an error names the file (and line) that is missing or wrong, or the
// candidate that linkages.csv does not have.
Expected<LinkageExport> LoadLinkageExport(const ExportOptions& options);

// Every number is written in the shortest form that reads back to the identical double.
std::string FormatExportJson(const LinkageExport& linkage);
std::string FormatExportCsv(const LinkageExport& linkage);
std::string FormatExportDxf(const LinkageExport& linkage);
std::string FormatExport(const LinkageExport& linkage, ExportFormat format);

// The inverses of FormatExportJson and FormatExportCsv (for scripts and the round-trip tests).
Expected<LinkageExport> ParseExportJson(std::string_view text, const std::string& file_name);
Expected<LinkageExport> ParseExportCsv(std::string_view text, const std::string& file_name);

}  // namespace synth
