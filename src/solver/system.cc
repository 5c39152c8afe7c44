#include "src/solver/system.h"

#include <algorithm>

namespace synth {
namespace {
int IndexOf(const std::vector<std::string>& names, const std::string& name) {
  auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}
}  // namespace

int PolynomialSystem::VariableIndex(const std::string& name) const {
  return IndexOf(variables, name);
}
int PolynomialSystem::ParameterIndex(const std::string& name) const {
  return IndexOf(parameters, name);
}

}  // namespace synth
