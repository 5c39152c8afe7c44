#include "src/solver/evaluator.h"

#include <algorithm>

namespace synth {

Evaluator::Evaluator(const PolynomialSystem& system)
    : num_variables_(system.num_variables()),
      num_parameters_(system.num_parameters()),
      num_equations_(system.num_equations()) {
  ExpressionPool& pool = *system.pool;
  value_program_ = Program::Compile(pool, system.equations, num_variables_, num_parameters_);

  std::vector<ExprId> outputs(system.equations.begin(), system.equations.end());
  for (int j = 0; j < num_variables_; ++j) {
    for (int i = 0; i < num_equations_; ++i) {
      const ExprId d = pool.DifferentiateByVariable(system.equations[static_cast<std::size_t>(i)], j);
      if (pool.IsZero(d)) continue;
      outputs.push_back(d);
      jacobian_positions_.push_back(j * num_equations_ + i);
    }
  }
  jacobian_program_ = Program::Compile(pool, outputs, num_variables_, num_parameters_);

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
      Program::Compile(pool, parameter_outputs, num_variables_, num_parameters_);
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
  ws.taylor_registers[1].resize(r * 2);
  value_program_.InitializeTaylorRegisters<1>(ws.taylor_registers[1]);
  ws.taylor_registers[2].resize(r * 3);
  value_program_.InitializeTaylorRegisters<2>(ws.taylor_registers[2]);
  ws.taylor_registers[3].resize(r * 4);
  value_program_.InitializeTaylorRegisters<3>(ws.taylor_registers[3]);
  ws.taylor_registers[4].resize(r * 5);
  value_program_.InitializeTaylorRegisters<4>(ws.taylor_registers[4]);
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

void Evaluator::TaylorCoefficient(int order, const Complex* const* x_coefficients,
                                  const Complex* p0, const Complex* dp, Complex* out,
                                  EvaluatorWorkspace& ws) const {
  // The order-`order` coefficient of x is unknown and taken as zero: F's coefficient of that
  // order is then exactly the right-hand side of J·x_order = -(that coefficient).
  const Complex* coefficients[kMaxTaylorOrder + 1] = {};
  for (int k = 0; k < order; ++k) coefficients[k] = x_coefficients[k];
  const auto outputs = value_program_.output_registers();
  auto gather = [&](const std::vector<Complex>& regs, int stride) {
    for (int i = 0; i < num_equations_; ++i) {
      out[i] = regs[static_cast<std::size_t>(outputs[static_cast<std::size_t>(i)]) * stride + order];
    }
  };
  switch (order) {
    case 1:
      value_program_.RunTaylor<1>(coefficients, p0, dp, ws.taylor_registers[1].data());
      gather(ws.taylor_registers[1], 2);
      break;
    case 2:
      value_program_.RunTaylor<2>(coefficients, p0, dp, ws.taylor_registers[2].data());
      gather(ws.taylor_registers[2], 3);
      break;
    case 3:
      value_program_.RunTaylor<3>(coefficients, p0, dp, ws.taylor_registers[3].data());
      gather(ws.taylor_registers[3], 4);
      break;
    default:
      value_program_.RunTaylor<4>(coefficients, p0, dp, ws.taylor_registers[4].data());
      gather(ws.taylor_registers[4], 5);
      break;
  }
}

}  // namespace synth
