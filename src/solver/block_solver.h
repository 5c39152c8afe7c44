// A linear solver for the block-arrow Jacobians of systems that declare a BlockStructure
// (src/solver/system.h): per block b a diagonal block D_b (m_b × c_b) on its own columns and a
// border S_b (m_b × s) on the s shared columns,
//     ⎡ D_1          S_1 ⎤ ⎡x_1⎤   ⎡f_1⎤
//     ⎢      ⋱        ⋮  ⎥ ⎢ ⋮ ⎥ = ⎢ ⋮ ⎥ .
//     ⎣          D_B S_B ⎦ ⎣x_s⎦   ⎣f_B⎦
// Elimination of the block unknowns by orthogonal transformations (the classical approach to
// bordered block-diagonal systems; e.g. Golub & Van Loan, "Matrix Computations", 4th ed.,
// §5.1–5.2 on Householder QR, §4.5.4 on block elimination):
//  1. Row equilibration: each row is scaled by a power of two, σ_i = 2^−e with e the exponent of
//     the row's largest |re| + |im| (exact, so no rounding is introduced).
//  2. Per block, Householder QR of D_b (reflectors as LAPACK's zlarfg makes them: H = I − τ v vᴴ,
//     v_0 = 1, Hᴴ x = β e_0 with β = −sign(Re x_0)‖x‖ real), applied to the whole block row:
//        Q_bᴴ [D_b | S_b | f_b] = ⎡R_b  T_b  u_b⎤   (R_b: c_b × c_b upper triangular)
//                                  ⎣ 0   Z_b  z_b⎦   (Z_b: (m_b − c_b) × s).
//  3. The rows Z_b stacked give the s × s reduced system Z x_s = z (Σ_b (m_b − c_b) = s); it is
//     factored by LU with partial pivoting, P Z = L U.
//  4. Back-substitution per block: x_b = R_b⁻¹ (u_b − T_b x_s).
// Sparsity inside the blocks is used when the Jacobian pattern is given: a symbolic pass at
// construction orders the columns of each D_b greedily by the cost of their reflection (rows it
// touches × width of the union of their patterns), takes the sparsest touched row as the row
// of R, and records which rows each reflection touches and which columns it updates (H leaves
// the rows where v is zero unchanged, and the columns outside the union are zero in all the
// rows it touches). For the Watt I blocks (10 × 8, two nonzeros per row of D_b) a reflection
// then updates 2.6 rows × 7 columns on average, instead of 6.5 × 14 for dense blocks.
// Blocks with the same sizes and pattern (all of them in Watt I) are factored together, four at
// a time, one per lane of a vector register; a block that matches no other gets a vector of its
// own (the spare lanes repeat it).
//
// Stability. The row scaling is exact, so the computed factors are those of D·A (D diagonal).
// Householder QR of an equilibrated block is normwise backward stable, and since every row of
// the block then has norm ~1, the backward error is also small relative to each row: the block
// elimination is row-wise backward stable in the original scaling (plain QR is not: its error,
// relative to the largest rows, can swamp badly scaled ones). Orthogonal transformations do not
// grow entries, so the only growth is that of partial pivoting on the small reduced system Z,
// the same kind of growth as in the dense LU with partial pivoting that this replaces. The
// back-substitution with R_b is no worse conditioned than A: σ_min(R_b) = σ_min(D_b) ≥ σ_min(A),
// because the columns of block b are zero outside its rows. (Block LU with pivoting inside D_b
// would be Gaussian elimination with partial pivoting on A with the block columns first, as
// stable as the dense solver; QR avoids its growth in the blocks at a small extra cost.)
//
// Reciprocal condition (1-norm): Hager's estimator as refined by Higham (LAPACK zlacon) for
// ‖A⁻¹‖₁, with solves by A and Aᴴ from the factors, and ‖A‖₁ computed exactly by rebuilding
// the columns of A from the factors (on demand, so Factor pays nothing for it). The estimate of
// ‖A⁻¹‖₁ is a lower bound, in practice within a factor of a few.
//
// Fixed workspace: allocates only in the constructor. The kernels are written with vectors of
// four doubles (GCC vector extensions) and compiled for the baseline ISA and, where the
// processor has it, for AVX2: the same arithmetic, so the same results.
#pragma once

#include "src/core/types.h"
#include "src/solver/linear_solver.h"
#include "src/solver/system.h"

#include <span>
#include <vector>

namespace synth {

class BlockSolver final : public LinearSolver {
 public:
  // structure: must pass ValidateBlockStructure for an n × n matrix. jacobian_positions: the
  // structurally nonzero entries (column-major i + n·j), which must satisfy the structure
  // (CheckBlockStructure); entries outside them are never read. Empty: every entry of the
  // blocks and borders may be nonzero. Aborts with a message on a broken contract.
  BlockSolver(const BlockStructure& structure, int n, std::span<const int> jacobian_positions = {});

  bool Factor(const MatrixXc& matrix) override { return Factor(matrix.data()); }
  void Solve(const VectorXc& b, VectorXc& x) override { Solve(b.data(), x.data(), false); }
  void SolveNegated(const VectorXc& b, VectorXc& x) override { Solve(b.data(), x.data(), true); }
  double ReciprocalCondition() override;

  // Column-major n × n data. Returns false when the matrix is singular to working precision
  // in the sense of a zero (or non-finite) pivot: a zero row, a column of some D_b with no
  // weight left for its reflection, or a zero pivot of the reduced LU.
  bool Factor(const Complex* a);
  // x = ±A⁻¹ b; b and x may alias.
  void Solve(const Complex* b, Complex* x, bool negate);
  // x = A⁻ᴴ b; b and x may alias.
  void SolveAdjoint(const Complex* b, Complex* x);
  // y = A x with A rebuilt from the factors (checks and the 1-norm); x and y may not alias.
  void Multiply(const Complex* x, Complex* y);
  int size() const { return n_; }
  // Size of the reduced system (the shared unknowns).
  int num_shared() const { return s_; }

 private:
  static constexpr int kLanes = 4;  // blocks factored together (one per vector lane)
  struct Block {
    int first_equation = 0, first_variable = 0;
    int rows = 0, own = 0;  // m_b, c_b
    int reduced = 0;        // first row of its Z_b in the reduced system
    int group = 0, lane = 0;
  };
  // Blocks with identical sizes and pattern, one per lane; lanes beyond `lanes` repeat lane 0.
  // Its panel holds m rows of c + s "units", each unit one entry of the four blocks: 4 real
  // parts, then 4 imaginary parts. Rows are in panel order (the rows of R by step, then those
  // of Z_b), columns too (own columns by step, then the shared ones).
  struct Group {
    int lanes = 0;
    int block[kLanes] = {0, 0, 0, 0};
    int rows = 0, own = 0, width = 0;  // m, c, c + s
    int panel = 0;                     // its first unit in panel_
    int first_row = 0;   // its rows in row_equation_ / row_scale_ / g_ (kLanes per row)
    int first_step = 0;  // its reflections in steps_
    int first_own = 0;   // its own columns in own_variable_ (kLanes per column)
    int extended = 0;    // its [x_b | x_s] in extended_ (width units)
  };
  // Reflection k of a group: H = I − τ v vᴴ with v_0 = 1 on the rows it touches, chosen so
  // that Hᴴ x = β e_0 for column k (β real).
  struct Step {
    int active_begin = 0, active_end = 0;    // rows (the row of R first) in active_rows_
    int columns_begin = 0, columns_end = 0;  // columns > k that it updates, in step_columns_
    int back_begin = 0, back_end = 0;        // the same: shared ones, then own ones descending
  };

  bool FactorBody(const Complex* a);
  bool FactorBaseline(const Complex* a);
  void SolveBody(const Complex* b, Complex* x, bool negate);
  void SolveBaseline(const Complex* b, Complex* x, bool negate);
#if defined(__GNUC__) && defined(__x86_64__)
  __attribute__((target("avx2"))) bool FactorAvx2(const Complex* a);
  __attribute__((target("avx2"))) void SolveAvx2(const Complex* b, Complex* x, bool negate);
#endif
  // g ← Q g = H_0···H_{c−1} g for the block in `lane` of `group` (g: one complex per row).
  void ApplyQ(const Group& group, int lane, Complex* g) const;
  // Entry (row, column) of the panel of `group` in `lane`.
  Complex PanelEntry(const Group& group, int lane, int row, int column) const;

  int n_ = 0;
  int s_ = 0;        // shared unknowns = rows of the reduced system
  int s_width_ = 0;  // row length of the reduced system: s rounded up to a multiple of 4
  int first_shared_ = 0;
  int max_own_ = 0;  // largest c_b
  std::vector<Block> blocks_;
  std::vector<Group> groups_;
  std::vector<Step> steps_;
  std::vector<int> active_rows_;   // per step: its rows in panel order, the row of R first
  std::vector<int> step_columns_;  // per step: panel columns it updates
  std::vector<int> back_columns_;  // per step: the same in back-substitution order
  std::vector<int> row_equation_;  // per group row and lane: the equation
  std::vector<int> own_variable_;  // per group own column and lane: the variable
  // The units that Factor gathers from A, by group row (row_begin_[row] to
  // row_begin_[row + 1]), and for each the entries of A (complex index) of its kLanes lanes.
  std::vector<int> row_units_;
  std::vector<int> row_begin_;
  std::vector<int> gather_source_;
  std::vector<int> fill_units_;  // units that only fill-in makes nonzero (zeroed first)
  // Numerical data, in units of 2·kLanes doubles (real parts, then imaginary parts).
  std::vector<double> panel_;
  std::vector<double> v_;          // per entry of active_rows_ (entry 0 of a step unused)
  std::vector<double> tau_;        // per step
  std::vector<double> r_inverse_;  // per step: 1/β (kLanes doubles)
  std::vector<double> row_scale_;  // per group row: σ (kLanes doubles)
  // Reduced system: U (upper, row-major s × s_width) and the unit lower L apart, so that the
  // rows of U keep exact zeros left of the diagonal and updates run on aligned full rows.
  std::vector<double> upper_re_, upper_im_, lower_re_, lower_im_;
  std::vector<double> u_inverse_re_, u_inverse_im_;  // 1 / U_kk
  std::vector<int> pivots_;                          // step k swapped rows k and pivots_[k]
  // Scratch of the solves.
  std::vector<double> g_;            // right-hand side per group row (units)
  std::vector<double> extended_;     // per group [x_b | x_s] (units)
  std::vector<double> z_re_, z_im_;  // reduced right-hand side / shared unknowns
  std::vector<Complex> work_, iterate_, column_, lane_;  // ReciprocalCondition, Multiply, …
  double norm1_ = -1.0;  // ‖A‖₁ of the last factorization; −1: not computed yet
  bool ok_ = false;
};

}  // namespace synth
