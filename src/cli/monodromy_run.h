// Running monodromy from a command: options from flags, live progress, checkpoints, SIGINT,
// and the files every monodromy command writes (solutions.csv, parameters.csv, loops.csv,
// estimates.svg, summary.json, run.json, checkpoint).
#pragma once

#include "src/estimate/capture_recapture.h"
#include "src/parallel/cluster.h"
#include "src/solver/certify.h"
#include "src/solver/irreducibility.h"
#include "src/solver/monodromy.h"
#include "src/solver/parameter_homotopy.h"
#include "src/solver/system.h"
#include "src/solver/trace_certificate.h"
#include "src/solver/tracker.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace synth::cli {

// The defaults are the solver's and the estimators' own (one place each).
inline const MonodromyOptions kSolverDefaults{};
inline const EstimatorOptions kEstimatorDefaults{};

struct MonodromyFlags {
  std::uint64_t seed = kSolverDefaults.seed;
  int threads = kSolverDefaults.threads;
  // Stop after at least stale_loops loops in a row with nothing new, once they bound the chance
  // of a missed class by stale_bound (MonodromyOptions::stale_miss_bound: the random-permutation
  // model, corrected by the catch rate the run's late loops showed).
  int stale_loops = kSolverDefaults.stale_loops;
  double stale_bound = kSolverDefaults.stale_miss_bound;
  // MonodromyOptions::stale_min_paths: the stale loops must together track this many paths.
  std::int64_t stale_min_paths = kSolverDefaults.stale_min_paths;
  std::int64_t target_count = kSolverDefaults.target_count;
  double coverage = 0;
  double time_limit = kSolverDefaults.time_limit_seconds;
  int window = kEstimatorDefaults.window;
  std::string linear_solver = "auto";  // auto, dense or block (TrackerOptions::linear_solver)
  bool quiet = false;
  bool mpi = false;  // per invocation: not stored in run.json

  void AddTo(CLI::App& app);
  nlohmann::json ToJson() const;
  static MonodromyFlags FromJson(const nlohmann::json& json);
  MonodromyOptions ToOptions() const;
};

struct MonodromyRunResult {
  MonodromySummary summary;
  std::vector<LoopEstimates> estimates;
};

// Completeness certificate flags: the trace test after monodromy, repeated with more
// monodromy when it fails, and Krawczyk certificates of every solution.
// --trace-direction auto: probe a few pencils with short W' searches and take the cheapest.
inline constexpr std::string_view kAutoPencil = "auto";

struct CertifyFlags {
  bool certify = false;
  int rounds = 3;
  // Comma-separated parameter names; "" or "all" = all parameters; "auto" = the cheapest of a
  // few pencils by probing (kAutoPencil).
  std::string direction = std::string(kAutoPencil);
  std::string form;  // variable name; empty = a random linear form
  // The W' search stops after this many loops without a new point (and, as the main run,
  // once they bound the chance of a missed point by --stale-bound). One is enough for a large
  // W': a W' that is still incomplete makes the test fail (never pass), and the next round
  // searches again.
  int other_stale_loops = 1;
  // How W' is searched: "graph" (closure under a fixed graph of parameter points, the test
  // evaluated at each closure) or "loops" (random loops, stopped by other_stale_loops).
  std::string other_search = "graph";
  // Run the trace test on a warm-started set as well (its completeness already follows from
  // the certified cache entry; see docs/warm-start.md).
  bool test_warm_start = false;
  // Where the trace test runs: "random" moves the set by a parameter homotopy to a random
  // complex point and tests it there (a task with real data can have solutions of huge norm
  // that the test's pencil loses; at a random point they are of moderate size), falling back to
  // the task when the move fails; "task" tests at the task itself.
  std::string point = "random";
  // Wall-clock budget in seconds for each trace test (its W' search and pencil); 0 = none.
  // When even the optimistic prediction of a probe exceeds it, the test is not started; when
  // it runs out, the test ends with status "budget" (exit 3).
  double budget = 300;

  void AddTo(CLI::App& app, bool default_on);
  nlohmann::json ToJson() const;
  static CertifyFlags FromJson(const nlohmann::json& json, bool default_on);
  // Translates names into TraceTestOptions; false (with a message) for unknown names.
  bool ToOptions(const PolynomialSystem& system, const MonodromyFlags& flags, int round,
                 TraceTestOptions* options, std::string* why) const;
};

// "passed", "FAILED", "NOT FINISHED (budget)" or "interrupted", for the lines that report a test.
const char* VerdictWord(const TraceTestResult& trace);

// The search for W' can be long: callbacks that report each of its loops on stderr.
// "residual R (bending B)" of a test's verdict, or "no verdict" when the pencil was never
// evaluated (a search cut short by the budget or Ctrl-C).
std::string ResidualText(const TraceTestResult& trace);
MonodromyCallbacks OtherSolutionsProgress();
// Progress lines of the graph search for W′ (TraceTestOptions::other_search kGraph).
GraphProgressCallback OtherSolutionsGraphProgress();

// What a short W' search (OtherSolutionsProbe) says about one pencil.
struct PencilProbeReport {
  std::string direction;  // "all" or the parameter names
  std::string form;       // "random" or the variable name
  bool reached = false;
  bool abandoned = false;    // stopped once it knew more points than a cheaper pencil predicts
  std::int64_t known = 0;    // points of W' found
  double estimate = 0;       // Chapman estimate of #W' from its last loop (known if complete)
  double low = 0, high = 0;  // its 95% interval, clipped at known
  double seconds = 0;
  std::int64_t paths = 0;
  double predicted_seconds = 0;      // of the whole test, at the probe's speed
  double predicted_low_seconds = 0;  // the same at the interval's lower end
  double failure_rate = 0;           // failed paths / paths started, over the probe's loops
};

struct CertificationResult {
  bool requested = false;
  std::vector<PencilProbeReport> probes;  // of the last round
  int chosen_probe = -1;                  // index into probes of the pencil used
  // Completeness carried over from a certified set (a warm start from the solution cache whose
  // endpoints are all distinct and regular): no trace test ran, and none was needed.
  bool inherited = false;
  std::string inherited_from;  // the cache file
  TraceTestResult trace;
  // Whether the family's incidence variety was shown (or declared) irreducible. Without it a
  // passed test covers only the component through the start solution ("component" scope), and
  // the set is not certified complete.
  IrreducibilityCheck family;
  int rounds = 0;
  CertifySummary krawczyk;
  // Where the (last) test ran: "task", or "random" with the set moved there (the moved set, at
  // moved_parameters; the solution cache stores it).
  std::string point;
  std::string move_message;  // why a requested move to a random point was not made
  ParameterHomotopySummary move;
  VectorXc moved_parameters;
  std::optional<SolutionSet> moved;

  // "full" or "component" (see `family`; src/cli/certificate_scope.h).
  // "nondegenerate": not shown irreducible, but the family declares that the start component
  // holds every solution of interest (a mechanism's non-degenerate linkages).
  const char* scope() const {
    return family.shown ? "full" : family.start_component_declared ? "nondegenerate" : "component";
  }
  // The set is certified complete: the test passed (or completeness was inherited) for a
  // family shown to be irreducible.
  bool complete() const {
    return (trace.passed || inherited) && (family.shown || family.start_component_declared);
  }
};

// The parameter homotopy options of the run's flags (threads, condition cap, tracker).
ParameterHomotopyOptions HomotopyOptionsFor(const MonodromyFlags& flags);

// A random complex point near p*: each coordinate |p*_i| (floored at the monodromy loop floor
// times the root-mean-square of p*) times a complex normal, as monodromy's loop points.
VectorXc RandomComplexPoint(const VectorXc& base, const MonodromyFlags& flags, std::uint64_t seed,
                            std::uint64_t stream);

// MoveSolutionSet (src/solver/parameter_homotopy.h) with the run's flags, stopped by Ctrl-C.
MovedSet MoveSolutionSet(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                         const SolutionSet& set, const VectorXc& base, const VectorXc& point,
                         const MonodromyFlags& flags);

// The trace test of `set` (solutions at `base`) for round `round`, at the task or at a random
// complex point as certify.point says. With "random", the set's class representatives are
// moved by a parameter homotopy; when every endpoint is a distinct regular solution and the
// orbits hold the set's count, the test runs on the moved set. A pass there certifies the set at
// the task too: the random fibre then has exactly that many points, and no fibre has more
// isolated regular solutions (Morgan & Sommese 1989). Fills trace, point, move and moved.
// With a `handover` from the monodromy solver that found the set, a set whose moves to fresh
// random points fail is built at the last loop's point instead, where most classes are known
// already (see SetAtHandover in monodromy_run.cc).
void RunTraceTestFor(const PolynomialSystem& system, const std::vector<SymmetryMap>& symmetries,
                     const SolutionSet& set, const VectorXc& base, const MonodromyFlags& flags,
                     const CertifyFlags& certify, int round, bool progress,
                     CertificationResult* out, const MonodromySolver::Handover& handover = {});

// Runs the trace test on the solver's solution set; while it fails and rounds remain,
// continues monodromy (resetting the stale count) and tests again. Then certifies every
// solution by Krawczyk's method. `result` is updated with the continued monodromy.
CertificationResult CertifyRun(MonodromySolver& solver, const MonodromyFlags& flags,
                               const CertifyFlags& certify, const std::string& directory,
                               MonodromyRunResult& result);

// CertifyRun when certification was asked for and monodromy finished (not interrupted, not
// failed); otherwise a result with requested = false.
// For a set that is complete by construction (see CertificationResult::inherited): only the
// Krawczyk certificates of its points.
CertificationResult CertifyInherited(const MonodromySolver& solver, const MonodromyFlags& flags,
                                     const std::string& source);

CertificationResult CertifyIfRequested(MonodromySolver& solver, const MonodromyFlags& flags,
                                       const CertifyFlags& certify, const std::string& directory,
                                       MonodromyRunResult& result);

// Adds the certification fields to summary and writes the W' search's log into directory as
// <log_prefix>search.csv (graph search) or <log_prefix>loops.csv (loop search): a run's
// "trace_", synth certify's "certificate_", so that certifying a run directory again does not
// replace the run's own log.
void AddCertification(const std::string& directory, const CertificationResult& certification,
                      nlohmann::json& summary, const std::string& log_prefix = "trace_");

// False (after printing why) when --linear-solver block was asked for a system that declares
// no block-arrow structure: a bad flag, refused before any work.
bool CheckLinearSolver(const MonodromySolver& solver);

// The runaway detector: a diagnosis when the run cannot be producing a result, else empty.
// Either more points are known than the Bezout bound allows (numerical duplicates), or more
// than kRunawayFailureShare of the paths of two or more loops (at least kRunawayMinPaths)
// failed. RunMonodromy stops such a run as failed (exit 1) with the diagnosis. Healthy runs
// lose well under 5% of their paths; badly scaled tasks lose about half.
inline constexpr double kRunawayFailureShare = 0.25;
inline constexpr std::int64_t kRunawayMinPaths = 500;
std::string RunawayDiagnosis(const std::vector<LoopRecord>& history, std::int64_t points,
                             std::int64_t bezout_bound);

// Runs the solver from (base, starts), or resumes from `resume` when it is not null, writing
// the checkpoint in `directory` and reporting progress on stderr.
MonodromyRunResult RunMonodromy(MonodromySolver& solver, const MonodromyFlags& flags,
                                const std::string& directory, const VectorXc& base,
                                const std::vector<VectorXc>& starts, const MonodromyState* resume);

// Writes solutions.csv, parameters.csv, loops.csv, estimates.svg and returns the summary JSON
// (the caller adds its own fields and writes it with WriteSummary).
nlohmann::json WriteMonodromyOutputs(const std::string& directory, const PolynomialSystem& system,
                                     const MonodromySolver& solver,
                                     const MonodromyRunResult& result, const MonodromyFlags& flags,
                                     const CertificationResult* certification = nullptr);
bool WriteSummary(const std::string& directory, const nlohmann::json& summary);

// False (after printing why) when --trace-direction or --trace-form names no parameter or
// variable of `system`: checked before any work, as every other flag.
bool CheckCertifyFlags(const CertifyFlags& certify, const PolynomialSystem& system,
                       const MonodromyFlags& flags);

// Exit code for a finished run: 130 when interrupted, 1 when it failed, else
// CertificationExitCode of a requested certificate, else 0.
int ExitCodeFor(const MonodromySummary& summary,
                const CertificationResult* certification = nullptr);

// The exit code a certificate gives a set, the same for a run and for `synth certify`:
// 3 when completeness is not certified (the trace test failed, ran out of its budget, or
// covers only the start component) or a class has fewer points than its orbit (short_orbits),
// 130 when the test was cut short by Ctrl-C, else 0. A point that Krawczyk's method does not
// certify does not make exit 3: exit 0 promises that no solution is missing, and such a point
// is still one of the set's (it is flagged in solutions.csv, in linkages.csv and on stderr;
// docs/certificates.md, "Exit codes").
int CertificationExitCode(const CertificationResult& certification, std::int64_t short_orbits);

// The indices (into the solver's points, set.point(i)) of the points whose Krawczyk
// certificate failed, ascending. summary.json lists them as "uncertified_points".
std::vector<int> UncertifiedPoints(const CertifySummary& krawczyk);

// What linkages.csv's `certified` column says of the candidate decoded from point `point`,
// from the summary WriteMonodromyOutputs returned: "true" or "false", or "" when no per-point
// certificates were computed (--no-certify).
std::string PointCertifiedColumn(const nlohmann::json& summary, int point);

// One line for stderr: how many points Krawczyk's method did not certify and why, and `where`
// they are marked; "" when every point is certified.
std::string UncertifiedPointsWarning(const CertifySummary& krawczyk, const std::string& where);

inline constexpr const char* kCheckpointFile = "checkpoint.txt";

// Reads DIR/checkpoint.txt and checks that it belongs to `system` and `seed`; prints why and
// returns nullopt otherwise.
std::optional<MonodromyState> LoadCheckpoint(const std::string& directory,
                                             const PolynomialSystem& system, std::uint64_t seed);

// The relative (weighted) size of one Newton update at x for parameters p: near the rounding
// error for a regular solution written in full precision, many orders of magnitude larger for
// a point with one changed digit; infinity at a singular Jacobian or a non-finite point.
double NewtonUpdateAt(Tracker& tracker, const VectorXc& x, const VectorXc& p);
// The largest NewtonUpdateAt accepted for a point that claims to be a solution.
inline constexpr double kMaxSolutionUpdate = 1e-6;

// True when every stored class representative of `state` is a solution of `system` at its
// base parameters (one Newton update, relative, below 1e-6); otherwise prints which one is not
// and returns false. LoadCheckpoint applies it.
bool VerifyCheckpointSolutions(const PolynomialSystem& system, const MonodromyState& state,
                               const std::string& path);

// Resumes `solver` from `state` (printing what is resumed) and returns the run's result.
MonodromyRunResult ResumeRun(MonodromySolver& solver, const MonodromyFlags& flags,
                             const std::string& directory, const MonodromyState& state);
std::string CheckpointFingerprint(const PolynomialSystem& system, std::uint64_t seed);

// With --mpi: joins the MPI job. On a worker rank (rank > 0) this tracks paths for rank 0
// until rank 0 is done and returns false with *exit_code set: the command returns it at once
// and writes nothing. Rank 0 (and every run without --mpi) gets true and goes on; with --mpi
// `*cluster` is set and its trackers go to the solver (AttachCluster). A failure to join
// prints why and returns false with kExitBadInput.
bool JoinClusterIfRequested(const MonodromyFlags& flags, const PolynomialSystem& system,
                            std::unique_ptr<Cluster>* cluster, int* exit_code);
void AttachCluster(const std::unique_ptr<Cluster>& cluster, MonodromySolver& solver);

// The --mpi flag (for commands whose other monodromy flags come from run.json).
void AddMpiFlag(CLI::App& app, bool* mpi);

}  // namespace synth::cli
