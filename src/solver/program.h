// Straight-line evaluation programs compiled from expressions.
//
// A Program is a flat instruction tape over a register file laid out as
//   [0, n) variables | [n, n+m) parameters | constants | temporaries,
// compiled once from a set of output expressions (common subexpressions are already shared by
// the hash-consed ExpressionPool; integer powers become square-and-multiply chains). Running it
// touches only caller-provided buffers, so evaluation allocates nothing. The scalar type is a
// template parameter (complex double, double-double or interval types later).
//
// Compilation fuses a product that is used once into the sum or difference that consumes it
// (d = c ± a·b, one instruction instead of two) and then reuses the registers of dead
// temporaries, so that the register file of Run stays small (it is touched at every call).
//
// Series (Taylor) mode, for the tracker's predictor (Timme 2020, HomotopyContinuation.jl):
// F(x(s); p(s)) along x(s) = x0 + x1 s + x2 s² + ..., p(s) = p0 + dp s as truncated power
// series in s. Two implementations:
//  * RunTaylor<K> evaluates the whole series to order K in one pass (general, any K);
//  * the incremental predictor passes (SeriesBegin / SeriesNext): pass k computes only the
//    coefficients k−1 and k of every register, reusing the lower ones from the previous
//    passes. The predictor's pass k needs [F]_k with x_k still unknown (taken as 0), and
//    x_{k−1} has just been solved for; only coefficient k−1 (now final) and k (provisional)
//    change. Registers that do not depend on x are evaluated once per Begin, and a product
//    with a factor of known low degree in s (a constant: degree 0; a parameter: degree 1)
//    computes only the terms that can be nonzero. For the three predictor orders this costs
//    3 + 5 + 7 coefficient products per general product instead of 3 + 6 + 10, and 3 + 4 + 4
//    per parameter × expression product.
#pragma once

#include "src/core/types.h"
#include "src/solver/expression.h"

#include <cstdint>
#include <span>
#include <vector>

namespace synth {

enum class TapeOp : std::uint8_t {
  kAdd,      // d = a + b
  kSub,      // d = a − b
  kMul,      // d = a · b
  kDiv,      // d = a / b
  kNeg,      // d = −a
  kCopy,     // d = a
  kMulAdd,   // d = c + a · b
  kMulSub,   // d = c − a · b
  kMulRsub,  // d = a · b − c
};

struct TapeInstruction {
  TapeOp op;
  std::int32_t dst;
  std::int32_t a;
  std::int32_t b;
  std::int32_t c = -1;
};

// Product of complex doubles without the C99 NaN/infinity recovery of operator* (a call to
// __muldc3 on its slow path, and a branch that blocks vectorization). Other scalar types use
// their own operator*.
inline Complex TapeMul(const Complex& a, const Complex& b) {
  return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}
template <typename T>
inline T TapeMul(const T& a, const T& b) {
  return a * b;
}

// Compilation choices (all on by default; switches for benchmarks and tests).
struct ProgramOptions {
  bool fuse_products = true;      // d = c ± a·b instructions
  bool schedule_by_level = true;  // interleave independent dependency chains
  bool reuse_registers = true;    // compact the register file of Run
};

class Program {
 public:
  // Series coefficients kept per register by the incremental predictor passes: orders 0..3.
  static constexpr int kSeriesStride = 4;
  static constexpr int kMaxSeriesPass = kSeriesStride - 1;

  Program() = default;
  static Program Compile(const ExpressionPool& pool, std::span<const ExprId> outputs,
                         int num_variables, int num_parameters);
  static Program Compile(const ExpressionPool& pool, std::span<const ExprId> outputs,
                         int num_variables, int num_parameters, const ProgramOptions& options);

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
        case TapeOp::kMul: d = TapeMul(registers[in.a], registers[in.b]); break;
        case TapeOp::kDiv: d = registers[in.a] / registers[in.b]; break;
        case TapeOp::kNeg: d = -registers[in.a]; break;
        case TapeOp::kCopy: d = registers[in.a]; break;
        case TapeOp::kMulAdd: d = registers[in.c] + TapeMul(registers[in.a], registers[in.b]); break;
        case TapeOp::kMulSub: d = registers[in.c] - TapeMul(registers[in.a], registers[in.b]); break;
        case TapeOp::kMulRsub: d = TapeMul(registers[in.a], registers[in.b]) - registers[in.c]; break;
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

  // Incremental series passes. The register file has series_register_count() registers of
  // kSeriesStride coefficients each (no initialisation needed; the first SeriesBegin writes
  // everything that is read).
  //  SeriesBegin: pass 1 along x(s) = x0 + 0·s, p(s) = p0 + dp·s; afterwards coefficients
  //    0 and 1 of every register are those of the truncated series.
  //  SeriesNext(k, x_prev): pass k (2..kMaxSeriesPass) with the coefficient x_{k−1} of x now
  //    given and x_k = 0; coefficients k−1 and k of every register are updated.
  // After pass k, series_output(k, i, registers) is [F_i]_k.
  int series_register_count() const { return series_num_registers_; }
  // initialized: the register file has been through SeriesBegin before (the coefficients no
  // pass writes are then in place and are not written again).
  void SeriesBegin(const Complex* x0, const Complex* p0, const Complex* dp, Complex* registers,
                   bool initialized = false) const;
  void SeriesNext(int pass, const Complex* x_previous, Complex* registers) const;
  Complex series_output(int order, int i, const Complex* registers) const {
    return registers[static_cast<std::size_t>(series_outputs_[static_cast<std::size_t>(i)]) *
                         kSeriesStride +
                     static_cast<std::size_t>(order)];
  }

 private:
  // The series tape. Operand classes: X = depends on x (coefficients change from pass to
  // pass); F = free of x (all coefficients computed once in SeriesBegin, zero above its
  // degree in s). Variants name the degree class of the b operand of a product: kFull (any),
  // kLinear (b has degree ≤ 1 in s: a parameter expression), kScalar (degree 0: a constant).
  enum class SeriesOp : std::uint8_t {
    kAdd, kSub, kNeg, kCopy,
    kMulFull, kMulLinear, kMulScalar,
    kMulAddFull, kMulAddLinear, kMulAddScalar,
    kMulSubFull, kMulSubLinear, kMulSubScalar,
    kMulRsubFull, kMulRsubLinear, kMulRsubScalar,
    kSquare,
    kDiv,
  };
  struct SeriesInstruction {
    SeriesOp op;
    std::int32_t dst;
    std::int32_t a;
    std::int32_t b;
    std::int32_t c;
  };
  void BuildSeriesTape(const std::vector<TapeInstruction>& ssa_code, int num_registers,
                       const std::vector<std::int32_t>& ssa_outputs);
  template <int kPass>
  void SeriesPass(Complex* registers) const;

  int num_variables_ = 0;
  int num_parameters_ = 0;
  int first_constant_ = 0;
  int num_registers_ = 0;
  std::vector<Complex> constants_;
  std::vector<TapeInstruction> code_;
  std::vector<std::int32_t> outputs_;

  // Series tape over its own (SSA: registers are never reused) numbering; inputs and constants
  // have the same numbers as in code_.
  int series_num_registers_ = 0;
  std::vector<std::int32_t> series_outputs_;
  std::vector<TapeInstruction> series_free_code_;  // x-free instructions, run in SeriesBegin
  std::vector<SeriesInstruction> series_code_;      // x-dependent instructions
};

// Runs `code` over series registers of K + 1 coefficients each (register r holds
// registers[r*(K+1) + 0..K]): the truncated power-series arithmetic of the Taylor mode.
template <int K>
void RunSeriesCode(std::span<const TapeInstruction> code, Complex* registers) {
  constexpr int kStride = K + 1;
  for (const TapeInstruction& in : code) {
    Complex* d = registers + static_cast<std::ptrdiff_t>(in.dst) * kStride;
    const Complex* a = registers + static_cast<std::ptrdiff_t>(in.a) * kStride;
    const Complex* b = registers + static_cast<std::ptrdiff_t>(in.b) * kStride;
    const Complex* c = in.c >= 0 ? registers + static_cast<std::ptrdiff_t>(in.c) * kStride : nullptr;
    switch (in.op) {
      case TapeOp::kAdd:
        for (int k = 0; k <= K; ++k) d[k] = a[k] + b[k];
        break;
      case TapeOp::kSub:
        for (int k = 0; k <= K; ++k) d[k] = a[k] - b[k];
        break;
      case TapeOp::kMul:
      case TapeOp::kMulAdd:
      case TapeOp::kMulSub:
      case TapeOp::kMulRsub:
        // Cauchy product; computed from the top so that d may alias a, b or c.
        for (int k = K; k >= 0; --k) {
          Complex sum = 0.0;
          for (int i = 0; i <= k; ++i) sum += TapeMul(a[i], b[k - i]);
          if (in.op == TapeOp::kMulAdd) sum = c[k] + sum;
          else if (in.op == TapeOp::kMulSub) sum = c[k] - sum;
          else if (in.op == TapeOp::kMulRsub) sum = sum - c[k];
          d[k] = sum;
        }
        break;
      case TapeOp::kDiv: {
        // d = a / b: d_k = (a_k - sum_{i=1..k} b_i d_{k-i}) / b_0. The tape never aliases
        // the destination of a division with its operands.
        const Complex inv = 1.0 / b[0];
        for (int k = 0; k <= K; ++k) {
          Complex sum = a[k];
          for (int i = 1; i <= k; ++i) sum -= TapeMul(b[i], d[k - i]);
          d[k] = TapeMul(sum, inv);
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
  RunSeriesCode<K>(code_, registers);
}

}  // namespace synth
