// synth solve SYSTEM.yaml: monodromy from a start pair (given, or built automatically for
// systems affine in the parameters), with live estimates, checkpoints and resume.
#include "src/cli/commands.h"
#include "src/cli/monodromy_run.h"
#include "src/cli/run_support.h"
#include "src/cli/target_run.h"
#include "src/io/checkpoint.h"
#include "src/io/file_util.h"
#include "src/io/system_file.h"
#include "src/solver/evaluator.h"
#include "src/solver/start_pair.h"
#include "src/solver/tracker.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

namespace synth::cli {
namespace {

struct SolveArgs {
  std::string system_path;
  std::string out;
  bool force = false;
  MonodromyFlags flags;
  CertifyFlags certify;
};

// Every declared symmetry must map solutions to solutions: checked on each start solution, so
// that a wrong map is refused (naming its line) before it fills the set with non-solutions.
bool CheckSymmetries(const SystemFile& file, const VectorXc& base,
                     const std::vector<VectorXc>& starts) {
  if (file.symmetries.empty()) return true;
  const Evaluator evaluator(file.system);
  Tracker tracker(evaluator);
  const ExpressionPool& pool = *file.system.pool;
  for (std::size_t s = 0; s < starts.size(); ++s) {
    // A start that is no solution is refused elsewhere; it tells nothing about the maps.
    if (!(NewtonUpdateAt(tracker, starts[s], base) <= kMaxSolutionUpdate)) continue;
    for (std::size_t k = 0; k < file.symmetries.size(); ++k) {
      VectorXc image(starts[s].size());
      for (Eigen::Index i = 0; i < image.size(); ++i) {
        image[i] = pool.Evaluate(file.symmetries[k].images[static_cast<std::size_t>(i)],
                                 {starts[s].data(), static_cast<std::size_t>(starts[s].size())},
                                 {base.data(), static_cast<std::size_t>(base.size())});
      }
      const double update = NewtonUpdateAt(tracker, image, base);
      if (!(update <= kMaxSolutionUpdate)) {
        const int line = k < file.symmetry_lines.size() ? file.symmetry_lines[k] : 0;
        std::fprintf(stderr,
                     "%s:%d: symmetries[%zu]: maps start solution %zu to a point that is not a "
                     "solution (relative Newton update %.3g); a symmetry must map every "
                     "solution to a solution\n",
                     file.path.c_str(), line, k, s + 1, update);
        return false;
      }
    }
  }
  return true;
}

// Finishes a run (fresh or resumed): outputs, the target homotopy when the system file has
// target_parameters, summary, message, exit code. `started` is when this command began.
int FinishSolve(const std::string& dir, const SystemFile& file, MonodromySolver& solver,
                MonodromyRunResult& result, const MonodromyFlags& flags,
                const CertifyFlags& certify, std::chrono::steady_clock::time_point started) {
  const CertificationResult certification = CertifyIfRequested(solver, flags, certify, dir, result);
  nlohmann::json summary =
      WriteMonodromyOutputs(dir, file.system, solver, result, flags, &certification);
  summary["system"] = "system.yaml";
  const MonodromyTermination termination = result.summary.termination;
  bool target_failed = false;
  if (file.target_parameters && termination != MonodromyTermination::kInterrupted &&
      termination != MonodromyTermination::kFailed) {
    // Coefficient-parameter continuation: the (complete) set at the generic base point
    // tracked to the user's parameters.
    const SolutionSet& set = solver.solutions();
    std::vector<VectorXc> starts;
    starts.reserve(static_cast<std::size_t>(set.num_points()));
    for (int i = 0; i < set.num_points(); ++i) starts.push_back(set.point(i));
    const TargetRun target = RunTargetHomotopy(dir, file.system, starts, solver.base_parameters(),
                                               *file.target_parameters, flags.threads);
    summary["target"] = target.summary;
    target_failed = target.all_failed;
  }
  summary["total_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  WriteSummary(dir, summary);
  std::fprintf(stderr, "%s\noutput in %s\n", result.summary.BriefReport().c_str(), dir.c_str());
  if (termination == MonodromyTermination::kInterrupted) {
    std::fprintf(stderr, "interrupted: continue with  synth resume %s\n", dir.c_str());
  }
  const int code = ExitCodeFor(result.summary, &certification);
  // Ctrl-C during the target homotopy leaves its remaining paths failed: not a result.
  if (code == kExitOk && InterruptFlag().load()) return kExitInterrupted;
  if (code == kExitOk && target_failed) return kExitRuntimeFailure;
  return code;
}

// The checks of a system file that monodromy needs before it starts; false after printing
// what is wrong.
bool CheckSolveInput(const SolveArgs& args, const SystemFile& file) {
  const PolynomialSystem& system = file.system;
  if (file.target_parameters) {
    ErrorList errors;
    CheckFiniteParameters(args.system_path, "target_parameters", system.parameters,
                          *file.target_parameters, &errors);
    if (!errors.empty()) {
      PrintErrors(errors);
      return false;
    }
  }
  if (system.num_parameters() == 0) {
    std::fprintf(stderr, "%s: parameters: monodromy needs at least one parameter\n",
                 args.system_path.c_str());
    return false;
  }
  return CheckCertifyFlags(args.certify, system, args.flags);
}

// The start pair: the file's, or one built for a system affine in its parameters.
bool ChooseStart(const SolveArgs& args, const SystemFile& file, VectorXc* base,
                 std::vector<VectorXc>* starts) {
  if (file.start_parameters && !file.start_solutions.empty()) {
    *base = *file.start_parameters;
    *starts = file.start_solutions;
    return true;
  }
  if (file.start_parameters || !file.start_solutions.empty()) {
    std::fprintf(stderr,
                 "%s: give both start_parameters and start_solutions, or neither (synth then "
                 "builds a start pair for systems affine in the parameters)\n",
                 args.system_path.c_str());
    return false;
  }
  const Evaluator evaluator(file.system);
  RandomStream rng(args.flags.seed, 7);
  StartPair pair;
  std::string why;
  if (!MakeAffineStartPair(file.system, evaluator, rng, &pair, &why)) {
    std::fprintf(stderr, "%s: %s\n", args.system_path.c_str(), why.c_str());
    return false;
  }
  *base = pair.p;
  *starts = {pair.x};
  return true;
}

// system.yaml (with the start pair) and run.json: what resume rereads. Without them the run
// could not be resumed, so it is not started.
bool WriteRunDescription(const std::string& dir, const SolveArgs& args, SystemFile stored,
                         const VectorXc& base, const std::vector<VectorXc>& starts) {
  stored.start_parameters = base;
  stored.start_solutions = starts;
  const nlohmann::json run = {
      {"command", "solve"}, {"flags", args.flags.ToJson()}, {"certify", args.certify.ToJson()}};
  if (!WriteOutput(dir, "system.yaml", FormatSystemFile(stored)) ||
      !WriteOutput(dir, "run.json", run.dump(2) + "\n")) {
    return false;
  }
  std::filesystem::remove(std::filesystem::path(dir) / kCheckpointFile);
  return true;
}

int RunSolve(SolveArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  Expected<SystemFile> file = ReadSystemFile(args.system_path);
  if (!file) {
    PrintErrors(file.error());
    return kExitBadInput;
  }
  std::string why;
  MonodromyOptions options = args.flags.ToOptions();
  if (!options.Validate(&why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return kExitBadInput;
  }
  if (!CheckSolveInput(args, *file)) return kExitBadInput;
  std::unique_ptr<Cluster> cluster;
  if (int code = 0; !JoinClusterIfRequested(args.flags, file->system, &cluster, &code)) {
    return code;
  }
  VectorXc base;
  std::vector<VectorXc> starts;
  if (!ChooseStart(args, *file, &base, &starts)) return kExitBadInput;
  if (!CheckSymmetries(*file, base, starts)) return kExitBadInput;
  MonodromySolver solver(file->system, file->symmetries, options);
  if (!CheckLinearSolver(solver)) return kExitBadInput;
  std::string dir;
  if (!PrepareOutputDirectory(args.system_path, args.out, args.force, &dir)) return kExitBadInput;
  if (!WriteRunDescription(dir, args, *file, base, starts)) return kExitRuntimeFailure;
  AttachCluster(cluster, solver);
  MonodromyRunResult result = RunMonodromy(solver, args.flags, dir, base, starts, nullptr);
  return FinishSolve(dir, *file, solver, result, args.flags, args.certify, started);
}

struct ResumeArgs {
  std::string directory;
  int threads = -1;
  bool quiet = false;
  double time_limit = 0;
  bool mpi = false;
};

int RunResume(const ResumeArgs& args) {
  const auto started = std::chrono::steady_clock::now();
  namespace fs = std::filesystem;
  const std::string dir = args.directory;
  const std::string run_path = (fs::path(dir) / "run.json").string();
  Expected<std::string> run_text = ReadTextFile(run_path);
  if (!run_text) {
    PrintErrors(run_text.error());
    return kExitBadInput;
  }
  nlohmann::json run = nlohmann::json::parse(*run_text, nullptr, false);
  if (run.is_discarded() || !run.contains("command") || !run.contains("flags")) {
    std::fprintf(stderr, "%s: not a synth run description\n", run_path.c_str());
    return kExitBadInput;
  }
  if (run["command"].is_string() && IsMechanismRun(run["command"].get<std::string>())) {
    MonodromyFlags flags = MonodromyFlags::FromJson(run["flags"]);
    if (args.threads >= 0) flags.threads = args.threads;
    flags.quiet = args.quiet;
    flags.time_limit = args.time_limit;
    flags.mpi = args.mpi;
    return ResumeMechanismRun(dir, run, flags);
  }
  if (run["command"] != "solve") {
    std::fprintf(stderr, "%s: resume of '%s' runs is not supported by this build\n",
                 run_path.c_str(), run["command"].get<std::string>().c_str());
    return kExitBadInput;
  }
  MonodromyFlags flags = MonodromyFlags::FromJson(run["flags"]);
  if (args.threads >= 0) flags.threads = args.threads;
  flags.quiet = args.quiet;
  flags.time_limit = args.time_limit;
  Expected<SystemFile> file = ReadSystemFile((fs::path(dir) / "system.yaml").string());
  if (!file) {
    PrintErrors(file.error());
    return kExitBadInput;
  }
  flags.mpi = args.mpi;
  std::unique_ptr<Cluster> cluster;
  if (int code = 0; !JoinClusterIfRequested(flags, file->system, &cluster, &code)) return code;
  const std::optional<MonodromyState> state = LoadCheckpoint(dir, file->system, flags.seed);
  if (!state) return kExitBadInput;
  MonodromySolver solver(file->system, file->symmetries, flags.ToOptions());
  if (!CheckLinearSolver(solver)) return kExitBadInput;
  AttachCluster(cluster, solver);
  MonodromyRunResult result = ResumeRun(solver, flags, dir, *state);
  const CertifyFlags certify =
      CertifyFlags::FromJson(run.value("certify", nlohmann::json::object()), false);
  return FinishSolve(dir, *file, solver, result, flags, certify, started);
}

}  // namespace

Command RegisterSolve(CLI::App& app) {
  auto args = std::make_shared<SolveArgs>();
  CLI::App* sub =
      app.add_subcommand("solve", "Find all solutions of a parameterized system by monodromy");
  sub->add_option("SYSTEM.yaml", args->system_path, "System file")->required();
  sub->add_option("--out", args->out, "Output directory (default synth-out/<input name>)")
      ->check(NonEmptyPathCheck());
  sub->add_flag("--force", args->force, "Overwrite an existing output directory");
  args->flags.AddTo(*sub);
  args->certify.AddTo(*sub, /*default_on=*/false);
  return [args, sub]() { return sub->parsed() ? RunSolve(*args) : -1; };
}

Command RegisterResume(CLI::App& app) {
  auto args = std::make_shared<ResumeArgs>();
  CLI::App* sub = app.add_subcommand("resume", "Continue an interrupted or killed run");
  sub->add_option("DIR", args->directory, "Output directory of the run")->required();
  sub->add_option("--threads", args->threads, "Worker threads (default: as the run was started)")
      ->check(ThreadCountCheck());
  sub->add_flag("--quiet", args->quiet, "No progress output");
  AddMpiFlag(*sub, &args->mpi);
  sub->add_option("--time-limit", args->time_limit,
                  "Stop once the run's total wall time (all sessions) reaches SEC; the original "
                  "limit is not carried over (0 = none)")
      ->check(SecondsCheck());
  return [args, sub]() { return sub->parsed() ? RunResume(*args) : -1; };
}

}  // namespace synth::cli
