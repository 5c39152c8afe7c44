#include "src/cli/mechanism_run.h"
#include "src/mechanisms/mechanism.h"
#include "src/report/report.h"

#include "src/cli/draw_command.h"
#include "src/cli/run_support.h"
#include "src/io/file_util.h"
#include "src/io/solution_cache.h"
#include "src/io/system_file.h"
#include "src/solver/evaluator.h"
#include "src/solver/parameter_homotopy.h"
#include "src/solver/tracker.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

namespace synth::cli {
namespace {

namespace fs = std::filesystem;

// Random stream of the cache point p_c (RandomStream(seed, kCachePointStream)).
constexpr std::uint64_t kCachePointStream = 0xcac4e;

// What the run did with the solution cache; reported in summary.json.
struct CacheUse {
  std::string path;  // the shape's cache file; empty when the cache is off or has no directory
  bool disabled = false;
  bool warm_used = false;
  std::int64_t warm_paths = 0;
  std::int64_t warm_failed = 0;
  std::int64_t warm_points = 0;  // points of the set the warm start produced
  std::string warm_message;      // why the warm start was not used
  double warm_seconds = 0;
  bool stored = false;
  std::string store_message;  // why the set was not stored
};

nlohmann::json CachePathJson(const CacheUse& use) {
  return use.path.empty() ? nlohmann::json(nullptr) : nlohmann::json(use.path);
}

nlohmann::json WarmStartJson(const CacheUse& use) {
  nlohmann::json json = {{"cache", CachePathJson(use)},
                         {"used", use.warm_used},
                         {"paths", use.warm_paths},
                         {"failed", use.warm_failed},
                         {"wall_seconds", use.warm_seconds}};
  if (!use.warm_message.empty()) json["message"] = use.warm_message;
  return json;
}

nlohmann::json CacheStoreJson(const CacheUse& use) {
  nlohmann::json json = {{"cache", CachePathJson(use)}, {"written", use.stored}};
  if (!use.store_message.empty()) json["message"] = use.store_message;
  return json;
}

CacheUse CacheFor(const CacheFlags& flags, const MechanismSetup& setup) {
  CacheUse use;
  use.disabled = flags.disabled;
  if (flags.disabled) {
    use.warm_message = "--no-cache";
    use.store_message = "--no-cache";
    return use;
  }
  const std::string directory = SolutionCacheDirectory(flags.directory);
  if (directory.empty()) {
    use.warm_message = use.store_message =
        "no cache directory (neither --cache, XDG_CACHE_HOME nor HOME is set)";
    return use;
  }
  use.path =
      SolutionCachePath(directory, setup.command, SystemIdentity(setup.system, setup.symmetries));
  return use;
}

// Why a cache entry cannot be the start of this problem, or empty when it can.
std::string EntryMismatch(const SolutionCacheEntry& entry, const MechanismSetup& setup) {
  const PolynomialSystem& system = setup.system;
  if (entry.command != setup.command) {
    return "the entry was written by '" + entry.command + "', not '" + setup.command + "'";
  }
  if (entry.identity != SystemIdentity(system, setup.symmetries)) {
    return "the entry belongs to another system (identity " + entry.identity + ")";
  }
  if (entry.parameters.size() != system.num_parameters()) {
    return "the entry has " + std::to_string(entry.parameters.size()) + " parameters, the system " +
           std::to_string(system.num_parameters());
  }
  if (entry.representatives.empty()) return "the entry holds no solutions";
  for (const VectorXc& x : entry.representatives) {
    if (x.size() != system.num_variables()) {
      return "the entry's solutions have " + std::to_string(x.size()) +
             " coordinates, the system " + std::to_string(system.num_variables()) + " variables";
    }
  }
  return {};
}

// The solver's summary after it was handed a warm-started set: a finished run with no loops.
void ReportWarmStart(const ParameterHomotopySummary& h, MonodromySummary& summary) {
  summary.termination = MonodromyTermination::kNotRun;
  summary.message = "warm start from the solution cache (one parameter homotopy)";
  summary.paths_tracked = h.paths + h.retracked + h.detours;
  summary.segments_tracked = summary.paths_tracked;  // one segment each
  summary.path_failures = 0;
  summary.threads = h.threads;
  summary.wall_seconds = h.wall_seconds;
}

// The warm start: the cached set tracked from its point p_c to the task. On success the solver
// holds the set at the task (as if monodromy had found it, with no loops) and `result` says so;
// otherwise use->warm_message says why and the caller runs monodromy.
bool WarmStart(const MechanismSetup& setup, const MonodromyFlags& flags, MonodromySolver& solver,
               MonodromyRunResult& result, CacheUse* use) {
  std::error_code ec;
  if (use->path.empty()) return false;
  if (!fs::exists(use->path, ec)) {
    use->warm_message = "no cache entry";
    return false;
  }
  auto fall_back = [&](const std::string& why) {
    use->warm_message = why;
    std::fprintf(stderr, "warm start from %s not used: %s; solving by monodromy\n",
                 use->path.c_str(), why.c_str());
    return false;
  };
  Expected<SolutionCacheEntry> entry = ReadSolutionCache(use->path);
  if (!entry) return fall_back(ToString(entry.error()));
  if (const std::string why = EntryMismatch(*entry, setup); !why.empty()) return fall_back(why);
  std::fprintf(stderr, "warm start from %s: %lld solutions (%zu paths)\n", use->path.c_str(),
               static_cast<long long>(entry->points), entry->representatives.size());
  InstallInterruptHandler();
  const ParameterHomotopyResult homotopy = TrackParameterHomotopy(
      setup.system, setup.symmetries, entry->representatives, entry->parameters, setup.target,
      HomotopyOptionsFor(flags), &InterruptFlag());
  const ParameterHomotopySummary& h = homotopy.summary;
  use->warm_paths = h.paths;
  use->warm_failed = h.failed + h.coincident;
  use->warm_seconds = h.wall_seconds;
  if (!flags.quiet) std::fprintf(stderr, "%s\n", h.BriefReport().c_str());
  if (h.termination == ParameterHomotopyTermination::kInterrupted) {
    return fall_back("interrupted");
  }
  if (!h.succeeded()) return fall_back(h.message);
  if (h.points != entry->points) {
    return fall_back("the endpoints' orbits hold " + std::to_string(h.points) +
                     " points, the entry " + std::to_string(entry->points));
  }

  // Hand the set to the solver as a finished state: no loops, nothing stale left to try.
  MonodromyState state;
  state.base_parameters = setup.target;
  for (int c = 0; c < homotopy.solutions->num_classes(); ++c) {
    state.representatives.push_back(homotopy.solutions->representative(c));
  }
  state.stale = std::max(flags.stale_loops, 1);
  result.summary = solver.Resume(state, {}, nullptr);
  if (result.summary.points != entry->points) {
    return fall_back("the solution set at the task holds " + std::to_string(result.summary.points) +
                     " points, the entry " + std::to_string(entry->points));
  }
  ReportWarmStart(h, result.summary);
  result.estimates.clear();
  use->warm_used = true;
  use->warm_points = result.summary.points;
  return true;
}

// After a passed trace test: writes the set to the cache at a random complex point p_c: the
// point where the test ran when it ran at one, else a fresh one the set is moved to.
void StoreInCache(const MechanismSetup& setup, const MonodromySolver& solver,
                  const MonodromyFlags& flags, const CertificationResult& certification,
                  CacheUse* use) {
  const SolutionSet& set = solver.solutions();
  if (use->warm_used && set.num_points() == use->warm_points) {
    use->store_message = "the cache entry is up to date";
    return;
  }
  VectorXc point;
  const SolutionSet* moved = nullptr;
  MovedSet fresh;
  double move_seconds = 0;
  if (certification.moved) {
    point = certification.moved_parameters;
    moved = &*certification.moved;
    move_seconds = certification.move.wall_seconds;
  } else {
    point = RandomComplexPoint(solver.base_parameters(), flags, flags.seed, kCachePointStream);
    fresh = MoveSolutionSet(setup.system, setup.symmetries, set, solver.base_parameters(), point,
                            flags);
    if (!fresh.set_there) {
      use->store_message = fresh.failure;
      std::fprintf(stderr, "not cached: moving the solutions to the cache point failed: %s\n",
                   use->store_message.c_str());
      return;
    }
    moved = &*fresh.set_there;
    move_seconds = fresh.summary.wall_seconds;
  }
  SolutionCacheEntry entry;
  entry.command = setup.command;
  entry.identity = SystemIdentity(setup.system, setup.symmetries);
  entry.parameters = point;
  for (int c = 0; c < moved->num_classes(); ++c) {
    entry.representatives.push_back(moved->representative(c));
  }
  entry.points = moved->num_points();
  std::string error;
  if (!WriteSolutionCache(use->path, entry, &error)) {
    use->store_message = error;
    std::fprintf(stderr, "not cached: %s\n", error.c_str());
    return;
  }
  use->stored = true;
  if (!flags.quiet) {
    std::fprintf(stderr, "cached %lld solutions in %s (%.3g s)\n",
                 static_cast<long long>(entry.points), use->path.c_str(), move_seconds);
  }
}

// report.html (src/report/report.h) for the finished run. The run's results are in its CSV
// files already, so a report that cannot be made is a warning, not a failed run.
void WriteRunReport(const std::string& dir, const std::string& mechanism, int candidates) {
  if (!FindDrawing(mechanism)) return;  // a mechanism without drawings has no report
  if (candidates == 0) {
    std::fprintf(stderr, "report: not written, no candidates to show\n");
    return;
  }
  const Expected<ReportSummary> written = WriteReport(dir, FindDrawing);
  if (!written) {
    std::fprintf(stderr, "warning: report.html not written: %s\n",
                 ToString(written.error()).c_str());
    return;
  }
  std::fprintf(stderr, "report: %s (%d candidates, %d drawn)\n", written->path.c_str(),
               written->candidates, written->drawn);
}

int Finish(const std::string& dir, const MechanismSetup& setup, MonodromySolver& solver,
           MonodromyRunResult& result, const MonodromyFlags& flags, const CertifyFlags& certify,
           const MechanismFinish& finish, CacheUse& cache, int svg) {
  // A warm start from a certified entry whose endpoints passed the checks is complete: a
  // parameter homotopy from a complete set at a random complex point reaches every isolated
  // regular solution at the task, and distinct endpoints rule out a jumped path.
  const bool inherited = cache.warm_used && certify.certify && !certify.test_warm_start;
  const CertificationResult certification =
      inherited ? CertifyInherited(solver, flags, cache.path)
                : CertifyIfRequested(solver, flags, certify, dir, result);
  if (certification.requested && certification.complete() && !cache.path.empty()) {
    StoreInCache(setup, solver, flags, certification, &cache);
  } else if (cache.store_message.empty()) {
    cache.store_message =
        certification.trace.passed || certification.inherited
            ? "not cached: the certificate covers only the start component (the family was not "
              "shown irreducible)"
            : "not certified (the cache holds only sets that passed the trace test)";
  }
  nlohmann::json summary =
      WriteMonodromyOutputs(dir, setup.system, solver, result, flags, &certification);
  summary["mechanism"] = setup.command;
  summary["tasks"] = "tasks.yaml";
  summary["warm_start"] = WarmStartJson(cache);
  summary["cache_store"] = CacheStoreJson(cache);
  const std::string report = finish(dir, solver, summary);
  WriteSummary(dir, summary);
  std::fprintf(stderr, "%s\n%s; output in %s\n", result.summary.BriefReport().c_str(),
               report.c_str(), dir.c_str());
  if (result.summary.termination == MonodromyTermination::kInterrupted) {
    std::fprintf(stderr, "interrupted: continue with  synth resume %s\n", dir.c_str());
  }
  int code = ExitCodeFor(result.summary, &certification);
  if (code != kExitInterrupted && InterruptFlag().load()) {
    // Interrupted after monodromy, during the refinement and fits: the solution set is saved
    // in the checkpoint, the candidates are incomplete.
    std::fprintf(stderr,
                 "interrupted while refining the candidates: linkages.csv is incomplete; the "
                 "solutions are saved, continue with  synth resume %s\n",
                 dir.c_str());
    summary["interrupted"] = true;
    WriteSummary(dir, summary);
    code = kExitInterrupted;
  }
  if (svg > 0 && code != kExitInterrupted) {
    if (summary.value("linkages", 0) == 0) {
      std::fprintf(stderr, "--svg: no candidates to draw\n");
    } else if (DrawCandidates(dir, svg) != kExitOk && code == kExitOk) {
      code = kExitRuntimeFailure;
    }
  }
  if (code != kExitInterrupted) {
    WriteRunReport(dir, setup.command, summary.value("linkages", 0));
  }
  return code;
}

}  // namespace

nlohmann::json CacheFlags::ToJson() const {
  return {{"directory", directory}, {"disabled", disabled}};
}

CacheFlags CacheFlags::FromJson(const nlohmann::json& json) {
  CacheFlags flags;
  if (!json.is_object()) return flags;
  flags.directory = json.value("directory", std::string());
  flags.disabled = json.value("disabled", false);
  return flags;
}

void AddMechanismOutputFlags(CLI::App& app, MechanismCommandArgs& args) {
  CLI::Option* cache =
      app.add_option("--cache", args.cache.directory,
                     "Solution cache directory (default $XDG_CACHE_HOME/synth, else "
                     "~/.cache/synth; docs/warm-start.md)")
          ->type_name("DIR");
  app.add_flag("--no-cache", args.cache.disabled,
               "Neither warm-start from the solution cache nor write to it")
      ->excludes(cache);
  app.add_flag("--test-warm-start", args.certify.test_warm_start,
               "Run the trace test on a warm-started set too (it is complete by construction)");
  app.add_option("--svg", args.svg, "After the run, draw the first N candidates (synth draw)")
      ->type_name("N")
      ->check(CLI::PositiveNumber);
  app.add_option("--filter", args.filters,
                 "Keep only candidates with COLUMN OP VALUE, OP one of < <= > >= = != (e.g. "
                 "longest_link<100); repeatable; as `synth rank`")
      ->type_name("EXPR")
      ->check(RowFilterCheck());
  app.add_option("--sort", args.sort,
                 "Order candidates by COLUMN (ascending) or -COLUMN (descending) instead of the "
                 "ranking; repeatable, the first is primary")
      ->type_name("COLUMN");
}

namespace {

// A first solution at the user's task: random complex start pairs tracked to it, up to 20.
std::optional<VectorXc> ReachTask(const MechanismSetup& setup, const MonodromyFlags& flags,
                                  double max_condition) {
  const Evaluator evaluator(setup.system);
  Tracker tracker(evaluator);
  RandomStream rng(flags.seed, 11);
  for (int attempt = 0; attempt < 20 && !InterruptFlag().load(); ++attempt) {
    const StartPair pair = setup.make_start_pair(rng);
    const PathResult path = tracker.Track(pair.x, pair.p, setup.target);
    if (path.status == PathStatus::kSuccess && path.condition < max_condition) return path.x;
  }
  return std::nullopt;
}

// tasks.yaml, run.json and system.yaml (with the start): what `synth resume` rereads.
bool WriteRunDescription(const std::string& dir, const MechanismCommandArgs& args,
                         const MechanismSetup& setup, const VectorXc& start) {
  const nlohmann::json run = {{"command", setup.command},
                              {"flags", args.flags.ToJson()},
                              {"certify", args.certify.ToJson()},
                              {"cache", args.cache.ToJson()},
                              {"svg", args.svg},
                              {"selection", {{"filters", args.filters}, {"sort", args.sort}}}};
  SystemFile stored;
  stored.system = setup.system;
  stored.start_parameters = setup.target;
  stored.symmetries = setup.symmetries;
  stored.start_solutions = {start};
  return WriteOutput(dir, "tasks.yaml", args.task_text) &&
         WriteOutput(dir, "run.json", run.dump(2) + "\n") &&
         WriteOutput(dir, "system.yaml", FormatSystemFile(stored));
}

}  // namespace

int RunMechanism(const MechanismCommandArgs& args, const MechanismSetup& setup,
                 const MechanismFinish& finish) {
  const MonodromyOptions options = args.flags.ToOptions();
  std::string why;
  if (!options.Validate(&why)) {
    std::fprintf(stderr, "%s\n", why.c_str());
    return kExitBadInput;
  }
  if (!CheckCertifyFlags(args.certify, setup.system, args.flags)) return kExitBadInput;
  InstallInterruptHandler();
  std::unique_ptr<Cluster> cluster;
  if (int code = 0; !JoinClusterIfRequested(args.flags, setup.system, &cluster, &code)) {
    return code;
  }
  CacheUse cache = CacheFor(args.cache, setup);
  MonodromySolver solver(setup.system, setup.symmetries, options);
  if (!CheckLinearSolver(solver)) return kExitBadInput;
  AttachCluster(cluster, solver);
  MonodromyRunResult result;
  // The start (from the cache, or a first solution at the task) comes before the output
  // directory, so that a task no start reaches leaves no partial run behind.
  const bool warm = WarmStart(setup, args.flags, solver, result, &cache);
  const std::optional<VectorXc> start = warm ? solver.solutions().representative(0)
                                             : ReachTask(setup, args.flags, options.max_condition);
  if (!start) {
    std::fprintf(stderr,
                 "%s: no regular solution could be reached at this task (is it in a special "
                 "position, e.g. points on a line or a circle?)\n",
                 args.task_path.c_str());
    return kExitRuntimeFailure;
  }
  std::string dir;
  if (!PrepareOutputDirectory(args.task_path, args.out, args.force, &dir)) return kExitBadInput;
  if (!WriteRunDescription(dir, args, setup, *start)) return kExitRuntimeFailure;
  if (!warm) result = RunMonodromy(solver, args.flags, dir, setup.target, {*start}, nullptr);
  return Finish(dir, setup, solver, result, args.flags, args.certify, finish, cache, args.svg);
}

int ResumeMechanism(const std::string& directory, const MonodromyFlags& flags,
                    const CertifyFlags& certify, const MechanismSetup& setup,
                    const MechanismFinish& finish) {
  nlohmann::json run = nlohmann::json::object();
  if (Expected<std::string> text = ReadTextFile((fs::path(directory) / "run.json").string())) {
    run = nlohmann::json::parse(*text, nullptr, false);
    if (!run.is_object()) run = nlohmann::json::object();
  }
  std::error_code ec;
  if (!fs::exists(fs::path(directory) / kCheckpointFile, ec)) {
    // A warm-started run that certified at once never ran monodromy, so it left no checkpoint.
    if (Expected<std::string> text =
            ReadTextFile((fs::path(directory) / "summary.json").string())) {
      const nlohmann::json summary = nlohmann::json::parse(*text, nullptr, false);
      if (summary.is_object() && summary.contains("warm_start") &&
          summary["warm_start"].value("used", false)) {
        std::fprintf(stderr,
                     "%s: nothing to resume: the run was warm-started from the solution cache "
                     "and finished without monodromy\n",
                     directory.c_str());
        return kExitOk;
      }
    }
  }
  std::unique_ptr<Cluster> cluster;
  if (int code = 0; !JoinClusterIfRequested(flags, setup.system, &cluster, &code)) return code;
  const std::optional<MonodromyState> state = LoadCheckpoint(directory, setup.system, flags.seed);
  if (!state) return kExitBadInput;
  MonodromySolver solver(setup.system, setup.symmetries, flags.ToOptions());
  if (!CheckLinearSolver(solver)) return kExitBadInput;
  AttachCluster(cluster, solver);
  MonodromyRunResult result = ResumeRun(solver, flags, directory, *state);
  MechanismSetup resumed = setup;
  resumed.target = state->base_parameters;
  CacheUse cache = CacheFor(CacheFlags::FromJson(run.value("cache", nlohmann::json())), resumed);
  if (cache.warm_message.empty()) cache.warm_message = "resumed run";
  return Finish(directory, resumed, solver, result, flags, certify, finish, cache,
                run.value("svg", 0));
}

}  // namespace synth::cli
