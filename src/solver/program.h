// Straight-line evaluation programs compiled from expressions.
//
// A Program is a flat instruction tape over a register file laid out as
//   [0, n) variables | [n, n+m) parameters | constants | temporaries,
// compiled once from a set of output expressions (common subexpressions are already shared by
// the hash-consed ExpressionPool; integer powers become square-and-multiply chains). Running it
// touches only caller-provided buffers, so evaluation allocates nothing. The scalar type is a
// template parameter (complex double, double-double or interval types later).
//
// RunTaylor evaluates the same tape over truncated power series in the path parameter s:
// given x(s) = x0 + x1 s + ... and p(s) = p0 + dp s it returns the series of F(x(s); p(s)).
// This is the Taylor mode used by the tracker's predictor (Timme 2020, HomotopyContinuation.jl).
#pragma once

#include "src/core/types.h"
#include "src/solver/expression.h"

#include <cstdint>
#include <span>
#include <vector>

namespace synth {

enum class TapeOp : std::uint8_t { kAdd, kSub, kMul, kDiv, kNeg, kCopy };

struct TapeInstruction {
  TapeOp op;
  std::int32_t dst;
  std::int32_t a;
  std::int32_t b;
};

class Program {
 public:
  Program() = default;
  static Program Compile(const ExpressionPool& pool, std::span<const ExprId> outputs,
                         int num_variables, int num_parameters);

  int num_variables() const { return num_variables_; }
  int num_parameters() const { return num_parameters_; }
  int num_registers() const { return num_registers_; }
  int num_instructions() const { return static_cast<int>(code_.size()); }
  std::span<const std::int32_t> output_registers() const { return outputs_; }

  // Writes the constants into a register file of num_registers() entries. Call once per
  // register file; Run never overwrites them.
  template <typename T>
  void InitializeRegisters(std::span<T> registers) const {
    for (std::size_t i = 0; i < constants_.size(); ++i) {
      registers[static_cast<std::size_t>(first_constant_) + i] = T(constants_[i]);
    }
  }

  // Loads x (n values) and p (m values) and runs the tape.
  template <typename T>
  void Run(const T* x, const T* p, T* registers) const {
    for (int i = 0; i < num_variables_; ++i) registers[i] = x[i];
    for (int j = 0; j < num_parameters_; ++j) registers[num_variables_ + j] = p[j];
    for (const TapeInstruction& in : code_) {
      T& d = registers[in.dst];
      switch (in.op) {
        case TapeOp::kAdd: d = registers[in.a] + registers[in.b]; break;
        case TapeOp::kSub: d = registers[in.a] - registers[in.b]; break;
        case TapeOp::kMul: d = registers[in.a] * registers[in.b]; break;
        case TapeOp::kDiv: d = registers[in.a] / registers[in.b]; break;
        case TapeOp::kNeg: d = -registers[in.a]; break;
        case TapeOp::kCopy: d = registers[in.a]; break;
      }
    }
  }

  // Series registers: register r holds coefficients registers[r*(K+1) + 0..K].
  // Constants must have been set with InitializeTaylorRegisters<K>.
  template <int K>
  void InitializeTaylorRegisters(std::span<Complex> registers) const {
    for (Complex& c : registers) c = 0.0;
    for (std::size_t i = 0; i < constants_.size(); ++i) {
      registers[(static_cast<std::size_t>(first_constant_) + i) * (K + 1)] = constants_[i];
    }
  }

  // x_coefficients[k] points to the n coefficients of order k (k = 0..K; a null pointer
  // means zero), p0 and dp give p(s) = p0 + dp*s.
  template <int K>
  void RunTaylor(const Complex* const* x_coefficients, const Complex* p0, const Complex* dp,
                 Complex* registers) const;

 private:
  int num_variables_ = 0;
  int num_parameters_ = 0;
  int first_constant_ = 0;
  int num_registers_ = 0;
  std::vector<Complex> constants_;
  std::vector<TapeInstruction> code_;
  std::vector<std::int32_t> outputs_;
};

template <int K>
void Program::RunTaylor(const Complex* const* x_coefficients, const Complex* p0,
                        const Complex* dp, Complex* registers) const {
  constexpr int kStride = K + 1;
  for (int i = 0; i < num_variables_; ++i) {
    Complex* r = registers + i * kStride;
    for (int k = 0; k <= K; ++k) r[k] = x_coefficients[k] ? x_coefficients[k][i] : Complex(0.0);
  }
  for (int j = 0; j < num_parameters_; ++j) {
    Complex* r = registers + (num_variables_ + j) * kStride;
    r[0] = p0[j];
    if constexpr (K >= 1) r[1] = dp[j];
    for (int k = 2; k <= K; ++k) r[k] = 0.0;
  }
  for (const TapeInstruction& in : code_) {
    Complex* d = registers + in.dst * kStride;
    const Complex* a = registers + in.a * kStride;
    const Complex* b = registers + in.b * kStride;
    switch (in.op) {
      case TapeOp::kAdd:
        for (int k = 0; k <= K; ++k) d[k] = a[k] + b[k];
        break;
      case TapeOp::kSub:
        for (int k = 0; k <= K; ++k) d[k] = a[k] - b[k];
        break;
      case TapeOp::kMul:
        // Cauchy product; computed from the top so that d may alias a or b.
        for (int k = K; k >= 0; --k) {
          Complex sum = 0.0;
          for (int i = 0; i <= k; ++i) sum += a[i] * b[k - i];
          d[k] = sum;
        }
        break;
      case TapeOp::kDiv: {
        // d = a / b: d_k = (a_k - sum_{i=1..k} b_i d_{k-i}) / b_0. The tape never aliases
        // the destination of a division with its operands.
        const Complex inv = 1.0 / b[0];
        for (int k = 0; k <= K; ++k) {
          Complex sum = a[k];
          for (int i = 1; i <= k; ++i) sum -= b[i] * d[k - i];
          d[k] = sum * inv;
        }
        break;
      }
      case TapeOp::kNeg:
        for (int k = 0; k <= K; ++k) d[k] = -a[k];
        break;
      case TapeOp::kCopy:
        for (int k = 0; k <= K; ++k) d[k] = a[k];
        break;
    }
  }
}

}  // namespace synth
