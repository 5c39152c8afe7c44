#include "src/report/report.h"

#include "src/io/file_util.h"
#include "src/io/linkage_svg.h"
#include "src/io/svg_plot.h"
#include "src/report/candidate_drawing.h"
#include "src/report/report_page.h"
#include "src/report/report_text.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>
#include <optional>
#include <system_error>

namespace synth {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string Html(const std::string& text) { return EscapeXml(text); }

std::string Paragraphs(const std::vector<std::string>& sentences) {
  std::string out;
  for (const std::string& s : sentences) out += "<p>" + Html(s) + "</p>\n";
  return out;
}

// A value rounded to 6 significant digits, so that the page stays small.
double Rounded(double value) {
  if (value == 0.0 || !std::isfinite(value)) return 0.0;
  const double magnitude = std::pow(10.0, 5 - std::floor(std::log10(std::abs(value))));
  return std::round(value * magnitude) / magnitude;
}

Json PointList(const std::vector<Eigen::Vector2d>& points) {
  Json list = Json::array();
  for (const Eigen::Vector2d& p : points) list.push_back({Rounded(p.x()), Rounded(p.y())});
  return list;
}

// What the page's player needs of one candidate.
Json MotionData(const CandidatePicture& picture) {
  const LinkageDrawing& d = picture.drawing;
  Json c;
  c["title"] = d.title;
  c["names"] = d.joint_names;
  c["links"] = d.links;
  c["ground"] = d.ground_joints;
  c["notes"] = d.notes;
  Json frames = Json::array();
  for (const auto& frame : d.motion_frames) {
    Json flat = Json::array();
    for (const Eigen::Vector2d& p : frame) {
      flat.push_back(Rounded(p.x()));
      flat.push_back(Rounded(p.y()));
    }
    frames.push_back(std::move(flat));
  }
  c["frames"] = std::move(frames);
  Json angles = Json::array();
  for (double a : picture.input_angles) angles.push_back(Rounded(a * 180.0 / std::numbers::pi));
  c["angles"] = std::move(angles);
  c["task_frames"] = d.motion_task_frames;
  std::vector<Eigen::Vector2d> tasks = d.task_points;
  for (const TaskFrame& frame : d.task_frames) tasks.push_back(frame.position);
  c["tasks"] = PointList(tasks);
  Json task_angles = Json::array();
  for (const TaskFrame& frame : d.task_frames) task_angles.push_back(Rounded(frame.angle));
  c["task_angles"] = std::move(task_angles);
  c["path"] = d.curves.empty() ? Json::array() : PointList(d.curves.front());
  c["other_paths"] = Json::array();
  for (const auto& curve : d.other_curves) c["other_paths"].push_back(PointList(curve));
  return c;
}

std::string TaskSection(const RunDirectory& run) {
  std::string out = "<h2>Task</h2>\n";
  const std::string units = run.units.empty() ? "" : " [" + run.units + "]";
  if (!run.task_points.empty()) {
    out += "<p>" + std::to_string(run.task_points.size()) +
           " points for the coupler point to pass through" + Html(units) + ".</p>\n";
  } else {
    out += "<p>" + std::to_string(run.task_poses.size()) +
           " poses (position and angle) for the end-effector link 5 to reach" + Html(units) +
           ".</p>\n";
  }
  Expected<std::string> text = ReadTextFile((fs::path(run.dir) / "tasks.yaml").string());
  if (text) out += "<pre class=\"task\">" + Html(*text) + "</pre>\n";
  return out;
}

// The run's estimates.svg (the estimates and the classes known per loop), inline; nothing when
// the run has no loops.
std::string EstimatesChart(const RunDirectory& run, const CsvTable& loops) {
  if (loops.rows.empty()) return "";
  Expected<std::string> svg = ReadTextFile((fs::path(run.dir) / "estimates.svg").string());
  if (!svg) return "";
  std::string text = *svg;
  if (text.rfind("<?xml", 0) == 0) text = text.substr(text.find('\n') + 1);
  return "<div class=\"chart\">" + text + "</div>\n";
}

std::string SolveSection(const RunDirectory& run) {
  CsvTable loops;
  if (Expected<CsvTable> table = ReadCsvFile((fs::path(run.dir) / "loops.csv").string())) {
    loops = std::move(*table);
  }
  return "<h2>Solve</h2>\n" + Paragraphs(SolveSentences(run.summary, loops)) +
         Paragraphs(CandidateSentences(run.summary)) + EstimatesChart(run, loops);
}

// Long numbers shown to 6 significant digits (the CSV keeps every digit).
std::string DisplayCell(const std::string& text) {
  if (text.size() <= 9) return text;
  const std::optional<double> value = ParseNumber(text);
  if (!value || !std::isfinite(*value)) return text;
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.6g", *value);
  return buffer;
}

bool IsDefectCell(const std::string& column, const std::string& value) {
  return value == "true" && column.size() > 7 && column.ends_with("_defect");
}

std::string CandidateTable(const RunDirectory& run) {
  const CsvTable& t = run.linkages;
  const std::map<std::string, std::string> help = run.drawing.column_help;
  std::string out =
      "<input id=\"filter\" type=\"search\" placeholder=\"filter: words, or terms "
      "such as grashof=crank_rocker transmission_min_deg&gt;30\">\n"
      "<div id=\"filter-status\"></div>\n<div class=\"table-wrap\">"
      "<table id=\"candidates\" class=\"candidates\">\n<thead><tr>";
  for (const std::string& column : t.header) {
    out += "<th data-column=\"" + Html(column) + "\" title=\"" + Html(ColumnHelp(help, column)) +
           "\">" + Html(column) + "</th>";
  }
  out += "</tr></thead>\n<tbody>\n";
  const int id_column = t.Column("candidate");
  for (const auto& row : t.rows) {
    out += "<tr data-candidate=\"" + Html(row[static_cast<std::size_t>(id_column)]) + "\">";
    for (std::size_t c = 0; c < row.size(); ++c) {
      out += IsDefectCell(t.header[c], row[c]) ? "<td class=\"defect\">" : "<td>";
      out += Html(DisplayCell(row[c])) + "</td>";
    }
    out += "</tr>\n";
  }
  return out + "</tbody></table></div>\n";
}

std::string ColumnLegend(const RunDirectory& run) {
  const std::map<std::string, std::string> help = run.drawing.column_help;
  std::string out = "<dl class=\"legend\">\n";
  for (const std::string& column : run.linkages.header) {
    out += "<dt>" + Html(column) + "</dt><dd>" + Html(ColumnHelp(help, column)) + "</dd>\n";
  }
  return out + "</dl>\n";
}

std::string ViewerSection(const std::string& stills) {
  return "<div class=\"viewer\">\n<h3 id=\"viewer-title\"></h3>\n"
         "<div class=\"controls\"><button id=\"play\" type=\"button\">pause</button> "
         "<input id=\"scrub\" type=\"range\" min=\"0\" max=\"1\" value=\"0\"> "
         "<span id=\"frame-info\"></span> <strong id=\"task-info\"></strong></div>\n"
         "<svg id=\"player\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 1 1\" "
         "width=\"640\" height=\"480\"></svg>\n"
         "<div class=\"player-legend\">Solid blue: the path of the coupler point (Watt I: the "
         "task frame's origin on link 5) over the circuit that holds the tasks; dashed grey: "
         "the other circuit, not reachable from task 1; pink rings: task points, filled while "
         "the linkage passes them; red and green strokes: task frames' x and y axes.</div>\n"
         "<ul id=\"viewer-notes\" class=\"notes\"></ul>\n"
         "<h3>Drawing at the tasks</h3>\n" +
         stills + "</div>\n";
}

// The drawings and the player's data of the first rows.
struct DrawnCandidates {
  std::string stills;
  Json motion = Json::object();
  int drawn = 0;
};

Expected<DrawnCandidates> DrawCandidates(const RunDirectory& run, const ReportOptions& options) {
  Expected<std::vector<CandidateRow>> rows =
      SelectCandidates(run, {}, options.max_drawn_candidates);
  if (!rows) return Fail(rows.error());
  DrawnCandidates drawn;
  for (const CandidateRow& row : *rows) {
    Expected<CandidatePicture> picture = DrawCandidate(run, row);
    if (!picture) return Fail(picture.error());
    std::string why;
    if (!picture->drawing.Validate(&why)) {
      return Fail(Error{run.linkages_path, 0, 0, "candidate",
                        "candidate " + std::to_string(row.id) + " cannot be drawn: " + why});
    }
    std::string svg = RenderLinkageSvg(picture->drawing);
    if (svg.rfind("<?xml", 0) == 0) svg = svg.substr(svg.find('\n') + 1);
    drawn.stills += "<div class=\"still\" data-candidate=\"" + std::to_string(row.id) +
                    "\" hidden>" + svg + "</div>\n";
    drawn.motion[std::to_string(row.id)] = MotionData(*picture);
    ++drawn.drawn;
  }
  return drawn;
}

// JSON inside <script>: "</" would end the element.
std::string ScriptSafe(std::string json) {
  for (std::size_t at = json.find("</"); at != std::string::npos; at = json.find("</", at + 3)) {
    json.replace(at, 2, "<\\/");
  }
  return json;
}

std::string Page(const RunDirectory& run, const DrawnCandidates& drawn) {
  const std::string title = "synth report: " + run.name;
  Json data;
  data["candidates"] = drawn.motion;
  data["drawn"] = drawn.drawn;
  data["seconds_per_cycle"] = 6.0;
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<title>" + Html(title) + "</title>\n<style>" + std::string(ReportStyle()) +
         "</style>\n</head>\n<body>\n";
  out += "<h1>" + Html(title) + "</h1>\n<p class=\"lead\">" +
         Html(run.mechanism + " run" +
              (run.summary.contains("variant") && run.summary["variant"].is_string()
                   ? ", variant " + run.summary["variant"].get<std::string>()
                   : std::string())) +
         ". Click a row to see that candidate move; click a column's head to sort.</p>\n";
  out += "<div class=\"columns\">\n<div>\n" + TaskSection(run) + "</div>\n<div>\n" +
         SolveSection(run) + "</div>\n</div>\n";
  out += "<h2>Candidates</h2>\n<div class=\"columns\">\n<div>\n" + CandidateTable(run) +
         "</div>\n<div>\n" + ViewerSection(drawn.stills) + "</div>\n</div>\n";
  out += "<h2>Columns</h2>\n" + ColumnLegend(run);
  out += "<script type=\"application/json\" id=\"motion-data\">" + ScriptSafe(data.dump()) +
         "</script>\n<script>" + std::string(ReportScript()) + "</script>\n</body>\n</html>\n";
  return out;
}

}  // namespace

bool ReportOptions::Validate(std::string* why) const {
  if (max_drawn_candidates < 0) {
    if (why) *why = "max_drawn_candidates must be >= 0";
    return false;
  }
  if (file_name.empty() || file_name.find('/') != std::string::npos) {
    if (why) *why = "file_name must be a plain file name";
    return false;
  }
  return true;
}

Expected<std::string> RenderReport(const RunDirectory& run, const ReportOptions& options,
                                   ReportSummary* summary) {
  std::string why;
  if (!options.Validate(&why)) return Fail(Error{"", 0, 0, "ReportOptions", why});
  Expected<DrawnCandidates> drawn = DrawCandidates(run, options);
  if (!drawn) return Fail(drawn.error());
  std::string page = Page(run, *drawn);
  if (summary != nullptr) {
    summary->candidates = static_cast<int>(run.linkages.rows.size());
    summary->drawn = drawn->drawn;
    summary->bytes = page.size();
  }
  return page;
}

Expected<ReportSummary> WriteReport(const std::string& run_dir, const DrawingLookup& drawings,
                                    const ReportOptions& options) {
  Expected<RunDirectory> run = ReadRunDirectory(run_dir, drawings);
  if (!run) return Fail(run.error());
  ReportSummary summary;
  Expected<std::string> page = RenderReport(*run, options, &summary);
  if (!page) return Fail(page.error());
  summary.path = (fs::path(run_dir) / options.file_name).string();
  std::string error;
  if (!WriteFileAtomically(summary.path, *page, &error)) {
    return Fail(Error{summary.path, 0, 0, "", "cannot write: " + error});
  }
  return summary;
}

}  // namespace synth
