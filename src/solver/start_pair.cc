#include "src/solver/start_pair.h"

#include <Eigen/LU>
#include <Eigen/QR>

namespace synth {

bool IsAffineInParameters(const PolynomialSystem& system) {
  for (ExprId eq : system.equations) {
    const int degree = system.pool->DegreeInParameters(eq);
    if (degree < 0 || degree > 1) return false;
  }
  return true;
}

bool MakeAffineStartPair(const PolynomialSystem& system, const Evaluator& evaluator,
                         RandomStream& rng, StartPair* pair, std::string* why) {
  if (!IsAffineInParameters(system)) {
    if (why) *why = "the system is not affine in its parameters; give start_parameters and a start solution";
    return false;
  }
  const int n = system.num_variables();
  const int m = system.num_parameters();
  if (m == 0) {
    if (why) *why = "the system has no parameters";
    return false;
  }
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  for (int attempt = 0; attempt < 5; ++attempt) {
    const VectorXc x0 = rng.ComplexNormalVector(n);
    const VectorXc zero = VectorXc::Zero(m);
    VectorXc b(n);
    MatrixXc a(n, m);
    evaluator.Evaluate(x0.data(), zero.data(), b.data(), ws);
    evaluator.EvaluateParameterJacobian(x0.data(), zero.data(), a.data(), ws);
    Eigen::CompleteOrthogonalDecomposition<MatrixXc> cod(a);
    if (cod.rank() < n) continue;  // A(x0) must have full row rank for a generic fibre
    const VectorXc least_norm = cod.solve(-b);
    const VectorXc z = rng.ComplexNormalVector(m);
    const VectorXc null_part = z - cod.solve(a * z);
    VectorXc p0 = least_norm + null_part;
    VectorXc f(n);
    MatrixXc jac(n, n);
    evaluator.EvaluateWithJacobian(x0.data(), p0.data(), f.data(), jac.data(), ws);
    const double residual = f.cwiseAbs().maxCoeff();
    Eigen::PartialPivLU<MatrixXc> lu(jac);
    const double rcond = lu.rcond();
    if (residual < 1e-10 * std::max(1.0, p0.cwiseAbs().maxCoeff()) && rcond > 1e-10) {
      pair->x = x0;
      pair->p = p0;
      return true;
    }
  }
  if (why) *why = "no nonsingular start pair found (the Jacobian is singular at random points)";
  return false;
}

}  // namespace synth
