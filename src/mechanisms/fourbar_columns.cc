#include "src/mechanisms/fourbar_columns.h"

#include "src/core/angles.h"
#include "src/io/csv.h"

#include <algorithm>

namespace synth {

std::array<double, 6> FourBarLinkLengths(const MadeUpFourBar& m) {
  return {(m.C0 - m.A).norm(),  (m.D0 - m.B).norm(),  (m.D0 - m.C0).norm(),
          (m.P0 - m.C0).norm(), (m.P0 - m.D0).norm(), (m.B - m.A).norm()};
}

std::string DefectNames(const FourBarDefects& d) {
  std::string names;
  for (const auto& [present, name] : {std::pair{d.circuit, "circuit"},
                                      std::pair{d.branch, "branch"}, std::pair{d.order, "order"}}) {
    if (present) names += (names.empty() ? "" : "+") + std::string(name);
  }
  return names.empty() ? "none" : names;
}

std::vector<std::string> FourBarGeometryColumns() {
  return {"A_x",    "A_y",    "B_x",          "B_y",        "C_x",        "C_y",
          "D_x",    "D_y",    "len_AC",       "len_BD",     "len_CD",     "len_CP",
          "len_DP", "len_AB", "longest_link", "link_ratio", "size_ratio", "footprint"};
}

void AppendFourBarGeometry(const MadeUpFourBar& m, double task_span, double footprint,
                           std::vector<std::string>& row) {
  for (const Eigen::Vector2d& joint : {m.A, m.B, m.C0, m.D0}) {
    row.push_back(FormatNumber(joint.x()));
    row.push_back(FormatNumber(joint.y()));
  }
  const std::array<double, 6> lengths = FourBarLinkLengths(m);
  for (double length : lengths) row.push_back(FormatNumber(length));
  const double longest = *std::max_element(lengths.begin(), lengths.end());
  const double shortest = *std::min_element(lengths.begin(), lengths.end());
  for (double value : {longest, longest / shortest, longest / task_span, footprint}) {
    row.push_back(FormatNumber(value));
  }
}

std::vector<std::string> FourBarDriveColumns() {
  return {"input_link",           "grashof",
          "circuit_defect",       "branch_defect",
          "order_defect",         "transmission_min_deg",
          "transmission_max_deg", "grashof_other_input",
          "defects_other_input"};
}

void AppendFourBarDrive(const FourBarDrive& drive, std::vector<std::string>& row) {
  auto flag = [](bool value) { return std::string(value ? "true" : "false"); };
  const FourBarDefects& d = *drive.defects;
  row.insert(row.end(),
             {drive.input_bd ? "BD" : "AC", std::string(ToString(drive.grashof)), flag(d.circuit),
              flag(d.branch), flag(d.order), FormatNumber(Degrees(drive.transmission.min_angle)),
              FormatNumber(Degrees(drive.transmission.max_angle)),
              std::string(ToString(drive.other_grashof)), DefectNames(*drive.other_defects)});
}

}  // namespace synth
