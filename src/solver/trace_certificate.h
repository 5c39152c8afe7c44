// The multihomogeneous trace test: certifies that a set W of solutions of F(x; p*) = 0 is
// complete (Leykin, Rodriguez, Sottile 2018, "Trace test", Arnold Math. J. 4; used as a
// stopping criterion in Hauenstein & Sherman 2020, §4; as HomotopyContinuation.jl's
// verify_solution_completeness).
//
// Pick a parameter direction v and an affine form ℓ(x) = a·x − 1. The auxiliary system in
// (x, λ) with pencil parameter t,
//     G(x, λ; t) = [ F(x; p* + λ v) ; ℓ(x)·λ + t ],
// has at t = 0 the solutions (w, 0), w ∈ W, plus the "other solutions"
//     W′ = {(x, λ) : F(x; p* + λ v) = 0, ℓ(x) = 0},
// which are found by monodromy (with their own loop log). All points are tracked from t = 0 to
// a random t1, and their velocities at t = 0 come from the implicit function theorem; with T(t)
// the sum of the points' coordinates (or of the form's variables and λ, see form_assumption),
// the set is complete exactly when T moves linearly: T(t1) = T(0) + t1·T′(0). The reported
// residual is the norm of the difference relative to Σ‖point‖. It assumes the solution set is one
// irreducible component (transitive monodromy) and that W′ is complete; a missing point of W or W′
// makes the test fail.
//
// The W′ search and the pencil run together: after every W′ loop the pencil paths of the points
// it found are tracked and the test is evaluated, and the search stops at the first pass that
// follows a loop which recaptured nearly all of its starts (stop_recapture). Stale loops, the
// main run's stopping rule, then only end a search that never passes.
//
// The auxiliary family moves only the coefficients of the form's support: one coefficient for a
// form on a single variable, so that its start point (tracked from a generic member to the
// base) stays in the family whose general member the base is.
#pragma once

#include "src/core/types.h"
#include "src/solver/graph_search.h"
#include "src/solver/monodromy.h"
#include "src/solver/system.h"

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

enum class TraceTestStatus {
  kNotRun,
  kPassed,
  kFailed,        // the trace is not linear, a pencil path failed or two endpoints coincide
  kBudget,        // the time budget ran out before a verdict
  kInterrupted,   // the interrupt flag was raised
  kNoOtherStart,  // no point of W′ could be reached
};

std::string_view ToString(TraceTestStatus status);

// How the W′ search runs.
enum class OtherSearch {
  // Closure under a fixed graph of parameter points (graph_search.h): one path per point of
  // W′ per edge, the test evaluated at each closure, one more cycle when it fails.
  kGraph,
  // MonodromySolver's random loops, stopped on its stale-loop rule or a passing evaluation
  // after a loop that recaptured stop_recapture of its endpoints.
  kLoops,
};

using GraphProgressCallback = std::function<void(const GraphSearchProgress&)>;

struct TraceTestOptions {
  std::uint64_t seed = 1;
  // Parameters moved by the pencil (indices into the system's parameters); empty = all.
  std::vector<int> direction_parameters;
  // Variables of the form ℓ(x) = Σ c_k·x_k − 1 (random c_k scaled to the solutions); empty =
  // every variable.
  std::vector<int> form_variables;
  // Why the form's variables x_S determine a solution (the projection of the curve to
  // (x_S, λ) is birational). When set, the trace sums x_S and λ only. The trace of a
  // coordinate is linear in t only where its poles on the curve are poles of ℓ(x)·λ, which
  // holds for the form's own variables but not in general for the others, so a form on a few
  // variables (a much smaller W′) passes only with this restriction; the test is then the
  // trace test of the curve's image in (x_S, λ), which speaks for the curve itself because
  // the projection is birational. Points of W ∪ W′ with the same (x_S, λ) fail the test.
  // Empty: the trace sums every coordinate (valid for any form; a form on a few variables
  // then fails complete sets).
  std::string form_assumption;
  // The set is declared complete when both residuals are below this. Complete sets give
  // 1e-15 to 1e-11 on the Σ‖point‖ scale; a W′ missing one small point among large ones gave
  // 8.8e-12 there and 2.1e-10 on the bending scale (docs/certificates.md).
  double pass_threshold = 1e-10;
  // A passing evaluation ends the W′ search only after a loop in which at least this fraction
  // of its endpoints were known points, i.e. when its Lincoln–Petersen estimate puts at most a
  // fraction 1 − stop_recapture of W′ outside the known points, so that a lucky pass of a set
  // that is still visibly short is not taken. 0 = never stop early (the search ends on stale
  // loops).
  double stop_recapture = 0.999;
  // Wall-clock budget of the W′ search and the pencil in seconds; 0 = none.
  double budget_seconds = 0;
  // Monodromy for W′ (its tracker, tolerance, threads and seed serve the graph search too).
  MonodromyOptions monodromy;
  OtherSearch other_search = OtherSearch::kGraph;
  // The graph search's cycles at the start, and at most after failed closures.
  int graph_cycles = 2;
  int graph_max_cycles = 40;
  // A failing closure adds a cycle until cycles that found no new point of W′ in a row have
  // tracked this many paths together (at least one such cycle): a short W fails every
  // closure, and a large W′ is complete after its first, while the cycles of a small family
  // move few points each (Katsura-6: 54 or 56 of 64 after two).
  std::int64_t graph_stale_min_paths = 2000;
  // Start the W′ search also from one path out of each point of W (SeedOtherPoints in
  // trace_certificate.cc): #W single segments in place of the search's first, growing loops.
  bool seed_from_solutions = true;
  // When the test fails although every pencil path succeeded, the W′ search continues (as
  // many stale loops again) up to this many times; the points it adds are tracked and the test
  // evaluated again. 0 = report the first verdict.
  int other_extra_looks = 1;
  // When pencil paths fail (after their detours) and the test does not pass, or the verdict
  // misses only narrowly on the bending scale, the whole pencil is tracked again with a new
  // value t1, up to this many times in all (during the W′ search and after it), for sets of
  // at most pencil_redraw_max_points points (W and W′ together). 0 = never.
  int pencil_redraws = 2;
  std::int64_t pencil_redraw_max_points = 200000;
  bool Validate(std::string* why) const;
};

struct TraceTestResult {
  bool performed = false;
  bool passed = false;
  TraceTestStatus status = TraceTestStatus::kNotRun;
  bool evaluated = false;  // the pencil was evaluated (residuals below are a verdict's)
  double residual = 0;     // linearity defect relative to Σ‖point‖
  // The same defect relative to Σ‖d_k‖, d_k the k-th point's own departure from linear
  // motion: a missing point of small norm shows here as ‖d_z‖/Σ‖d_k‖ however large the others.
  double bending_residual = 0;
  std::int64_t solutions = 0;        // #W
  std::int64_t other_solutions = 0;  // #W′
  std::int64_t paths_tracked = 0;    // pencil paths plus W′ monodromy paths
  std::int64_t path_failures = 0;
  std::int64_t pencil_retries = 0;  // pencil paths tried again after a failure
  int other_extra_looks = 0;     // further W′ searches (or graph cycles) after a failing verdict
  int pencil_redraws = 0;        // whole pencils tracked again after failed paths
  bool stopped_on_pass = false;  // the W′ search ended at a passing evaluation
  double seconds = 0;            // W′ search and pencil
  std::string direction;         // "all" or the parameter names
  std::string form;              // "random" or the variable names
  std::string form_assumption;   // options.form_assumption when the trace used it
  std::string message;
  // The loop log of the W′ search (kLoops); with kGraph only its path counts and termination.
  MonodromySummary other_monodromy;
  GraphSearchSummary other_graph;  // the W′ search (kGraph)
};

// Runs the test for the claimed solution set W (every point, not just class
// representatives) at parameters p_star. known_other: points of W′ already found for the same
// options (a probe's), which start its search.
TraceTestResult RunTraceTest(const PolynomialSystem& system, const VectorXc& p_star,
                             const std::vector<VectorXc>& solutions,
                             const TraceTestOptions& options,
                             const MonodromyCallbacks& other_callbacks = {},
                             const std::atomic<bool>* interrupt = nullptr,
                             const std::vector<VectorXc>& known_other = {},
                             const GraphProgressCallback& graph_progress = {});

// A short W′ search for one pencil, to estimate #W′ (and so the cost of the test) before
// committing to it: the same auxiliary family and start as RunTraceTest with these options,
// stopped after max_loops loops, after max_seconds, or once a loop recaptured at least
// min_recaptured of its starts (enough for a capture–recapture estimate).
struct OtherSolutionsProbeOptions {
  int max_loops = 14;
  double max_seconds = 30;
  std::int64_t min_recaptured = 40;
  // ...or once more than this many points are known (another pencil's W' is predicted to be
  // smaller, so this one cannot win); 0 = no such stop.
  std::int64_t abandon_above = 0;
};

struct OtherSolutionsProbe {
  bool reached = false;    // a point of W′ was reached
  bool abandoned = false;  // stopped on abandon_above
  std::string direction;
  std::string form;
  MonodromySummary search;       // its loop log and paths
  std::vector<VectorXc> points;  // the points of W′ it found (RunTraceTest's known_other)
  double seconds = 0;
};

OtherSolutionsProbe ProbeOtherSolutions(const PolynomialSystem& system, const VectorXc& p_star,
                                        const std::vector<VectorXc>& solutions,
                                        const TraceTestOptions& options,
                                        const OtherSolutionsProbeOptions& probe,
                                        const std::atomic<bool>* interrupt = nullptr);

}  // namespace synth
