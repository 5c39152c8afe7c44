// synth watt1 TASKS.yaml: every Watt I six-bar whose end-effector link passes through the task
// poses (6 poses with both ground pivots given, 7 with one, 8 with none).
#include "src/analysis/linkage_analysis.h"
#include "src/analysis/motion.h"
#include "src/cli/commands.h"
#include "src/cli/mechanism_run.h"
#include "src/cli/run_support.h"
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/io/task_file.h"
#include "src/mechanisms/watt1.h"
#include "src/refine/refine.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <string>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

constexpr std::array<const char*, kWatt1NumJoints> kJointLetters = {"A", "B", "C", "D",
                                                                    "E", "F", "G"};

Watt1Variant VariantOf(const Watt1Task& task) {
  // The reader accepts only the square combinations.
  return *Watt1VariantFor(static_cast<int>(task.poses.size()), task.pivot_a.has_value(),
                          task.pivot_b.has_value());
}

MechanismSetup SetupFor(const Watt1Task& task, bool with_target) {
  const Watt1Variant variant = VariantOf(task);
  Watt1Problem problem = BuildWatt1Problem(variant);
  MechanismSetup setup;
  setup.command = "watt1";
  setup.system = std::move(problem.system);
  setup.symmetries = std::move(problem.symmetries);
  if (with_target) {
    std::vector<Eigen::Vector2d> pivots;
    if (task.pivot_a) pivots.push_back(*task.pivot_a);
    if (task.pivot_b) pivots.push_back(*task.pivot_b);
    setup.target = Watt1Parameters(variant, task.poses, pivots);
  }
  setup.make_start_pair = [variant](RandomStream& rng) { return MakeWatt1StartPair(variant, rng); };
  return setup;
}

// One real six-bar after refinement and analysis.
struct Watt1Candidate {
  int cognate_class = 0;
  Watt1RefineResult refined;
  GrashofType grashof = GrashofType::kInvalid;  // of the four-bar loop A-C-D-B
  TransmissionAngleRange transmission;          // of that loop, at D
  FourBarDefects defects;                       // of that loop, driven through F's task points
  double task_error = 0;                        // largest loop-closure residual over the poses
};

double Degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

// linkages.csv (one row per real, non-degenerate solution: the Ω-cognates of a six-bar, which
// are distinct six-bars, share a cognate_class) and configurations.csv.
MechanismFinish FinishFor(const Watt1Task& task) {
  return [task](const std::string& dir, const MonodromySolver& solver, nlohmann::json& summary) {
    const Watt1Variant variant = VariantOf(task);
    const bool report_cognate_b = variant == Watt1Variant::kSixPosesPivotsAB;
    const Watt1Frame frame = Watt1FrameOf(task.poses);
    const FixedPivots fixed{.A = task.pivot_a.has_value(), .B = task.pivot_b.has_value()};
    const SolutionSet& set = solver.solutions();
    const VectorXc& p = solver.base_parameters();
    std::int64_t real_solutions = 0;
    std::map<std::string, int> degenerate, discarded;
    std::vector<Watt1Candidate> kept;
    for (int c = 0; c < set.num_classes(); ++c) {
      for (int point : set.class_points(c)) {
        const VectorXc& x = set.point(point);
        const std::optional<Watt1Linkage> linkage = DecodeRealWatt1(variant, x, p, frame);
        if (!linkage) continue;
        ++real_solutions;
        const Watt1Degeneracy why = ClassifyWatt1Degeneracy(variant, x, p);
        if (why != Watt1Degeneracy::kNone) {
          ++degenerate[std::string(ToString(why))];
          continue;
        }
        Watt1Candidate candidate;
        candidate.cognate_class = c;
        candidate.refined =
            RefineWatt1(linkage->joints, task.poses, fixed, linkage->rotation_angles);
        if (!candidate.refined.summary.converged()) {
          ++discarded["not_refined"];
          continue;
        }
        const auto& j = candidate.refined.joints;
        const MadeUpFourBar loop{j[kJointA], j[kJointB], j[kJointC], j[kJointD], j[kJointF]};
        candidate.grashof = ClassifyGrashof(loop);
        if (candidate.grashof == GrashofType::kInvalid) {
          ++discarded["flat"];
          continue;
        }
        candidate.transmission = FindTransmissionAngleRange(loop);
        std::vector<Eigen::Vector2d> f_points;
        for (const auto& at :
             Watt1JointsAtRotations(candidate.refined.joints, candidate.refined.rotations))
          f_points.push_back(at[kJointF]);
        candidate.defects = FindFourBarDefects(loop, f_points);
        candidate.task_error = candidate.refined.summary.max_residual;
        kept.push_back(std::move(candidate));
      }
    }
    // Ranking (docs/outputs.md): defect-free four-bar loops first, then by the larger
    // transmission margin min(μ_min, 180° − μ_max).
    auto defect_free = [](const Watt1Candidate& c) {
      return !c.defects.circuit && !c.defects.branch && !c.defects.order;
    };
    auto margin = [](const Watt1Candidate& c) {
      return std::min(Degrees(c.transmission.min_angle), 180.0 - Degrees(c.transmission.max_angle));
    };
    std::stable_sort(kept.begin(), kept.end(),
                     [&](const Watt1Candidate& a, const Watt1Candidate& b) {
                       if (defect_free(a) != defect_free(b)) return defect_free(a);
                       return margin(a) > margin(b);
                     });

    CsvTable table, configurations;
    table.header = {"candidate", "cognate_class"};
    configurations.header = {"candidate", "task"};
    for (const char* joint : kJointLetters) {
      for (CsvTable* t : {&table, &configurations}) {
        t->header.push_back(std::string(joint) + "_x");
        t->header.push_back(std::string(joint) + "_y");
      }
    }
    for (const char* name : kWatt1LengthNames) table.header.emplace_back(name);
    for (const char* name :
         {"grashof_ACDB", "circuit_defect", "branch_defect", "order_defect", "transmission_min_deg",
          "transmission_max_deg", "task_error", "refine_status", "refine_residual"}) {
      table.header.emplace_back(name);
    }
    if (report_cognate_b) {
      table.header.emplace_back("cognate_B_x");
      table.header.emplace_back("cognate_B_y");
    }
    int num_defect_free = 0;
    auto flag = [](bool value) { return std::string(value ? "true" : "false"); };
    for (std::size_t k = 0; k < kept.size(); ++k) {
      const Watt1Candidate& c = kept[k];
      num_defect_free += defect_free(c) ? 1 : 0;
      std::vector<std::string> row = {std::to_string(k), std::to_string(c.cognate_class)};
      for (const Eigen::Vector2d& joint : c.refined.joints) {
        row.push_back(FormatNumber(joint.x()));
        row.push_back(FormatNumber(joint.y()));
      }
      for (double length : MakeWatt1Linkage(c.refined.joints).lengths) {
        row.push_back(FormatNumber(length));
      }
      row.insert(row.end(),
                 {std::string(ToString(c.grashof)), flag(c.defects.circuit), flag(c.defects.branch),
                  flag(c.defects.order), FormatNumber(Degrees(c.transmission.min_angle)),
                  FormatNumber(Degrees(c.transmission.max_angle)), FormatNumber(c.task_error),
                  c.refined.summary.termination, FormatNumber(c.refined.summary.max_residual)});
      if (report_cognate_b) {
        const auto cognate = Watt1Cognate(c.refined.joints);
        row.push_back(cognate ? FormatNumber((*cognate)[kJointB].x()) : "");
        row.push_back(cognate ? FormatNumber((*cognate)[kJointB].y()) : "");
      }
      table.rows.push_back(std::move(row));
      const auto poses = Watt1JointsAtRotations(c.refined.joints, c.refined.rotations);
      for (std::size_t t = 0; t < poses.size(); ++t) {
        std::vector<std::string> line = {std::to_string(k), std::to_string(t)};
        for (const Eigen::Vector2d& joint : poses[t]) {
          line.push_back(FormatNumber(joint.x()));
          line.push_back(FormatNumber(joint.y()));
        }
        configurations.rows.push_back(std::move(line));
      }
    }
    WriteOutput(dir, "linkages.csv", FormatCsv(table));
    WriteOutput(dir, "configurations.csv", FormatCsv(configurations));
    summary["variant"] = std::string(ToString(variant));
    summary["units"] = task.units.empty() ? nlohmann::json(nullptr) : nlohmann::json(task.units);
    summary["angles"] = task.angles_in_degrees ? "deg" : "rad";
    summary["real_solutions"] = real_solutions;
    summary["linkages"] = static_cast<int>(kept.size());
    summary["defect_free"] = num_defect_free;
    summary["degenerate"] = degenerate;
    summary["discarded"] = discarded;
    return std::to_string(real_solutions) + " real solutions, " + std::to_string(kept.size()) +
           " six-bars (" + std::to_string(num_defect_free) + " with a defect-free four-bar loop)";
  };
}

struct Watt1Args {
  MechanismCommandArgs run;
};

int RunWatt1(Watt1Args& args) {
  Expected<std::string> text = ReadTextFile(args.run.task_path);
  if (!text) {
    PrintErrors(text.error());
    return kExitBadInput;
  }
  Expected<Watt1Task> task = ParseWatt1Task(*text, args.run.task_path);
  if (!task) {
    PrintErrors(task.error());
    return kExitBadInput;
  }
  args.run.task_text = *text;
  return RunMechanism(args.run, SetupFor(*task, true), FinishFor(*task));
}

}  // namespace

int ResumeWatt1(const std::string& dir, const MonodromyFlags& flags, const CertifyFlags& certify) {
  Expected<Watt1Task> task = ReadWatt1Task((fs::path(dir) / "tasks.yaml").string());
  if (!task) {
    PrintErrors(task.error());
    return kExitBadInput;
  }
  return ResumeMechanism(dir, flags, certify, SetupFor(*task, false), FinishFor(*task));
}

Command RegisterWatt1(CLI::App& app) {
  auto args = std::make_shared<Watt1Args>();
  CLI::App* sub = app.add_subcommand(
      "watt1", "Every Watt I six-bar whose end-effector link passes through the task poses");
  sub->add_option("TASKS.yaml", args->run.task_path, "Task file (mechanism: watt1)")->required();
  sub->add_option("--out", args->run.out, "Output directory (default synth-out/<input name>)")
      ->check(NonEmptyPathCheck());
  sub->add_flag("--force", args->run.force, "Overwrite an existing output directory");
  args->run.flags.AddTo(*sub);
  args->run.certify.certify = false;
  args->run.certify.AddTo(*sub, /*default_on=*/false);
  AddMechanismOutputFlags(*sub, args->run);
  return [args, sub]() { return sub->parsed() ? RunWatt1(*args) : -1; };
}

}  // namespace synth::cli
