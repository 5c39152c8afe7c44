// The linear algebra behind the tracker: factor the Jacobian once, solve several right-hand
// sides with it. Kept behind an interface so that a structured solver (block-arrow Jacobians
// of multi-pose synthesis systems) can replace dense LU without touching the tracker.
#pragma once

#include "src/core/types.h"

#include <Eigen/LU>  // kept for includers that use Eigen's decompositions

#include <algorithm>
#include <cmath>
#include <memory>
#include <span>
#include <vector>

namespace synth {

// Hager–Higham estimate of ‖A⁻¹‖₁ (Higham, "FORTRAN codes for estimating the one-norm of a
// real or complex matrix", ACM TOMS 14(4), 1988; LAPACK's zlacon): a few gradient steps that
// maximize ‖A⁻¹ξ‖₁ over ‖ξ‖_∞ = 1, plus Higham's alternating vector against underestimates.
// `solve(v)` overwrites v by A⁻¹v and `solve_adjoint(v)` by A⁻ᴴv; x is a workspace of n.
// Moduli are |re| + |im| (LAPACK's izamax), which changes the estimate by at most √2.
template <typename SolveFn, typename SolveAdjointFn>
double EstimateInverseNorm1(int n, Complex* x, SolveFn solve, SolveAdjointFn solve_adjoint) {
  auto modulus = [](Complex z) { return std::abs(z.real()) + std::abs(z.imag()); };
  auto norm1 = [&](const Complex* v) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += modulus(v[i]);
    return sum;
  };
  for (int i = 0; i < n; ++i) x[i] = Complex(1.0 / n);
  solve(x);
  double estimate = norm1(x);
  if (n > 1) {
    int previous = -1;
    for (int iteration = 0; iteration < 5; ++iteration) {
      for (int i = 0; i < n; ++i) {
        const double m = modulus(x[i]);
        x[i] = m > 0.0 ? x[i] / m : Complex(1.0);
      }
      solve_adjoint(x);
      int j = 0;
      double best = -1.0;
      for (int i = 0; i < n; ++i) {
        const double m = modulus(x[i]);
        if (m > best) {
          best = m;
          j = i;
        }
      }
      if (j == previous) break;
      previous = j;
      for (int i = 0; i < n; ++i) x[i] = 0.0;
      x[j] = 1.0;
      solve(x);
      const double next = norm1(x);
      if (next <= estimate) break;
      estimate = next;
    }
    double alternating = 1.0;
    for (int i = 0; i < n; ++i) {
      x[i] = Complex(alternating * (1.0 + static_cast<double>(i) / (n - 1)));
      alternating = -alternating;
    }
    solve(x);
    estimate = std::max(estimate, 2.0 * norm1(x) / (3.0 * n));
  }
  return estimate;
}

class LinearSolver {
 public:
  virtual ~LinearSolver() = default;
  // Factors the n×n matrix (column-major data owned by the caller). Returns false when the
  // matrix is numerically singular (a zero pivot).
  virtual bool Factor(const MatrixXc& matrix) = 0;
  // x = A^{-1} b with the last factorization; x and b may not alias.
  virtual void Solve(const VectorXc& b, VectorXc& x) = 0;
  // Estimate of the reciprocal condition number of the last factored matrix (1-norm).
  virtual double ReciprocalCondition() = 0;
  // x = -A^{-1} b (the Newton update for the residual b); x and b may not alias. The default
  // negates the result of Solve; solvers override it to save the pass.
  virtual void SolveNegated(const VectorXc& b, VectorXc& x) {
    Solve(b, x);
    x = -x;
  }
};

// Partial-pivoting LU, unblocked and hand-written for the small systems of path tracking
// (n ≤ ~100): Eigen's PartialPivLU spends most of its time at these sizes in blocking
// overhead and in std::abs (hypot) for the pivot search. Details:
//  * real and imaginary parts in separate column-major arrays, so that the inner loops
//    vectorize without complex shuffles (and, where the processor has AVX2, run 4-wide);
//  * pivots by |re| + |im| (LAPACK's izamax);
//  * row interchanges are applied to the trailing columns only: column k of L stays in the
//    row order of step k, and the solves apply the interchanges as they go (no O(n²) swaps);
//  * sparse matrices: columns whose pivot-row entry is zero are skipped, row loops run over
//    the span of nonzero multipliers, and an optional column order (SetColumnOrder) reduces
//    fill-in: the block-structured Jacobians of synthesis systems, eliminated with their
//    sparse per-pose columns first, leave only a small dense block for the shared unknowns.
// Fixed workspace: allocates only in the constructor.
class DenseLuSolver final : public LinearSolver {
 public:
  explicit DenseLuSolver(int n)
      : n_(n),
        re_(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        im_(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        pivots_(static_cast<std::size_t>(n)),
        lower_begin_(static_cast<std::size_t>(n)),
        lower_end_(static_cast<std::size_t>(n)),
        upper_begin_(static_cast<std::size_t>(n)),
        work_re_(static_cast<std::size_t>(n)),
        work_im_(static_cast<std::size_t>(n)),
        work_(static_cast<std::size_t>(n)),
        iterate_(static_cast<std::size_t>(n)),
        column_order_(static_cast<std::size_t>(n)) {
    for (int j = 0; j < n; ++j) column_order_[static_cast<std::size_t>(j)] = j;
  }

  bool Factor(const MatrixXc& matrix) override { return Factor(matrix.data()); }
  void Solve(const VectorXc& b, VectorXc& x) override { Solve(b.data(), x.data(), false); }
  void SolveNegated(const VectorXc& b, VectorXc& x) override { Solve(b.data(), x.data(), true); }
  double ReciprocalCondition() override;

  // Column-major n×n data. Returns false on a zero (or non-finite) pivot; the factorization is
  // then unusable.
  bool Factor(const Complex* a);
  // x = ±A^{-1} b; b and x may alias.
  void Solve(const Complex* b, Complex* x, bool negate);
  // x = A^{-H} x (conjugate transpose), in place.
  void SolveAdjointInPlace(Complex* x);
  int size() const { return n_; }

  // Factor A·Q instead of A, Q the column permutation that takes column order[j] of A to
  // position j (solves still return A^{-1} b).
  void SetColumnOrder(std::span<const int> order);
  // The order of SetColumnOrder for a sparsity pattern (column-major positions i + n·j of the
  // structural nonzeros): columns by increasing count of nonzeros, ties in their given order.
  static std::vector<int> SparseColumnOrder(int n, std::span<const int> positions);

 private:
  int n_;
  // L (unit, below the diagonal; column k in the row order of step k) and U, column-major.
  std::vector<double> re_, im_;
  std::vector<int> pivots_;  // step k interchanged rows k and pivots_[k] (≥ k)
  // Nonzero spans: multipliers of column k in rows [lower_begin_[k], lower_end_[k]); column j
  // of U from row upper_begin_[j] to j.
  std::vector<int> lower_begin_, lower_end_, upper_begin_;
  std::vector<double> work_re_, work_im_;  // scratch of Solve
  std::vector<Complex> work_, iterate_;    // scratch of SolveAdjointInPlace and of rcond
  std::vector<int> column_order_;  // column j of the factored matrix is column_order_[j] of A
  bool permuted_columns_ = false;
  double norm1_ = 0.0;  // 1-norm of the factored matrix, on demand (−1: not yet)
  bool ok_ = false;
};

inline void DenseLuSolver::SetColumnOrder(std::span<const int> order) {
  permuted_columns_ = false;
  for (int j = 0; j < n_; ++j) {
    column_order_[static_cast<std::size_t>(j)] = order[static_cast<std::size_t>(j)];
    permuted_columns_ = permuted_columns_ || order[static_cast<std::size_t>(j)] != j;
  }
}

inline std::vector<int> DenseLuSolver::SparseColumnOrder(int n, std::span<const int> positions) {
  std::vector<int> count(static_cast<std::size_t>(n), 0);
  for (int p : positions) ++count[static_cast<std::size_t>(p / n)];
  std::vector<int> order(static_cast<std::size_t>(n));
  for (int j = 0; j < n; ++j) order[static_cast<std::size_t>(j)] = j;
  std::stable_sort(order.begin(), order.end(), [&count](int a, int b) {
    return count[static_cast<std::size_t>(a)] < count[static_cast<std::size_t>(b)];
  });
  return order;
}

namespace lu_detail {

inline double Modulus(Complex z) { return std::sqrt(z.real() * z.real() + z.imag() * z.imag()); }

// The elimination and the triangular solves, written once and compiled twice: for the
// baseline ISA and, where the processor has them, for AVX2 (4-wide vectors; the arithmetic
// per entry is the same, so are the results).
#if defined(__GNUC__) && defined(__x86_64__)
#define SYNTH_LU_INLINE __attribute__((always_inline)) inline
#define SYNTH_LU_AVX2 __attribute__((target("avx2")))
#define SYNTH_LU_DISPATCH 1
#else
#define SYNTH_LU_INLINE inline
#define SYNTH_LU_DISPATCH 0
#endif

struct Factors {
  double* re;
  double* im;
  int* pivots;
  int* lower_begin;
  int* lower_end;
  int* upper_begin;
  int n;
};

SYNTH_LU_INLINE bool FactorKernelBody(const Factors& f) {
  const int n = f.n;
  double* __restrict re = f.re;
  double* __restrict im = f.im;
  for (int j = 0; j < n; ++j) f.upper_begin[j] = j;
  for (int k = 0; k < n; ++k) {
    double* __restrict rk = re + static_cast<std::ptrdiff_t>(k) * n;
    double* __restrict ik = im + static_cast<std::ptrdiff_t>(k) * n;
    int pivot = k;
    double best = std::abs(rk[k]) + std::abs(ik[k]);
    for (int i = k + 1; i < n; ++i) {
      const double v = std::abs(rk[i]) + std::abs(ik[i]);
      if (v > best) {
        best = v;
        pivot = i;
      }
    }
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    f.pivots[k] = pivot;
    if (pivot != k) {
      for (int j = k; j < n; ++j) {
        const std::ptrdiff_t o = static_cast<std::ptrdiff_t>(j) * n;
        std::swap(re[o + k], re[o + pivot]);
        std::swap(im[o + k], im[o + pivot]);
      }
    }
    int lo = k + 1, hi = n;
    while (lo < hi && rk[lo] == 0.0 && ik[lo] == 0.0) ++lo;
    while (hi > lo && rk[hi - 1] == 0.0 && ik[hi - 1] == 0.0) --hi;
    f.lower_begin[k] = lo;
    f.lower_end[k] = hi;
    const double d = rk[k] * rk[k] + ik[k] * ik[k];
    const double vr = rk[k] / d, vi = -ik[k] / d;
    for (int i = lo; i < hi; ++i) {
      const double x = rk[i], y = ik[i];
      rk[i] = x * vr - y * vi;
      ik[i] = x * vi + y * vr;
    }
    // Rank-one update of the trailing block, column by column (contiguous inner loop); also
    // finds the first nonzero row of each column of U.
    for (int j = k + 1; j < n; ++j) {
      double* __restrict rj = re + static_cast<std::ptrdiff_t>(j) * n;
      double* __restrict ij = im + static_cast<std::ptrdiff_t>(j) * n;
      const double ur = rj[k], ui = ij[k];
      if (ur == 0.0 && ui == 0.0) continue;
      if (f.upper_begin[j] == j) f.upper_begin[j] = k;
      for (int i = lo; i < hi; ++i) {
        rj[i] -= rk[i] * ur - ik[i] * ui;
        ij[i] -= rk[i] * ui + ik[i] * ur;
      }
    }
  }
  return true;
}

// y = U^{-1} L^{-1} P y, with the interchanges applied as the forward elimination reaches them.
SYNTH_LU_INLINE void SolveKernelBody(const Factors& f, double* __restrict yr,
                                     double* __restrict yi) {
  const int n = f.n;
  const double* __restrict re = f.re;
  const double* __restrict im = f.im;
  for (int k = 0; k < n; ++k) {
    const int p = f.pivots[k];
    if (p != k) {
      std::swap(yr[k], yr[p]);
      std::swap(yi[k], yi[p]);
    }
    const double* __restrict rk = re + static_cast<std::ptrdiff_t>(k) * n;
    const double* __restrict ik = im + static_cast<std::ptrdiff_t>(k) * n;
    const double ar = yr[k], ai = yi[k];
    if (ar == 0.0 && ai == 0.0) continue;
    const int end = f.lower_end[k];
    for (int i = f.lower_begin[k]; i < end; ++i) {
      yr[i] -= rk[i] * ar - ik[i] * ai;
      yi[i] -= rk[i] * ai + ik[i] * ar;
    }
  }
  for (int k = n - 1; k >= 0; --k) {
    const double* __restrict rk = re + static_cast<std::ptrdiff_t>(k) * n;
    const double* __restrict ik = im + static_cast<std::ptrdiff_t>(k) * n;
    const double d = rk[k] * rk[k] + ik[k] * ik[k];
    const double ar = (yr[k] * rk[k] + yi[k] * ik[k]) / d;
    const double ai = (yi[k] * rk[k] - yr[k] * ik[k]) / d;
    yr[k] = ar;
    yi[k] = ai;
    if (ar == 0.0 && ai == 0.0) continue;
    for (int i = f.upper_begin[k]; i < k; ++i) {
      yr[i] -= rk[i] * ar - ik[i] * ai;
      yi[i] -= rk[i] * ai + ik[i] * ar;
    }
  }
}

inline bool FactorKernelBaseline(const Factors& f) { return FactorKernelBody(f); }
inline void SolveKernelBaseline(const Factors& f, double* yr, double* yi) {
  SolveKernelBody(f, yr, yi);
}
#if SYNTH_LU_DISPATCH
SYNTH_LU_AVX2 inline bool FactorKernelAvx2(const Factors& f) { return FactorKernelBody(f); }
SYNTH_LU_AVX2 inline void SolveKernelAvx2(const Factors& f, double* yr, double* yi) {
  SolveKernelBody(f, yr, yi);
}
inline bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has;
}
#endif

inline bool FactorKernel(const Factors& f) {
#if SYNTH_LU_DISPATCH
  if (HasAvx2()) return FactorKernelAvx2(f);
#endif
  return FactorKernelBaseline(f);
}

inline void SolveKernel(const Factors& f, double* yr, double* yi) {
#if SYNTH_LU_DISPATCH
  if (HasAvx2()) {
    SolveKernelAvx2(f, yr, yi);
    return;
  }
#endif
  SolveKernelBaseline(f, yr, yi);
}

}  // namespace lu_detail

inline bool DenseLuSolver::Factor(const Complex* a) {
  const int n = n_;
  double* __restrict re = re_.data();
  double* __restrict im = im_.data();
  // The 1-norm for ReciprocalCondition is computed on demand from the factors (a sum of
  // moduli here would cost as much as the elimination of a sparse matrix).
  norm1_ = -1.0;
  for (int j = 0; j < n; ++j) {
    const Complex* aj =
        a + static_cast<std::ptrdiff_t>(column_order_[static_cast<std::size_t>(j)]) * n;
    const std::ptrdiff_t o = static_cast<std::ptrdiff_t>(j) * n;
    for (int i = 0; i < n; ++i) {
      re[o + i] = aj[i].real();
      im[o + i] = aj[i].imag();
    }
  }
  ok_ = lu_detail::FactorKernel(
      {re, im, pivots_.data(), lower_begin_.data(), lower_end_.data(), upper_begin_.data(), n});
  return ok_;
}

inline void DenseLuSolver::Solve(const Complex* b, Complex* x, bool negate) {
  const int n = n_;
  double* __restrict yr = work_re_.data();
  double* __restrict yi = work_im_.data();
  for (int i = 0; i < n; ++i) {
    yr[i] = b[i].real();
    yi[i] = b[i].imag();
  }
  lu_detail::SolveKernel({re_.data(), im_.data(), pivots_.data(), lower_begin_.data(),
                          lower_end_.data(), upper_begin_.data(), n},
                         yr, yi);
  const double sign = negate ? -1.0 : 1.0;
  if (permuted_columns_) {
    // (A Q) y = b, x = Q y.
    for (int j = 0; j < n; ++j) {
      x[column_order_[static_cast<std::size_t>(j)]] = Complex(sign * yr[j], sign * yi[j]);
    }
  } else {
    for (int i = 0; i < n; ++i) x[i] = Complex(sign * yr[i], sign * yi[i]);
  }
}

inline void DenseLuSolver::SolveAdjointInPlace(Complex* x) {
  // The forward elimination is y ← E_k S_k y for k = 0..n−1 (S_k the interchange of step k,
  // E_k = I − l_k e_kᵀ its elimination), so that E_{n−1}S_{n−1}···E_0S_0 · A Q = U. Hence
  // A^H z = b is U^H w = Qᵀ b, then z = S_0 E_0^H S_1 E_1^H ··· S_{n−1} E_{n−1}^H w.
  const int n = n_;
  auto entry = [this, n](int i, int k) {
    const std::size_t o =
        static_cast<std::size_t>(k) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
    return Complex(re_[o], -im_[o]);  // conj of the stored entry (i, k)
  };
  if (permuted_columns_) {
    Complex* t = work_.data();
    for (int j = 0; j < n; ++j) t[j] = x[column_order_[static_cast<std::size_t>(j)]];
    for (int j = 0; j < n; ++j) x[j] = t[j];
  }
  for (int k = 0; k < n; ++k) {  // U^H w = b (forward)
    Complex sum = x[k];
    for (int i = 0; i < k; ++i) sum -= entry(i, k) * x[i];
    x[k] = sum / entry(k, k);
  }
  for (int k = n - 1; k >= 0; --k) {
    Complex sum = x[k];
    for (int i = k + 1; i < n; ++i) sum -= entry(i, k) * x[i];  // E_k^H: x_k −= l_k^H x
    x[k] = sum;
    const int p = pivots_[static_cast<std::size_t>(k)];
    if (p != k) std::swap(x[k], x[p]);
  }
}

// Hager–Higham estimate of ‖A^{-1}‖₁ (as in LAPACK's zlacon and Eigen's rcond), then
// 1 / (‖A‖₁ · estimate).
inline double DenseLuSolver::ReciprocalCondition() {
  if (!ok_) return 0.0;
  const int n = n_;
  if (n == 0) return 1.0;
  if (norm1_ < 0.0) {
    // ‖A‖₁ = ‖A Q‖₁, column j of A Q = S_0 E_0⁻¹ ··· S_{n−1} E_{n−1}⁻¹ (column j of U)
    // (see SolveAdjointInPlace).
    norm1_ = 0.0;
    Complex* y = work_.data();
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i) {
        const std::size_t o =
            static_cast<std::size_t>(j) * static_cast<std::size_t>(n) + static_cast<std::size_t>(i);
        y[i] = i <= j ? Complex(re_[o], im_[o]) : Complex(0.0);
      }
      for (int k = n - 1; k >= 0; --k) {
        const Complex yk = y[k];
        if (yk != Complex(0.0)) {
          for (int i = k + 1; i < n; ++i) {
            const std::size_t o = static_cast<std::size_t>(k) * static_cast<std::size_t>(n) +
                                  static_cast<std::size_t>(i);
            y[i] += Complex(re_[o], im_[o]) * yk;
          }
        }
        const int p = pivots_[static_cast<std::size_t>(k)];
        if (p != k) std::swap(y[k], y[p]);
      }
      double column = 0.0;
      for (int i = 0; i < n; ++i) column += lu_detail::Modulus(y[i]);
      norm1_ = std::max(norm1_, column);
    }
  }
  const double estimate = EstimateInverseNorm1(
      n, iterate_.data(), [this](Complex* v) { Solve(v, v, false); },
      [this](Complex* v) { SolveAdjointInPlace(v); });
  if (!(estimate > 0.0) || !std::isfinite(estimate)) return 0.0;
  return 1.0 / (norm1_ * estimate);
}

}  // namespace synth
