#include "src/report/report_text.h"

#include <cmath>
#include <cstdio>
#include <map>

namespace synth {
namespace {

using Json = nlohmann::json;

// Column meanings shared by the mechanisms (docs/outputs.md).
std::map<std::string, std::string> CommonColumns() {
  return {
      {"candidate", "Rank from 0: defect-free rows first, then by transmission margin"},
      {"cognate_class", "Solution class; cognates (same motion, other linkage) share it"},
      {"circuit_defect",
       "true: some task lies on another circuit than the first, unreachable without taking the "
       "linkage apart"},
      {"branch_defect", "true: the input passes a toggle (dead centre) between two tasks"},
      {"order_defect", "true: driving the input from task 1 does not meet the tasks in order"},
      {"transmission_min_deg",
       "Smallest transmission angle (coupler to rocker at D) over the motion, degrees; near 0 "
       "the linkage jams"},
      {"transmission_max_deg", "Largest transmission angle over the motion, degrees (0-180)"},
      {"task_error", "Largest distance between a task and where the linkage puts it"},
      {"refine_status", "How the refinement ended (Ceres termination)"},
      {"refine_residual", "Largest residual of the refined equations, length units"},
      {"certified", "true: Krawczyk's method certifies this solution as an isolated root"},
      {"longest_link", "Length of the longest link"},
      {"footprint", "Size of the box around every joint over the whole motion"},
      {"link_ratio", "Longest link divided by the shortest"},
  };
}

std::string Number(double value, int decimals = 0) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, value);
  return buffer;
}

std::string NumberOr(const Json& j, const char* key, const std::string& fallback = "?") {
  const auto found = j.find(key);
  if (found == j.end() || !found->is_number()) return fallback;
  return Number(found->get<double>(), found->is_number_integer() ? 0 : 1);
}

std::string TerminationWords(const std::string& termination) {
  const std::map<std::string, std::string> words = {
      {"stale_loops", "no loop found a new solution for the last few loops (--stale-loops)"},
      {"target_count", "the known number of solutions was reached"},
      {"coverage", "the estimates said the set was all but complete"},
      {"time_limit", "the time limit ran out"},
      {"interrupted", "it was interrupted"},
      {"max_loops", "the loop limit was reached"},
      {"failed", "paths kept failing"},
      {"not_run", "no loops were needed"},
  };
  const auto found = words.find(termination);
  return found == words.end() ? termination : found->second;
}

// "Schnabel 36 (95% interval 36 to 40)" for one estimate of summary.json, or empty.
std::string EstimateWords(const Json& estimates, const char* key, const char* name) {
  const auto e = estimates.find(key);
  if (e == estimates.end() || !e->is_object()) return "";
  const auto value = e->find("value");
  if (value == e->end() || !value->is_number()) return "";
  std::string text = std::string(name) + " " + Number(value->get<double>());
  const auto low = e->find("low"), high = e->find("high");
  if (low != e->end() && low->is_number() && high != e->end() && high->is_number()) {
    text +=
        " (95% interval " + Number(low->get<double>()) + " to " + Number(high->get<double>()) + ")";
  } else if (low != e->end() && low->is_number()) {
    text += " (95% interval from " + Number(low->get<double>()) + ", no upper end)";
  }
  if (e->contains("interval_caveat")) text += " [interval not trusted: R < 5]";
  return text;
}

std::string HowFound(const Json& summary) {
  const Json warm = summary.value("warm_start", Json::object());
  if (warm.is_object() && warm.value("used", false)) {
    return "They were carried from a solved, certified task of the same shape in the solution "
           "cache by one parameter homotopy (" +
           NumberOr(warm, "paths") + " paths, " + NumberOr(warm, "failed") + " failed).";
  }
  return "Monodromy found them in " + NumberOr(summary, "loops") + " loops (" +
         NumberOr(summary, "paths_tracked") + " paths tracked, " +
         NumberOr(summary, "path_failures") + " failed) and stopped because " +
         TerminationWords(summary.value("termination", std::string("unknown"))) + ".";
}

std::string EstimateSentence(const Json& summary, const CsvTable& loops) {
  const Json estimates = summary.value("estimates", Json::object());
  std::string parts;
  for (const auto& [key, name] :
       {std::pair{"schnabel", "Schnabel"}, std::pair{"chapman", "Chapman"},
        std::pair{"likelihood", "likelihood ratio"},
        std::pair{"lincoln_petersen", "Lincoln-Petersen"}}) {
    const std::string words = estimates.is_object() ? EstimateWords(estimates, key, name) : "";
    if (!words.empty()) parts += (parts.empty() ? "" : "; ") + words;
  }
  if (parts.empty()) {
    return loops.rows.empty() ? "No capture-recapture estimates: no monodromy loops were run."
                              : "No estimate had enough recaptures yet.";
  }
  const int orbit = summary.value("orbit_size", 1);
  return "After the last loop the capture-recapture estimates of the total number of " +
         std::string(orbit > 1 ? "classes" : "solutions") + " were: " + parts + ".";
}

std::string TraceTestSentence(const Json& trace) {
  const bool inherited = trace.is_object() && trace.contains("inherited_from");
  if (!trace.is_object() || (!trace.value("performed", false) && !inherited)) {
    return "Completeness was not certified: no trace test was run (--certify runs it).";
  }
  const bool passed = trace.value("passed", false);
  const std::string scope = trace.value("scope", std::string());
  std::string text = passed ? "The set is certified complete by the trace test"
                            : "The set is NOT certified complete: the trace test " +
                                  trace.value("status", std::string("did not pass"));
  if (passed && !trace.value("performed", true)) text += " (inherited from the cache entry)";
  if (scope == "nondegenerate") text += "; this covers the solutions of non-degenerate linkages";
  if (scope == "component") text += "; this covers only the component through the start";
  text += ".";
  const std::string reason = trace.value("scope_reason", std::string());
  if (!reason.empty()) text += " Why the scope holds: " + reason + ".";
  return text;
}

std::string KrawczykSentence(const Json& summary) {
  if (!summary.contains("certified_solutions")) return "";
  std::string text = "Krawczyk's method certifies " + NumberOr(summary, "certified_solutions") +
                     " of the " + NumberOr(summary, "solutions") +
                     " points as isolated solutions each in its own box";
  text += summary.value("certificate_boxes_disjoint", false) ? ", the boxes disjoint."
                                                             : "; the boxes are not all disjoint.";
  return text;
}

}  // namespace

std::string ColumnHelp(const std::map<std::string, std::string>& mechanism_columns,
                       const std::string& column) {
  if (const auto found = mechanism_columns.find(column); found != mechanism_columns.end()) {
    return found->second;
  }
  const std::map<std::string, std::string> common = CommonColumns();
  if (const auto found = common.find(column); found != common.end()) return found->second;
  return "See docs/outputs.md";
}

std::vector<std::string> SolveSentences(const nlohmann::json& summary, const CsvTable& loops) {
  std::vector<std::string> sentences;
  std::string count = "The system has " + NumberOr(summary, "solutions") + " solutions";
  const int orbit = summary.value("orbit_size", 1);
  if (orbit > 1) {
    count += " (" + NumberOr(summary, "solution_classes") + " classes of " + std::to_string(orbit) +
             " symmetric solutions each)";
  }
  sentences.push_back(count + ".");
  sentences.push_back(HowFound(summary));
  sentences.push_back(EstimateSentence(summary, loops));
  sentences.push_back(TraceTestSentence(summary.value("trace_test", Json())));
  if (std::string k = KrawczykSentence(summary); !k.empty()) sentences.push_back(k);
  return sentences;
}

std::vector<std::string> CandidateSentences(const nlohmann::json& summary) {
  std::vector<std::string> sentences;
  sentences.push_back(NumberOr(summary, "real_solutions") + " solutions are real; " +
                      NumberOr(summary, "linkages") + " linkages were kept after refinement, " +
                      "analysis and the task's filters, " + NumberOr(summary, "defect_free") +
                      " of them without defects.");
  for (const char* key : {"degenerate", "discarded", "filtered"}) {
    const Json counts = summary.value(key, Json::object());
    if (!counts.is_object() || counts.empty()) continue;
    std::string list;
    for (const auto& [reason, n] : counts.items()) {
      list += (list.empty() ? "" : ", ") + reason + " " + n.dump();
    }
    sentences.push_back(std::string("Left out as ") + key + ": " + list + ".");
  }
  return sentences;
}

}  // namespace synth
