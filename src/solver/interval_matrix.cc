#include "src/solver/interval_matrix.h"

#include <cmath>
#include <limits>

namespace synth {

SparsePattern SparsePattern::FromPositions(int n, std::span<const int> positions) {
  SparsePattern pattern;
  pattern.n = n;
  pattern.column_start.assign(static_cast<std::size_t>(n) + 1, 0);
  for (int position : positions) ++pattern.column_start[static_cast<std::size_t>(position / n) + 1];
  for (int k = 0; k < n; ++k) {
    pattern.column_start[static_cast<std::size_t>(k) + 1] +=
        pattern.column_start[static_cast<std::size_t>(k)];
  }
  pattern.rows.resize(positions.size());
  std::vector<int> fill(pattern.column_start.begin(), pattern.column_start.end() - 1);
  for (int position : positions) {
    const int k = position / n;
    pattern.rows[static_cast<std::size_t>(fill[static_cast<std::size_t>(k)]++)] = position % n;
  }
  return pattern;
}

IdentityMinusProductWorkspace::IdentityMinusProductWorkspace(const SparsePattern& pattern)
    : center_re(pattern.rows.size()),
      center_im(pattern.rows.size()),
      radius_re(pattern.rows.size()),
      radius_im(pattern.rows.size()),
      gamma(static_cast<std::size_t>(pattern.n)),
      inflate(static_cast<std::size_t>(pattern.n)),
      underflow(static_cast<std::size_t>(pattern.n)) {
  constexpr double kUnitRoundoff = 0x1p-53;
  for (int k = 0; k < pattern.n; ++k) {
    const std::size_t sk = static_cast<std::size_t>(k);
    // Terms of one real dot product: δ_ik and two products per nonzero of the column.
    const int terms = 2 * (pattern.column_start[sk + 1] - pattern.column_start[sk]) + 1;
    const double nu = terms * kUnitRoundoff;  // exact (a small integer times a power of 2)
    gamma[sk] = RoundUp(nu / RoundDown(1.0 - nu));
    inflate[sk] = RoundUp(1.0 / RoundDown(1.0 - gamma[sk]));
    underflow[sk] = 3.0 * terms * std::numeric_limits<double>::denorm_min();
  }
}

bool BoundIdentityMinusProduct(const MatrixXc& y, const std::vector<ComplexInterval>& jacobian,
                               const SparsePattern& pattern,
                               IdentityMinusProductWorkspace& workspace,
                               std::vector<double>& mag_re, std::vector<double>& mag_im) {
  const int n = pattern.n;
  const std::size_t un = static_cast<std::size_t>(n);
  for (int k = 0; k < n; ++k) {
    for (int e = pattern.column_start[static_cast<std::size_t>(k)];
         e < pattern.column_start[static_cast<std::size_t>(k) + 1]; ++e) {
      const std::size_t se = static_cast<std::size_t>(e);
      const ComplexInterval& entry =
          jacobian[static_cast<std::size_t>(pattern.rows[se]) + static_cast<std::size_t>(k) * un];
      if (!entry.IsBounded()) return false;
      // Midpoint() lies in the interval and Radius() bounds the distance to both ends.
      workspace.center_re[se] = entry.real().Midpoint();
      workspace.center_im[se] = entry.imag().Midpoint();
      workspace.radius_re[se] = entry.real().Radius();
      workspace.radius_im[se] = entry.imag().Radius();
    }
  }
  constexpr double kInfinity = std::numeric_limits<double>::infinity();
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < n; ++k) {
      const std::size_t sk = static_cast<std::size_t>(k);
      const double delta = i == k ? 1.0 : 0.0;
      double sum_re = delta, sum_im = 0;  // Re and Im of δ_ik − Σ_j Y_ij c_jk
      double abs_re = delta, abs_im = 0;  // the sums of the terms' magnitudes
      double rad_re = 0, rad_im = 0;      // Σ_j |Y_ij| ρ_jk, real and imaginary part
      for (int e = pattern.column_start[sk]; e < pattern.column_start[sk + 1]; ++e) {
        const std::size_t se = static_cast<std::size_t>(e);
        const Complex yij = y(i, pattern.rows[se]);
        const double yr = yij.real(), yi = yij.imag();
        const double cr = workspace.center_re[se], ci = workspace.center_im[se];
        const double ayr = std::abs(yr), ayi = std::abs(yi);
        sum_re -= yr * cr;
        sum_re += yi * ci;
        sum_im -= yr * ci;
        sum_im -= yi * cr;
        abs_re += ayr * std::abs(cr) + ayi * std::abs(ci);
        abs_im += ayr * std::abs(ci) + ayi * std::abs(cr);
        rad_re += ayr * workspace.radius_re[se] + ayi * workspace.radius_im[se];
        rad_im += ayr * workspace.radius_im[se] + ayi * workspace.radius_re[se];
      }
      // |exact − computed center| ≤ γ_N·(exact magnitude sum) and both exact sums of
      // nonnegative terms are at most (computed)/(1 − γ_N).
      auto bound = [&](double sum, double abs_sum, double radius) {
        const double spread = RoundUp(RoundUp(RoundUp(workspace.gamma[sk] * abs_sum) + radius) *
                                      workspace.inflate[sk]);
        const double b = RoundUp(RoundUp(std::abs(sum) + spread) + workspace.underflow[sk]);
        return b >= 0 ? b : kInfinity;  // NaN (from ∞ − ∞) becomes +∞
      };
      mag_re[static_cast<std::size_t>(i) * un + sk] = bound(sum_re, abs_re, rad_re);
      mag_im[static_cast<std::size_t>(i) * un + sk] = bound(sum_im, abs_im, rad_im);
    }
  }
  return true;
}

}  // namespace synth
