// The three written forms of a LinkageExport (docs/export.md) and the readers of two of them.
#include "src/io/csv.h"
#include "src/io/linkage_export.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>

namespace synth {

namespace {

using nlohmann::json;

// nlohmann writes the shortest text that reads back to the same double.
json Point(const Eigen::Vector2d& p) { return json::array({p.x(), p.y()}); }

Error ParseError(const std::string& file, const std::string& message) {
  Error error;
  error.file = file;
  error.message = message;
  return error;
}

}  // namespace

std::string FormatExportJson(const LinkageExport& linkage) {
  json out;
  out["mechanism"] = linkage.mechanism;
  out["candidate"] = linkage.candidate;
  out["units"] = linkage.units;
  out["angles"] = "deg";
  out["input_link"] = linkage.input_link;
  // Arrays keep the joints' order (a JSON object's keys are sorted by the writer).
  json joints = json::array();
  for (const NamedPoint& joint : linkage.joints) joints.push_back({{joint.name, Point(joint.at)}});
  out["joints"] = joints;
  json links = json::array();
  for (const ExportedLink& link : linkage.links) {
    links.push_back({{"link", link.name}, {"length", link.length}});
  }
  out["links"] = links;
  json tasks = json::array();
  for (std::size_t k = 0; k < linkage.tasks.size(); ++k) {
    const ExportedTask& task = linkage.tasks[k];
    json joints_at = json::array();
    for (const NamedPoint& joint : task.joints)
      joints_at.push_back({{joint.name, Point(joint.at)}});
    tasks.push_back({{"task", k},
                     {"input_angle_deg", task.input_angle_deg},
                     {"curve_point", Point(task.curve_point)},
                     {"joints", joints_at}});
  }
  out["tasks"] = tasks;
  if (linkage.frame_on_link5) {
    out["frame_on_link5"] = {{"origin", Point(linkage.frame_on_link5->origin)},
                             {"angle_deg", linkage.frame_on_link5->angle_deg}};
  }
  json circuits = json::array();
  for (const CurveCircuit& circuit : linkage.curve) {
    json points = json::array();
    for (const Eigen::Vector2d& p : circuit.points) points.push_back(Point(p));
    circuits.push_back(
        {{"closed", circuit.closed}, {"holds_tasks", circuit.holds_tasks}, {"points", points}});
  }
  out["curve"] = {{"point", linkage.curve_point}, {"circuits", circuits}};
  return out.dump(1) + "\n";
}

namespace {

std::vector<NamedPoint> ReadJointList(const json& list) {
  std::vector<NamedPoint> joints;
  for (const json& entry : list) {
    for (const auto& [name, at] : entry.items()) {
      joints.push_back({name, {at.at(0).get<double>(), at.at(1).get<double>()}});
    }
  }
  return joints;
}

Eigen::Vector2d ReadPoint(const json& at) {
  return {at.at(0).get<double>(), at.at(1).get<double>()};
}

LinkageExport FromJson(const json& in) {
  LinkageExport out;
  out.mechanism = in.at("mechanism").get<std::string>();
  out.candidate = in.at("candidate").get<int>();
  out.units = in.at("units").get<std::string>();
  out.input_link = in.at("input_link").get<std::string>();
  out.joints = ReadJointList(in.at("joints"));
  for (const json& link : in.at("links")) {
    out.links.push_back({link.at("link").get<std::string>(), link.at("length").get<double>()});
  }
  for (const json& task : in.at("tasks")) {
    out.tasks.push_back({ReadJointList(task.at("joints")), task.at("input_angle_deg").get<double>(),
                         ReadPoint(task.at("curve_point"))});
  }
  if (in.contains("frame_on_link5")) {
    const json& frame = in.at("frame_on_link5");
    out.frame_on_link5 =
        FrameOffset{ReadPoint(frame.at("origin")), frame.at("angle_deg").get<double>()};
  }
  out.curve_point = in.at("curve").at("point").get<std::string>();
  for (const json& circuit : in.at("curve").at("circuits")) {
    CurveCircuit c;
    c.closed = circuit.at("closed").get<bool>();
    c.holds_tasks = circuit.at("holds_tasks").get<bool>();
    for (const json& p : circuit.at("points")) c.points.push_back(ReadPoint(p));
    out.curve.push_back(std::move(c));
  }
  return out;
}

}  // namespace

Expected<LinkageExport> ParseExportJson(std::string_view text, const std::string& file_name) {
  const json in = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (in.is_discarded()) return Fail(ParseError(file_name, "not JSON"));
  try {
    return FromJson(in);
  } catch (const json::exception& e) {
    return Fail(ParseError(file_name, std::string("not an export: ") + e.what()));
  }
}

// CSV: one table, columns record,name,index,x,y,value (docs/export.md).
namespace {

constexpr const char* kCsvColumns[] = {"record", "name", "index", "x", "y", "value"};

std::vector<std::string> Row(const std::string& record, const std::string& name,
                             const std::string& index, const std::string& x, const std::string& y,
                             const std::string& value) {
  return {record, name, index, x, y, value};
}

void AddPointRows(CsvTable& table, const std::string& record, const std::string& index,
                  const std::vector<NamedPoint>& joints) {
  for (const NamedPoint& joint : joints) {
    table.rows.push_back(
        Row(record, joint.name, index, FormatNumber(joint.at.x()), FormatNumber(joint.at.y()), ""));
  }
}

}  // namespace

std::string FormatExportCsv(const LinkageExport& linkage) {
  CsvTable table;
  table.header.assign(std::begin(kCsvColumns), std::end(kCsvColumns));
  table.rows.push_back(Row("mechanism", linkage.mechanism, "", "", "", ""));
  table.rows.push_back(Row("candidate", "", "", "", "", std::to_string(linkage.candidate)));
  table.rows.push_back(Row("units", linkage.units, "", "", "", ""));
  table.rows.push_back(Row("input_link", linkage.input_link, "", "", "", ""));
  AddPointRows(table, "joint", "", linkage.joints);
  for (const ExportedLink& link : linkage.links) {
    table.rows.push_back(Row("link", link.name, "", "", "", FormatNumber(link.length)));
  }
  for (std::size_t k = 0; k < linkage.tasks.size(); ++k) {
    const std::string index = std::to_string(k);
    table.rows.push_back(Row("input_angle", linkage.input_link, index, "", "",
                             FormatNumber(linkage.tasks[k].input_angle_deg)));
    table.rows.push_back(Row("task_point", linkage.curve_point, index,
                             FormatNumber(linkage.tasks[k].curve_point.x()),
                             FormatNumber(linkage.tasks[k].curve_point.y()), ""));
    AddPointRows(table, "task_joint", index, linkage.tasks[k].joints);
  }
  if (linkage.frame_on_link5) {
    const FrameOffset& f = *linkage.frame_on_link5;
    table.rows.push_back(Row("frame_on_link5", "FG", "", FormatNumber(f.origin.x()),
                             FormatNumber(f.origin.y()), FormatNumber(f.angle_deg)));
  }
  for (std::size_t c = 0; c < linkage.curve.size(); ++c) {
    const CurveCircuit& circuit = linkage.curve[c];
    const std::string index = std::to_string(c);
    table.rows.push_back(Row(
        "circuit", linkage.curve_point, index, "", "",
        std::string(circuit.closed ? "closed" : "open") + (circuit.holds_tasks ? " tasks" : "")));
    for (const Eigen::Vector2d& p : circuit.points) {
      table.rows.push_back(
          Row("curve", linkage.curve_point, index, FormatNumber(p.x()), FormatNumber(p.y()), ""));
    }
  }
  return FormatCsv(table);
}

namespace {

// Applies one CSV row to `out`; false for a row it does not know.
bool ApplyCsvRow(const std::vector<std::string>& row, LinkageExport* out) {
  const std::string& record = row[0];
  const std::string& name = row[1];
  const std::optional<double> index = ParseNumber(row[2]);
  const std::optional<double> x = ParseNumber(row[3]);
  const std::optional<double> y = ParseNumber(row[4]);
  const std::optional<double> value = ParseNumber(row[5]);
  const std::size_t k = index && *index >= 0 ? static_cast<std::size_t>(*index) : 0;
  if (record == "mechanism") {
    out->mechanism = name;
  } else if (record == "candidate" && value) {
    out->candidate = static_cast<int>(*value);
  } else if (record == "units") {
    out->units = name;
  } else if (record == "input_link") {
    out->input_link = name;
  } else if (record == "joint" && x && y) {
    out->joints.push_back({name, {*x, *y}});
  } else if (record == "link" && value) {
    out->links.push_back({name, *value});
  } else if ((record == "input_angle" || record == "task_joint" || record == "task_point") &&
             index) {
    if (out->tasks.size() <= k) out->tasks.resize(k + 1);
    if (record == "input_angle" && value) out->tasks[k].input_angle_deg = *value;
    if (record == "task_point" && x && y) out->tasks[k].curve_point = {*x, *y};
    if (record == "task_joint" && x && y) out->tasks[k].joints.push_back({name, {*x, *y}});
  } else if (record == "frame_on_link5" && x && y && value) {
    out->frame_on_link5 = FrameOffset{{*x, *y}, *value};
  } else if ((record == "circuit" || record == "curve") && index) {
    if (out->curve.size() <= k) out->curve.resize(k + 1);
    out->curve_point = name;
    if (record == "circuit") {
      out->curve[k].closed = row[5].rfind("closed", 0) == 0;
      out->curve[k].holds_tasks = row[5].find("tasks") != std::string::npos;
    } else if (x && y) {
      out->curve[k].points.push_back({*x, *y});
    }
  } else {
    return false;
  }
  return true;
}

}  // namespace

Expected<LinkageExport> ParseExportCsv(std::string_view text, const std::string& file_name) {
  Expected<CsvTable> table = ParseCsv(text, file_name);
  if (!table) return Fail(table.error());
  if (table->header != std::vector<std::string>(std::begin(kCsvColumns), std::end(kCsvColumns))) {
    return Fail(ParseError(file_name, "header is not record,name,index,x,y,value"));
  }
  LinkageExport out;
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    if (!ApplyCsvRow(table->rows[r], &out)) {
      Error error =
          ParseError(file_name, "unknown or incomplete record '" + table->rows[r][0] + "'");
      if (r < table->row_lines.size()) error.line = table->row_lines[r];
      return Fail(error);
    }
  }
  return out;
}

// DXF: R12 ASCII, every entity on a layer that says what it is (docs/export.md).
namespace {

class DxfWriter {
 public:
  void Pair(int code, const std::string& value) { out_ << code << "\n" << value << "\n"; }
  void Number(int code, double value) { Pair(code, FormatNumber(value)); }
  void At(const Eigen::Vector2d& p, int base = 10) {
    Number(base, p.x());
    Number(base + 10, p.y());
    Number(base + 20, 0.0);
  }
  void Entity(const std::string& type, const std::string& layer) {
    Pair(0, type);
    Pair(8, layer);
  }
  std::string Text() const { return out_.str(); }

 private:
  std::ostringstream out_;
};

// The drawing's extent (joints and curve), for the header and the sizes of marks and labels.
void Extent(const LinkageExport& linkage, Eigen::Vector2d* low, Eigen::Vector2d* high) {
  *low = Eigen::Vector2d::Constant(INFINITY);
  *high = Eigen::Vector2d::Constant(-INFINITY);
  auto add = [&](const Eigen::Vector2d& p) {
    if (!p.allFinite()) return;
    *low = low->cwiseMin(p);
    *high = high->cwiseMax(p);
  };
  for (const NamedPoint& joint : linkage.joints) add(joint.at);
  for (const CurveCircuit& circuit : linkage.curve) {
    for (const Eigen::Vector2d& p : circuit.points) add(p);
  }
  if (!low->allFinite()) *low = *high = Eigen::Vector2d::Zero();
}

void WriteDxfHeader(DxfWriter& dxf, const Eigen::Vector2d& low, const Eigen::Vector2d& high) {
  dxf.Pair(0, "SECTION");
  dxf.Pair(2, "HEADER");
  dxf.Pair(9, "$ACADVER");
  dxf.Pair(1, "AC1009");
  dxf.Pair(9, "$EXTMIN");
  dxf.At(low);
  dxf.Pair(9, "$EXTMAX");
  dxf.At(high);
  dxf.Pair(0, "ENDSEC");
}

// The layers the entities use, with a colour each (AutoCAD colour index), declared so that a
// reader that wants its tables finds them; every line is continuous.
void WriteDxfTables(DxfWriter& dxf, const LinkageExport& linkage) {
  std::vector<std::pair<std::string, int>> layers = {
      {"GROUND", 8},      {"LINKS", 7}, {"JOINT_MARKS", 5},        {"LABELS", 7},
      {"TASK_POINTS", 1}, {"CURVE", 3}, {"CURVE_OTHER_CIRCUIT", 9}};
  for (const NamedPoint& joint : linkage.joints) layers.push_back({"JOINT_" + joint.name, 5});
  dxf.Pair(0, "SECTION");
  dxf.Pair(2, "TABLES");
  dxf.Pair(0, "TABLE");
  dxf.Pair(2, "LTYPE");
  dxf.Pair(70, "1");
  dxf.Pair(0, "LTYPE");
  dxf.Pair(2, "CONTINUOUS");
  dxf.Pair(70, "0");
  dxf.Pair(3, "Solid line");
  dxf.Pair(72, "65");
  dxf.Pair(73, "0");
  dxf.Number(40, 0.0);
  dxf.Pair(0, "ENDTAB");
  dxf.Pair(0, "TABLE");
  dxf.Pair(2, "LAYER");
  dxf.Pair(70, std::to_string(layers.size()));
  for (const auto& [name, colour] : layers) {
    dxf.Pair(0, "LAYER");
    dxf.Pair(2, name);
    dxf.Pair(70, "0");
    dxf.Pair(62, std::to_string(colour));
    dxf.Pair(6, "CONTINUOUS");
  }
  dxf.Pair(0, "ENDTAB");
  dxf.Pair(0, "ENDSEC");
}

void WriteDxfLinks(DxfWriter& dxf, const LinkageExport& linkage) {
  for (const ExportedLink& link : linkage.links) {
    if (link.name.size() != 2) continue;
    auto find = [&](char name) {
      return std::find_if(linkage.joints.begin(), linkage.joints.end(),
                          [&](const NamedPoint& j) { return j.name == std::string(1, name); });
    };
    const auto from = find(link.name[0]);
    const auto to = find(link.name[1]);
    if (from == linkage.joints.end() || to == linkage.joints.end()) continue;
    dxf.Entity("LINE", link.name == "AB" ? "GROUND" : "LINKS");
    dxf.At(from->at, 10);
    dxf.At(to->at, 11);
  }
}

void WriteDxfCurve(DxfWriter& dxf, const LinkageExport& linkage) {
  for (const CurveCircuit& circuit : linkage.curve) {
    if (circuit.points.size() < 2) continue;
    dxf.Entity("POLYLINE", circuit.holds_tasks ? "CURVE" : "CURVE_OTHER_CIRCUIT");
    dxf.Pair(66, "1");
    dxf.At(Eigen::Vector2d::Zero());
    dxf.Pair(70, circuit.closed ? "1" : "0");
    for (const Eigen::Vector2d& p : circuit.points) {
      dxf.Entity("VERTEX", circuit.holds_tasks ? "CURVE" : "CURVE_OTHER_CIRCUIT");
      dxf.At(p);
    }
    dxf.Entity("SEQEND", circuit.holds_tasks ? "CURVE" : "CURVE_OTHER_CIRCUIT");
  }
}

}  // namespace

std::string FormatExportDxf(const LinkageExport& linkage) {
  Eigen::Vector2d low, high;
  Extent(linkage, &low, &high);
  const double size = std::max((high - low).norm(), 1e-12);
  DxfWriter dxf;
  WriteDxfHeader(dxf, low, high);
  WriteDxfTables(dxf, linkage);
  dxf.Pair(0, "SECTION");
  dxf.Pair(2, "ENTITIES");
  WriteDxfLinks(dxf, linkage);
  for (const NamedPoint& joint : linkage.joints) {
    // The joint itself on a layer of its own (JOINT_A), so that a reader finds it by name.
    dxf.Entity("POINT", "JOINT_" + joint.name);
    dxf.At(joint.at);
    dxf.Entity("CIRCLE", "JOINT_MARKS");
    dxf.At(joint.at);
    dxf.Number(40, 0.01 * size);
    dxf.Entity("TEXT", "LABELS");
    dxf.At(joint.at + Eigen::Vector2d(0.015, 0.015) * size);
    dxf.Number(40, 0.03 * size);
    dxf.Pair(1, joint.name);
  }
  for (const ExportedTask& task : linkage.tasks) {
    dxf.Entity("POINT", "TASK_POINTS");
    dxf.At(task.curve_point);
  }
  WriteDxfCurve(dxf, linkage);
  dxf.Pair(0, "ENDSEC");
  dxf.Pair(0, "EOF");
  return dxf.Text();
}

std::string FormatExport(const LinkageExport& linkage, ExportFormat format) {
  switch (format) {
    case ExportFormat::kJson:
      return FormatExportJson(linkage);
    case ExportFormat::kDxf:
      return FormatExportDxf(linkage);
    case ExportFormat::kCsv:
      return FormatExportCsv(linkage);
  }
  return "";
}

}  // namespace synth
