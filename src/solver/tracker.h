// Path tracking for parameter homotopies F(x; (1-s)·p0 + s·p1) = 0, s: 0 -> 1, complex p0, p1.
//
// Design after the tracker of HomotopyContinuation.jl (Timme 2020, "Mixed precision path
// tracking for polynomial homotopy continuation", Adv. Comput. Math.):
//  * Predictor: Taylor coefficients x1, x2, x3 of the path from Taylor-mode evaluation of the
//    tape (each one solve with the factored Jacobian), then a coordinate-wise Padé(2,1) step
//    x_i + Δs·(x1_i + Δs·x2_i / (1 - Δs·x3_i/x2_i)). The nearest Padé pole
//    τ = min_i |x2_i|/|x3_i| is a trust region: Δs never exceeds a fraction of it. The three
//    Taylor passes are incremental (Evaluator::TaylorPredictorBegin/Next): pass k computes only
//    the series coefficients k−1 and k of the tape's registers.
//  * Corrector: Newton from the prediction: update 0 with the Jacobian evaluated and factored
//    at the prediction, update 1 with it re-evaluated and factored at the corrected point
//    (refresh_jacobian: a full Newton step, and the next predictor's Taylor solves then use a
//    Jacobian within θ·|Δx₀| of the path, which makes x1..x3 accurate), further updates chord
//    steps with that factorization. Approximate-zero test: every update must contract by
//    a = 1/8 relative to the previous one; otherwise the step is rejected. This is the guard
//    against path jumping. Only the part of an update above the rounding noise of the current
//    point counts (μ, the Newton update at x, times noise_margin; at least noise_floor ·
//    corrector_tolerance): a prediction accurate to rounding level gives updates whose ratio
//    is noise, and would otherwise be rejected until the step underflows.
//  * Step size: from the predictor error (the first Newton update, local error O(Δs^4)) and
//    the estimated Lipschitz constant ω = 2θ/|Δx₀|, aiming at an error that the corrector
//    removes in a few contracting iterations (at most max_predictor_error); growth at most 10×
//    per step, halving on rejection. Norms are weighted by max(1, |x_i|), so accuracy is
//    relative for large coordinates.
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

// The linear algebra of the Jacobian.
enum class LinearSolverType {
  kAuto,   // kBlock when the system declares a block structure its Jacobian satisfies, else kDense
  kDense,  // DenseLuSolver (sparse column order), whatever the system declares
  kBlock,  // BlockSolver (src/solver/block_solver.h); the structure must be valid
};

// "auto", "dense", "block".
std::string_view ToString(LinearSolverType type);
bool LinearSolverTypeFromString(std::string_view text, LinearSolverType* type);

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
  // Largest |x_i| before a path is declared diverging.
  double divergence_norm = 1e10;
  // Endpoints whose condition estimate exceeds this are reported as kSingular.
  double max_condition = 1e12;
  // The contraction test counts only the part of an update above the rounding noise,
  // max(noise_margin · μ, noise_floor · corrector_tolerance), μ = the Newton update at the
  // current point (its accuracy; see Track).
  double noise_margin = 10.0;
  double noise_floor = 1e-4;
  // Largest weighted predictor error (first Newton update) the step control aims at.
  double max_predictor_error = 3e-2;
  // Re-evaluate and factor the Jacobian after the first Newton update of a step, so that the
  // second update is a full Newton step and the next predictor's Taylor solves use a Jacobian
  // within θ·|Δx₀| of the path instead of one at the predicted point.
  bool refresh_jacobian = true;
  // Linear solver for the Jacobian; kDense forces dense LU (e.g. to compare in a benchmark).
  LinearSolverType linear_solver = LinearSolverType::kAuto;

  bool Validate(std::string* why) const;
  // Options with every step-size limit tightened, used to re-track suspected path jumps.
  TrackerOptions Stricter() const;
};

struct PathResult {
  PathStatus status = PathStatus::kNotRun;
  VectorXc x;      // endpoint, or where the path stopped
  double s = 0.0;  // how far the path got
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

// Work counters of a Tracker, summed over every call since construction or ResetStats (for
// benchmarks and tuning).
struct TrackerStats {
  long jacobian_evaluations = 0;  // EvaluateWithJacobian
  long evaluations = 0;           // Evaluate (corrector iterations)
  long taylor_passes = 0;         // Taylor-mode passes of the predictor
  long factorizations = 0;
  long solves = 0;
  long corrector_iterations = 0;  // Newton updates inside steps (accepted or rejected)
  long trust_region_steps = 0;    // steps (tried) whose length the Padé pole limited
  long rejected_contraction = 0;  // rejections by the approximate-zero test
  long rejected_unconverged = 0;  // rejections: tolerance not reached within the iterations
  long rejected_singular = 0;     // rejections: singular Jacobian or non-finite update
  // Which bound set the predictor error target of accepted steps.
  long target_cap = 0, target_contraction = 0, target_convergence = 0;
};

// The relative accuracy of a refined solution with condition estimate κ: about κ·ε, with a
// safety factor of 10.
double AccuracyFromCondition(double condition);

// The linear solver `type` selects for the Jacobians of `evaluator` (square systems), sized
// for them; *chosen (when not null) receives kDense or kBlock. kBlock without a valid block
// structure (Evaluator::block_structure) aborts with the reason.
std::unique_ptr<LinearSolver> MakeLinearSolver(const Evaluator& evaluator, LinearSolverType type,
                                               LinearSolverType* chosen = nullptr);

// One tracker per thread: it owns a reusable workspace, so tracking allocates nothing after
// construction (beyond the endpoint copy when a PathResult is first sized).
class Tracker {
 public:
  explicit Tracker(const Evaluator& evaluator, TrackerOptions options = {});

  const TrackerOptions& options() const { return options_; }
  // A new linear_solver replaces the solver (the only allocation).
  void set_options(const TrackerOptions& options);
  // The solver in use: kDense or kBlock.
  LinearSolverType linear_solver() const { return linear_solver_; }
  const Evaluator& evaluator() const { return evaluator_; }
  const TrackerStats& stats() const { return stats_; }
  void ResetStats() { stats_ = {}; }

  // Tracks `start` (a solution at p0) to s = 1 (parameters p1).
  void Track(const VectorXc& start, const VectorXc& p0, const VectorXc& p1, PathResult& result);
  PathResult Track(const VectorXc& start, const VectorXc& p0, const VectorXc& p1);

  // Newton's method at fixed parameters p, Jacobian re-evaluated each iteration, until the
  // weighted update is below `tolerance` (relative) or `max_iterations` are used.
  RefineResult Refine(VectorXc& x, const VectorXc& p, double tolerance, int max_iterations);

 private:
  double WeightedNorm(const VectorXc& v) const;
  void UpdateWeights(const VectorXc& x);
  void SolveNegated(const VectorXc& rhs, VectorXc& out);        // out = -J^{-1} rhs
  void EvaluateJacobian(const VectorXc& x, const VectorXc& p);  // f_, jacobian_
  // 1-norm condition estimate of the row-equilibrated, column-weighted jacobian_ at x.
  double ScaledCondition(const VectorXc& x);
  void EvaluateResidual(const VectorXc& x, const VectorXc& p);  // f_
  bool FactorJacobian();

  const Evaluator& evaluator_;
  TrackerOptions options_;
  EvaluatorWorkspace eval_ws_;
  std::unique_ptr<LinearSolver> solver_;
  LinearSolverType linear_solver_ = LinearSolverType::kDense;
  int n_;
  MatrixXc jacobian_;
  VectorXc x_, x_hat_, f_, residual_, mu_update_, dx_, x1_, x2_, x3_, pade_ratio_, p_, p_step_, dp_;
  Eigen::VectorXd weights_;           // max(1, |x_i|)
  Eigen::VectorXd inverse_weights2_;  // 1 / weights_²
  TrackerStats stats_;
};

}  // namespace synth
