// synth track SYSTEM.yaml, or synth track --from RUN_DIR --target TARGET.yaml: the
// parameter homotopy from start_parameters (or a run's base point) to target_parameters for
// every start solution, with the endgame classifying each endpoint (src/cli/target_run.h).
#include "src/cli/commands.h"
#include "src/cli/monodromy_run.h"
#include "src/cli/run_support.h"
#include "src/cli/target_run.h"
#include "src/io/run_files.h"
#include "src/io/system_file.h"
#include "src/solver/evaluator.h"
#include "src/solver/tracker.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>

namespace synth::cli {
namespace {

struct TrackArgs {
  std::string system_path;
  std::string from;
  std::string target;
  std::string out;
  bool force = false;
  int threads = 0;
};

// `synth track --from RUN_DIR --target T.yaml`: the run's system, parameters and solutions,
// and the target; false after printing what is wrong.
bool ReadRunTrackInput(const TrackArgs& args, SystemFile* file, ErrorList& errors) {
  namespace fs = std::filesystem;
  const std::string system_path = (fs::path(args.from) / "system.yaml").string();
  const std::string solutions_path = (fs::path(args.from) / "solutions.csv").string();
  const std::string parameters_path = (fs::path(args.from) / "parameters.csv").string();
  for (const std::string& path : {system_path, solutions_path, parameters_path}) {
    if (!fs::is_regular_file(path)) {
      errors.push_back(
          {args.from, 0, 0, "--from", "not a synth run directory: " + path + " is missing"});
    }
  }
  if (!errors.empty()) return false;
  Expected<SystemFile> read = ReadSystemFile(system_path);
  if (!read) return errors = read.error(), false;
  *file = std::move(*read);
  Expected<VectorXc> base = ReadParametersCsv(parameters_path, file->system.parameters);
  if (!base) return errors = base.error(), false;
  Expected<std::vector<VectorXc>> starts =
      ReadPointsCsv(solutions_path, file->system.variables, "class", nullptr);
  if (!starts) return errors = starts.error(), false;
  Expected<VectorXc> target = ReadTargetFile(args.target, file->system.parameters);
  if (!target) return errors = target.error(), false;
  file->start_parameters = *base;
  file->start_solutions = std::move(*starts);
  file->target_parameters = *target;
  CheckFiniteParameters(parameters_path, "start_parameters", file->system.parameters, *base,
                        &errors);
  return true;
}

// `synth track SYSTEM.yaml`: a system file with start_parameters, start_solutions and
// target_parameters; false when it cannot be read.
bool ReadSystemTrackInput(const TrackArgs& args, SystemFile* file, ErrorList& errors) {
  Expected<SystemFile> read = ReadSystemFile(args.system_path);
  if (!read) return errors = read.error(), false;
  *file = std::move(*read);
  for (const auto& [present, key] :
       {std::pair{file->start_parameters.has_value(), "start_parameters"},
        std::pair{file->target_parameters.has_value(), "target_parameters"},
        std::pair{!file->start_solutions.empty(), "start_solutions"}}) {
    if (!present) errors.push_back({args.system_path, 0, 0, key, "required by synth track"});
  }
  if (file->start_parameters) {
    CheckFiniteParameters(args.system_path, "start_parameters", file->system.parameters,
                          *file->start_parameters, &errors);
  }
  return true;
}

// The system, start parameters, start solutions and target of either form of the command;
// false after printing what is wrong.
bool ReadTrackInput(const TrackArgs& args, SystemFile* file, std::string* input_path) {
  const bool from_run = !args.from.empty();
  if (from_run != !args.target.empty()) {
    std::fprintf(stderr, "synth track: give --from RUN_DIR together with --target TARGET.yaml\n");
    return false;
  }
  if (from_run == !args.system_path.empty()) {
    std::fprintf(stderr,
                 from_run ? "synth track: give either SYSTEM.yaml or --from and --target\n"
                          : "synth track: give SYSTEM.yaml, or --from RUN_DIR --target T.yaml\n");
    return false;
  }
  ErrorList errors;
  *input_path = from_run ? args.target : args.system_path;
  const bool read =
      from_run ? ReadRunTrackInput(args, file, errors) : ReadSystemTrackInput(args, file, errors);
  if (read && file->target_parameters) {
    CheckFiniteParameters(*input_path, "target_parameters", file->system.parameters,
                          *file->target_parameters, &errors);
  }
  for (std::size_t i = 0; read && i < file->start_solutions.size(); ++i) {
    if (!file->start_solutions[i].allFinite()) {
      errors.push_back({from_run ? args.from : args.system_path, 0, 0,
                        "start_solutions[" + std::to_string(i) + "]",
                        "expected finite coordinates"});
    }
  }
  if (!errors.empty()) {
    PrintErrors(errors);
    return false;
  }
  return read;
}

// Every start must be a solution at the start parameters (ReadTrackInput checked that all
// values are finite): a path from a non-solution ends nowhere meaningful, so such input is
// refused before any work.
bool CheckStartsAreSolutions(const SystemFile& file) {
  const Evaluator evaluator(file.system);
  Tracker tracker(evaluator);
  for (std::size_t i = 0; i < file.start_solutions.size(); ++i) {
    const VectorXc& x = file.start_solutions[i];
    const double update = NewtonUpdateAt(tracker, x, *file.start_parameters);
    if (!(update <= kMaxSolutionUpdate)) {
      char why[160];
      std::snprintf(why, sizeof why,
                    "not a regular solution at start_parameters (relative Newton update %.3g)",
                    update);
      PrintErrors({{file.path, 0, 0, "start_solutions[" + std::to_string(i) + "]", why}});
      return false;
    }
  }
  return true;
}

int RunTrack(const TrackArgs& args) {
  const auto t0 = std::chrono::steady_clock::now();
  SystemFile file;
  std::string input_path;
  if (!ReadTrackInput(args, &file, &input_path)) return kExitBadInput;
  if (!CheckStartsAreSolutions(file)) return kExitBadInput;
  std::string dir;
  if (!PrepareOutputDirectory(input_path, args.out, args.force, &dir)) return kExitBadInput;
  WriteOutput(dir, "system.yaml", FormatSystemFile(file));

  const PolynomialSystem& system = file.system;
  const TargetRun run = RunTargetHomotopy(dir, system, file.start_solutions, *file.start_parameters,
                                          *file.target_parameters, args.threads);
  // solutions.csv: the regular endpoints, a start set at the target for further commands.
  std::vector<std::int64_t> ids;
  std::vector<VectorXc> ends;
  std::map<std::string, int> others;
  for (std::size_t i = 0; i < run.result.endpoints.size(); ++i) {
    const EndpointResult& e = run.result.endpoints[i];
    if (e.status == EndpointStatus::kRegular) {
      ids.push_back(static_cast<std::int64_t>(i));
      ends.push_back(e.x);
    } else {
      ++others[std::string(ToString(e.status))];
    }
  }
  WriteOutput(dir, "solutions.csv", FormatPointsCsv("path", system.variables, ids, ends));
  WriteOutput(dir, "parameters.csv",
              FormatParametersCsv(system.parameters, *file.target_parameters));
  nlohmann::json summary;
  summary["paths"] = run.result.summary.paths;
  summary["successes"] = ends.size();
  summary["failures"] = others;
  summary["threads"] = run.result.summary.threads;
  summary["target"] = run.summary;
  if (!args.from.empty()) summary["from"] = args.from;
  summary["total_seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteOutput(dir, "summary.json", summary.dump(2) + "\n");
  std::fprintf(stderr, "output in %s\n", dir.c_str());
  if (InterruptFlag().load()) return kExitInterrupted;
  return run.all_failed ? kExitRuntimeFailure : kExitOk;
}

}  // namespace

Command RegisterTrack(CLI::App& app) {
  auto args = std::make_shared<TrackArgs>();
  CLI::App* sub = app.add_subcommand(
      "track", "Track start solutions to target parameters and classify every endpoint");
  sub->add_option("SYSTEM.yaml", args->system_path,
                  "System file with start_parameters, start_solutions and target_parameters");
  sub->add_option("--from", args->from,
                  "Start from the solutions of a synth solve run (its output directory)");
  sub->add_option("--target", args->target,
                  "With --from: a file with target_parameters (a value for every parameter)");
  sub->add_option("--out", args->out, "Output directory (default synth-out/<input name>)")
      ->check(NonEmptyPathCheck());
  sub->add_flag("--force", args->force, "Overwrite an existing output directory");
  sub->add_option("--threads", args->threads, "Worker threads (0 = all cores)")
      ->check(ThreadCountCheck());
  return [args, sub]() { return sub->parsed() ? RunTrack(*args) : -1; };
}

}  // namespace synth::cli
