// A square parameterized system F(x; p) = 0: n equations in n variables x and m parameters p,
// held as expressions in a shared pool. Mechanism modules and the YAML front end both produce
// this one representation; nothing downstream knows which problem it came from.
#pragma once

#include "src/solver/expression.h"

#include <memory>
#include <string>
#include <vector>

namespace synth {

struct PolynomialSystem {
  std::vector<std::string> variables;
  std::vector<std::string> parameters;
  std::shared_ptr<ExpressionPool> pool = std::make_shared<ExpressionPool>();
  std::vector<ExprId> equations;

  int num_variables() const { return static_cast<int>(variables.size()); }
  int num_parameters() const { return static_cast<int>(parameters.size()); }
  int num_equations() const { return static_cast<int>(equations.size()); }
  // Index of a variable or parameter by name; -1 when absent.
  int VariableIndex(const std::string& name) const;
  int ParameterIndex(const std::string& name) const;
};

// A group action on solutions: x -> g(x; p), one expression per variable (may use division).
struct SymmetryMap {
  std::vector<ExprId> images;  // images[i] = new value of variable i, in the system's pool
};

}  // namespace synth
