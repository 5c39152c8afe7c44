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

#include <string>
#include <vector>

namespace synth {

struct EvaluatorWorkspace {
  std::vector<Complex> value_registers;
  std::vector<Complex> jacobian_registers;
  std::vector<Complex> parameter_registers;
  std::vector<Complex> taylor_registers[5];  // index K = series order; only K = 4 is used
  // Incremental predictor passes (TaylorPredictorBegin/Next): the series register file
  // (aligned to 64 bytes inside the vector at each call) and the last pass run.
  std::vector<Complex> series_registers;
  int series_pass = 0;
  const Complex* series_initialized = nullptr;  // aligned file that SeriesBegin has set up
};

class Evaluator {
 public:
  static constexpr int kMaxTaylorOrder = 4;

  explicit Evaluator(const PolynomialSystem& system);
  Evaluator(const PolynomialSystem& system, const ProgramOptions& options);

  int num_variables() const { return num_variables_; }
  int num_parameters() const { return num_parameters_; }
  int num_equations() const { return num_equations_; }
  // Sizes of the compiled tapes, for reports and benchmarks.
  int value_instructions() const { return value_program_.num_instructions(); }
  int jacobian_instructions() const { return jacobian_program_.num_instructions(); }
  int jacobian_nonzeros() const { return static_cast<int>(jacobian_positions_.size()); }
  // Column-major positions (i + n·j) of the structurally nonzero entries of ∂F/∂x.
  std::span<const int> jacobian_positions() const { return jacobian_positions_; }
  // The block structure the system declares, when its Jacobian pattern satisfies it (checked
  // once, here: CheckBlockStructure); empty otherwise. block_structure_error() says why a
  // declared structure was dropped (empty when none was declared or it holds).
  const BlockStructure& block_structure() const { return block_structure_; }
  const std::string& block_structure_error() const { return block_structure_error_; }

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
  // x_coefficients[k] the n entries of x_k (k < order). order in 1..kMaxTaylorOrder. Orders up
  // to kMaxPredictorOrder run the incremental passes below (order passes), order 4 the
  // one-pass Program::RunTaylor<4>.
  void TaylorCoefficient(int order, const Complex* const* x_coefficients, const Complex* p0,
                         const Complex* dp, Complex* out, EvaluatorWorkspace& ws) const;

  // The predictor's Taylor coefficients, one order per call, each pass reusing the previous
  // ones (Program::SeriesBegin/SeriesNext). Along x(s) = x0 + x1 s + x2 s² + ...,
  // p(s) = p0 + dp s:
  //   TaylorPredictorBegin: out = [F]_1 with x1 taken as 0 (so J·x1 = −out);
  //   TaylorPredictorNext(x_k): x_k is the coefficient just solved for; out = [F]_{k+1} with
  //     x_{k+1} taken as 0. At most kMaxPredictorOrder − 1 calls after one Begin.
  // Equivalent to TaylorCoefficient(k + 1, {x0, ..., x_k}, ...), at a fraction of the cost.
  static constexpr int kMaxPredictorOrder = Program::kMaxSeriesPass;
  // value, when not null, receives F(x0; p0) (coefficient 0 of the series, computed anyway).
  void TaylorPredictorBegin(const Complex* x0, const Complex* p0, const Complex* dp,
                            Complex* out, EvaluatorWorkspace& ws,
                            Complex* value = nullptr) const;
  void TaylorPredictorNext(const Complex* x_k, Complex* out, EvaluatorWorkspace& ws) const;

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
  BlockStructure block_structure_;
  std::string block_structure_error_;
};

}  // namespace synth
