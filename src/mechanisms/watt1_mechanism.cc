// The Watt I six-bar motion generator of `synth watt1`: 6 task poses with both ground pivots
// given, 7 with one, 8 with none (src/mechanisms/watt1.h for the equations).
//
// The candidate pipeline: each real, non-degenerate solution is refined on the real equations
// (Ceres) and its four-bar loop A-C-D-B is analysed (Grashof type, transmission angle at D,
// defects with F's task points); rows are ranked as the four-bar's (src/mechanisms/ranking.h)
// and written in an order that does not depend on the order of discovery. The Ω-cognates of a
// six-bar are distinct six-bars and share a cognate_class.
#include "src/analysis/linkage_analysis.h"
#include "src/analysis/motion.h"
#include "src/core/check.h"
#include "src/io/candidate_filter.h"
#include "src/io/csv.h"
#include "src/io/task_file.h"
#include "src/mechanisms/mechanism.h"
#include "src/mechanisms/ranking.h"
#include "src/mechanisms/watt1.h"
#include "src/refine/refine.h"
#include "src/report/candidate_drawing.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

namespace synth {
namespace {

constexpr std::array<const char*, kWatt1NumJoints> kJointLetters = {"A", "B", "C", "D",
                                                                    "E", "F", "G"};

struct Watt1TaskData final : MechanismTask {
  Watt1Task task;
};

Watt1Variant VariantOf(const Watt1Task& task) {
  // The reader accepts only the square combinations.
  return *Watt1VariantFor(static_cast<int>(task.poses.size()), task.pivot_a.has_value(),
                          task.pivot_b.has_value());
}

// One real six-bar after refinement and analysis.
struct Watt1Candidate {
  int cognate_class = 0;
  Watt1RefineResult refined;
  GrashofType grashof = GrashofType::kInvalid;  // of the four-bar loop A-C-D-B
  TransmissionAngleRange transmission;          // of that loop, at D
  FourBarDefects defects;                       // of that loop, driven through F's task points
  double task_error = 0;                        // largest loop-closure residual over the poses
  std::string certified;  // linkages.csv's `certified` (CandidateOptions::CertifiedColumn)
  double footprint = 0;   // FootprintOf the motion over the tasks' crank range

  bool defect_free() const { return !defects.circuit && !defects.branch && !defects.order; }
  double longest_link() const {
    double longest = 0;
    for (double length : MakeWatt1Linkage(refined.joints).lengths) {
      longest = std::max(longest, length);
    }
    return longest;
  }
  RankingKey Key(double task_span) const {
    RankingKey key;
    key.defect_free = defect_free();
    key.transmission_margin_deg = TransmissionMarginDeg(transmission);
    key.longest_link = longest_link();
    key.task_span = task_span;
    for (const Eigen::Vector2d& joint : refined.joints) {
      key.coordinates.push_back(joint.x());
      key.coordinates.push_back(joint.y());
    }
    return key;
  }
};

// The joints at every pose (world frame) from the joints at pose 1 and the link rotations.
std::vector<std::array<Eigen::Vector2d, kWatt1NumJoints>> JointsAtPoses(
    const Watt1RefineResult& r) {
  return Watt1JointsAtRotations(r.joints, r.rotations);
}

struct Watt1Counts {
  std::int64_t real_solutions = 0;
  std::map<std::string, int> degenerate, discarded;
};

// The candidate of solution x, if it is one; counts why not.
std::optional<Watt1Candidate> ConsiderWatt1(const Watt1Task& task, int c, const VectorXc& x,
                                            const VectorXc& p, Watt1Counts& counts) {
  const Watt1Variant variant = VariantOf(task);
  const std::optional<Watt1Linkage> linkage =
      DecodeRealWatt1(variant, x, p, Watt1FrameOf(task.poses));
  if (!linkage) return std::nullopt;
  ++counts.real_solutions;
  const Watt1Degeneracy why = ClassifyWatt1Degeneracy(variant, x, p);
  if (why != Watt1Degeneracy::kNone) {
    ++counts.degenerate[std::string(ToString(why))];
    return std::nullopt;
  }
  const FixedPivots fixed{.A = task.pivot_a.has_value(), .B = task.pivot_b.has_value()};
  Watt1Candidate candidate;
  candidate.cognate_class = c;
  candidate.refined = RefineWatt1(linkage->joints, task.poses, fixed, linkage->rotation_angles);
  if (!candidate.refined.summary.converged()) {
    ++counts.discarded["not_refined"];
    return std::nullopt;
  }
  const auto& j = candidate.refined.joints;
  const MadeUpFourBar loop{j[kJointA], j[kJointB], j[kJointC], j[kJointD], j[kJointF]};
  candidate.grashof = ClassifyGrashof(loop);
  if (candidate.grashof == GrashofType::kInvalid) {
    ++counts.discarded["flat"];
    return std::nullopt;
  }
  candidate.transmission = FindTransmissionAngleRange(loop);
  std::vector<Eigen::Vector2d> f_points;
  for (const auto& at : JointsAtPoses(candidate.refined)) f_points.push_back(at[kJointF]);
  candidate.defects = FindFourBarDefects(loop, f_points);
  candidate.task_error = candidate.refined.summary.max_residual;
  const LinkageMotion motion = SampleWatt1Motion(JointsAtPoses(candidate.refined), task.poses);
  std::vector<std::vector<Eigen::Vector2d>> frames;
  for (const MotionFrame& frame : motion.circuits.front().frames) frames.push_back(frame.joints);
  candidate.footprint = FootprintOf(frames);
  return candidate;
}

std::string Flag(bool value) { return value ? "true" : "false"; }

std::vector<std::string> LinkageHeader(bool report_cognate_b) {
  std::vector<std::string> header = {"candidate", "cognate_class"};
  for (const char* joint : kJointLetters) {
    header.push_back(std::string(joint) + "_x");
    header.push_back(std::string(joint) + "_y");
  }
  for (const char* name : kWatt1LengthNames) header.emplace_back(name);
  for (const char* name :
       {"longest_link", "size_ratio", "footprint", "grashof_ACDB", "circuit_defect",
        "branch_defect", "order_defect", "transmission_min_deg", "transmission_max_deg",
        "task_error", "refine_status", "refine_residual", "certified"}) {
    header.emplace_back(name);
  }
  if (report_cognate_b) {
    header.emplace_back("cognate_B_x");
    header.emplace_back("cognate_B_y");
  }
  return header;
}

CsvTable LinkagesTable(const std::vector<Watt1Candidate>& kept, const std::vector<int>& classes,
                       bool report_cognate_b, double task_span) {
  CsvTable table;
  table.header = LinkageHeader(report_cognate_b);
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const Watt1Candidate& c = kept[k];
    std::vector<std::string> row = {std::to_string(k), std::to_string(classes[k])};
    for (const Eigen::Vector2d& joint : c.refined.joints) {
      row.push_back(FormatNumber(joint.x()));
      row.push_back(FormatNumber(joint.y()));
    }
    for (double length : MakeWatt1Linkage(c.refined.joints).lengths) {
      row.push_back(FormatNumber(length));
    }
    row.insert(row.end(),
               {FormatNumber(c.longest_link()), FormatNumber(c.longest_link() / task_span),
                FormatNumber(c.footprint), std::string(ToString(c.grashof)),
                Flag(c.defects.circuit), Flag(c.defects.branch), Flag(c.defects.order),
                FormatNumber(Degrees(c.transmission.min_angle)),
                FormatNumber(Degrees(c.transmission.max_angle)), FormatNumber(c.task_error),
                std::string(ToString(c.refined.summary.termination)),
                FormatNumber(c.refined.summary.max_residual), c.certified});
    if (report_cognate_b) {
      const auto cognate = Watt1Cognate(c.refined.joints);
      row.push_back(cognate ? FormatNumber((*cognate)[kJointB].x()) : "");
      row.push_back(cognate ? FormatNumber((*cognate)[kJointB].y()) : "");
    }
    table.rows.push_back(std::move(row));
  }
  return table;
}

CsvTable ConfigurationsTable(const std::vector<Watt1Candidate>& kept) {
  CsvTable configurations;
  configurations.header = {"candidate", "task"};
  for (const char* joint : kJointLetters) {
    configurations.header.push_back(std::string(joint) + "_x");
    configurations.header.push_back(std::string(joint) + "_y");
  }
  for (std::size_t k = 0; k < kept.size(); ++k) {
    const auto poses = JointsAtPoses(kept[k].refined);
    for (std::size_t t = 0; t < poses.size(); ++t) {
      std::vector<std::string> line = {std::to_string(k), std::to_string(t)};
      for (const Eigen::Vector2d& joint : poses[t]) {
        line.push_back(FormatNumber(joint.x()));
        line.push_back(FormatNumber(joint.y()));
      }
      configurations.rows.push_back(std::move(line));
    }
  }
  return configurations;
}

// The task's `filters:` applied to the tables (as --filter); the number of rows removed.
int ApplyTaskFilters(const Watt1Task& task, std::vector<OutputTable>& tables) {
  if (task.filters.empty()) return 0;
  CandidateSelection selection;
  for (const Watt1Task::Filter& f : task.filters) {
    selection.filters.push_back(*ParseRowFilter(f.expression));
  }
  std::vector<CandidateTable> candidate_tables;
  for (OutputTable& t : tables) candidate_tables.push_back({t.file_name, std::move(t.table)});
  Expected<CandidateSelectionResult> selected =
      SelectCandidates(std::move(candidate_tables), selection);
  SYNTH_CHECK(selected.has_value(), "ApplyTaskFilters", "columns were checked by ParseTask");
  tables.clear();
  for (CandidateTable& t : selected->tables) tables.push_back({t.file_name, std::move(t.table)});
  return selected->removed;
}

class Watt1MechanismImpl final : public Mechanism {
 public:
  std::string_view name() const override { return "watt1"; }
  std::string_view description() const override {
    return "Every Watt I six-bar whose end-effector link passes through the task poses";
  }
  std::string_view example_task() const override { return "tasks/watt1-six-poses.yaml"; }
  bool certify_by_default() const override { return true; }

  Expected<std::unique_ptr<const MechanismTask>> ParseTask(std::string_view text,
                                                           const std::string& path) const override {
    Expected<Watt1Task> task = ParseWatt1Task(text, path);
    if (!task) return std::unexpected(task.error());
    const std::vector<std::string> columns =
        LinkageHeader(VariantOf(*task) == Watt1Variant::kSixPosesPivotsAB);
    ErrorList unknown;
    for (std::size_t i = 0; i < task->filters.size(); ++i) {
      const Watt1Task::Filter& f = task->filters[i];
      const std::string column = ParseRowFilter(f.expression)->column;
      if (std::find(columns.begin(), columns.end(), column) == columns.end()) {
        unknown.push_back({path, f.line, f.column, "filters[" + std::to_string(i) + "]",
                           "no column '" + column + "' in linkages.csv"});
      }
    }
    if (!unknown.empty()) return std::unexpected(std::move(unknown));
    auto data = std::make_unique<Watt1TaskData>();
    data->task = std::move(*task);
    return std::unique_ptr<const MechanismTask>(std::move(data));
  }

  MechanismFamily Family(const MechanismTask& generic) const override {
    const Watt1Task& task = TaskOf(generic);
    const Watt1Variant variant = VariantOf(task);
    Watt1Problem problem = BuildWatt1Problem(variant);
    std::vector<Eigen::Vector2d> pivots;
    if (task.pivot_a) pivots.push_back(*task.pivot_a);
    if (task.pivot_b) pivots.push_back(*task.pivot_b);
    return {.system = std::move(problem.system),
            .symmetries = std::move(problem.symmetries),
            .target = Watt1Parameters(variant, task.poses, pivots),
            .make_start_pair = [variant](RandomStream& rng) {
              return MakeWatt1StartPair(variant, rng);
            }};
  }

  std::vector<std::string> LinkageColumns(const MechanismTask& generic) const override {
    return LinkageHeader(VariantOf(TaskOf(generic)) == Watt1Variant::kSixPosesPivotsAB);
  }

  CandidateResult FindCandidates(const MechanismTask& generic, const SolutionSet& set,
                                 const VectorXc& parameters,
                                 const CandidateOptions& options) const override {
    const Watt1Task& task = TaskOf(generic);
    CandidateResult result;
    Watt1Counts counts;
    std::vector<Watt1Candidate> kept;
    for (int c = 0; c < set.num_classes() && !result.interrupted; ++c) {
      for (int point : set.class_points(c)) {
        if (options.interrupt && options.interrupt->load()) {
          result.interrupted = true;
          break;
        }
        std::optional<Watt1Candidate> candidate =
            ConsiderWatt1(task, c, set.point(point), parameters, counts);
        if (candidate) {
          candidate->certified = options.CertifiedColumn({point});
          kept.push_back(std::move(*candidate));
        }
      }
    }
    std::vector<Eigen::Vector2d> origins;
    for (const Pose2& pose : task.poses) origins.push_back(pose.position);
    const double span = std::max(2 * ExtentOf(origins).radius, 1e-300);
    const std::vector<int> classes = RankCanonically(
        kept, [span](const Watt1Candidate& c) { return c.Key(span); },
        [](const Watt1Candidate& c) { return c.cognate_class; });
    const bool report_cognate_b = VariantOf(task) == Watt1Variant::kSixPosesPivotsAB;
    result.tables = {{"linkages.csv", LinkagesTable(kept, classes, report_cognate_b, span)},
                     {"configurations.csv", ConfigurationsTable(kept)}};
    const int filtered = ApplyTaskFilters(task, result.tables);
    const CsvTable& rows = result.tables.front().table;
    int defect_free = 0;
    for (const auto& row : rows.rows) {
      bool any = false;
      for (const char* flag : {"circuit_defect", "branch_defect", "order_defect"}) {
        any = any || row[static_cast<std::size_t>(rows.Column(flag))] == "true";
      }
      defect_free += any ? 0 : 1;
    }
    result.candidates = static_cast<int>(rows.rows.size());
    result.summary = {
        {"variant", std::string(ToString(VariantOf(task)))},
        {"units", task.units.empty() ? nlohmann::json(nullptr) : nlohmann::json(task.units)},
        {"angles", task.angles_in_degrees ? "deg" : "rad"},
        {"real_solutions", counts.real_solutions},
        {"linkages", result.candidates},
        {"defect_free", defect_free},
        {"degenerate", counts.degenerate},
        {"discarded", counts.discarded},
        {"filtered", {{"filters", filtered}}}};
    result.report = std::to_string(counts.real_solutions) + " real solutions, " +
                    std::to_string(result.candidates) + " six-bars (" +
                    std::to_string(defect_free) + " with a defect-free four-bar loop)" +
                    (task.filters.empty() ? "" : ", " + std::to_string(filtered) + " filtered out");
    return result;
  }

  std::optional<MechanismDrawing> Drawing() const override { return Watt1Drawing(); }
  std::optional<ExportPart> Export() const override { return Watt1ExportPart; }

 private:
  static const Watt1Task& TaskOf(const MechanismTask& task) {
    return static_cast<const Watt1TaskData&>(task).task;
  }
};

}  // namespace

const Mechanism& Watt1Mechanism() {
  static const Watt1MechanismImpl mechanism;
  return mechanism;
}

}  // namespace synth
