// A PolynomialSystem compiled for evaluation: F(x; p), the Jacobian ∂F/∂x, the parameter
// Jacobian ∂F/∂p, and Taylor coefficients of F along a path (x(s), p0 + s·dp).
//
// Derivatives are symbolic (ExpressionPool::Differentiate), compiled together with F into one
// tape so that shared subexpressions are computed once. All Evaluate* calls run on an
// EvaluatorWorkspace created once per thread: they allocate nothing.
#pragma once

#include "src/core/types.h"
#include "src/solver/program.h"
#include "src/solver/system.h"

#include <vector>

namespace synth {

struct EvaluatorWorkspace {
  std::vector<Complex> value_registers;
  std::vector<Complex> jacobian_registers;
  std::vector<Complex> parameter_registers;
  std::vector<Complex> taylor_registers[5];  // index K = series order 1..4
};

class Evaluator {
 public:
  static constexpr int kMaxTaylorOrder = 4;

  explicit Evaluator(const PolynomialSystem& system);

  int num_variables() const { return num_variables_; }
  int num_parameters() const { return num_parameters_; }
  int num_equations() const { return num_equations_; }
  // Sizes of the compiled tapes, for reports and benchmarks.
  int value_instructions() const { return value_program_.num_instructions(); }
  int jacobian_instructions() const { return jacobian_program_.num_instructions(); }
  int jacobian_nonzeros() const { return static_cast<int>(jacobian_positions_.size()); }

  EvaluatorWorkspace MakeWorkspace() const;

  // f: n values.
  void Evaluate(const Complex* x, const Complex* p, Complex* f, EvaluatorWorkspace& ws) const;
  // f: n values; jacobian: n×n column-major (entries outside the sparsity pattern set to 0).
  void EvaluateWithJacobian(const Complex* x, const Complex* p, Complex* f, Complex* jacobian,
                            EvaluatorWorkspace& ws) const;
  // jacobian_p: n×m column-major ∂F/∂p.
  void EvaluateParameterJacobian(const Complex* x, const Complex* p, Complex* jacobian_p,
                                 EvaluatorWorkspace& ws) const;

  // Coefficient of s^order in F(x0 + x1 s + ... + x_{order-1} s^{order-1}; p0 + dp s), with
  // x_coefficients[k] the n entries of x_k (k < order). order in 1..kMaxTaylorOrder.
  void TaylorCoefficient(int order, const Complex* const* x_coefficients, const Complex* p0,
                         const Complex* dp, Complex* out, EvaluatorWorkspace& ws) const;

  // Generic-scalar evaluation of F and the Jacobian (for double-double or interval types).
  // registers must hold jacobian_register_count() values, initialised with
  // InitializeJacobianRegisters.
  int jacobian_register_count() const { return jacobian_program_.num_registers(); }
  template <typename T>
  void InitializeJacobianRegisters(std::span<T> registers) const {
    jacobian_program_.InitializeRegisters(registers);
  }
  template <typename T>
  void EvaluateWithJacobianGeneric(const T* x, const T* p, T* f, T* jacobian,
                                   T* registers) const {
    jacobian_program_.Run(x, p, registers);
    const auto out = jacobian_program_.output_registers();
    for (int i = 0; i < num_equations_; ++i) f[i] = registers[out[i]];
    for (int k = 0; k < num_equations_ * num_variables_; ++k) jacobian[k] = T(0.0);
    for (std::size_t k = 0; k < jacobian_positions_.size(); ++k) {
      jacobian[jacobian_positions_[k]] = registers[out[static_cast<std::size_t>(num_equations_) + k]];
    }
  }

 private:
  int num_variables_ = 0;
  int num_parameters_ = 0;
  int num_equations_ = 0;
  Program value_program_;
  Program jacobian_program_;   // outputs: F, then the structurally nonzero Jacobian entries
  Program parameter_program_;  // outputs: structurally nonzero ∂F/∂p entries
  std::vector<int> jacobian_positions_;   // column-major positions of those entries
  std::vector<int> parameter_positions_;
};

}  // namespace synth
