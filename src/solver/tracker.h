// Path tracking for parameter homotopies F(x; (1-s)·p0 + s·p1) = 0, s: 0 -> 1, complex p0, p1.
//
// Design after the tracker of HomotopyContinuation.jl (Timme 2020, "Mixed precision path
// tracking for polynomial homotopy continuation", Adv. Comput. Math.):
//  * Predictor: Taylor coefficients x1, x2, x3 of the path from Taylor-mode evaluation of the
//    tape (each one solve with the factored Jacobian), then a coordinate-wise Padé(2,1) step
//    x_i + Δs·(x1_i + Δs·x2_i / (1 - Δs·x3_i/x2_i)). The nearest Padé pole
//    τ = min_i |x2_i|/|x3_i| is a trust region: Δs never exceeds a fraction of it.
//  * Corrector: Newton from the prediction, with the Jacobian factored once at the predicted
//    point and reused for the remaining iterations and for the next predictor (one LU per
//    step). Approximate-zero test: the contraction ratio of the first two updates must not
//    exceed a = 1/8, and the updates must keep contracting; otherwise the step is rejected.
//    This is the guard against path jumping.
//  * Step size: from the predictor error (the first Newton update, local error O(Δs^4)) and
//    the estimated Lipschitz constant ω, aiming at an error that the corrector removes in a
//    few contracting iterations; growth at most 10× per step, halving on rejection.
//    Norms are weighted by max(1, |x_i|), so accuracy is relative for large coordinates.
//  * Endgame: at s = 1 full Newton refinement to ~1e-13 relative; residual and a condition
//    estimate are reported for every path.
// Every path ends with a PathStatus; failures are data, never hidden.
#pragma once

#include "src/core/types.h"
#include "src/solver/evaluator.h"
#include "src/solver/linear_solver.h"

#include <memory>
#include <string>
#include <string_view>

namespace synth {

enum class PathStatus {
  kNotRun,
  kSuccess,
  kStepSizeTooSmall,
  kTooManySteps,
  kSingular,
  kDiverged,
  kStartNotASolution,
};

std::string_view ToString(PathStatus status);
bool PathStatusFromString(std::string_view text, PathStatus* status);

struct TrackerOptions {
  // First step length in s (the segment has length 1); adapted from the first step on.
  double initial_step = 0.05;
  // A step shorter than this ends the path with kStepSizeTooSmall.
  double min_step = 1e-13;
  // Accepted plus rejected steps before kTooManySteps.
  int max_steps = 20000;
  // Largest growth factor of the step from one step to the next.
  double max_step_growth = 10.0;
  // Contraction bound a of the approximate-zero test (ratio of successive Newton updates).
  double contraction_bound = 0.125;
  // Newton iterations in one corrector call, the first included.
  int max_corrector_iterations = 4;
  // Weighted norm of the last corrector update that counts as converged mid-path.
  double corrector_tolerance = 1e-7;
  // Steps stay below this fraction of the distance to the nearest Padé pole.
  double trust_region_fraction = 0.9;
  // Final refinement at s = 1: relative update at which Newton stops, and its iteration cap.
  double final_tolerance = 1e-13;
  int max_refinement_iterations = 8;
  // Weighted norm above which a path is declared diverging.
  double divergence_norm = 1e10;
  // Endpoints whose condition estimate exceeds this are reported as kSingular.
  double max_condition = 1e12;

  bool Validate(std::string* why) const;
  // Options with every step-size limit tightened, used to re-track suspected path jumps.
  TrackerOptions Stricter() const;
};

struct PathResult {
  PathStatus status = PathStatus::kNotRun;
  VectorXc x;            // endpoint, or where the path stopped
  double s = 0.0;        // how far the path got
  int accepted_steps = 0;
  int rejected_steps = 0;
  double residual = 0.0;   // ‖F(x; p1)‖∞ after refinement
  double condition = 0.0;  // 1-norm condition estimate of ∂F/∂x at the endpoint
};

struct RefineResult {
  bool converged = false;
  int iterations = 0;
  double last_update = 0.0;  // weighted norm of the last Newton update
  double residual = 0.0;     // ‖F‖∞ at the returned point
  double condition = 0.0;    // 1-norm condition estimate at the returned point
};

// One tracker per thread: it owns a reusable workspace, so tracking allocates nothing after
// construction (beyond the endpoint copy when a PathResult is first sized).
class Tracker {
 public:
  explicit Tracker(const Evaluator& evaluator, TrackerOptions options = {});

  const TrackerOptions& options() const { return options_; }
  void set_options(const TrackerOptions& options) { options_ = options; }
  const Evaluator& evaluator() const { return evaluator_; }

  // Tracks `start` (a solution at p0) to s = 1 (parameters p1).
  void Track(const VectorXc& start, const VectorXc& p0, const VectorXc& p1, PathResult& result);
  PathResult Track(const VectorXc& start, const VectorXc& p0, const VectorXc& p1);

  // Newton's method at fixed parameters p, Jacobian re-evaluated each iteration, until the
  // weighted update is below `tolerance` (relative) or `max_iterations` are used.
  RefineResult Refine(VectorXc& x, const VectorXc& p, double tolerance, int max_iterations);

 private:
  double WeightedNorm(const VectorXc& v) const;
  void UpdateWeights(const VectorXc& x);
  void SolveNegated(const VectorXc& rhs, VectorXc& out);  // out = -J^{-1} rhs

  const Evaluator& evaluator_;
  TrackerOptions options_;
  EvaluatorWorkspace eval_ws_;
  std::unique_ptr<LinearSolver> solver_;
  int n_;
  MatrixXc jacobian_;
  VectorXc x_, x_hat_, f_, dx_, x1_, x2_, x3_, p_, p_step_, dp_, weights_;
};

}  // namespace synth
