#include "src/solver/program.h"

#include <algorithm>

namespace synth {

Program Program::Compile(const ExpressionPool& pool, std::span<const ExprId> outputs,
                         int num_variables, int num_parameters) {
  Program program;
  program.num_variables_ = num_variables;
  program.num_parameters_ = num_parameters;

  // Nodes reachable from the outputs; ids are topologically ordered (children first).
  ExprId max_id = -1;
  for (ExprId id : outputs) max_id = std::max(max_id, id);
  std::vector<char> needed(static_cast<std::size_t>(max_id + 1), 0);
  for (ExprId id : outputs) needed[static_cast<std::size_t>(id)] = 1;
  for (ExprId id = max_id; id >= 0; --id) {
    if (!needed[static_cast<std::size_t>(id)]) continue;
    const ExprNode& n = pool.node(id);
    if (n.a >= 0) needed[static_cast<std::size_t>(n.a)] = 1;
    if (n.b >= 0) needed[static_cast<std::size_t>(n.b)] = 1;
  }

  // Constants first, so that they sit in a contiguous block after the inputs.
  std::vector<std::int32_t> reg(needed.size(), -1);
  program.first_constant_ = num_variables + num_parameters;
  for (ExprId id = 0; id <= max_id; ++id) {
    if (!needed[static_cast<std::size_t>(id)]) continue;
    const ExprNode& n = pool.node(id);
    if (n.op == OpCode::kConstant) {
      reg[static_cast<std::size_t>(id)] =
          program.first_constant_ + static_cast<std::int32_t>(program.constants_.size());
      program.constants_.push_back(n.value);
    } else if (n.op == OpCode::kVariable) {
      reg[static_cast<std::size_t>(id)] = n.index;
    } else if (n.op == OpCode::kParameter) {
      reg[static_cast<std::size_t>(id)] = num_variables + n.index;
    }
  }
  std::int32_t next = program.first_constant_ + static_cast<std::int32_t>(program.constants_.size());
  auto emit = [&program](TapeOp op, std::int32_t dst, std::int32_t a, std::int32_t b) {
    program.code_.push_back({op, dst, a, b});
  };
  for (ExprId id = 0; id <= max_id; ++id) {
    if (!needed[static_cast<std::size_t>(id)]) continue;
    const ExprNode& n = pool.node(id);
    if (reg[static_cast<std::size_t>(id)] >= 0) continue;
    const std::int32_t a = n.a >= 0 ? reg[static_cast<std::size_t>(n.a)] : -1;
    const std::int32_t b = n.b >= 0 ? reg[static_cast<std::size_t>(n.b)] : -1;
    if (n.op == OpCode::kPow) {
      // Square-and-multiply; the last product holds the power.
      int e = n.index;
      std::int32_t base = a;
      std::int32_t acc = -1;
      while (true) {
        if (e & 1) {
          if (acc < 0) {
            acc = base;
          } else {
            const std::int32_t t = next++;
            emit(TapeOp::kMul, t, acc, base);
            acc = t;
          }
        }
        e >>= 1;
        if (e == 0) break;
        const std::int32_t sq = next++;
        emit(TapeOp::kMul, sq, base, base);
        base = sq;
      }
      reg[static_cast<std::size_t>(id)] = acc;
      continue;
    }
    const std::int32_t dst = next++;
    switch (n.op) {
      case OpCode::kAdd: emit(TapeOp::kAdd, dst, a, b); break;
      case OpCode::kSub: emit(TapeOp::kSub, dst, a, b); break;
      case OpCode::kMul: emit(TapeOp::kMul, dst, a, b); break;
      case OpCode::kDiv: emit(TapeOp::kDiv, dst, a, b); break;
      case OpCode::kNeg: emit(TapeOp::kNeg, dst, a, a); break;
      case OpCode::kPow:
      case OpCode::kConstant:
      case OpCode::kVariable:
      case OpCode::kParameter:
        break;
    }
    reg[static_cast<std::size_t>(id)] = dst;
  }
  program.num_registers_ = next;
  program.outputs_.reserve(outputs.size());
  for (ExprId id : outputs) program.outputs_.push_back(reg[static_cast<std::size_t>(id)]);
  return program;
}

}  // namespace synth
