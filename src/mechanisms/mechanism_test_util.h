// Shared checks for the mechanism tests: residuals, Jacobians and symmetry images of a system
// at a point.
#pragma once

#include "src/solver/evaluator.h"
#include "src/solver/program.h"
#include "src/solver/system.h"

#include <Eigen/SVD>

#include <span>
#include <vector>

namespace synth::test_util {

inline double Residual(const Evaluator& evaluator, const VectorXc& x, const VectorXc& p) {
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  VectorXc f(evaluator.num_equations());
  evaluator.Evaluate(x.data(), p.data(), f.data(), ws);
  return f.cwiseAbs().maxCoeff();
}

inline MatrixXc Jacobian(const Evaluator& evaluator, const VectorXc& x, const VectorXc& p) {
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  VectorXc f(evaluator.num_equations());
  MatrixXc jacobian(evaluator.num_equations(), evaluator.num_variables());
  evaluator.EvaluateWithJacobian(x.data(), p.data(), f.data(), jacobian.data(), ws);
  return jacobian;
}

// σ_min/σ_max of the Jacobian.
inline double InverseCondition(const Evaluator& evaluator, const VectorXc& x, const VectorXc& p) {
  const Eigen::JacobiSVD<MatrixXc> svd(Jacobian(evaluator, x, p));
  const Eigen::VectorXd& s = svd.singularValues();
  return s[s.size() - 1] / s[0];
}

// Applies a symmetry by compiling its images into a program and running it.
inline VectorXc ApplySymmetry(const PolynomialSystem& system, const SymmetryMap& map,
                              const VectorXc& x, const VectorXc& p) {
  const Program program =
      Program::Compile(*system.pool, map.images, system.num_variables(), system.num_parameters());
  std::vector<Complex> registers(static_cast<std::size_t>(program.num_registers()));
  program.InitializeRegisters(std::span<Complex>(registers));
  program.Run(x.data(), p.data(), registers.data());
  VectorXc image(system.num_variables());
  for (int i = 0; i < image.size(); ++i) {
    image[i] = registers[static_cast<std::size_t>(program.output_registers()[i])];
  }
  return image;
}

inline double RelativeDistance(const VectorXc& u, const VectorXc& v) {
  return (u - v).norm() / (1.0 + u.norm());
}

}  // namespace synth::test_util
