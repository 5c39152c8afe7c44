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
// t1 and to t2; with T(t) the sum of the points' coordinates, the set is complete exactly when
// T moves linearly: T(t2) − T(0) = (t2/t1)(T(t1) − T(0)). The reported residual is the norm of
// the difference relative to Σ‖point‖. It assumes the solution set is one irreducible
// component (transitive monodromy) and that W′ is complete; a missing point of W or W′ makes
// the test fail.
#pragma once

#include "src/core/types.h"
#include "src/solver/monodromy.h"
#include "src/solver/system.h"

#include <cstdint>
#include <string>
#include <vector>

namespace synth {

struct TraceTestOptions {
  std::uint64_t seed = 1;
  // Parameters moved by the pencil (indices into the system's parameters); empty = all.
  std::vector<int> direction_parameters;
  // Variable whose (randomly scaled) value defines ℓ(x) = c·x_k − 1; -1 = random linear form.
  int form_variable = -1;
  // The set is declared complete when both residuals are below this. Complete sets give
  // 1e-15 to 1e-11 on the Σ‖point‖ scale; a W′ missing one small point among large ones gave
  // 8.8e-12 there and 2.1e-10 on the bending scale (docs/certificates.md).
  double pass_threshold = 1e-10;
  // Monodromy for W′.
  MonodromyOptions monodromy;
  // When the test fails although every pencil path succeeded, the W′ search continues (as
  // many stale loops again) up to this many times; the points it adds are tracked and the test
  // evaluated again. 0 = report the first verdict.
  int other_extra_looks = 1;
  bool Validate(std::string* why) const;
};

struct TraceTestResult {
  bool performed = false;
  bool passed = false;
  double residual = 0;  // linearity defect relative to Σ‖point‖
  // The same defect relative to Σ‖d_k‖, d_k the k-th point's own departure from linear
  // motion: a missing point of small norm shows here as ‖d_z‖/Σ‖d_k‖ however large the others.
  double bending_residual = 0;
  std::int64_t solutions = 0;        // #W
  std::int64_t other_solutions = 0;  // #W′
  std::int64_t paths_tracked = 0;    // pencil paths plus W′ monodromy paths
  std::int64_t path_failures = 0;
  std::int64_t pencil_retries = 0;  // pencil paths tried again after a failure
  int other_extra_looks = 0;        // further W′ searches after a failing verdict
  std::string direction;            // "all" or the parameter names
  std::string form;                 // "random" or the variable name
  std::string message;
  MonodromySummary other_monodromy;  // the loop log of the W′ search
};

// Runs the test for the claimed solution set W (every point, not just class
// representatives) at parameters p_star.
TraceTestResult RunTraceTest(const PolynomialSystem& system, const VectorXc& p_star,
                             const std::vector<VectorXc>& solutions,
                             const TraceTestOptions& options,
                             const MonodromyCallbacks& other_callbacks = {},
                             const std::atomic<bool>* interrupt = nullptr);

}  // namespace synth
