#include "src/report/run_directory.h"

#include "src/io/file_util.h"
#include "src/report/candidate_drawing.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <system_error>

namespace synth {
namespace {

namespace fs = std::filesystem;

std::string PathIn(const std::string& dir, const std::string& name) {
  return (fs::path(dir) / name).string();
}

std::optional<int> ParseIndex(const std::string& text) {
  int value = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (ec != std::errc() || ptr != end || value < 0) return std::nullopt;
  return value;
}

std::vector<std::string> CoordinateColumns(const std::vector<std::string>& joints) {
  std::vector<std::string> columns;
  for (const std::string& j : joints) {
    columns.push_back(j + "_x");
    columns.push_back(j + "_y");
  }
  return columns;
}

// Reads columns of one table row, adding an error per malformed cell.
class RowReader {
 public:
  RowReader(const CsvTable& table, std::string path) : table_(table), path_(std::move(path)) {}

  bool HasColumns(const std::vector<std::string>& names, ErrorList* errors) const {
    bool ok = true;
    for (const std::string& name : names) {
      if (table_.Column(name) < 0) {
        errors->push_back({path_, 1, 0, name, "missing column"});
        ok = false;
      }
    }
    return ok;
  }

  int Line(std::size_t row) const {
    return row < table_.row_lines.size() ? table_.row_lines[row] : 0;
  }

  const std::string& Cell(std::size_t row, const std::string& column) const {
    return table_.rows[row][static_cast<std::size_t>(table_.Column(column))];
  }

  std::optional<int> Index(std::size_t row, const std::string& column, ErrorList* errors) const {
    std::optional<int> value = ParseIndex(Cell(row, column));
    if (!value) {
      errors->push_back({path_, Line(row), 0, column,
                         "expected a non-negative integer, got '" + Cell(row, column) + "'"});
    }
    return value;
  }

  std::optional<double> Number(std::size_t row, const std::string& column,
                               ErrorList* errors) const {
    std::optional<double> value = ParseNumber(Cell(row, column));
    if (!value || !std::isfinite(*value)) {
      errors->push_back({path_, Line(row), 0, column,
                         "expected a finite number, got '" + Cell(row, column) + "'"});
      return std::nullopt;
    }
    return value;
  }

  // Joints `names` of one row; nullopt (with errors added) when a coordinate is malformed.
  std::optional<std::vector<Eigen::Vector2d>> Joints(std::size_t row,
                                                     const std::vector<std::string>& names,
                                                     ErrorList* errors) const {
    std::vector<Eigen::Vector2d> joints;
    bool ok = true;
    for (const std::string& name : names) {
      const std::optional<double> x = Number(row, name + "_x", errors);
      const std::optional<double> y = Number(row, name + "_y", errors);
      ok = ok && x && y;
      joints.emplace_back(x.value_or(0.0), y.value_or(0.0));
    }
    if (!ok) return std::nullopt;
    return joints;
  }

 private:
  const CsvTable& table_;
  std::string path_;
};

Expected<bool> ReadSummary(RunDirectory* run, const DrawingLookup& drawings) {
  const std::string path = PathIn(run->dir, "summary.json");
  Expected<std::string> text = ReadTextFile(path);
  if (!text) return Fail(text.error());
  run->summary = nlohmann::json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (run->summary.is_discarded() || !run->summary.is_object()) {
    return Fail(Error{path, 0, 0, "", "not a JSON object"});
  }
  const auto mechanism = run->summary.find("mechanism");
  if (mechanism == run->summary.end() || !mechanism->is_string()) {
    return Fail(Error{path, 0, 0, "mechanism",
                      "missing (a run of synth fourbar has \"mechanism\": \"fourbar\")"});
  }
  run->mechanism = mechanism->get<std::string>();
  std::optional<MechanismDrawing> drawing = drawings ? drawings(run->mechanism) : std::nullopt;
  if (!drawing) {
    return Fail(Error{path, 0, 0, "mechanism", "'" + run->mechanism + "' runs cannot be drawn"});
  }
  run->drawing = std::move(*drawing);
  if (const auto u = run->summary.find("units"); u != run->summary.end() && u->is_string()) {
    run->units = u->get<std::string>();
  }
  return true;
}

// Checks linkages.csv's columns and ids (each once).
Expected<bool> ReadLinkages(const MechanismDrawing& mechanism, RunDirectory* run) {
  run->linkages_path = PathIn(run->dir, "linkages.csv");
  Expected<CsvTable> table = ReadCsvFile(run->linkages_path);
  if (!table) return Fail(table.error());
  run->linkages = std::move(*table);
  const RowReader reader(run->linkages, run->linkages_path);
  ErrorList errors;
  std::vector<std::string> columns = CoordinateColumns(mechanism.stored_joints);
  columns.insert(columns.begin(), "candidate");
  if (!reader.HasColumns(columns, &errors)) return Fail(errors);
  std::map<int, int> seen;
  for (std::size_t r = 0; r < run->linkages.rows.size(); ++r) {
    const std::optional<int> id = reader.Index(r, "candidate", &errors);
    if (id && ++seen[*id] == 2) {
      errors.push_back({run->linkages_path, reader.Line(r), 0, "candidate",
                        "candidate " + std::to_string(*id) + " is listed twice"});
    }
  }
  if (!errors.empty()) return Fail(errors);
  return true;
}

Expected<RunConfigurations> ReadConfigurations(const std::string& path,
                                               const MechanismDrawing& mechanism) {
  Expected<CsvTable> table = ReadCsvFile(path);
  if (!table) return Fail(table.error());
  const RowReader reader(*table, path);
  ErrorList errors;
  std::vector<std::string> columns = CoordinateColumns(mechanism.configuration_joints);
  columns.insert(columns.begin(), {"candidate", "task"});
  if (!reader.HasColumns(columns, &errors)) return Fail(errors);
  RunConfigurations result;
  result.path = path;
  std::vector<std::string> names = mechanism.configuration_joints;
  for (const std::string& name : CoordinateColumns(mechanism.optional_configuration_joints)) {
    result.has_optional = result.has_optional && table->Column(name) >= 0;
  }
  if (result.has_optional) {
    names.insert(names.end(), mechanism.optional_configuration_joints.begin(),
                 mechanism.optional_configuration_joints.end());
  }
  for (std::size_t r = 0; r < table->rows.size(); ++r) {
    const std::optional<int> candidate = reader.Index(r, "candidate", &errors);
    const std::optional<int> task = reader.Index(r, "task", &errors);
    std::optional<std::vector<Eigen::Vector2d>> joints = reader.Joints(r, names, &errors);
    if (!candidate || !task || !joints) continue;
    if (!result.joints[*candidate].emplace(*task, std::move(*joints)).second) {
      errors.push_back({path, reader.Line(r), 0, "task",
                        "candidate " + std::to_string(*candidate) + " has task " +
                            std::to_string(*task) + " twice"});
    }
  }
  if (!errors.empty()) return Fail(errors);
  return result;
}

std::string DirectoryName(const std::string& dir) {
  std::error_code ec;
  fs::path absolute = fs::weakly_canonical(fs::absolute(dir, ec), ec);
  if (absolute.filename().empty()) absolute = absolute.parent_path();
  return ec ? dir : absolute.filename().string();
}

}  // namespace

int RunDirectory::NumTasks() const {
  return static_cast<int>(task_points.empty() ? task_poses.size() : task_points.size());
}

Expected<RunDirectory> ReadRunDirectory(const std::string& dir, const DrawingLookup& drawings) {
  RunDirectory run;
  run.dir = dir;
  run.name = DirectoryName(dir);
  if (Expected<bool> ok = ReadSummary(&run, drawings); !ok) return Fail(ok.error());
  const MechanismDrawing& mechanism = run.drawing;
  if (Expected<bool> ok = mechanism.read_tasks(PathIn(dir, "tasks.yaml"), &run); !ok) {
    return Fail(ok.error());
  }
  if (Expected<bool> ok = ReadLinkages(mechanism, &run); !ok) return Fail(ok.error());
  const std::string configurations_path = PathIn(dir, "configurations.csv");
  std::error_code ec;
  if (fs::exists(configurations_path, ec)) {
    Expected<RunConfigurations> configurations = ReadConfigurations(configurations_path, mechanism);
    if (!configurations) return Fail(configurations.error());
    run.configurations = std::move(*configurations);
  }
  return run;
}

Expected<std::vector<CandidateRow>> SelectCandidates(const RunDirectory& run,
                                                     const std::vector<int>& wanted, int top) {
  const CsvTable& table = run.linkages;
  if (table.rows.empty()) return Fail(Error{run.linkages_path, 0, 0, "", "lists no candidates"});
  const RowReader reader(table, run.linkages_path);
  std::map<int, std::size_t> row_of;
  for (std::size_t r = 0; r < table.rows.size(); ++r) {
    row_of.emplace(*ParseIndex(reader.Cell(r, "candidate")), r);
  }
  std::vector<std::size_t> rows;
  for (int id : wanted) {
    const auto found = row_of.find(id);
    if (found == row_of.end()) {
      return Fail(Error{run.linkages_path, 0, 0, "candidate",
                        "no candidate " + std::to_string(id) + " (the file lists " +
                            std::to_string(row_of.size()) + " candidates, ids " +
                            std::to_string(row_of.begin()->first) + " to " +
                            std::to_string(row_of.rbegin()->first) + ")"});
    }
    rows.push_back(found->second);
  }
  for (std::size_t r = 0; wanted.empty() && r < table.rows.size() && static_cast<int>(r) < top;
       ++r) {
    rows.push_back(r);
  }
  const MechanismDrawing& mechanism = run.drawing;
  const int class_column = table.Column("cognate_class");
  ErrorList errors;
  std::vector<CandidateRow> candidates;
  for (std::size_t r : rows) {
    CandidateRow candidate;
    candidate.id = *ParseIndex(reader.Cell(r, "candidate"));
    candidate.row = r;
    if (class_column >= 0) candidate.cognate_class = table.rows[r][class_column];
    std::optional<std::vector<Eigen::Vector2d>> joints =
        reader.Joints(r, mechanism.stored_joints, &errors);
    if (joints) candidate.joints = std::move(*joints);
    candidates.push_back(std::move(candidate));
  }
  if (!errors.empty()) return Fail(errors);
  return candidates;
}

Expected<std::vector<std::vector<Eigen::Vector2d>>> ConfigurationsOf(
    const RunConfigurations& configurations, int candidate, int tasks) {
  const auto found = configurations.joints.find(candidate);
  if (found == configurations.joints.end()) {
    return Fail(Error{configurations.path, 0, 0, "candidate",
                      "has no rows for candidate " + std::to_string(candidate)});
  }
  std::vector<std::vector<Eigen::Vector2d>> result;
  for (int t = 0; t < tasks; ++t) {
    const auto row = found->second.find(t);
    if (row == found->second.end()) {
      return Fail(Error{configurations.path, 0, 0, "task",
                        "candidate " + std::to_string(candidate) + " has no row for task " +
                            std::to_string(t) + " (tasks are numbered 0 to " +
                            std::to_string(tasks - 1) + " in the order of tasks.yaml)"});
    }
    result.push_back(row->second);
  }
  if (static_cast<int>(found->second.size()) != tasks) {
    return Fail(Error{configurations.path, 0, 0, "task",
                      "candidate " + std::to_string(candidate) + " has rows for tasks beyond " +
                          std::to_string(tasks - 1) + ", but tasks.yaml has " +
                          std::to_string(tasks) + " tasks"});
  }
  return result;
}

}  // namespace synth
