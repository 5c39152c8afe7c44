// Bounds on M = I − Y·J for a point matrix Y ≈ J(x̃)⁻¹ and an interval Jacobian J = J(X):
// the matrix of Krawczyk's operator (certify.h), in midpoint-radius form.
//
// Entry-wise interval products (ComplexInterval) cost four interval products with eight
// outward roundings per term and dominate the certificate. Here each interval entry J_jk is
// replaced by its midpoint c_jk and the half-widths ρ_jk of its real and imaginary parts, and
//     |Re M_ik| ≤ |Re(δ_ik − Σ_j Y_ij c_jk)| + Σ_j (|Re Y_ij| ρre_jk + |Im Y_ij| ρim_jk)
// (and the same for Im with the half-widths swapped) is evaluated in plain round-to-nearest
// arithmetic, inflated by the a-priori bound of recursive summation: a dot product of N terms
// computed in floating point is within γ_N = N·u/(1 − N·u) of the exact one relative to the sum
// of the terms' magnitudes (u = 2⁻⁵³; Higham, "Accuracy and Stability of Numerical
// Algorithms", 2nd ed., §3.1), plus 2⁻¹⁰⁷⁴ per product for underflow. Those final few operations
// are rounded upward. This is Rump's midpoint-radius matrix product (S. M. Rump, "Fast and
// parallel interval arithmetic", BIT 39, 1999), specialised to the sparsity of J. Because every
// term is linear in one entry of J, the bound is the exact range up to rounding: it is as tight as
// the interval product.
#pragma once

#include "src/core/types.h"
#include "src/solver/interval.h"

#include <span>
#include <vector>

namespace synth {

// The structural nonzeros of an n×n matrix, column by column (compressed sparse columns).
struct SparsePattern {
  int n = 0;
  std::vector<int> column_start;  // n + 1 offsets into rows
  std::vector<int> rows;

  // From column-major positions j + k·n (any order, no repeats).
  static SparsePattern FromPositions(int n, std::span<const int> positions);
};

// Scratch for BoundIdentityMinusProduct, sized once for a pattern (no allocation per call).
struct IdentityMinusProductWorkspace {
  explicit IdentityMinusProductWorkspace(const SparsePattern& pattern);
  std::vector<double> center_re, center_im, radius_re, radius_im;  // per nonzero
  std::vector<double> gamma, inflate, underflow;                   // per column
};

// mag_re[i·n + k] ≥ max |Re M_ik| and mag_im[i·n + k] ≥ max |Im M_ik| over every J in the
// interval matrix `jacobian` (column-major n×n; entries outside the pattern are ignored and
// taken as 0), for M = I − Y·J. Returns false, leaving the outputs unspecified, when an entry
// of the pattern is unbounded; an overflow gives +∞ bounds, never NaN.
bool BoundIdentityMinusProduct(const MatrixXc& y, const std::vector<ComplexInterval>& jacobian,
                               const SparsePattern& pattern,
                               IdentityMinusProductWorkspace& workspace,
                               std::vector<double>& mag_re, std::vector<double>& mag_im);

}  // namespace synth
