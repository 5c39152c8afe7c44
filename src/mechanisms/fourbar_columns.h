// The columns of linkages.csv that every four-bar mechanism shares (path generation and
// Burmester's motion generation): joints, link lengths, size, and the analysis with either
// ground link driving (docs/outputs.md).
#pragma once

#include "src/analysis/linkage_analysis.h"
#include "src/mechanisms/fourbar.h"

#include <array>
#include <string>
#include <vector>

namespace synth {

// The links |AC|, |BD|, |CD|, |CP|, |DP|, |AB|.
std::array<double, 6> FourBarLinkLengths(const MadeUpFourBar& m);

// "none", or the defects joined by '+' ("branch+order").
std::string DefectNames(const FourBarDefects& defects);

// A_x … D_y, len_AC … len_AB, longest_link, link_ratio, size_ratio, footprint.
std::vector<std::string> FourBarGeometryColumns();
void AppendFourBarGeometry(const MadeUpFourBar& m, double task_span, double footprint,
                           std::vector<std::string>& row);

// The analysis with one ground link driving (`input_link`, AC or BD) and with the other.
struct FourBarDrive {
  bool input_bd = false;
  GrashofType grashof = GrashofType::kInvalid;
  const FourBarDefects* defects = nullptr;
  TransmissionAngleRange transmission;
  GrashofType other_grashof = GrashofType::kInvalid;
  const FourBarDefects* other_defects = nullptr;
};

// input_link, grashof, circuit_defect, branch_defect, order_defect, transmission_min_deg,
// transmission_max_deg, grashof_other_input, defects_other_input.
std::vector<std::string> FourBarDriveColumns();
void AppendFourBarDrive(const FourBarDrive& drive, std::vector<std::string>& row);

}  // namespace synth
