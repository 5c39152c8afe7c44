#include "src/solver/tracker.h"

#include "src/core/check.h"

#include "src/solver/block_solver.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace synth {

std::string_view ToString(PathStatus status) {
  switch (status) {
    case PathStatus::kNotRun:
      return "not_run";
    case PathStatus::kSuccess:
      return "success";
    case PathStatus::kStepSizeTooSmall:
      return "step_size_too_small";
    case PathStatus::kTooManySteps:
      return "too_many_steps";
    case PathStatus::kSingular:
      return "singular";
    case PathStatus::kDiverged:
      return "diverged";
    case PathStatus::kStartNotASolution:
      return "start_not_a_solution";
  }
  return "unknown";
}

bool PathStatusFromString(std::string_view text, PathStatus* status) {
  for (PathStatus s : {PathStatus::kNotRun, PathStatus::kSuccess, PathStatus::kStepSizeTooSmall,
                       PathStatus::kTooManySteps, PathStatus::kSingular, PathStatus::kDiverged,
                       PathStatus::kStartNotASolution}) {
    if (ToString(s) == text) {
      *status = s;
      return true;
    }
  }
  return false;
}

std::string_view ToString(LinearSolverType type) {
  switch (type) {
    case LinearSolverType::kAuto:
      return "auto";
    case LinearSolverType::kDense:
      return "dense";
    case LinearSolverType::kBlock:
      return "block";
  }
  return "unknown";
}

bool LinearSolverTypeFromString(std::string_view text, LinearSolverType* type) {
  for (LinearSolverType t :
       {LinearSolverType::kAuto, LinearSolverType::kDense, LinearSolverType::kBlock}) {
    if (ToString(t) == text) {
      *type = t;
      return true;
    }
  }
  return false;
}

double AccuracyFromCondition(double condition) {
  return std::isfinite(condition) ? 10.0 * condition * std::numeric_limits<double>::epsilon() : 0.0;
}

std::unique_ptr<LinearSolver> MakeLinearSolver(const Evaluator& evaluator, LinearSolverType type,
                                               LinearSolverType* chosen) {
  const int n = evaluator.num_variables();
  const BlockStructure& structure = evaluator.block_structure();
  SYNTH_CHECK(!(type == LinearSolverType::kBlock && structure.empty()), "MakeLinearSolver",
              "block solver asked for, but " +
                  (evaluator.block_structure_error().empty()
                       ? std::string("the system declares no block structure")
                       : "its block structure is invalid: " + evaluator.block_structure_error()));
  if (type != LinearSolverType::kDense && !structure.empty()) {
    if (chosen) *chosen = LinearSolverType::kBlock;
    return std::make_unique<BlockSolver>(structure, n, evaluator.jacobian_positions());
  }
  if (chosen) *chosen = LinearSolverType::kDense;
  // Sparse columns first: the Jacobians of block-structured systems then fill in little.
  auto lu = std::make_unique<DenseLuSolver>(n);
  if (evaluator.num_equations() == n) {
    lu->SetColumnOrder(DenseLuSolver::SparseColumnOrder(n, evaluator.jacobian_positions()));
  }
  return lu;
}

bool TrackerOptions::Validate(std::string* why) const {
  auto fail = [why](const char* field, const char* expected) {
    if (why) *why = std::string(field) + " must be " + expected;
    return false;
  };
  if (!(initial_step > 0 && initial_step <= 1)) return fail("initial_step", "in (0, 1]");
  if (!(min_step > 0 && min_step < initial_step)) return fail("min_step", "in (0, initial_step)");
  if (max_steps < 1) return fail("max_steps", ">= 1");
  if (!(max_step_growth > 1)) return fail("max_step_growth", "> 1");
  if (!(contraction_bound > 0 && contraction_bound < 1)) {
    return fail("contraction_bound", "in (0, 1)");
  }
  if (max_corrector_iterations < 2) return fail("max_corrector_iterations", ">= 2");
  if (!(corrector_tolerance > 0)) return fail("corrector_tolerance", "> 0");
  if (!(trust_region_fraction > 0 && trust_region_fraction < 1)) {
    return fail("trust_region_fraction", "in (0, 1)");
  }
  if (!(final_tolerance > 0)) return fail("final_tolerance", "> 0");
  if (max_refinement_iterations < 1) return fail("max_refinement_iterations", ">= 1");
  if (!(divergence_norm > 1)) return fail("divergence_norm", "> 1");
  if (!(max_condition > 1)) return fail("max_condition", "> 1");
  if (!(noise_margin >= 0)) return fail("noise_margin", ">= 0");
  if (!(noise_floor >= 0 && noise_floor < 1)) return fail("noise_floor", "in [0, 1)");
  if (!(max_predictor_error > 0)) return fail("max_predictor_error", "> 0");
  return true;
}

TrackerOptions TrackerOptions::Stricter() const {
  TrackerOptions o = *this;
  o.initial_step = std::max(initial_step * 0.1, min_step * 10);
  o.max_step_growth = std::min(max_step_growth, 2.0);
  o.contraction_bound = contraction_bound * 0.5;
  o.corrector_tolerance = corrector_tolerance * 0.01;
  o.trust_region_fraction = trust_region_fraction * 0.5;
  o.max_predictor_error = max_predictor_error * 0.1;
  o.max_steps = max_steps * 4;
  return o;
}

Tracker::Tracker(const Evaluator& evaluator, TrackerOptions options)
    : evaluator_(evaluator),
      options_(options),
      eval_ws_(evaluator.MakeWorkspace()),
      n_(evaluator.num_variables()) {
  solver_ = MakeLinearSolver(evaluator, options_.linear_solver, &linear_solver_);
  jacobian_.resize(n_, n_);
  for (VectorXc* v :
       {&x_, &x_hat_, &f_, &residual_, &mu_update_, &dx_, &x1_, &x2_, &x3_, &pade_ratio_}) {
    v->resize(n_);
  }
  weights_.setOnes(n_);
  inverse_weights2_.setOnes(n_);
  for (VectorXc* v : {&p_, &p_step_, &dp_}) v->resize(evaluator.num_parameters());
}

void Tracker::set_options(const TrackerOptions& options) {
  const bool new_solver = options.linear_solver != options_.linear_solver;
  options_ = options;
  if (new_solver) solver_ = MakeLinearSolver(evaluator_, options_.linear_solver, &linear_solver_);
}

namespace {

// a / b for b ≠ 0 of moderate size, without the scaling and NaN recovery of the C99 complex
// division (a library call).
inline Complex Divide(Complex a, Complex b) {
  const double d = b.real() * b.real() + b.imag() * b.imag();
  return {(a.real() * b.real() + a.imag() * b.imag()) / d,
          (a.imag() * b.real() - a.real() * b.imag()) / d};
}

}  // namespace

double Tracker::WeightedNorm(const VectorXc& v) const {
  // max_i |v_i| / w_i, with one square root (std::abs of a complex number is hypot: slow).
  double norm2 = 0.0;
  double poison = 0.0;  // becomes NaN when an entry is NaN or infinite (callers test isfinite)
  for (int i = 0; i < n_; ++i) {
    const double a = (v[i].real() * v[i].real() + v[i].imag() * v[i].imag()) * inverse_weights2_[i];
    norm2 = a > norm2 ? a : norm2;
    poison += a * 0.0;
  }
  return std::sqrt(norm2) + poison;
}

void Tracker::UpdateWeights(const VectorXc& x) {
  for (int i = 0; i < n_; ++i) {
    const double m2 = x[i].real() * x[i].real() + x[i].imag() * x[i].imag();
    const double w2 = m2 > 1.0 ? m2 : 1.0;
    weights_[i] = std::sqrt(w2);
    inverse_weights2_[i] = 1.0 / w2;
  }
}

void Tracker::EvaluateJacobian(const VectorXc& x, const VectorXc& p) {
  ++stats_.jacobian_evaluations;
  evaluator_.EvaluateWithJacobian(x.data(), p.data(), f_.data(), jacobian_.data(), eval_ws_);
}

void Tracker::EvaluateResidual(const VectorXc& x, const VectorXc& p) {
  ++stats_.evaluations;
  evaluator_.Evaluate(x.data(), p.data(), f_.data(), eval_ws_);
}

bool Tracker::FactorJacobian() {
  ++stats_.factorizations;
  return solver_->Factor(jacobian_);
}

void Tracker::SolveNegated(const VectorXc& rhs, VectorXc& out) {
  ++stats_.solves;
  solver_->SolveNegated(rhs, out);
}

// Condition of the scaled Jacobian R·J·W at x (jacobian_ must hold J(x)): columns weighted like
// the norm (W = diag of max(1, |x_i|)), rows equilibrated. This measures the sensitivity of the
// solution in the weighted norm the tracker uses, independent of the units of variables and
// equations. Overwrites jacobian_ and the factorization.
double Tracker::ScaledCondition(const VectorXc& x) {
  UpdateWeights(x);
  for (int j = 0; j < n_; ++j) jacobian_.col(j) *= weights_[j];
  for (int i = 0; i < n_; ++i) {
    double row2 = 0.0;
    for (int j = 0; j < n_; ++j) row2 = std::max(row2, std::norm(jacobian_(i, j)));
    if (row2 > 0) jacobian_.row(i) /= std::sqrt(row2);
  }
  if (!FactorJacobian()) return std::numeric_limits<double>::infinity();
  const double rcond = solver_->ReciprocalCondition();
  return rcond > 0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
}

RefineResult Tracker::Refine(VectorXc& x, const VectorXc& p, double tolerance, int max_iterations) {
  RefineResult result;
  UpdateWeights(x);
  for (int it = 0; it < max_iterations; ++it) {
    EvaluateJacobian(x, p);
    if (!FactorJacobian()) {
      result.residual = f_.cwiseAbs().maxCoeff();
      result.condition = std::numeric_limits<double>::infinity();
      return result;
    }
    SolveNegated(f_, dx_);
    x += dx_;
    result.iterations = it + 1;
    result.last_update = WeightedNorm(dx_);
    if (!std::isfinite(result.last_update)) break;
    if (result.last_update <= tolerance) {
      result.converged = true;
      break;
    }
  }
  EvaluateJacobian(x, p);
  result.residual = f_.cwiseAbs().maxCoeff();
  result.condition = ScaledCondition(x);
  return result;
}

PathResult Tracker::Track(const VectorXc& start, const VectorXc& p0, const VectorXc& p1) {
  PathResult result;
  Track(start, p0, p1, result);
  return result;
}

void Tracker::Track(const VectorXc& start, const VectorXc& p0, const VectorXc& p1,
                    PathResult& result) {
  const TrackerOptions& o = options_;
  result.status = PathStatus::kNotRun;
  result.accepted_steps = 0;
  result.rejected_steps = 0;
  result.s = 0.0;
  dp_ = p1 - p0;
  x_ = start;

  // The start must be a (nearly exact) regular solution at p0: a few Newton steps polish it
  // and factor the Jacobian for the first predictor. Newton's updates stall at about the
  // accuracy κ·ε of an ill-conditioned point, so a start whose last update is within that
  // accuracy is one too (the trace test's pencil lost points of norm 1e5 to a fixed 1e-8).
  {
    UpdateWeights(x_);
    bool ok = false;
    bool factored = false;
    double update = std::numeric_limits<double>::infinity();
    for (int it = 0; it < 3; ++it) {
      EvaluateJacobian(x_, p0);
      factored = FactorJacobian();
      if (!factored) break;
      SolveNegated(f_, dx_);
      update = WeightedNorm(dx_);
      if (!(update < 1e-4)) break;
      x_ += dx_;
      if (update < 1e-12) {
        ok = true;
        break;
      }
      ok = update < 1e-8;
    }
    if (!ok && factored && update < 1e-4) {
      // The condition in the tracker's weighted norm, as endpoints are judged: a start that a
      // path ended at must be one a path can leave (a W′ point of norm 3e8 of the six-pose
      // Watt I pencil failed the unscaled condition).
      EvaluateJacobian(x_, p0);
      const double condition = ScaledCondition(x_);
      ok = condition <= o.max_condition && update <= AccuracyFromCondition(condition);
    }
    if (!ok) {
      result.status = PathStatus::kStartNotASolution;
      result.x = x_;
      return;
    }
    EvaluateJacobian(x_, p0);
    FactorJacobian();
  }

  double s = 0.0;
  double step = o.initial_step;
  double omega = 0.0;  // Lipschitz estimate from the last corrector that measured it
  const double a = o.contraction_bound;
  bool first_step = true;

  while (true) {
    if (result.accepted_steps + result.rejected_steps >= o.max_steps) {
      result.status = PathStatus::kTooManySteps;
      break;
    }
    // Taylor coefficients of the path at (x, s), with the current factorization. Pass 1 also
    // yields F(x) at no cost: the Newton update it gives is the accuracy μ of x (its error
    // plus the rounding noise of one update), the scale below which update ratios mean
    // nothing.
    p_ = p0 + s * dp_;
    evaluator_.TaylorPredictorBegin(x_.data(), p_.data(), dp_.data(), f_.data(), eval_ws_,
                                    residual_.data());
    SolveNegated(f_, x1_);
    evaluator_.TaylorPredictorNext(x1_.data(), f_.data(), eval_ws_);
    SolveNegated(f_, x2_);
    evaluator_.TaylorPredictorNext(x2_.data(), f_.data(), eval_ws_);
    SolveNegated(f_, x3_);
    stats_.taylor_passes += 3;
    // μ is needed only when an update ratio fails the contraction test; solved for then.
    double noise = -1.0;
    auto noise_level = [&]() {
      if (noise < 0.0) {
        SolveNegated(residual_, mu_update_);
        const double mu = WeightedNorm(mu_update_);
        noise = std::max(std::isfinite(mu) ? o.noise_margin * mu : 0.0,
                         o.noise_floor * o.corrector_tolerance);
      }
      return noise;
    };

    double pole = std::numeric_limits<double>::infinity();
    double x3_norm = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double a2 = std::sqrt(std::norm(x2_[i]));
      const double a3 = std::sqrt(std::norm(x3_[i]));
      x3_norm = std::max(x3_norm, a3 / weights_[i]);
      if (a3 > 0 && a2 > 1e-12 * weights_[i]) pole = std::min(pole, a2 / a3);
      pade_ratio_[i] = a2 > 1e-12 * weights_[i] ? Divide(x3_[i], x2_[i]) : Complex(0.0);
    }
    if (first_step) {
      // A first step whose cubic term is about the corrector's comfortable error.
      if (x3_norm > 0) step = std::min(step, std::cbrt(1e-4 / x3_norm));
      step = std::max(step, 100 * o.min_step);
      first_step = false;
    }

    // Inner loop: predict and correct at s + ds, shrinking ds until the corrector accepts.
    bool accepted = false;
    while (!accepted) {
      if (result.accepted_steps + result.rejected_steps >= o.max_steps) break;
      double ds = std::min(step, o.trust_region_fraction * pole);
      if (ds < step) ++stats_.trust_region_steps;
      bool to_end = false;
      if (ds >= 1.0 - s) {
        ds = 1.0 - s;
        to_end = true;
      }
      if (ds < o.min_step) break;
      // Padé(2,1) per coordinate, x + ds·(x1 + ds·x2 / (1 − ds·x3/x2)); Taylor where the
      // quadratic term vanishes (pade_ratio_ = x3/x2, or 0 there).
      for (int i = 0; i < n_; ++i) {
        const Complex c2 = x2_[i];
        if (pade_ratio_[i] != Complex(0.0)) {
          x_hat_[i] = x_[i] + ds * (x1_[i] + ds * Divide(c2, 1.0 - ds * pade_ratio_[i]));
        } else {
          x_hat_[i] = x_[i] + ds * (x1_[i] + ds * (c2 + ds * x3_[i]));
        }
      }
      const double s_next = to_end ? 1.0 : s + ds;
      if (to_end) {
        p_step_ = p1;
      } else {
        p_step_ = p0 + s_next * dp_;
      }

      // Corrector. Update 0: Newton with the Jacobian at the prediction. Update 1: Newton
      // again with the Jacobian re-evaluated (refresh_jacobian) or the chord step. Further
      // updates: chord steps with the last factorization.
      EvaluateJacobian(x_hat_, p_step_);
      bool ok = FactorJacobian();
      double n0 = 0.0;
      double theta = 0.0;
      if (ok) {
        SolveNegated(f_, dx_);
        ++stats_.corrector_iterations;
        n0 = WeightedNorm(dx_);
        x_hat_ += dx_;
        ok = std::isfinite(n0);
      }
      double previous = n0;
      bool theta_measured = false;
      bool converged = false;
      bool contraction_failed = false;
      // The corrected point must be accurate well below the next predictor error target,
      // which shrinks with the nonlinearity ω; otherwise the error carried into the next step
      // dominates its predictor error and the step size collapses.
      double tolerance = o.corrector_tolerance;
      int max_iterations = o.max_corrector_iterations;
      for (int it = 1; ok && it < max_iterations; ++it) {
        if (it == 1 && o.refresh_jacobian) {
          EvaluateJacobian(x_hat_, p_step_);
          if (!FactorJacobian()) {
            ok = false;
            break;
          }
        } else {
          EvaluateResidual(x_hat_, p_step_);
        }
        SolveNegated(f_, dx_);
        ++stats_.corrector_iterations;
        const double update = WeightedNorm(dx_);
        x_hat_ += dx_;
        if (!std::isfinite(update)) {
          ok = false;
          break;
        }
        const double ratio = previous > 0 ? update / previous : 0.0;
        // Approximate-zero test: contraction by at least a at every iteration. Only the part
        // of the update above the rounding noise of x (noise_margin·μ) counts: a prediction
        // accurate to the noise level gives updates whose ratio is rounding. (The factorization
        // used for μ is the current one, at a point within the step of x: good enough for a
        // noise scale.)
        const bool contracts = update <= a * previous || update <= 1e-14;
        if (it == 1) {
          theta = ratio;
          // A second update at the rounding noise says nothing about ω.
          theta_measured = update > o.corrector_tolerance || update > 10.0 * noise_level();
          if (theta_measured && theta > 0) {
            const double needed = 1e-3 * 0.5 * a / (2.0 * theta / n0);
            if (needed < tolerance) {
              // Not below what rounding allows at this point.
              tolerance = std::max({needed, noise_level(), 1e-14});
              max_iterations = o.max_corrector_iterations + 3;
            }
          }
        }
        if (!contracts && update > a * previous + noise_level()) {
          ok = false;
          ++stats_.rejected_contraction;
          contraction_failed = true;
          break;
        }
        if (update <= tolerance) {
          converged = true;
          break;
        }
        previous = update;
      }
      if (!ok || !converged) {
        ++result.rejected_steps;
        if (!ok && !contraction_failed) ++stats_.rejected_singular;
        if (ok) ++stats_.rejected_unconverged;
        step = ds * 0.5;
        // The factorization now belongs to a rejected point; the Taylor coefficients at
        // (x, s) are still valid, so the next prediction reuses them.
        continue;
      }

      // Accept.
      accepted = true;
      ++result.accepted_steps;
      x_ = x_hat_;
      s = s_next;
      UpdateWeights(x_);
      if (theta_measured) omega = n0 > 0 ? 2.0 * theta / n0 : 0.0;
      // Predictor error target: the corrector contracts comfortably (θ ≈ a/4) and converges to
      // the tolerance within its iterations.
      double target = o.max_predictor_error;
      if (omega > 0) {
        const int k = o.max_corrector_iterations;
        const double t2 = 0.5 * a / omega;
        // Chord Newton: update k−1 ~ ω^(k−1) n0^k. With the refreshed Jacobian, updates 1 and
        // 2 are (nearly) Newton steps: update 2 ~ (ω/2)³ n0⁴, reached one iteration early.
        const double t3 = o.refresh_jacobian
                              ? std::pow(o.corrector_tolerance * std::pow(2.0 / omega, 3), 0.25)
                              : std::pow(o.corrector_tolerance / std::pow(omega, k - 1), 1.0 / k);
        if (target <= t2 && target <= t3)
          ++stats_.target_cap;
        else if (t2 <= t3)
          ++stats_.target_contraction;
        else
          ++stats_.target_convergence;
        target = std::min({target, t2, t3});
      } else {
        ++stats_.target_cap;
      }
      double factor = o.max_step_growth;
      if (n0 > 0 && theta_measured) {
        factor = std::min(factor, 0.9 * std::pow(target / n0, 0.25));
      }
      factor = std::max(factor, 0.5);
      step = std::min(1.0, ds * factor);
      if (to_end) break;
    }
    if (!accepted) {
      result.status = result.accepted_steps + result.rejected_steps >= o.max_steps
                          ? PathStatus::kTooManySteps
                          : PathStatus::kStepSizeTooSmall;
      break;
    }
    // Diverging: a coordinate beyond divergence_norm (the weighted norm of x itself is at most
    // 1 with weights max(1, |x_i|)), or not finite.
    const double bound2 = o.divergence_norm * o.divergence_norm;
    bool bounded = true;
    for (int i = 0; i < n_; ++i) bounded = bounded && std::norm(x_[i]) <= bound2;  // NaN: false
    if (!bounded) {
      result.status = PathStatus::kDiverged;
      break;
    }
    if (s >= 1.0) {
      result.status = PathStatus::kSuccess;
      break;
    }
  }
  result.s = s;
  if (result.status != PathStatus::kSuccess) {
    result.x = x_;
    result.residual = std::numeric_limits<double>::infinity();
    return;
  }
  const RefineResult refined = Refine(x_, p1, o.final_tolerance, o.max_refinement_iterations);
  result.x = x_;
  result.residual = refined.residual;
  result.condition = refined.condition;
  if (!(refined.condition <= o.max_condition)) result.status = PathStatus::kSingular;
}

}  // namespace synth
