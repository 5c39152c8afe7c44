#include "src/solver/tracker.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace synth {

std::string_view ToString(PathStatus status) {
  switch (status) {
    case PathStatus::kNotRun: return "not_run";
    case PathStatus::kSuccess: return "success";
    case PathStatus::kStepSizeTooSmall: return "step_size_too_small";
    case PathStatus::kTooManySteps: return "too_many_steps";
    case PathStatus::kSingular: return "singular";
    case PathStatus::kDiverged: return "diverged";
    case PathStatus::kStartNotASolution: return "start_not_a_solution";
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
  return true;
}

TrackerOptions TrackerOptions::Stricter() const {
  TrackerOptions o = *this;
  o.initial_step = std::max(initial_step * 0.1, min_step * 10);
  o.max_step_growth = std::min(max_step_growth, 2.0);
  o.contraction_bound = contraction_bound * 0.5;
  o.corrector_tolerance = corrector_tolerance * 0.01;
  o.trust_region_fraction = trust_region_fraction * 0.5;
  o.max_steps = max_steps * 4;
  return o;
}

Tracker::Tracker(const Evaluator& evaluator, TrackerOptions options)
    : evaluator_(evaluator),
      options_(options),
      eval_ws_(evaluator.MakeWorkspace()),
      solver_(std::make_unique<DenseLuSolver>(evaluator.num_variables())),
      n_(evaluator.num_variables()) {
  jacobian_.resize(n_, n_);
  for (VectorXc* v : {&x_, &x_hat_, &f_, &dx_, &x1_, &x2_, &x3_, &weights_}) v->resize(n_);
  for (VectorXc* v : {&p_, &p_step_, &dp_}) v->resize(evaluator.num_parameters());
}

double Tracker::WeightedNorm(const VectorXc& v) const {
  double norm = 0.0;
  for (int i = 0; i < n_; ++i) norm = std::max(norm, std::abs(v[i]) / weights_[i].real());
  return norm;
}

void Tracker::UpdateWeights(const VectorXc& x) {
  for (int i = 0; i < n_; ++i) weights_[i] = std::max(1.0, std::abs(x[i]));
}

void Tracker::SolveNegated(const VectorXc& rhs, VectorXc& out) {
  solver_->Solve(rhs, out);
  out = -out;
}

RefineResult Tracker::Refine(VectorXc& x, const VectorXc& p, double tolerance,
                             int max_iterations) {
  RefineResult result;
  UpdateWeights(x);
  for (int it = 0; it < max_iterations; ++it) {
    evaluator_.EvaluateWithJacobian(x.data(), p.data(), f_.data(), jacobian_.data(), eval_ws_);
    if (!solver_->Factor(jacobian_)) {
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
  evaluator_.EvaluateWithJacobian(x.data(), p.data(), f_.data(), jacobian_.data(), eval_ws_);
  result.residual = f_.cwiseAbs().maxCoeff();
  // Condition of the scaled Jacobian R·J·W: columns weighted like the norm (W = diag of
  // max(1, |x_i|)), rows equilibrated. This measures the sensitivity of the solution in the
  // weighted norm the tracker uses, independent of the units of variables and equations.
  UpdateWeights(x);
  for (int j = 0; j < n_; ++j) jacobian_.col(j) *= weights_[j].real();
  for (int i = 0; i < n_; ++i) {
    const double row = jacobian_.row(i).cwiseAbs().maxCoeff();
    if (row > 0) jacobian_.row(i) /= row;
  }
  if (solver_->Factor(jacobian_)) {
    const double rcond = solver_->ReciprocalCondition();
    result.condition = rcond > 0 ? 1.0 / rcond : std::numeric_limits<double>::infinity();
  } else {
    result.condition = std::numeric_limits<double>::infinity();
  }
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
  // and factor the Jacobian for the first predictor.
  {
    UpdateWeights(x_);
    bool ok = false;
    for (int it = 0; it < 3; ++it) {
      evaluator_.EvaluateWithJacobian(x_.data(), p0.data(), f_.data(), jacobian_.data(),
                                      eval_ws_);
      if (!solver_->Factor(jacobian_)) break;
      SolveNegated(f_, dx_);
      const double update = WeightedNorm(dx_);
      if (!(update < 1e-4)) break;
      x_ += dx_;
      if (update < 1e-12) {
        ok = true;
        break;
      }
      ok = update < 1e-8;
    }
    if (!ok) {
      result.status = PathStatus::kStartNotASolution;
      result.x = x_;
      return;
    }
    evaluator_.EvaluateWithJacobian(x_.data(), p0.data(), f_.data(), jacobian_.data(), eval_ws_);
    solver_->Factor(jacobian_);
  }

  double s = 0.0;
  double step = o.initial_step;
  double omega = 0.0;  // Lipschitz estimate from the last accepted corrector
  const double a = o.contraction_bound;
  const Complex* coefficients[4] = {x_.data(), x1_.data(), x2_.data(), x3_.data()};
  bool first_step = true;

  while (true) {
    if (result.accepted_steps + result.rejected_steps >= o.max_steps) {
      result.status = PathStatus::kTooManySteps;
      break;
    }
    // Taylor coefficients of the path at (x, s), with the current factorization.
    p_ = p0 + s * dp_;
    evaluator_.TaylorCoefficient(1, coefficients, p_.data(), dp_.data(), f_.data(), eval_ws_);
    SolveNegated(f_, x1_);
    evaluator_.TaylorCoefficient(2, coefficients, p_.data(), dp_.data(), f_.data(), eval_ws_);
    SolveNegated(f_, x2_);
    evaluator_.TaylorCoefficient(3, coefficients, p_.data(), dp_.data(), f_.data(), eval_ws_);
    SolveNegated(f_, x3_);

    double pole = std::numeric_limits<double>::infinity();
    double x3_norm = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double a2 = std::abs(x2_[i]);
      const double a3 = std::abs(x3_[i]);
      x3_norm = std::max(x3_norm, a3 / weights_[i].real());
      if (a3 > 0 && a2 > 1e-12 * weights_[i].real()) pole = std::min(pole, a2 / a3);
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
      bool to_end = false;
      if (ds >= 1.0 - s) {
        ds = 1.0 - s;
        to_end = true;
      }
      if (ds < o.min_step) break;
      // Padé(2,1) per coordinate; Taylor where the quadratic term vanishes.
      for (int i = 0; i < n_; ++i) {
        const Complex c2 = x2_[i];
        if (std::abs(c2) > 1e-12 * weights_[i].real()) {
          x_hat_[i] = x_[i] + ds * (x1_[i] + ds * c2 / (1.0 - ds * x3_[i] / c2));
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

      evaluator_.EvaluateWithJacobian(x_hat_.data(), p_step_.data(), f_.data(), jacobian_.data(),
                                      eval_ws_);
      bool ok = solver_->Factor(jacobian_);
      double n0 = 0.0;
      double theta = 0.0;
      if (ok) {
        SolveNegated(f_, dx_);
        n0 = WeightedNorm(dx_);
        x_hat_ += dx_;
        ok = std::isfinite(n0);
      }
      double previous = n0;
      bool converged = false;
      // The corrected point must be accurate well below the next predictor error target,
      // which shrinks with the nonlinearity ω; otherwise the error carried into the next step
      // dominates its predictor error and the step size collapses.
      double tolerance = o.corrector_tolerance;
      int max_iterations = o.max_corrector_iterations;
      for (int it = 1; ok && it < max_iterations; ++it) {
        evaluator_.Evaluate(x_hat_.data(), p_step_.data(), f_.data(), eval_ws_);
        SolveNegated(f_, dx_);
        const double update = WeightedNorm(dx_);
        x_hat_ += dx_;
        if (!std::isfinite(update)) {
          ok = false;
          break;
        }
        const double ratio = previous > 0 ? update / previous : 0.0;
        if (it == 1) {
          theta = ratio;
          if (n0 > 1e-11 && theta > 0) {
            const double omega_estimate = 2.0 * theta / n0;
            const double needed = 1e-3 * 0.5 * a / omega_estimate;
            if (needed < tolerance) {
              tolerance = std::max(needed, 1e-14);
              max_iterations = o.max_corrector_iterations + 3;
            }
          }
        }
        // Approximate-zero test: contraction by at least a at every iteration.
        if (ratio > a && update > 1e-14) {
          ok = false;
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
      // Below ~1e-11 the first update is rounding noise and so is θ: no curvature information.
      omega = n0 > 1e-11 ? 2.0 * theta / n0 : 0.0;
      // Predictor error target: the corrector contracts comfortably (θ ≈ a/2) and converges to
      // the tolerance within its iterations (chord Newton: error ~ ω^(k-1) n0^k).
      double target = 1e-2;
      if (omega > 0) {
        const int k = o.max_corrector_iterations;
        target = std::min({target, 0.5 * a / omega,
                           std::pow(o.corrector_tolerance / std::pow(omega, k - 1), 1.0 / k)});
      }
      double factor = o.max_step_growth;
      if (n0 > 0) factor = std::min(factor, 0.9 * std::pow(target / n0, 0.25));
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
    if (WeightedNorm(x_) > o.divergence_norm || !std::isfinite(x_.cwiseAbs().maxCoeff())) {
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
