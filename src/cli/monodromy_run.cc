#include "src/cli/monodromy_run.h"

#include "src/cli/certificate_scope.h"
#include "src/cli/run_support.h"
#include "src/core/parallel_for.h"
#include "src/core/random.h"
#include "src/io/checkpoint.h"
#include "src/io/csv.h"
#include "src/io/run_files.h"
#include "src/io/solution_cache.h"
#include "src/io/svg_plot.h"
#include "src/solver/evaluator.h"
#include "src/solver/tracker.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <thread>

namespace synth::cli {

void MonodromyFlags::AddTo(CLI::App& app) {
  app.add_option("--seed", seed, "Seed of every random choice (same seed, same result)")
      ->check(SeedCheck());
  app.add_option("--threads", threads, "Worker threads (0 = all cores)")->check(ThreadCountCheck());
  app.add_option("--stale-loops", stale_loops,
                 "Stop after at least K loops in a row with nothing new (see --stale-bound)")
      ->check(CLI::PositiveNumber);
  app.add_option("--stale-bound", stale_bound,
                 "...and once those loops would have missed a remaining solution with "
                 "probability at most B (0 = K loops alone)")
      ->check(CLI::Range(0.0, 0.999999));
  app.add_option("--stale-min-paths", stale_min_paths,
                 "...and once those loops tracked at least N paths together (more confirming "
                 "loops for small problems; 0 = no floor)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--target-count", target_count, "Stop once K solutions (points) are known")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--coverage", coverage,
                 "Stop when known >= F x Schnabel estimate in two loops in a row (0 = off)")
      ->check(CLI::Range(0.0, 1.0));
  app.add_option("--time-limit", time_limit, "Stop after SEC seconds (0 = none)")
      ->check(SecondsCheck());
  app.add_option("--window", window, "Schnabel rolling window (loops)")->check(CLI::PositiveNumber);
  app.add_option("--linear-solver", linear_solver,
                 "Jacobian solver: auto (block when the system declares a block-arrow "
                 "structure), dense or block")
      ->check(CLI::IsMember({"auto", "dense", "block"}));
  app.add_flag("--quiet", quiet, "No progress output");
  AddMpiFlag(app, &mpi);
}

void AddMpiFlag(CLI::App& app, bool* mpi) {
  app.add_flag("--mpi", *mpi,
               "One process of an MPI job (mpirun -np K synth ... --mpi): rank 0 runs the "
               "command, the other ranks track paths for it; --threads applies to each rank");
}

bool JoinClusterIfRequested(const MonodromyFlags& flags, const PolynomialSystem& system,
                            std::unique_ptr<Cluster>* cluster, int* exit_code) {
  if (!flags.mpi) return true;
  std::string why;
  *cluster = Cluster::Join(&why);
  if (!*cluster) {
    std::fprintf(stderr, "--mpi: %s\n", why.c_str());
    *exit_code = kExitBadInput;
    return false;
  }
  if (!(*cluster)->leader()) {
    // Stopping is rank 0's business: on Ctrl-C (which mpirun turns into SIGTERM for every
    // rank) it finishes the batches in flight, saves, and then releases the workers.
    std::signal(SIGINT, SIG_IGN);
    std::signal(SIGTERM, SIG_IGN);
    // The same tracker options as rank 0's solver: both come from the same flags.
    const MonodromySolver solver(system, {}, flags.ToOptions());
    const int threads = ResolveThreads(flags.threads);
    (*cluster)->ServeAsWorker(solver.evaluator(), solver.tracker_options(), threads);
    *exit_code = kExitOk;
    return false;
  }
  if (!flags.quiet) {
    std::fprintf(stderr, "mpi: %d ranks (rank 0 and %d tracking ranks)\n", (*cluster)->size(),
                 (*cluster)->size() - 1);
  }
  return true;
}

void AttachCluster(const std::unique_ptr<Cluster>& cluster, MonodromySolver& solver) {
  if (cluster) solver.SetRemoteTrackers(cluster->trackers());
}

nlohmann::json MonodromyFlags::ToJson() const {
  return {{"seed", seed},
          {"threads", threads},
          {"stale_loops", stale_loops},
          {"stale_bound", stale_bound},
          {"stale_min_paths", stale_min_paths},
          {"target_count", target_count},
          {"coverage", coverage},
          {"time_limit", time_limit},
          {"window", window},
          {"linear_solver", linear_solver}};
}

MonodromyFlags MonodromyFlags::FromJson(const nlohmann::json& json) {
  MonodromyFlags flags;
  flags.seed = json.value("seed", flags.seed);
  flags.threads = json.value("threads", flags.threads);
  flags.stale_loops = json.value("stale_loops", flags.stale_loops);
  flags.stale_bound = json.value("stale_bound", 0.0);  // runs from before the bound: none
  flags.stale_min_paths = json.value("stale_min_paths", std::int64_t{0});  // likewise
  flags.target_count = json.value("target_count", flags.target_count);
  flags.coverage = json.value("coverage", flags.coverage);
  flags.time_limit = json.value("time_limit", flags.time_limit);
  flags.window = json.value("window", flags.window);
  flags.linear_solver = json.value("linear_solver", flags.linear_solver);
  return flags;
}

MonodromyOptions MonodromyFlags::ToOptions() const {
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  options.stale_loops = stale_loops;
  options.stale_miss_bound = stale_bound;
  options.stale_min_paths = stale_min_paths;
  options.target_count = target_count;
  options.time_limit_seconds = time_limit;
  // AddTo checks the name; a run.json edited by hand falls back to auto.
  if (!LinearSolverTypeFromString(linear_solver, &options.tracker.linear_solver)) {
    options.tracker.linear_solver = LinearSolverType::kAuto;
  }
  return options;
}

std::string CheckpointFingerprint(const PolynomialSystem& system, std::uint64_t seed) {
  // The system's identity (a digest of its system file: unknowns in order, parameters,
  // equations) is part of it: a checkpoint of another system, or of this one with its unknowns
  // reordered (the four-bar's once were), must not resume.
  return "seed=" + std::to_string(seed) + " variables=" + std::to_string(system.num_variables()) +
         " parameters=" + std::to_string(system.num_parameters()) +
         " system=" + SystemIdentity(system, {});
}

namespace {

// The Bézout bound of the system (the product of its equations' degrees), saturated at 2^62:
// no system has more isolated solutions than that.
std::int64_t BezoutBound(const PolynomialSystem& system) {
  constexpr std::int64_t kCap = std::int64_t{1} << 62;
  std::int64_t bound = 1;
  for (ExprId equation : system.equations) {
    const std::int64_t degree = std::max(1, system.pool->DegreeInVariables(equation));
    bound = bound > kCap / degree ? kCap : bound * degree;
  }
  return bound;
}

}  // namespace

std::string RunawayDiagnosis(const std::vector<LoopRecord>& history, std::int64_t points,
                             std::int64_t bezout_bound) {
  if (points > bezout_bound) {
    return "runaway: " + std::to_string(points) + " points known, more than the Bezout bound " +
           std::to_string(bezout_bound) +
           " of the system allows; they cannot all be distinct solutions (the tracker is "
           "losing accuracy: rescale the task or its coordinates)";
  }
  std::int64_t started = 0;
  std::int64_t failed = 0;
  for (const LoopRecord& r : history) {
    started += r.started;
    failed += r.failed;
  }
  if (history.size() >= 2 && started >= kRunawayMinPaths &&
      static_cast<double>(failed) > kRunawayFailureShare * static_cast<double>(started)) {
    char share[32];
    std::snprintf(share, sizeof share, "%.0f%%",
                  100.0 * static_cast<double>(failed) / static_cast<double>(started));
    return "runaway: " + std::to_string(failed) + " of " + std::to_string(started) +
           " paths failed (" + share +
           "); the tracker cannot follow this task's paths (badly scaled or degenerate data?)";
  }
  return {};
}

namespace {

std::vector<LoopCounts> Counts(const std::vector<LoopRecord>& loops) {
  std::vector<LoopCounts> counts;
  counts.reserve(loops.size());
  for (const LoopRecord& r : loops) {
    counts.push_back({r.started, r.ended, r.recaptured, r.known_after});
  }
  return counts;
}

}  // namespace

namespace {
constexpr const char* kNoBlockStructure =
    "--linear-solver block: this system declares no block-arrow Jacobian (use auto or dense)";
bool LinearSolverFits(const MonodromySolver& solver) {
  return solver.tracker_options().linear_solver != LinearSolverType::kBlock ||
         !solver.evaluator().block_structure().empty();
}
}  // namespace

bool CheckLinearSolver(const MonodromySolver& solver) {
  if (LinearSolverFits(solver)) return true;
  std::fprintf(stderr, "%s\n", kNoBlockStructure);
  return false;
}

namespace {

// What a monodromy run does between loops: the progress display, the checkpoint (every loop
// end, mid-pass saves throttled) and the stopping checks of the command line (runaway sets,
// a checkpoint that cannot be written, --coverage).
class RunObserver {
 public:
  RunObserver(const MonodromySolver& solver, const MonodromyFlags& flags,
              const std::string& directory, const MonodromyState* resume)
      : flags_(flags),
        checkpoint_path_((std::filesystem::path(directory) / kCheckpointFile).string()),
        options_(flags.ToOptions()),
        reporter_({.quiet = flags.quiet,
                   .stale_loops = options_.stale_loops,
                   .stale_min_paths = options_.stale_min_paths}),
        history_(resume ? resume->loops : std::vector<LoopRecord>{}),
        bezout_bound_(BezoutBound(solver.system())),
        fingerprint_(CheckpointFingerprint(solver.system(), flags.seed)) {
    estimator_.window = flags.window;
  }

  MonodromyCallbacks Callbacks() {
    MonodromyCallbacks callbacks;
    callbacks.on_progress = [this](const PassProgress& p) { reporter_.OnPass(p); };
    callbacks.on_checkpoint = [this](const MonodromyStateView& state) { OnCheckpoint(state); };
    callbacks.on_loop = [this](const LoopRecord& record, const SolutionSet& set) {
      return OnLoop(record, set);
    };
    return callbacks;
  }

  // Ends the display, turns a stop by the checks above into a failure, and writes the final
  // checkpoint, whatever ended the run.
  void Finish(const MonodromySolver& solver, MonodromyRunResult& result) {
    reporter_.Finish();
    MonodromySummary& summary = result.summary;
    if (!failed_because_.empty() && summary.termination == MonodromyTermination::kStoppedByRule) {
      // Not a result: a set that grows without bound, or of mostly failed paths, is noise;
      // and a run whose checkpoint is lost cannot be resumed.
      summary.termination = MonodromyTermination::kFailed;
      summary.message = failed_because_;
      std::fprintf(stderr, "%s\n", failed_because_.c_str());
    }
    MonodromyStateView state = solver.View();
    state.elapsed_seconds = summary.wall_seconds;
    if (summary.termination != MonodromyTermination::kFailed) Save(state);
    result.estimates = EstimateLoops(Counts(summary.loops), estimator_);
  }

 private:
  bool Save(const MonodromyStateView& state) {
    std::string error;
    if (WriteCheckpoint(checkpoint_path_, state, fingerprint_, &error)) return true;
    std::fprintf(stderr, "cannot write checkpoint %s: %s\n", checkpoint_path_.c_str(),
                 error.c_str());
    NoteOutputWriteFailure();
    return false;
  }

  void OnCheckpoint(const MonodromyStateView& state) {
    // Mid-pass saves are throttled to one every few seconds, and to at most about 5% of the
    // run's time when a save is slow (a state of a hundred thousand solutions takes seconds to
    // write). Loop ends write too, except when a save takes over a second and the last one is
    // more recent than that interval: between passes every tracker waits for the save, while
    // during the next pass (whose first throttled save then includes this loop) they go on.
    // What a crash can lose stays bounded by the same interval.
    const bool loop_end = state.pending_loop == 0;
    const auto now = std::chrono::steady_clock::now();
    const double interval = std::max(3.0, 20.0 * last_write_seconds_);
    const bool slow = last_write_seconds_ >= 1.0;
    if ((!loop_end || slow) && now - last_write_ < std::chrono::duration<double>(interval)) return;
    if (!Save(state)) {
      failed_because_ = "stopped: the checkpoint " + checkpoint_path_ + " cannot be written";
    }
    last_write_ = std::chrono::steady_clock::now();
    last_write_seconds_ = std::chrono::duration<double>(last_write_ - now).count();
  }

  bool OnLoop(const LoopRecord& record, const SolutionSet& set) {
    history_.push_back(record);
    const std::vector<LoopEstimates> estimates = EstimateLoops(Counts(history_), estimator_);
    reporter_.OnLoop(record, estimates.back(), set.orbit_size());
    if (failed_because_.empty()) {
      failed_because_ = RunawayDiagnosis(history_, set.num_points(), bezout_bound_);
    }
    if (!failed_because_.empty()) return false;
    if (flags_.coverage > 0) {
      const Estimate& s = estimates.back().schnabel;
      const bool covered =
          s.available && static_cast<double>(record.known_after) >= flags_.coverage * s.value;
      coverage_hits_ = covered ? coverage_hits_ + 1 : 0;
      if (coverage_hits_ >= 2) return false;
    }
    return true;
  }

  const MonodromyFlags& flags_;
  const std::string checkpoint_path_;
  const MonodromyOptions options_;
  ProgressReporter reporter_;
  EstimatorOptions estimator_;
  std::vector<LoopRecord> history_;
  const std::int64_t bezout_bound_;
  const std::string fingerprint_;
  int coverage_hits_ = 0;
  // Set when the run must stop as failed: a runaway, or a checkpoint that cannot be written
  // (a full disk: going on would only lose more work).
  std::string failed_because_;
  std::chrono::steady_clock::time_point last_write_ =
      std::chrono::steady_clock::now() - std::chrono::hours(1);
  double last_write_seconds_ = 0;
};

}  // namespace

MonodromyRunResult RunMonodromy(MonodromySolver& solver, const MonodromyFlags& flags,
                                const std::string& directory, const VectorXc& base,
                                const std::vector<VectorXc>& starts, const MonodromyState* resume) {
  if (!LinearSolverFits(solver)) {
    // The commands refuse this before any work (CheckLinearSolver); a guard for other callers.
    MonodromyRunResult refused;
    refused.summary.termination = MonodromyTermination::kFailed;
    refused.summary.message = kNoBlockStructure;
    return refused;
  }
  InstallInterruptHandler();
  RunObserver observer(solver, flags, directory, resume);
  const MonodromyCallbacks callbacks = observer.Callbacks();
  MonodromyRunResult result;
  result.summary = resume ? solver.Resume(*resume, callbacks, &InterruptFlag())
                          : solver.Solve(base, starts, callbacks, &InterruptFlag());
  observer.Finish(solver, result);
  return result;
}

namespace {

// solutions.csv (with the Krawczyk columns when certificates ran), parameters.csv, loops.csv
// and estimates.svg.
void WriteSolutionFiles(const std::string& directory, const PolynomialSystem& system,
                        const MonodromySolver& solver, const MonodromyRunResult& result,
                        const MonodromyFlags& flags, const CertificationResult* certification) {
  const SolutionSet& set = solver.solutions();
  std::vector<std::int64_t> ids;
  std::vector<VectorXc> points;
  // solutions.csv lists points class by class; certificates are in point-index order.
  std::vector<std::vector<std::string>> certified;
  const bool with_certificates =
      certification && certification->requested &&
      certification->krawczyk.certificates.size() == static_cast<std::size_t>(set.num_points());
  for (int c = 0; c < set.num_classes(); ++c) {
    for (int p : set.class_points(c)) {
      ids.push_back(c);
      points.push_back(set.point(p));
      if (!with_certificates) continue;
      const SolutionCertificate& certificate =
          certification->krawczyk.certificates[static_cast<std::size_t>(p)];
      certified.push_back({certificate.certified ? "true" : "false", certificate.note});
    }
  }
  const std::vector<std::string> extra_names = {"certified", "certificate_note"};
  const std::string solutions =
      with_certificates
          ? FormatPointsCsv("class", system.variables, ids, points, extra_names, certified)
          : FormatPointsCsv("class", system.variables, ids, points);
  WriteOutput(directory, "solutions.csv", solutions);
  WriteOutput(directory, "parameters.csv",
              FormatParametersCsv(system.parameters, solver.base_parameters()));
  WriteOutput(directory, "loops.csv", FormatLoopsCsv(result.summary.loops, result.estimates));
  WriteOutput(directory, "estimates.svg",
              RenderRunEstimatesSvg(result.summary.loops, result.estimates, flags.window,
                                    set.orbit_size()));
}

// The monodromy part of summary.json: counts, termination and the last loop's estimates.
nlohmann::json MonodromySummaryJson(const MonodromyRunResult& result, const MonodromyFlags& flags) {
  const MonodromySummary& s = result.summary;
  nlohmann::json summary;
  summary["solutions"] = s.points;
  summary["solution_classes"] = s.classes;
  summary["orbit_size"] = s.orbit_size;
  summary["short_orbits"] = s.short_orbits;
  summary["loops"] = s.loops.size();
  summary["paths_tracked"] = s.paths_tracked;
  summary["segments_tracked"] = s.segments_tracked;
  summary["path_failures"] = s.path_failures;
  summary["termination"] = std::string(ToString(s.termination));
  summary["seed"] = s.seed;
  summary["threads"] = s.threads;
  summary["wall_seconds"] = s.wall_seconds;
  nlohmann::json estimates = {{"window", flags.window}};
  summary["estimated_solutions"] = nullptr;
  if (!result.estimates.empty()) {
    const LoopEstimates& last = result.estimates.back();
    estimates["lincoln_petersen"] = EstimateJson(last.lincoln_petersen);
    estimates["chapman"] = EstimateJson(last.chapman);
    estimates["schnabel"] = EstimateJson(last.schnabel);
    estimates["likelihood"] = EstimateJson(last.likelihood);
    if (last.schnabel.available) {
      summary["estimated_solutions"] = JsonNumber(last.schnabel.value * s.orbit_size);
    }
  }
  summary["estimates"] = estimates;
  if (!s.message.empty()) summary["message"] = s.message;
  return summary;
}

}  // namespace

nlohmann::json WriteMonodromyOutputs(const std::string& directory, const PolynomialSystem& system,
                                     const MonodromySolver& solver,
                                     const MonodromyRunResult& result, const MonodromyFlags& flags,
                                     const CertificationResult* certification) {
  WriteSolutionFiles(directory, system, solver, result, flags, certification);
  nlohmann::json summary = MonodromySummaryJson(result, flags);
  if (certification && certification->requested) {
    AddCertification(directory, *certification, summary);
  } else {
    summary["trace_test"] = {{"performed", false}};
  }
  return summary;
}

bool WriteSummary(const std::string& directory, const nlohmann::json& summary) {
  return WriteOutput(directory, "summary.json", summary.dump(2) + "\n");
}

double NewtonUpdateAt(Tracker& tracker, const VectorXc& x, const VectorXc& p) {
  if (!x.allFinite() || !p.allFinite()) return std::numeric_limits<double>::infinity();
  VectorXc y = x;
  const RefineResult refined = tracker.Refine(y, p, 0.0, 1);
  if (refined.iterations == 0 || !std::isfinite(refined.last_update)) {
    return std::numeric_limits<double>::infinity();  // singular Jacobian
  }
  return refined.last_update;
}

bool VerifyCheckpointSolutions(const PolynomialSystem& system, const MonodromyState& state,
                               const std::string& path) {
  // A checkpoint is plain text that anyone can edit: every stored solution must still be one.
  const Evaluator evaluator(system);
  Tracker tracker(evaluator);
  for (std::size_t c = 0; c < state.representatives.size(); ++c) {
    const VectorXc& x = state.representatives[c];
    if (x.size() != system.num_variables() ||
        state.base_parameters.size() != system.num_parameters()) {
      std::fprintf(stderr, "%s: solution %zu has %lld values, the system %d variables\n",
                   path.c_str(), c + 1, static_cast<long long>(x.size()), system.num_variables());
      return false;
    }
    const double update = NewtonUpdateAt(tracker, x, state.base_parameters);
    if (!(update <= kMaxSolutionUpdate)) {
      std::fprintf(stderr,
                   "%s: stored solution %zu is not a regular solution of the system (relative "
                   "Newton update %.3g): the checkpoint was changed or damaged; start the run "
                   "again\n",
                   path.c_str(), c + 1, update);
      return false;
    }
  }
  return true;
}

std::optional<MonodromyState> LoadCheckpoint(const std::string& directory,
                                             const PolynomialSystem& system, std::uint64_t seed) {
  const std::string path = (std::filesystem::path(directory) / kCheckpointFile).string();
  RemoveStaleTemporaryFiles(directory);
  std::string fingerprint;
  Expected<MonodromyState> state = ReadCheckpoint(path, &fingerprint);
  if (!state) {
    PrintErrors(state.error());
    return std::nullopt;
  }
  if (fingerprint != CheckpointFingerprint(system, seed)) {
    std::fprintf(stderr, "%s: checkpoint does not belong to this run (%s)\n", path.c_str(),
                 fingerprint.c_str());
    return std::nullopt;
  }
  if (!VerifyCheckpointSolutions(system, *state, path)) return std::nullopt;
  return std::move(*state);
}

MonodromyRunResult ResumeRun(MonodromySolver& solver, const MonodromyFlags& flags,
                             const std::string& directory, const MonodromyState& state) {
  std::fprintf(stderr, "resuming %s: %zu classes known, %zu loops done\n", directory.c_str(),
               state.representatives.size(), state.loops.size());
  return RunMonodromy(solver, flags, directory, state.base_parameters, {}, &state);
}

bool CheckCertifyFlags(const CertifyFlags& certify, const PolynomialSystem& system,
                       const MonodromyFlags& flags) {
  TraceTestOptions options;
  std::string why;
  if (certify.ToOptions(system, flags, 0, &options, &why)) return true;
  std::fprintf(stderr, "%s\n", why.c_str());
  return false;
}

int ExitCodeFor(const MonodromySummary& summary, const CertificationResult* certification) {
  switch (summary.termination) {
    case MonodromyTermination::kInterrupted:
      return kExitInterrupted;
    case MonodromyTermination::kFailed:
      return kExitRuntimeFailure;
    default:
      break;
  }
  if (certification && certification->requested) {
    return CertificationExitCode(*certification, summary.short_orbits);
  }
  return kExitOk;
}

int CertificationExitCode(const CertificationResult& certification, std::int64_t short_orbits) {
  // A test cut short by Ctrl-C has not failed: the run was interrupted (and saved).
  if (!certification.complete()) {
    return InterruptFlag().load() ? kExitInterrupted : kExitNotCertified;
  }
  // A class with fewer points than its orbit: the set is known to be short.
  if (short_orbits > 0) return kExitNotCertified;
  return kExitOk;
}

std::vector<int> UncertifiedPoints(const CertifySummary& krawczyk) {
  std::vector<int> points;
  for (std::size_t i = 0; i < krawczyk.certificates.size(); ++i) {
    if (!krawczyk.certificates[i].certified) points.push_back(static_cast<int>(i));
  }
  return points;
}

std::string PointCertifiedColumn(const nlohmann::json& summary, int point) {
  const auto found = summary.find("uncertified_points");
  if (found == summary.end() || !found->is_array()) return "";
  for (const nlohmann::json& index : *found) {
    if (index.is_number_integer() && index.get<int>() == point) return "false";
  }
  return "true";
}

std::string UncertifiedPointsWarning(const CertifySummary& krawczyk, const std::string& where) {
  const std::vector<int> points = UncertifiedPoints(krawczyk);
  if (points.empty()) return "";
  // The distinct reasons, in order of first appearance: a few words each.
  std::vector<std::string> notes;
  for (int p : points) {
    const std::string& note = krawczyk.certificates[static_cast<std::size_t>(p)].note;
    if (!note.empty() && std::find(notes.begin(), notes.end(), note) == notes.end()) {
      notes.push_back(note);
    }
  }
  std::string line = "warning: " + std::to_string(points.size()) + " of " +
                     std::to_string(krawczyk.total) + " points not certified by Krawczyk's method";
  for (std::size_t k = 0; k < notes.size() && k < 3; ++k) line += (k ? "; " : " (") + notes[k];
  if (!notes.empty()) line += notes.size() > 3 ? "; ...)" : ")";
  return line + ": " + where +
         "; completeness does not depend on them, the exit code stays (docs/certificates.md, "
         "\"Exit codes\")";
}

void CertifyFlags::AddTo(CLI::App& app, bool default_on) {
  if (default_on) {
    // A callback, not the "--no-certify{false}" form, which --help prints as it is written.
    app.add_flag_callback(
        "--no-certify", [this]() { certify = false; },
        "Skip the trace test and the per-solution certificates");
  } else {
    app.add_flag("--certify", certify,
                 "After monodromy, certify completeness (trace test) and every solution "
                 "(Krawczyk)");
  }
  app.add_option("--certify-rounds", rounds,
                 "Trace-test rounds: after a failed test monodromy continues, up to N tests")
      ->check(CLI::PositiveNumber);
  app.add_option("--trace-direction", direction,
                 "Parameters moved by the trace test's pencil: comma-separated names, 'all', or "
                 "'auto' (probe a few pencils with short W' searches and use the cheapest)");
  app.add_option("--trace-form", form,
                 "Variable defining the trace test's linear form (none: a random form)");
  app.add_option("--trace-search", other_search,
                 "How the trace test searches W': 'graph' (every point tracked once along each "
                 "edge of a fixed graph of parameter points) or 'loops' (random monodromy loops)")
      ->check(CLI::IsMember({"graph", "loops"}));
  app.add_option("--trace-stale-loops", other_stale_loops,
                 "With --trace-search loops: the search for W' stops after N loops without a new "
                 "point")
      ->check(CLI::PositiveNumber);
  app.add_option("--trace-at", point,
                 "Where the trace test runs: 'random' (the set moved to a random complex point) "
                 "or 'task'")
      ->check(CLI::IsMember({"random", "task"}));
  app.add_option("--certify-budget", budget,
                 "Seconds each trace test may take (0 = no limit); over it the run ends with "
                 "exit 3 and trace_test.status \"budget\"")
      ->check(SecondsCheck());
}

nlohmann::json CertifyFlags::ToJson() const {
  return {{"certify", certify},
          {"rounds", rounds},
          {"direction", direction},
          {"form", form},
          {"other_stale_loops", other_stale_loops},
          {"other_search", other_search},
          {"test_warm_start", test_warm_start},
          {"point", point},
          {"budget", budget}};
}

CertifyFlags CertifyFlags::FromJson(const nlohmann::json& json, bool default_on) {
  CertifyFlags flags;
  flags.certify = json.value("certify", default_on);
  flags.rounds = json.value("rounds", flags.rounds);
  flags.direction = json.value("direction", std::string());
  flags.form = json.value("form", std::string());
  flags.other_stale_loops = json.value("other_stale_loops", flags.other_stale_loops);
  flags.other_search = json.value("other_search", flags.other_search);
  flags.test_warm_start = json.value("test_warm_start", flags.test_warm_start);
  flags.point = json.value("point", flags.point);
  flags.budget = json.value("budget", flags.budget);
  return flags;
}

namespace {

// Indices of the comma-separated names in `list` (none for "" or `everything`), looked up by
// `index_of`; false, with why, at the first name it does not know.
template <typename IndexOf>
bool ParseNameList(const std::string& list, const std::string& everything, IndexOf index_of,
                   const std::string& flag, const char* kind, std::vector<int>* indices,
                   std::string* why) {
  indices->clear();
  std::size_t start = list == everything ? list.size() : 0;
  while (start < list.size()) {
    std::size_t end = list.find(',', start);
    if (end == std::string::npos) end = list.size();
    const std::string name = list.substr(start, end - start);
    const int index = index_of(name);
    if (index < 0) {
      *why = flag + ": '" + name + "' is not a " + kind + " of the system";
      return false;
    }
    indices->push_back(index);
    start = end + 1;
  }
  return true;
}

// Sets the pencil of `options` from parameter names (comma-separated; empty or "all" = all)
// and variable names (empty or "random" = a random form on every variable).
bool ParsePencil(const PolynomialSystem& system, const std::string& direction,
                 const std::string& form, TraceTestOptions* options, std::string* why) {
  options->form_assumption.clear();
  auto parameter = [&](const std::string& name) { return system.ParameterIndex(name); };
  auto variable = [&](const std::string& name) { return system.VariableIndex(name); };
  if (!ParseNameList(direction, "all", parameter, "--trace-direction", "parameter",
                     &options->direction_parameters, why) ||
      !ParseNameList(form, "random", variable, "--trace-form", "variable", &options->form_variables,
                     why)) {
    return false;
  }
  // The trace may be taken over the form's own variables when they determine a solution.
  if (!options->form_variables.empty() && !system.determining_variables.empty()) {
    bool contains_all = true;
    for (const std::string& name : system.determining_variables) {
      const int index = system.VariableIndex(name);
      contains_all =
          contains_all && std::find(options->form_variables.begin(), options->form_variables.end(),
                                    index) != options->form_variables.end();
    }
    if (contains_all) options->form_assumption = system.determining_reason;
  }
  return true;
}

}  // namespace

bool CertifyFlags::ToOptions(const PolynomialSystem& system, const MonodromyFlags& flags, int round,
                             TraceTestOptions* options, std::string* why) const {
  options->seed = flags.seed * 1000 + static_cast<std::uint64_t>(round) + 17;
  options->monodromy = flags.ToOptions();
  options->monodromy.seed = options->seed;
  options->monodromy.time_limit_seconds = 0;
  options->monodromy.stale_loops = other_stale_loops;
  options->other_search = other_search == "loops" ? OtherSearch::kLoops : OtherSearch::kGraph;
  options->monodromy.target_count = 0;  // the user's target counts W, not W'
  options->budget_seconds = budget;
  if (direction == kAutoPencil) {
    if (!form.empty()) {
      *why = "--trace-form needs a --trace-direction: 'auto' chooses the form as well";
      return false;
    }
    return ParsePencil(system, "", "", options, why);
  }
  return ParsePencil(system, direction, form, options, why);
}

const char* VerdictWord(const TraceTestResult& trace) {
  switch (trace.status) {
    case TraceTestStatus::kPassed:
      return "passed";
    case TraceTestStatus::kBudget:
      return "NOT FINISHED (budget)";
    case TraceTestStatus::kInterrupted:
      return "interrupted";
    default:
      return "FAILED";
  }
}

std::string ResidualText(const TraceTestResult& trace) {
  if (!trace.evaluated) return "no verdict";
  char text[80];
  std::snprintf(text, sizeof text, "residual %.3g (bending %.3g)", trace.residual,
                trace.bending_residual);
  return text;
}

MonodromyCallbacks OtherSolutionsProgress() {
  MonodromyCallbacks callbacks;
  callbacks.on_loop = [](const LoopRecord& r, const SolutionSet&) {
    std::fprintf(stderr, "trace test W' loop %d: known %lld (+%lld), recaptured %lld/%lld\n",
                 r.loop, static_cast<long long>(r.known_after),
                 static_cast<long long>(r.new_classes), static_cast<long long>(r.recaptured),
                 static_cast<long long>(r.started));
    return true;
  };
  return callbacks;
}

GraphProgressCallback OtherSolutionsGraphProgress() {
  // One line per chunk of paths at most every 2 s: a search of a million paths is hundreds
  // of chunks.
  auto last = std::make_shared<double>(-1e9);
  auto found = std::make_shared<std::int64_t>(0);
  return [last, found](const GraphSearchProgress& g) {
    *found += g.new_at_base;
    if (g.seconds - *last < 2.0 && g.pending > 0) return;
    *last = g.seconds;
    std::fprintf(stderr,
                 "trace test W' search: known %lld (+%lld), chunk %d, %lld paths queued, "
                 "%d cycles, %.0f s\n",
                 static_cast<long long>(g.known_at_base), static_cast<long long>(*found), g.chunk,
                 static_cast<long long>(g.pending), g.cycles, g.seconds);
    *found = 0;
  };
}

namespace {

CertifySummary CertifyPoints(const MonodromySolver& solver, const MonodromyFlags& flags) {
  std::vector<VectorXc> points;
  const SolutionSet& set = solver.solutions();
  for (int i = 0; i < set.num_points(); ++i) points.push_back(set.point(i));
  CertifyOptions options;
  options.threads = flags.threads;
  CertifySummary krawczyk =
      CertifySolutions(solver.evaluator(), points, solver.base_parameters(), options);
  if (!flags.quiet) std::fprintf(stderr, "%s\n", krawczyk.BriefReport().c_str());
  const std::string warning = UncertifiedPointsWarning(
      krawczyk, "marked certified=false in solutions.csv (and in linkages.csv)");
  if (!warning.empty()) std::fprintf(stderr, "%s\n", warning.c_str());
  return krawczyk;
}

}  // namespace

ParameterHomotopyOptions HomotopyOptionsFor(const MonodromyFlags& flags) {
  const MonodromyOptions monodromy = flags.ToOptions();
  ParameterHomotopyOptions options;
  options.threads = flags.threads;
  options.max_condition = monodromy.max_condition;
  options.tolerance = monodromy.tolerance;
  options.seed = flags.seed;
  options.tracker = monodromy.tracker;
  return options;
}

VectorXc RandomComplexPoint(const VectorXc& base, const MonodromyFlags& flags, std::uint64_t seed,
                            std::uint64_t stream) {
  const Eigen::VectorXd scales = RandomPointScales(base, flags.ToOptions().loop_scale_floor);
  RandomStream rng(seed, stream);
  VectorXc point(scales.size());
  for (Eigen::Index i = 0; i < scales.size(); ++i) point[i] = scales[i] * rng.ComplexNormal();
  return point;
}

MovedSet MoveSolutionSet(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                         const SolutionSet& set, const VectorXc& base, const VectorXc& point,
                         const MonodromyFlags& flags) {
  return synth::MoveSolutionSet(system, symmetries, set, base, point, HomotopyOptionsFor(flags),
                                &InterruptFlag());
}

namespace {
// Random stream of the trace test's random point (one point per round).
constexpr std::uint64_t kTracePointStream = 0x7ace9;
}  // namespace

namespace {

// The cost model of a trace test, in paths around whole loops (the probe's unit): the W' search
// costs about kSearchPathsPerOtherPoint of those per point of W' (the graph search tracks each
// point once along each of its 5 edges, single segments; the loop search took 4.5), and the
// pencil tracks every point of W and W' over one single segment. 1.8 is fitted to the
// default certified runs: Alt's nine points (W' 11,853) took 29–30 s of test for seeds 1–3,
// Watt I's six poses (W' 7511) 59 s, where 2.8 had predicted 36–52 s and 95 s.
constexpr double kSearchPathsPerOtherPoint = 1.8;
// Segments per loop path (the loops' handover saves one of three): for a test's own rate.
constexpr double kSegmentsPerLoopPath = 2.0;
constexpr double kPencilPathsPerPoint = 0.5;
// Recaptures a probe needs before it stops when it has no rival (20 put Alt's W' within about
// 15%; 40, the default, is for choosing between pencils).
constexpr std::int64_t kLoneProbeRecaptures = 20;

double PredictedTestSeconds(double other, std::int64_t solutions, double paths_per_second) {
  const double paths = kSearchPathsPerOtherPoint * other +
                       kPencilPathsPerPoint * (other + static_cast<double>(solutions));
  return paths / std::max(paths_per_second, 1e-9);
}

// The pencils --trace-direction auto compares, as (direction, form) names, in tiers: each
// parameter of the first task point or pose (those whose names end in the smallest number)
// alone; then that point's parameters together; then every parameter; each with a random form.
// A later tier is probed only when no pencil of the earlier ones reached W'. The order is that
// of W' sizes: W' is the isolated solution set of a system whose parameters include the
// direction v, and a special v (one coordinate line) has at most as many isolated solutions as
// a more general one (on the seven-point four-bar: 2923 for d1, about 5200 for d1,db1 and
// 19,320 for all parameters).
// Where the system declares variables that determine a solution, a form on them comes first
// (its trace is taken over its own variables, TraceTestOptions::form_assumption). Any other
// form on a few variables is not among them: with the trace over every coordinate it fails
// complete sets (on the seven-point four-bar, residuals of 0.02 to 0.2).
std::vector<std::vector<std::pair<std::string, std::string>>> AutoPencilCandidates(
    const PolynomialSystem& system) {
  std::vector<std::vector<std::pair<std::string, std::string>>> tiers;
  auto trailing_number = [](const std::string& name) {
    std::size_t i = name.size();
    while (i > 0 && std::isdigit(static_cast<unsigned char>(name[i - 1]))) --i;
    return i == name.size() ? -1 : std::stoi(name.substr(i));
  };
  int smallest = -1;
  for (const std::string& name : system.parameters) {
    const int k = trailing_number(name);
    if (k >= 0 && (smallest < 0 || k < smallest)) smallest = k;
  }
  std::vector<std::string> group;
  for (const std::string& name : system.parameters) {
    if (smallest >= 0 && trailing_number(name) == smallest) group.push_back(name);
  }
  if (group.empty() && system.num_parameters() > 1) group.push_back(system.parameters.front());
  // A form on the variables that determine a solution has a much smaller W' than a random
  // one (docs/certificates.md), and is probed with the first parameter only: the probes'
  // estimates of the others differed by less than their own intervals (the four-bars' d1 and
  // db1 have the same W'), and on Alt each probe costs a twentieth of the test. The random
  // forms remain as the fallback.
  if (!group.empty() && !system.determining_variables.empty()) {
    std::string form;
    for (const std::string& name : system.determining_variables) {
      form += (form.empty() ? "" : ",") + name;
    }
    tiers.push_back({{group.front(), form}});
  }
  if (!group.empty()) {
    tiers.emplace_back();
    for (const std::string& name : group) tiers.back().emplace_back(name, "");
  }
  if (group.size() > 1) {
    std::string joined;
    for (const std::string& name : group) joined += (joined.empty() ? "" : ",") + name;
    tiers.push_back({{joined, ""}});
  }
  tiers.push_back({{"all", ""}});
  return tiers;
}

PencilProbeReport ReportProbe(const OtherSolutionsProbe& probe, const std::string& direction,
                              const std::string& form, std::int64_t solutions) {
  PencilProbeReport report;
  // The probe's own names ("all", "random" for the defaults); the candidate's where it could
  // not choose a pencil.
  report.direction = probe.direction.empty() ? direction : probe.direction;
  report.form = probe.form.empty() ? form : probe.form;
  report.reached = probe.reached;
  report.known = static_cast<std::int64_t>(probe.points.size());
  report.seconds = probe.seconds;
  report.paths = probe.search.paths_tracked;
  report.abandoned = probe.abandoned;
  double started = 0, failed = 0;
  for (const LoopRecord& loop : probe.search.loops) {
    started += static_cast<double>(loop.started);
    failed += static_cast<double>(loop.failed);
  }
  report.failure_rate = started > 0 ? failed / started : 0;
  if (!probe.reached) return report;
  const double known = static_cast<double>(report.known);
  if (probe.abandoned || probe.search.loops.empty()) {
    report.estimate = report.high = std::numeric_limits<double>::infinity();
    report.low = known;
  } else if (probe.search.termination == MonodromyTermination::kStaleLoops) {
    report.estimate = report.low = report.high = known;
  } else {
    const LoopRecord& last = probe.search.loops.back();
    const Estimate chapman = Chapman({last.started, last.ended, last.recaptured});
    if (chapman.available && last.recaptured > 0) {
      report.estimate = std::max(chapman.value, known);
      report.low = std::max(chapman.low, known);
      report.high = std::max(chapman.high, known);
    } else {
      // No recapture yet: W' is at least what is known, and probably much larger.
      report.estimate = std::numeric_limits<double>::infinity();
      report.low = known;
      report.high = std::numeric_limits<double>::infinity();
    }
  }
  const double rate = static_cast<double>(report.paths) / std::max(report.seconds, 1e-3);
  report.predicted_seconds = PredictedTestSeconds(report.estimate, solutions, rate);
  report.predicted_low_seconds = PredictedTestSeconds(report.low, solutions, rate);
  return report;
}

struct PencilChoice {
  int chosen = -1;  // index into the reports; -1: none usable or over the budget
  TraceTestOptions options;
  std::vector<VectorXc> known_other;
  std::int64_t paths = 0;
  double seconds = 0;
  bool over_budget = false;
  int refused = -1;  // with over_budget: the cheapest probe, which was not started
  std::string message;
};

// Whether probe a predicts a smaller W' than probe b: by the estimate of #W', not the predicted
// seconds, so that the choice depends on the seed and not on how busy the machine was during
// each probe; between two probes without an estimate, by the points each found.
bool SmallerOtherSet(const PencilProbeReport& a, const PencilProbeReport& b) {
  if (std::isinf(a.estimate) && std::isinf(b.estimate)) return a.low < b.low;
  return a.estimate < b.estimate;
}

// Pencils whose estimates lie within this factor of the smallest are equally cheap; among
// them the one whose probe lost the fewest paths is taken. Points that only failing paths
// lead to are missing from a probe's estimate, which makes a pencil look cheaper than it is,
// and from the test's search, which then fails: Boon's family had pencils whose probes lost
// 5-10% of their paths and found 37 or 38 of 40 points, beside pencils that lost 1%.
constexpr double kEquallyCheap = 1.1;

// The probe of `reached` (indices into reports) the test uses: the fewest failed paths among
// the near-cheapest (kEquallyCheap), then the smallest estimate; -1 when `reached` is empty.
int ChoosePencil(const std::vector<PencilProbeReport>& reports, const std::vector<int>& reached) {
  int smallest = -1;
  for (int i : reached) {
    if (smallest < 0 || SmallerOtherSet(reports[static_cast<std::size_t>(i)],
                                        reports[static_cast<std::size_t>(smallest)])) {
      smallest = i;
    }
  }
  if (smallest < 0) return -1;
  const double bound = kEquallyCheap * reports[static_cast<std::size_t>(smallest)].estimate;
  if (!std::isfinite(bound)) return smallest;
  int chosen = smallest;
  for (int i : reached) {
    const PencilProbeReport& r = reports[static_cast<std::size_t>(i)];
    const PencilProbeReport& c = reports[static_cast<std::size_t>(chosen)];
    if (r.estimate <= bound && (r.failure_rate < c.failure_rate ||
                                (r.failure_rate == c.failure_rate && SmallerOtherSet(r, c)))) {
      chosen = i;
    }
  }
  return chosen;
}

std::string PencilName(const PencilProbeReport& probe) {
  return "direction " + probe.direction + ", form " + probe.form;
}

// One probe's line on the terminal.
void PrintProbe(const PencilProbeReport& report, std::size_t loops, int round) {
  if (!report.reached) {
    std::fprintf(stderr, "trace test (round %d): %s: no point of W' reached\n", round + 1,
                 PencilName(report).c_str());
  } else if (report.abandoned) {
    std::fprintf(stderr,
                 "trace test (round %d): %s: abandoned, W' has more than %lld points (%.1f s)\n",
                 round + 1, PencilName(report).c_str(), static_cast<long long>(report.known),
                 report.seconds);
  } else {
    char failures[64] = "";
    if (report.failure_rate > 0) {
      std::snprintf(failures, sizeof failures, ", %.2g%% of its paths failed",
                    100 * report.failure_rate);
    }
    std::fprintf(stderr,
                 "trace test (round %d): %s: W' about %.0f [%.0f, %.0f] (%lld found in %zu "
                 "loops, %.1f s%s), predicted test %.0f s\n",
                 round + 1, PencilName(report).c_str(), report.estimate, report.low, report.high,
                 static_cast<long long>(report.known), loops, report.seconds, failures,
                 report.predicted_seconds);
  }
}

// The pencil the test will use, on the terminal.
void PrintChosen(const PencilProbeReport& best, double budget, int round) {
  char budget_text[40] = "none";
  if (budget > 0) std::snprintf(budget_text, sizeof budget_text, "%.3g s", budget);
  std::fprintf(stderr, "trace test (round %d): using %s (predicted %.0f s, budget %s)\n", round + 1,
               PencilName(best).c_str(), best.predicted_seconds, budget_text);
}

// Why the cheapest pencil's test is not started: its predicted size and time against the
// budget, and the budget that would do.
std::string OverBudgetMessage(const PencilProbeReport& best, double budget) {
  char line[400];
  if (std::isfinite(best.predicted_seconds)) {
    std::snprintf(line, sizeof line,
                  "not started: the cheapest pencil (%s) predicts W' of about %.0f points and "
                  "%.0f s (at least %.0f s), over the budget of %.3g s; rerun with "
                  "--certify-budget %.0f or more",
                  PencilName(best).c_str(), best.estimate, best.predicted_seconds,
                  best.predicted_low_seconds, budget,
                  std::ceil(1.5 * best.predicted_seconds / 60) * 60);
  } else {
    std::snprintf(line, sizeof line,
                  "not started: the probes of the budget of %.3g s found too few points of W' "
                  "to predict its size (the cheapest pencil, %s, needs at least %.3g s); rerun "
                  "with a larger --certify-budget",
                  budget, PencilName(best).c_str(), best.predicted_low_seconds);
  }
  return line;
}

// Probes the candidate pencils (certify's own, or the automatic ones) and picks the one whose
// test is predicted cheapest; refuses when even the optimistic prediction exceeds the budget.
PencilChoice ChooseByProbes(const PolynomialSystem& system, const VectorXc& base,
                            const std::vector<VectorXc>& points,
                            const TraceTestOptions& base_options, const CertifyFlags& certify,
                            int round, bool progress, std::vector<PencilProbeReport>* reports) {
  PencilChoice choice;
  reports->clear();
  std::vector<std::vector<std::pair<std::string, std::string>>> tiers;
  if (certify.direction == kAutoPencil) {
    tiers = AutoPencilCandidates(system);
  } else {
    tiers = {{{certify.direction, certify.form}}};
  }
  OtherSolutionsProbeOptions probe_options;
  if (certify.budget > 0) probe_options.max_seconds = std::min(30.0, certify.budget / 10);
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& candidates : tiers) {
    if (choice.chosen >= 0 || InterruptFlag().load()) break;
    // A lone candidate is not compared with others: its estimate only predicts the time, for
    // which fewer recaptures do (the test's search starts from the probe's points anyway).
    OtherSolutionsProbeOptions tier_probe = probe_options;
    if (candidates.size() == 1) tier_probe.min_recaptured = kLoneProbeRecaptures;
    std::vector<int> reached;  // the tier's probes that reached W', indices into reports
    std::vector<TraceTestOptions> tier_options;
    std::vector<std::vector<VectorXc>> tier_points;
    int smallest = -1;
    for (const auto& [direction, form] : candidates) {
      TraceTestOptions options = base_options;
      std::string why;
      if (!ParsePencil(system, direction, form, &options, &why)) continue;
      // Later probes stop once they know more points than a near-cheapest pencil could have.
      tier_probe.abandon_above = 0;
      if (smallest >= 0) {
        const double best = (*reports)[static_cast<std::size_t>(smallest)].estimate;
        tier_probe.abandon_above =
            std::isfinite(best) ? static_cast<std::int64_t>(std::ceil(kEquallyCheap * best)) : 0;
      }
      OtherSolutionsProbe probe =
          ProbeOtherSolutions(system, base, points, options, tier_probe, &InterruptFlag());
      PencilProbeReport report =
          ReportProbe(probe, direction, form, static_cast<std::int64_t>(points.size()));
      choice.paths += report.paths;
      if (progress) PrintProbe(report, probe.search.loops.size(), round);
      reports->push_back(report);
      const int index = static_cast<int>(reports->size()) - 1;
      if (report.reached) {
        if (smallest < 0 ||
            SmallerOtherSet(report, (*reports)[static_cast<std::size_t>(smallest)])) {
          smallest = index;
        }
        reached.push_back(index);
        tier_options.push_back(std::move(options));
        tier_points.push_back(std::move(probe.points));
      }
      if (InterruptFlag().load()) break;
    }
    const int chosen = ChoosePencil(*reports, reached);
    for (std::size_t k = 0; k < reached.size(); ++k) {
      if (reached[k] != chosen) continue;
      choice.chosen = chosen;
      choice.options = std::move(tier_options[k]);
      choice.known_other = std::move(tier_points[k]);
    }
  }
  choice.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (choice.chosen < 0) {
    choice.message = "could not reach a point of the auxiliary set W' with any pencil";
    return choice;
  }
  const PencilProbeReport& best = (*reports)[static_cast<std::size_t>(choice.chosen)];
  if (certify.budget > 0 && best.predicted_low_seconds > certify.budget - choice.seconds) {
    choice.message = OverBudgetMessage(best, certify.budget);
    choice.over_budget = true;
    choice.refused = choice.chosen;
    choice.chosen = -1;
    return choice;
  }
  if (progress) PrintChosen(best, certify.budget, round);
  return choice;
}

}  // namespace

namespace {

// What SetAtHandover did.
struct HandoverUse {
  int moved = 0;        // classes moved from the task (no usable point at q)
  int move_failed = 0;  // of those, moves that gave no new regular point
  ParameterHomotopySummary move;
  int completion_loops = 0;  // monodromy loops based at q for the points still missing
  std::int64_t completion_paths = 0;
};

// The set at the monodromy's last loop point q (a random complex point). The classes whose
// final segment q → p* was tracked in the last loop are solutions at q already (refined there);
// the others are moved from the task; and where such a move fails (a nearly singular solution
// at the task, which paths can reach but not leave: one of the 5754 six-pose Watt I points,
// condition 7e19), monodromy loops based at q find the points still missing, up to
// kCompletionLoops of them. Only the count matters at q: a complete set of distinct regular
// solutions there, whichever class each came from. Null when it stays short or two points
// coincide.
std::optional<SolutionSet> SetAtHandover(const PolynomialSystem& system,
                                         const std::vector<SymmetryMap>& symmetries,
                                         const SolutionSet& set, const VectorXc& base,
                                         const MonodromySolver::Handover& handover,
                                         const MonodromyFlags& flags, HandoverUse* use) {
  constexpr int kCompletionLoops = 3;
  const ParameterHomotopyOptions options = HomotopyOptionsFor(flags);
  const VectorXc& q = handover.parameters;
  const std::vector<VectorXc>& points = *handover.points;
  const Evaluator evaluator(system);
  TrackerOptions tracker_options = options.tracker;
  tracker_options.max_condition = options.max_condition;
  Tracker tracker(evaluator, tracker_options);
  SolutionSet there(system, symmetries, options.tolerance, options.seed);
  // A regular point at q that is not there yet joins the set.
  auto take = [&](const VectorXc& y, double condition) {
    const double accuracy = AccuracyFromCondition(condition);
    if (!(condition < options.max_condition) || there.FindClass(y, accuracy) >= 0) return false;
    there.InsertClass(y, q, accuracy);
    return true;
  };
  std::vector<VectorXc> to_move;
  VectorXc x;
  for (int c = 0; c < set.num_classes(); ++c) {
    const VectorXc& point = points[static_cast<std::size_t>(c)];
    bool taken = false;
    if (point.size() == set.representative(c).size()) {
      x = point;
      const RefineResult refined = tracker.Refine(x, q, tracker_options.final_tolerance,
                                                  tracker_options.max_refinement_iterations);
      // Newton stalls at the rounding of a point with condition κ, about κ·ε, not at 1e-13.
      const bool settled =
          refined.converged || refined.last_update <= AccuracyFromCondition(refined.condition);
      taken = settled && take(x, refined.condition);
    }
    if (!taken) to_move.push_back(set.representative(c));
  }
  use->moved = static_cast<int>(to_move.size());
  if (!to_move.empty()) {
    ParameterHomotopyResult moved =
        TrackParameterHomotopy(system, symmetries, to_move, base, q, options, &InterruptFlag());
    use->move = moved.summary;
    for (const PathResult& path : moved.paths) {
      if (path.status == PathStatus::kSuccess && take(path.x, path.condition)) continue;
      ++use->move_failed;
    }
  }
  if (there.num_points() < set.num_points() && !InterruptFlag().load()) {
    MonodromyOptions completion = flags.ToOptions();
    completion.target_count = set.num_points();
    completion.max_loops = kCompletionLoops;
    completion.seed = flags.seed + 0x5eed;
    MonodromySolver solver(system, symmetries, completion);
    std::vector<VectorXc> starts;
    for (int c = 0; c < there.num_classes(); ++c) starts.push_back(there.representative(c));
    const MonodromySummary summary = solver.Solve(q, starts, {}, &InterruptFlag());
    use->completion_loops = static_cast<int>(summary.loops.size());
    use->completion_paths = summary.paths_tracked;
    if (solver.solutions().num_points() == set.num_points()) there = solver.solutions();
  }
  if (there.num_points() != set.num_points()) return std::nullopt;
  return there;
}

// Moves the set to a random complex point for the test (two tries); when both fail, builds it
// at the monodromy's last loop point if the solver left one (SetAtHandover); else leaves it at
// the task. The fresh point comes first: at the last loop point Alt's first round lost 3
// pencil paths (seed 1) where fresh points have passed every first round measured.
void MoveForTraceTest(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                      const SolutionSet& set, const VectorXc& base, const MonodromyFlags& flags,
                      const MonodromySolver::Handover& handover, int round, bool progress,
                      CertificationResult* out) {
  const bool has_handover = handover.points != nullptr;
  constexpr int kMoveAttempts = 2;
  for (int attempt = 0; attempt < kMoveAttempts && !out->moved; ++attempt) {
    const VectorXc point =
        RandomComplexPoint(base, flags,
                           flags.seed * 1000 + static_cast<std::uint64_t>(round) +
                               100000 * static_cast<std::uint64_t>(attempt),
                           kTracePointStream);
    MovedSet moved = MoveSolutionSet(system, symmetries, set, base, point, flags);
    // The summary of the last attempt, with the paths and time of all of them.
    const ParameterHomotopySummary before = out->move;
    out->move = moved.summary;
    out->move.paths += before.paths;
    out->move.retracked += before.retracked;
    out->move.detours += before.detours;
    out->move.wall_seconds += before.wall_seconds;
    if (moved.set_there) {
      out->point = "random";
      out->moved_parameters = point;
      out->moved = std::move(moved.set_there);
      if (progress) {
        std::fprintf(stderr,
                     "trace test (round %d): moved the set to a random complex point (%.3g s)\n",
                     round + 1, moved.summary.wall_seconds);
      }
      continue;
    }
    out->move_message = moved.failure;
    if (progress) {
      const char* next = attempt + 1 < kMoveAttempts ? "trying another point"
                         : has_handover              ? "trying the last monodromy loop's point"
                                                     : "testing at the task";
      std::fprintf(stderr,
                   "trace test (round %d): moving the set to a random complex point failed "
                   "(%s); %s\n",
                   round + 1, out->move_message.c_str(), next);
    }
  }
  if (!out->moved && has_handover) {
    const auto t0 = std::chrono::steady_clock::now();
    HandoverUse use;
    std::optional<SolutionSet> there =
        SetAtHandover(system, symmetries, set, base, handover, flags, &use);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    out->move.paths += use.move.paths + use.completion_paths;
    out->move.retracked += use.move.retracked;
    out->move.detours += use.move.detours;
    out->move.wall_seconds += seconds;
    char completion[120] = "";
    if (use.completion_loops > 0) {
      std::snprintf(completion, sizeof completion,
                    ", %d monodromy loops there for the %d the move missed", use.completion_loops,
                    use.move_failed);
    }
    if (there) {
      out->point = "random";
      out->moved_parameters = handover.parameters;
      out->moved = std::move(there);
      if (progress) {
        std::fprintf(stderr,
                     "trace test (round %d): the set at the last monodromy loop's random point "
                     "(%d of %d classes moved there from the task%s; %.3g s)\n",
                     round + 1, use.moved, set.num_classes(), completion, seconds);
      }
    } else {
      out->move_message += "; the set could not be completed at the last monodromy loop's point";
      if (progress) {
        std::fprintf(stderr,
                     "trace test (round %d): the set could not be completed at the last "
                     "monodromy loop's point (%d classes moved from the task%s); testing at the "
                     "task\n",
                     round + 1, use.moved, completion);
      }
    }
  }
  if (out->moved) out->move_message.clear();
}

// The trace test's result when the probes chose no pencil (none reached W', or the cheapest
// is over the budget).
TraceTestResult NoPencilChosen(const PencilChoice& choice, std::size_t solutions,
                               const std::vector<PencilProbeReport>& probes) {
  TraceTestResult trace;
  trace.performed = true;
  trace.solutions = static_cast<std::int64_t>(solutions);
  trace.status = choice.over_budget ? TraceTestStatus::kBudget : TraceTestStatus::kNoOtherStart;
  trace.message = choice.message;
  trace.paths_tracked = choice.paths;
  if (choice.refused >= 0) {
    const PencilProbeReport& best = probes[static_cast<std::size_t>(choice.refused)];
    trace.direction = best.direction;
    trace.form = best.form;
  }
  return trace;
}

// What a test that ran out of budget adds to its message: the size and time the probe and the
// test's own rate predict.
std::string BudgetPrediction(const TraceTestResult& trace, const PencilProbeReport& probe) {
  char line[300];
  // The graph search counts single segments, the loop search whole loops.
  const double loop_paths =
      trace.other_graph.nodes > 0
          ? static_cast<double>(trace.other_graph.paths) / kSegmentsPerLoopPath
          : static_cast<double>(trace.other_monodromy.paths_tracked);
  const double rate = loop_paths / std::max(trace.seconds, 1e-3);
  const double known =
      std::max(static_cast<double>(probe.known), static_cast<double>(trace.other_solutions));
  if (!std::isfinite(probe.estimate)) {
    // No recapture in the probe's loops: W' is large, but how large is not known.
    const double at_least = PredictedTestSeconds(known, trace.solutions, std::max(rate, 1.0));
    std::snprintf(line, sizeof line,
                  "; the probe's loops recaptured too little to estimate W': it has more than "
                  "%.0f points, a test of more than %.0f s (rerun with --certify-budget 0 for no "
                  "limit)",
                  known, at_least);
    return line;
  }
  const double estimate = std::max(probe.estimate, known);
  const double predicted = PredictedTestSeconds(estimate, trace.solutions, std::max(rate, 1.0));
  std::snprintf(line, sizeof line,
                "; the probe predicted W' of about %.0f points, a test of about %.0f s in all "
                "(rerun with --certify-budget %.0f or more)",
                estimate, predicted, std::ceil(1.5 * predicted / 60) * 60);
  return line;
}

}  // namespace

void RunTraceTestFor(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                     const SolutionSet& set, const VectorXc& base, const MonodromyFlags& flags,
                     const CertifyFlags& certify, int round, bool progress,
                     CertificationResult* out, const MonodromySolver::Handover& handover) {
  out->point.clear();  // stays empty when the options are invalid
  out->move = {};
  out->move_message.clear();
  out->moved.reset();
  out->moved_parameters = base;
  TraceTestOptions options;
  std::string why;
  if (!certify.ToOptions(system, flags, round, &options, &why)) {
    out->trace = {};
    out->trace.message = why;
    return;
  }
  out->point = "task";
  if (certify.point == "random") {
    MoveForTraceTest(system, symmetries, set, base, flags, handover, round, progress, out);
  }
  const SolutionSet& tested = out->moved ? *out->moved : set;
  std::vector<VectorXc> points;
  for (int i = 0; i < tested.num_points(); ++i) points.push_back(tested.point(i));
  std::vector<VectorXc> known_other;
  std::int64_t probe_paths = 0;
  if (certify.direction == kAutoPencil || certify.budget > 0) {
    PencilChoice choice = ChooseByProbes(system, out->moved_parameters, points, options, certify,
                                         round, progress, &out->probes);
    out->chosen_probe = choice.chosen;
    probe_paths = choice.paths;
    if (choice.chosen < 0) {
      out->trace = NoPencilChosen(choice, points.size(), out->probes);
      return;
    }
    options = choice.options;
    known_other = std::move(choice.known_other);
    // What the probes left of the budget; none left: the test ends at its first check.
    options.budget_seconds =
        certify.budget > 0 ? std::max(certify.budget - choice.seconds, 1e-6) : 0;
  }
  if (progress) {
    std::fprintf(stderr, "trace test (round %d): %zu solutions, searching the other solutions W'\n",
                 round + 1, points.size());
  }
  out->trace =
      RunTraceTest(system, out->moved_parameters, points, options,
                   progress ? OtherSolutionsProgress() : MonodromyCallbacks{}, &InterruptFlag(),
                   known_other, progress ? OtherSolutionsGraphProgress() : GraphProgressCallback{});
  if (out->trace.status == TraceTestStatus::kBudget && out->chosen_probe >= 0) {
    out->trace.message +=
        BudgetPrediction(out->trace, out->probes[static_cast<std::size_t>(out->chosen_probe)]);
  }
  out->trace.paths_tracked +=
      out->move.paths + out->move.retracked + out->move.detours + probe_paths;
}

CertificationResult CertifyRun(MonodromySolver& solver, const MonodromyFlags& flags,
                               const CertifyFlags& certify, const std::string& directory,
                               MonodromyRunResult& result) {
  CertificationResult out;
  out.requested = true;
  while (true) {
    RunTraceTestFor(solver.system(), solver.symmetries(), solver.solutions(),
                    solver.base_parameters(), flags, certify, out.rounds, !flags.quiet, &out,
                    solver.LastHandover());
    if (out.point.empty()) return out;  // invalid --trace-direction or --trace-form
    ++out.rounds;
    if (!flags.quiet) {
      std::fprintf(stderr, "trace test (round %d): %s, %s, %lld other solutions%s%s\n", out.rounds,
                   VerdictWord(out.trace), ResidualText(out.trace).c_str(),
                   static_cast<long long>(out.trace.other_solutions),
                   out.trace.message.empty() ? "" : "; ", out.trace.message.c_str());
    }
    // A budget that ran out stays out: more rounds would only take longer.
    if (out.trace.passed || out.rounds >= certify.rounds || InterruptFlag().load() ||
        out.trace.status == TraceTestStatus::kBudget) {
      break;
    }
    // Not complete (or W' incomplete): more monodromy on W, then test again with a new W'.
    MonodromyState state = solver.State();
    state.stale = 0;
    MonodromyFlags more = flags;
    result = RunMonodromy(solver, more, directory, state.base_parameters, {}, &state);
    if (result.summary.termination == MonodromyTermination::kInterrupted) break;
  }
  SetScope(solver.system(), flags.seed, &out);
  if (out.trace.passed) PrintScope(out, flags.quiet);
  out.krawczyk = CertifyPoints(solver, flags);
  return out;
}

CertificationResult CertifyInherited(const MonodromySolver& solver, const MonodromyFlags& flags,
                                     const std::string& source) {
  CertificationResult out;
  out.requested = true;
  out.inherited = true;
  out.inherited_from = source;
  out.trace.solutions = solver.solutions().num_points();
  SetScope(solver.system(), flags.seed, &out);
  out.trace.message =
      "not run: the set was carried from a certified cache entry by a parameter homotopy whose "
      "endpoints are all distinct regular solutions";
  if (!flags.quiet) std::fprintf(stderr, "trace test: %s\n", out.trace.message.c_str());
  out.krawczyk = CertifyPoints(solver, flags);
  return out;
}

CertificationResult CertifyIfRequested(MonodromySolver& solver, const MonodromyFlags& flags,
                                       const CertifyFlags& certify, const std::string& directory,
                                       MonodromyRunResult& result) {
  const MonodromyTermination t = result.summary.termination;
  if (!certify.certify || t == MonodromyTermination::kInterrupted ||
      t == MonodromyTermination::kFailed) {
    return {};
  }
  return CertifyRun(solver, flags, certify, directory, result);
}

void AddCertification(const std::string& directory, const CertificationResult& c,
                      nlohmann::json& summary, const std::string& log_prefix) {
  nlohmann::json trace = {{"performed", c.trace.performed},
                          {"passed", c.trace.passed},
                          {"residual", JsonNumber(c.trace.residual)},
                          {"bending_residual", JsonNumber(c.trace.bending_residual)},
                          {"other_solutions", c.trace.other_solutions},
                          {"direction", c.trace.direction},
                          {"form", c.trace.form},
                          {"rounds", c.rounds},
                          {"paths_tracked", c.trace.paths_tracked},
                          {"pencil_retries", c.trace.pencil_retries},
                          {"other_extra_looks", c.trace.other_extra_looks},
                          {"pencil_redraws", c.trace.pencil_redraws},
                          {"path_failures", c.trace.path_failures},
                          {"status", std::string(ToString(c.trace.status))},
                          {"seconds", JsonNumber(c.trace.seconds)},
                          {"stopped_on_pass", c.trace.stopped_on_pass}};
  if (!c.trace.form_assumption.empty()) trace["form_assumption"] = c.trace.form_assumption;
  const GraphSearchSummary& graph = c.trace.other_graph;
  if (graph.nodes > 0) {
    trace["other_search"] = {{"kind", "graph"},
                             {"cycles", graph.cycles},
                             {"nodes", graph.nodes},
                             {"closures", graph.closures},
                             {"paths", graph.paths},
                             {"failures", graph.failures},
                             {"jumps", graph.jumps},
                             {"end", ToString(graph.end)},
                             {"seconds", JsonNumber(graph.wall_seconds)}};
  } else if (c.trace.performed) {
    trace["other_search"] = {{"kind", "loops"},
                             {"loops", c.trace.other_monodromy.loops.size()},
                             {"paths", c.trace.other_monodromy.paths_tracked}};
  }
  if (!c.probes.empty()) {
    nlohmann::json probes = nlohmann::json::array();
    for (std::size_t i = 0; i < c.probes.size(); ++i) {
      const PencilProbeReport& p = c.probes[i];
      probes.push_back({{"direction", p.direction},
                        {"form", p.form},
                        {"reached", p.reached},
                        {"abandoned", p.abandoned},
                        {"known", p.known},
                        {"estimate", JsonNumber(p.estimate)},
                        {"low", JsonNumber(p.low)},
                        {"high", JsonNumber(p.high)},
                        {"seconds", JsonNumber(p.seconds)},
                        {"paths", p.paths},
                        {"predicted_seconds", JsonNumber(p.predicted_seconds)},
                        {"chosen", static_cast<int>(i) == c.chosen_probe}});
    }
    trace["pencil_probes"] = probes;
  }
  if (!c.trace.message.empty()) trace["message"] = c.trace.message;
  if (!c.point.empty()) trace["point"] = c.point;
  if (!c.move_message.empty()) trace["move_message"] = c.move_message;
  if (c.inherited) {
    // Complete without a test of its own: "passed" says the set is certified complete.
    trace["passed"] = true;
    trace["inherited_from"] = c.inherited_from;
  }
  AddScope(c, trace);
  summary["trace_test"] = trace;
  summary["certified_solutions"] = c.krawczyk.certified;
  summary["certified_in_double_double"] = c.krawczyk.certified_in_double_double;
  // Point indices (set.point(i)) for the finish step's per-candidate `certified` column.
  summary["uncertified_points"] = UncertifiedPoints(c.krawczyk);
  summary["certificate_boxes_disjoint"] = c.krawczyk.boxes_disjoint;
  if (c.trace.performed && graph.nodes > 0) {
    std::string csv = "chunk,cycles,paths,failed,known_at_base,new_at_base,queued,seconds\n";
    for (const GraphSearchProgress& g : graph.chunks) {
      csv += std::to_string(g.chunk) + "," + std::to_string(g.cycles) + "," +
             std::to_string(g.paths) + "," + std::to_string(g.failed) + "," +
             std::to_string(g.known_at_base) + "," + std::to_string(g.new_at_base) + "," +
             std::to_string(g.pending) + "," + FormatNumber(g.seconds) + "\n";
    }
    WriteOutput(directory, log_prefix + "search.csv", csv);
  } else if (c.trace.performed) {
    EstimatorOptions estimator;
    const std::vector<LoopCounts> counts = Counts(c.trace.other_monodromy.loops);
    WriteOutput(directory, log_prefix + "loops.csv",
                FormatLoopsCsv(c.trace.other_monodromy.loops, EstimateLoops(counts, estimator)));
  }
}

}  // namespace synth::cli
