// synth fourbar TASKS.yaml: every four-bar whose coupler curve passes through the task points
// (Alt's nine-point problem, or the 7- and 5-point variants with given ground pivots).
#include "src/cli/commands.h"
#include "src/cli/monodromy_run.h"
#include "src/cli/run_support.h"
#include "src/io/checkpoint.h"
#include "src/io/csv.h"
#include "src/io/file_util.h"
#include "src/io/system_file.h"
#include "src/io/task_file.h"
#include "src/mechanisms/fourbar.h"
#include "src/solver/tracker.h"

#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

struct FourBarArgs {
  std::string task_path;
  std::string out;
  bool force = false;
  MonodromyFlags flags;
  CertifyFlags certify;
};

FourBarVariant VariantOf(const FourBarTask& task) {
  if (task.pivot_a && task.pivot_b) return FourBarVariant::kFivePointPivotsAB;
  if (task.pivot_a) return FourBarVariant::kSevenPointPivotA;
  return FourBarVariant::kNinePoint;
}

std::vector<Eigen::Vector2d> PivotsOf(const FourBarTask& task) {
  std::vector<Eigen::Vector2d> pivots;
  if (task.pivot_a) pivots.push_back(*task.pivot_a);
  if (task.pivot_b) pivots.push_back(*task.pivot_b);
  return pivots;
}

bool SameFourBar(const FourBarLinkage& u, const FourBarLinkage& v, double tolerance) {
  auto close = [tolerance](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - b).norm() <= tolerance * std::max(1.0, a.norm());
  };
  const bool same = close(u.A, v.A) && close(u.C, v.C) && close(u.B, v.B) && close(u.D, v.D);
  const bool swapped = close(u.A, v.B) && close(u.C, v.D) && close(u.B, v.A) && close(u.D, v.C);
  return same || swapped;
}

// linkages.csv and the four-bar part of summary.json.
int FinishFourBar(const std::string& dir, const FourBarTask& task, const FourBarProblem& problem,
                  MonodromySolver& solver, MonodromyRunResult& result,
                  const MonodromyFlags& flags, const CertifyFlags& certify) {
  const CertificationResult certification =
      CertifyIfRequested(solver, flags, certify, dir, result);
  nlohmann::json summary =
      WriteMonodromyOutputs(dir, problem.system, solver, result, flags, &certification);
  const SolutionSet& set = solver.solutions();
  const VectorXc& p = solver.base_parameters();
  CsvTable table;
  table.header = {"candidate", "cognate_class", "A_x", "A_y", "B_x", "B_y", "C_x", "C_y",
                  "D_x", "D_y", "len_AC", "len_BD", "len_CD", "len_CP", "len_DP", "len_AB"};
  std::int64_t real_solutions = 0;
  std::map<std::string, int> degenerate;
  int candidate = 0;
  for (int c = 0; c < set.num_classes(); ++c) {
    std::vector<FourBarLinkage> emitted;
    for (int point : set.class_points(c)) {
      const VectorXc& x = set.point(point);
      std::optional<FourBarLinkage> linkage =
          DecodeRealFourBar(problem.variant, x, p, task.points.front());
      if (!linkage) continue;
      ++real_solutions;
      const FourBarDegeneracy why = ClassifyFourBarDegeneracy(problem.variant, x, p);
      if (why != FourBarDegeneracy::kNone) {
        ++degenerate[std::string(ToString(why))];
        continue;
      }
      bool duplicate = false;
      for (const FourBarLinkage& e : emitted) duplicate = duplicate || SameFourBar(e, *linkage, 1e-7);
      if (duplicate) continue;  // the other labelling of a four-bar already listed
      emitted.push_back(*linkage);
      const FourBarLinkage& l = *linkage;
      table.rows.push_back({std::to_string(candidate++), std::to_string(c), FormatNumber(l.A.x()),
                            FormatNumber(l.A.y()), FormatNumber(l.B.x()), FormatNumber(l.B.y()),
                            FormatNumber(l.C.x()), FormatNumber(l.C.y()), FormatNumber(l.D.x()),
                            FormatNumber(l.D.y()), FormatNumber(l.len_AC), FormatNumber(l.len_BD),
                            FormatNumber(l.len_CD), FormatNumber(l.len_CP), FormatNumber(l.len_DP),
                            FormatNumber(l.len_AB)});
    }
  }
  WriteOutput(dir, "linkages.csv", FormatCsv(table));
  summary["mechanism"] = "fourbar";
  summary["variant"] = std::string(ToString(problem.variant));
  summary["units"] = task.units.empty() ? nlohmann::json(nullptr) : nlohmann::json(task.units);
  summary["real_solutions"] = real_solutions;
  summary["linkages"] = candidate;
  summary["degenerate"] = degenerate;
  summary["tasks"] = "tasks.yaml";
  WriteSummary(dir, summary);
  std::fprintf(stderr, "%s\n%lld real solutions, %d distinct real four-bars; output in %s\n",
               result.summary.BriefReport().c_str(), static_cast<long long>(real_solutions),
               candidate, dir.c_str());
  if (result.summary.termination == MonodromyTermination::kInterrupted) {
    std::fprintf(stderr, "interrupted: continue with  synth resume %s\n", dir.c_str());
  }
  return ExitCodeFor(result.summary, &certification);
}

int RunFourBar(FourBarArgs& args) {
  Expected<std::string> text = ReadTextFile(args.task_path);
  if (!text) {
    PrintErrors(text.error());
    return kExitBadInput;
  }
  Expected<FourBarTask> task = ParseFourBarTask(*text, args.task_path);
  if (!task) {
    PrintErrors(task.error());
    return kExitBadInput;
  }
  MonodromyOptions options = args.flags.ToOptions();
  std::string why;
  if (!options.Validate(&why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return kExitBadInput;
  }
  const FourBarVariant variant = VariantOf(*task);
  const FourBarProblem problem = BuildFourBarProblem(variant);
  const VectorXc target = FourBarParameters(variant, task->points, PivotsOf(*task));
  std::string dir;
  if (!PrepareOutputDirectory(args.task_path, args.out, args.force, &dir)) return kExitBadInput;
  WriteOutput(dir, "tasks.yaml", *text);
  nlohmann::json run = {{"command", "fourbar"},
                        {"flags", args.flags.ToJson()},
                        {"certify", args.certify.ToJson()}};
  WriteOutput(dir, "run.json", run.dump(2) + "\n");
  fs::remove(fs::path(dir) / kCheckpointFile);

  // A start solution at the user's points: a random complex start pair tracked to them.
  const Evaluator evaluator(problem.system);
  Tracker tracker(evaluator);
  RandomStream rng(args.flags.seed, 11);
  std::optional<VectorXc> start;
  for (int attempt = 0; attempt < 20 && !start; ++attempt) {
    const StartPair pair = MakeFourBarStartPair(variant, rng);
    const PathResult path = tracker.Track(pair.x, pair.p, target);
    if (path.status == PathStatus::kSuccess && path.condition < 1e10) start = path.x;
  }
  if (!start) {
    std::fprintf(stderr,
                 "%s: no regular solution could be reached at these points (are they in special "
                 "position, e.g. on a line or a circle?)\n",
                 args.task_path.c_str());
    return kExitRuntimeFailure;
  }
  SystemFile stored;
  stored.system = problem.system;
  stored.start_parameters = target;
  stored.start_solutions = {*start};
  stored.symmetries = problem.symmetries;
  WriteOutput(dir, "system.yaml", FormatSystemFile(stored));

  MonodromySolver solver(problem.system, problem.symmetries, options);
  MonodromyRunResult result = RunMonodromy(solver, args.flags, dir, target, {*start}, nullptr);
  return FinishFourBar(dir, *task, problem, solver, result, args.flags, args.certify);
}

}  // namespace

int ResumeFourBar(const std::string& dir, const MonodromyFlags& flags,
                  const CertifyFlags& certify) {
  const std::string task_path = (fs::path(dir) / "tasks.yaml").string();
  Expected<FourBarTask> task = ReadFourBarTask(task_path);
  if (!task) {
    PrintErrors(task.error());
    return kExitBadInput;
  }
  const FourBarProblem problem = BuildFourBarProblem(VariantOf(*task));
  const std::optional<MonodromyState> state = LoadCheckpoint(dir, problem.system, flags.seed);
  if (!state) return kExitBadInput;
  MonodromySolver solver(problem.system, problem.symmetries, flags.ToOptions());
  MonodromyRunResult result = ResumeRun(solver, flags, dir, *state);
  return FinishFourBar(dir, *task, problem, solver, result, flags, certify);
}

Command RegisterFourBar(CLI::App& app) {
  auto args = std::make_shared<FourBarArgs>();
  CLI::App* sub = app.add_subcommand(
      "fourbar", "Every four-bar whose coupler curve passes through the task points");
  sub->add_option("TASKS.yaml", args->task_path, "Task file (mechanism: fourbar)")->required();
  sub->add_option("--out", args->out, "Output directory (default synth-out/<input name>)");
  sub->add_flag("--force", args->force, "Overwrite an existing output directory");
  args->flags.AddTo(*sub);
  args->certify.certify = true;
  args->certify.AddTo(*sub, /*default_on=*/true);
  return [args, sub]() { return sub->parsed() ? RunFourBar(*args) : -1; };
}

}  // namespace synth::cli
