#include "src/cli/monodromy_run.h"

#include "src/cli/run_support.h"
#include "src/io/checkpoint.h"
#include "src/io/run_files.h"
#include "src/io/svg_plot.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

namespace synth::cli {

void MonodromyFlags::AddTo(CLI::App& app) {
  app.add_option("--seed", seed, "Seed of every random choice (same seed, same result)");
  app.add_option("--threads", threads, "Worker threads (0 = all cores)")->check(CLI::NonNegativeNumber);
  app.add_option("--stale-loops", stale_loops, "Stop after K loops in a row with nothing new")
      ->check(CLI::PositiveNumber);
  app.add_option("--target-count", target_count, "Stop once K solutions (points) are known")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--coverage", coverage,
                 "Stop when known >= F x Schnabel estimate in two loops in a row (0 = off)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--time-limit", time_limit, "Stop after SEC seconds (0 = none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--window", window, "Schnabel rolling window (loops)")->check(CLI::PositiveNumber);
  app.add_flag("--quiet", quiet, "No progress output");
}

nlohmann::json MonodromyFlags::ToJson() const {
  return {{"seed", seed},         {"threads", threads},     {"stale_loops", stale_loops},
          {"target_count", target_count}, {"coverage", coverage}, {"time_limit", time_limit},
          {"window", window}};
}

MonodromyFlags MonodromyFlags::FromJson(const nlohmann::json& json) {
  MonodromyFlags flags;
  flags.seed = json.value("seed", flags.seed);
  flags.threads = json.value("threads", flags.threads);
  flags.stale_loops = json.value("stale_loops", flags.stale_loops);
  flags.target_count = json.value("target_count", flags.target_count);
  flags.coverage = json.value("coverage", flags.coverage);
  flags.time_limit = json.value("time_limit", flags.time_limit);
  flags.window = json.value("window", flags.window);
  return flags;
}

MonodromyOptions MonodromyFlags::ToOptions() const {
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  options.stale_loops = stale_loops;
  options.target_count = target_count;
  options.time_limit_seconds = time_limit;
  return options;
}

std::string CheckpointFingerprint(const PolynomialSystem& system, std::uint64_t seed) {
  return "seed=" + std::to_string(seed) + " variables=" + std::to_string(system.num_variables()) +
         " parameters=" + std::to_string(system.num_parameters());
}

namespace {

std::vector<LoopCounts> Counts(const std::vector<LoopRecord>& loops) {
  std::vector<LoopCounts> counts;
  counts.reserve(loops.size());
  for (const LoopRecord& r : loops) counts.push_back({r.started, r.ended, r.recaptured});
  return counts;
}

}  // namespace

MonodromyRunResult RunMonodromy(MonodromySolver& solver, const MonodromyFlags& flags,
                                const std::string& directory, const VectorXc& base,
                                const std::vector<VectorXc>& starts,
                                const MonodromyState* resume) {
  InstallInterruptHandler();
  const std::string checkpoint_path = (std::filesystem::path(directory) / kCheckpointFile).string();
  ProgressReporter reporter(flags.quiet);
  EstimatorOptions estimator;
  estimator.window = flags.window;
  std::vector<LoopRecord> history = resume ? resume->loops : std::vector<LoopRecord>{};
  int coverage_hits = 0;
  auto last_write = std::chrono::steady_clock::now() - std::chrono::hours(1);
  const std::string print = CheckpointFingerprint(solver.system(), flags.seed);

  MonodromyCallbacks callbacks;
  callbacks.on_progress = [&reporter](const PassProgress& p) { reporter.OnPass(p); };
  callbacks.on_checkpoint = [&](const MonodromyState& state) {
    // Loop ends always write (that is when solutions are added); mid-pass saves are
    // throttled to one every few seconds.
    const bool loop_end = state.pending_loop == 0;
    const auto now = std::chrono::steady_clock::now();
    if (!loop_end && now - last_write < std::chrono::seconds(3)) return;
    last_write = now;
    std::string error;
    if (!WriteCheckpoint(checkpoint_path, state, print, &error)) {
      std::fprintf(stderr, "%s: cannot write checkpoint: %s\n", checkpoint_path.c_str(),
                   error.c_str());
    }
  };
  callbacks.on_loop = [&](const LoopRecord& record, const SolutionSet& set) {
    history.push_back(record);
    const std::vector<LoopCounts> counts = Counts(history);
    const std::vector<LoopEstimates> estimates = EstimateLoops(counts, estimator);
    reporter.OnLoop(record, estimates.back(), set.orbit_size());
    if (flags.coverage > 0) {
      const Estimate& s = estimates.back().schnabel;
      const bool covered =
          s.available && static_cast<double>(record.known_after) >= flags.coverage * s.value;
      coverage_hits = covered ? coverage_hits + 1 : 0;
      if (coverage_hits >= 2) return false;
    }
    return true;
  };

  MonodromyRunResult result;
  if (resume) {
    result.summary = solver.Resume(*resume, callbacks, &InterruptFlag());
  } else {
    result.summary = solver.Solve(base, starts, callbacks, &InterruptFlag());
  }
  reporter.Finish();
  // Final checkpoint, whatever ended the run.
  {
    std::string error;
    MonodromyState state = solver.State();
    state.elapsed_seconds = result.summary.wall_seconds;
    if (result.summary.termination != MonodromyTermination::kFailed &&
        !WriteCheckpoint(checkpoint_path, state, print, &error)) {
      std::fprintf(stderr, "%s: cannot write checkpoint: %s\n", checkpoint_path.c_str(),
                   error.c_str());
    }
  }
  result.estimates = EstimateLoops(Counts(result.summary.loops), estimator);
  return result;
}

nlohmann::json WriteMonodromyOutputs(const std::string& directory, const PolynomialSystem& system,
                                     const MonodromySolver& solver,
                                     const MonodromyRunResult& result,
                                     const MonodromyFlags& flags) {
  const SolutionSet& set = solver.solutions();
  std::vector<std::int64_t> ids;
  std::vector<VectorXc> points;
  ids.reserve(static_cast<std::size_t>(set.num_points()));
  points.reserve(static_cast<std::size_t>(set.num_points()));
  for (int c = 0; c < set.num_classes(); ++c) {
    for (int p : set.class_points(c)) {
      ids.push_back(c);
      points.push_back(set.point(p));
    }
  }
  WriteOutput(directory, "solutions.csv", FormatPointsCsv("class", system.variables, ids, points));
  WriteOutput(directory, "parameters.csv",
              FormatParametersCsv(system.parameters, solver.base_parameters()));
  WriteOutput(directory, "loops.csv", FormatLoopsCsv(result.summary.loops, result.estimates));

  std::vector<std::vector<EstimateSeriesPoint>> panels(3);
  for (std::size_t k = 0; k < result.summary.loops.size(); ++k) {
    const LoopRecord& r = result.summary.loops[k];
    const Estimate* e[3] = {&result.estimates[k].lincoln_petersen, &result.estimates[k].chapman,
                            &result.estimates[k].schnabel};
    for (int panel = 0; panel < 3; ++panel) {
      panels[static_cast<std::size_t>(panel)].push_back(
          {r.loop, static_cast<double>(r.known_after), e[panel]->available, e[panel]->value,
           e[panel]->low, e[panel]->high});
    }
  }
  WriteOutput(directory, "estimates.svg",
              RenderEstimatesSvg({"Lincoln-Petersen", "Chapman",
                                  "Schnabel (window " + std::to_string(flags.window) + ")"},
                                 panels, "Estimated number of solution classes per loop"));

  const MonodromySummary& s = result.summary;
  nlohmann::json summary;
  summary["solutions"] = s.points;
  summary["solution_classes"] = s.classes;
  summary["orbit_size"] = s.orbit_size;
  summary["loops"] = s.loops.size();
  summary["paths_tracked"] = s.paths_tracked;
  summary["path_failures"] = s.path_failures;
  summary["termination"] = std::string(ToString(s.termination));
  summary["seed"] = s.seed;
  summary["threads"] = s.threads;
  summary["wall_seconds"] = s.wall_seconds;
  nlohmann::json estimates = {{"window", flags.window}};
  if (!result.estimates.empty()) {
    const LoopEstimates& last = result.estimates.back();
    estimates["lincoln_petersen"] = EstimateJson(last.lincoln_petersen);
    estimates["chapman"] = EstimateJson(last.chapman);
    estimates["schnabel"] = EstimateJson(last.schnabel);
    summary["estimated_solutions"] =
        last.schnabel.available ? JsonNumber(last.schnabel.value * s.orbit_size) : nullptr;
  } else {
    summary["estimated_solutions"] = nullptr;
  }
  summary["estimates"] = estimates;
  if (!s.message.empty()) summary["message"] = s.message;
  return summary;
}

bool WriteSummary(const std::string& directory, const nlohmann::json& summary) {
  return WriteOutput(directory, "summary.json", summary.dump(2) + "\n");
}

int ExitCodeFor(const MonodromySummary& summary) {
  switch (summary.termination) {
    case MonodromyTermination::kInterrupted: return kExitInterrupted;
    case MonodromyTermination::kFailed: return kExitRuntimeFailure;
    default: return kExitOk;
  }
}

}  // namespace synth::cli
