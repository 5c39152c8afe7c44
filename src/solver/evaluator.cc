#include "src/solver/evaluator.h"

#include <algorithm>
#include <cstdint>

namespace synth {

Evaluator::Evaluator(const PolynomialSystem& system) : Evaluator(system, ProgramOptions{}) {}

Evaluator::Evaluator(const PolynomialSystem& system, const ProgramOptions& options)
    : num_variables_(system.num_variables()),
      num_parameters_(system.num_parameters()),
      num_equations_(system.num_equations()) {
  ExpressionPool& pool = *system.pool;
  value_program_ =
      Program::Compile(pool, system.equations, num_variables_, num_parameters_, options);

  std::vector<ExprId> outputs(system.equations.begin(), system.equations.end());
  for (int j = 0; j < num_variables_; ++j) {
    for (int i = 0; i < num_equations_; ++i) {
      const ExprId d = pool.DifferentiateByVariable(system.equations[static_cast<std::size_t>(i)], j);
      if (pool.IsZero(d)) continue;
      outputs.push_back(d);
      jacobian_positions_.push_back(j * num_equations_ + i);
    }
  }
  jacobian_program_ = Program::Compile(pool, outputs, num_variables_, num_parameters_, options);

  std::vector<ExprId> parameter_outputs;
  for (int j = 0; j < num_parameters_; ++j) {
    for (int i = 0; i < num_equations_; ++i) {
      const ExprId d =
          pool.DifferentiateByParameter(system.equations[static_cast<std::size_t>(i)], j);
      if (pool.IsZero(d)) continue;
      parameter_outputs.push_back(d);
      parameter_positions_.push_back(j * num_equations_ + i);
    }
  }
  parameter_program_ =
      Program::Compile(pool, parameter_outputs, num_variables_, num_parameters_, options);

  if (!system.block_structure.empty()) {
    if (CheckBlockStructure(system.block_structure, num_equations_, num_variables_,
                            jacobian_positions_, &block_structure_error_)) {
      block_structure_ = system.block_structure;
    }
  }
}

EvaluatorWorkspace Evaluator::MakeWorkspace() const {
  EvaluatorWorkspace ws;
  ws.value_registers.resize(static_cast<std::size_t>(value_program_.num_registers()));
  value_program_.InitializeRegisters(std::span<Complex>(ws.value_registers));
  ws.jacobian_registers.resize(static_cast<std::size_t>(jacobian_program_.num_registers()));
  jacobian_program_.InitializeRegisters(std::span<Complex>(ws.jacobian_registers));
  ws.parameter_registers.resize(static_cast<std::size_t>(parameter_program_.num_registers()));
  parameter_program_.InitializeRegisters(std::span<Complex>(ws.parameter_registers));
  const std::size_t r = static_cast<std::size_t>(value_program_.num_registers());
  ws.taylor_registers[4].resize(r * 5);
  value_program_.InitializeTaylorRegisters<4>(ws.taylor_registers[4]);
  // Room to align the series file to a cache line (4 complex values = 64 bytes).
  ws.series_registers.assign(
      static_cast<std::size_t>(value_program_.series_register_count()) * Program::kSeriesStride + 4,
      Complex(0.0));
  return ws;
}

void Evaluator::Evaluate(const Complex* x, const Complex* p, Complex* f,
                         EvaluatorWorkspace& ws) const {
  Complex* regs = ws.value_registers.data();
  value_program_.Run(x, p, regs);
  const auto out = value_program_.output_registers();
  for (int i = 0; i < num_equations_; ++i) f[i] = regs[out[static_cast<std::size_t>(i)]];
}

void Evaluator::EvaluateWithJacobian(const Complex* x, const Complex* p, Complex* f,
                                     Complex* jacobian, EvaluatorWorkspace& ws) const {
  EvaluateWithJacobianGeneric(x, p, f, jacobian, ws.jacobian_registers.data());
}

void Evaluator::EvaluateParameterJacobian(const Complex* x, const Complex* p, Complex* jacobian_p,
                                          EvaluatorWorkspace& ws) const {
  Complex* regs = ws.parameter_registers.data();
  parameter_program_.Run(x, p, regs);
  const auto out = parameter_program_.output_registers();
  std::fill(jacobian_p, jacobian_p + static_cast<std::ptrdiff_t>(num_equations_) * num_parameters_,
            Complex(0.0));
  for (std::size_t k = 0; k < parameter_positions_.size(); ++k) {
    jacobian_p[parameter_positions_[k]] = regs[out[k]];
  }
}

namespace {

Complex* AlignedSeries(EvaluatorWorkspace& ws) {
  Complex* base = ws.series_registers.data();
  const auto address = reinterpret_cast<std::uintptr_t>(base);
  const std::uintptr_t misalignment = address % 64;
  return misalignment == 0 ? base : base + (64 - misalignment) / sizeof(Complex);
}

}  // namespace

void Evaluator::TaylorPredictorBegin(const Complex* x0, const Complex* p0, const Complex* dp,
                                     Complex* out, EvaluatorWorkspace& ws,
                                     Complex* value) const {
  Complex* regs = AlignedSeries(ws);
  value_program_.SeriesBegin(x0, p0, dp, regs, ws.series_initialized == regs);
  ws.series_initialized = regs;
  ws.series_pass = 1;
  for (int i = 0; i < num_equations_; ++i) out[i] = value_program_.series_output(1, i, regs);
  if (value) {
    for (int i = 0; i < num_equations_; ++i) value[i] = value_program_.series_output(0, i, regs);
  }
}

void Evaluator::TaylorPredictorNext(const Complex* x_k, Complex* out,
                                    EvaluatorWorkspace& ws) const {
  Complex* regs = AlignedSeries(ws);
  const int pass = ++ws.series_pass;
  value_program_.SeriesNext(pass, x_k, regs);
  for (int i = 0; i < num_equations_; ++i) out[i] = value_program_.series_output(pass, i, regs);
}

void Evaluator::TaylorCoefficient(int order, const Complex* const* x_coefficients,
                                  const Complex* p0, const Complex* dp, Complex* out,
                                  EvaluatorWorkspace& ws) const {
  if (order <= kMaxPredictorOrder) {
    TaylorPredictorBegin(x_coefficients[0], p0, dp, out, ws);
    for (int k = 1; k < order; ++k) TaylorPredictorNext(x_coefficients[k], out, ws);
    return;
  }
  // The order-`order` coefficient of x is unknown and taken as zero: F's coefficient of that
  // order is then exactly the right-hand side of J·x_order = -(that coefficient).
  const Complex* coefficients[kMaxTaylorOrder + 1] = {};
  for (int k = 0; k < order; ++k) coefficients[k] = x_coefficients[k];
  const auto outputs = value_program_.output_registers();
  value_program_.RunTaylor<4>(coefficients, p0, dp, ws.taylor_registers[4].data());
  for (int i = 0; i < num_equations_; ++i) {
    out[i] = ws.taylor_registers[4][static_cast<std::size_t>(outputs[static_cast<std::size_t>(i)]) * 5 + 4];
  }
}

}  // namespace synth
