// The words of report.html (src/report/report.h): column explanations and the plain-language
// account of a solve, kept apart from the page's layout.
#pragma once

#include "src/io/csv.h"

#include <nlohmann/json.hpp>

#include <map>
#include <string>
#include <vector>

namespace synth {

// What a column of linkages.csv means (docs/outputs.md): the mechanism's own explanation
// (MechanismDrawing::column_help), else one shared by the mechanisms, else a pointer to the docs
// for a column this version does not know.
std::string ColumnHelp(const std::map<std::string, std::string>& mechanism_columns,
                       const std::string& column);

// Sentences (plain text, not escaped) on how many solutions were found and how, the estimates of
// the total, and the certificates, from summary.json and loops.csv (may be empty).
std::vector<std::string> SolveSentences(const nlohmann::json& summary, const CsvTable& loops);

// Sentences on the candidates: real solutions, linkages kept, defect-free, and what was left out.
std::vector<std::string> CandidateSentences(const nlohmann::json& summary);

}  // namespace synth
