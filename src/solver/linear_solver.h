// The linear algebra behind the tracker: factor the Jacobian once, solve several right-hand
// sides with it. Kept behind an interface so that a structured solver (block-arrow Jacobians
// of multi-pose synthesis systems) can replace dense LU without touching the tracker.
#pragma once

#include "src/core/types.h"

#include <Eigen/LU>

#include <memory>

namespace synth {

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Factors the n×n matrix (column-major data owned by the caller). Returns false when the
  // matrix is numerically singular (a zero pivot).
  virtual bool Factor(const MatrixXc& matrix) = 0;
  // x = A^{-1} b with the last factorization; x and b may not alias.
  virtual void Solve(const VectorXc& b, VectorXc& x) = 0;
  // Estimate of the reciprocal condition number of the last factored matrix (1-norm).
  virtual double ReciprocalCondition() = 0;
};

// Partial-pivoting LU (Eigen). Allocates only when the dimension changes.
class DenseLuSolver final : public LinearSolver {
 public:
  explicit DenseLuSolver(int n) : lu_(n) {}
  bool Factor(const MatrixXc& matrix) override {
    lu_.compute(matrix);
    const auto& lu = lu_.matrixLU();
    for (int i = 0; i < lu.rows(); ++i) {
      if (lu(i, i) == Complex(0.0)) return false;
    }
    return true;
  }
  void Solve(const VectorXc& b, VectorXc& x) override { x.noalias() = lu_.solve(b); }
  double ReciprocalCondition() override { return lu_.rcond(); }

 private:
  Eigen::PartialPivLU<MatrixXc> lu_;
};

}  // namespace synth
