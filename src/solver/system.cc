#include "src/solver/system.h"

#include <algorithm>
#include <string>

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

namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}

std::string Range(int first, int count) {
  return "[" + std::to_string(first) + ", " + std::to_string(first + count) + ")";
}

// Marks [first, first + count) in `owner` with `id`; false when the range leaves [0, size) or
// overlaps one marked before.
bool Claim(std::vector<int>& owner, int first, int count, int id) {
  if (first < 0 || count < 0 || first > static_cast<int>(owner.size()) - count) return false;
  for (int i = first; i < first + count; ++i) {
    if (owner[static_cast<std::size_t>(i)] != -1) return false;
    owner[static_cast<std::size_t>(i)] = id;
  }
  return true;
}

}  // namespace

bool ValidateBlockStructure(const BlockStructure& structure, int num_equations, int num_variables,
                            std::string* why) {
  if (structure.empty()) return Fail(why, "no blocks declared");
  if (num_equations != num_variables) {
    return Fail(why, "the system is not square (" + std::to_string(num_equations) + " equations, " +
                         std::to_string(num_variables) + " variables)");
  }
  std::vector<int> equation_block(static_cast<std::size_t>(num_equations), -1);
  std::vector<int> variable_block(static_cast<std::size_t>(num_variables), -1);
  const int shared = static_cast<int>(structure.blocks.size());  // owner id of shared variables
  if (!Claim(variable_block, structure.first_shared, structure.num_shared, shared)) {
    return Fail(why, "shared variables " + Range(structure.first_shared, structure.num_shared) +
                         " are not a range of the " + std::to_string(num_variables) + " variables");
  }
  for (std::size_t b = 0; b < structure.blocks.size(); ++b) {
    const EquationBlock& block = structure.blocks[b];
    const std::string name = "block " + std::to_string(b);
    if (block.num_equations < block.num_variables) {
      return Fail(why, name + " has fewer equations (" + std::to_string(block.num_equations) +
                           ") than variables (" + std::to_string(block.num_variables) + ")");
    }
    if (!Claim(equation_block, block.first_equation, block.num_equations, static_cast<int>(b))) {
      return Fail(why, name + ": equations " + Range(block.first_equation, block.num_equations) +
                           " leave the system or overlap another block");
    }
    if (!Claim(variable_block, block.first_variable, block.num_variables, static_cast<int>(b))) {
      return Fail(why, name + ": variables " + Range(block.first_variable, block.num_variables) +
                           " leave the system or overlap another block or the shared ones");
    }
  }
  for (int i = 0; i < num_equations; ++i) {
    if (equation_block[static_cast<std::size_t>(i)] == -1) {
      return Fail(why, "equation " + std::to_string(i) + " is in no block");
    }
  }
  for (int j = 0; j < num_variables; ++j) {
    if (variable_block[static_cast<std::size_t>(j)] == -1) {
      return Fail(why, "variable " + std::to_string(j) + " is in no block and not shared");
    }
  }
  return true;
}

bool CheckBlockStructure(const BlockStructure& structure, int num_equations, int num_variables,
                         std::span<const int> jacobian_positions, std::string* why) {
  if (!ValidateBlockStructure(structure, num_equations, num_variables, why)) return false;
  const int shared = static_cast<int>(structure.blocks.size());
  std::vector<int> equation_block(static_cast<std::size_t>(num_equations), -1);
  std::vector<int> variable_block(static_cast<std::size_t>(num_variables), -1);
  Claim(variable_block, structure.first_shared, structure.num_shared, shared);
  for (std::size_t b = 0; b < structure.blocks.size(); ++b) {
    const EquationBlock& block = structure.blocks[b];
    Claim(equation_block, block.first_equation, block.num_equations, static_cast<int>(b));
    Claim(variable_block, block.first_variable, block.num_variables, static_cast<int>(b));
  }
  const long size = static_cast<long>(num_equations) * num_variables;
  for (const int position : jacobian_positions) {
    if (position < 0 || position >= size) {
      return Fail(why, "Jacobian position " + std::to_string(position) + " is outside the " +
                           std::to_string(num_equations) + "×" + std::to_string(num_variables) +
                           " matrix");
    }
    const int i = position % num_equations, j = position / num_equations;
    const int block = equation_block[static_cast<std::size_t>(i)];
    const int owner = variable_block[static_cast<std::size_t>(j)];
    if (owner != shared && owner != block) {
      return Fail(why, "equation " + std::to_string(i) + " (block " + std::to_string(block) +
                           ") depends on variable " + std::to_string(j) + " of block " +
                           std::to_string(owner));
    }
  }
  return true;
}

}  // namespace synth
