#include "src/solver/certify.h"

#include "src/core/parallel_for.h"
#include "src/solver/ball.h"
#include "src/solver/interval_matrix.h"
#include "src/solver/linear_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <numeric>
#include <span>
#include <sstream>

namespace synth {
namespace {

constexpr double kEpsilon = std::numeric_limits<double>::epsilon();

// max over coordinates of max(|Re|, |Im|): the norm whose unit ball is the box shape.
double BoxNorm(const VectorXc& v) {
  double norm = 0;
  for (int i = 0; i < v.size(); ++i) {
    norm = std::max({norm, std::abs(v[i].real()), std::abs(v[i].imag())});
  }
  return norm;
}

bool AllFinite(const VectorXc& v) {
  for (int i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i].real()) || !std::isfinite(v[i].imag())) return false;
  }
  return true;
}

bool AllFinite(const MatrixXc& m) {
  for (int k = 0; k < m.size(); ++k) {
    const Complex v = m.data()[k];
    if (!std::isfinite(v.real()) || !std::isfinite(v.imag())) return false;
  }
  return true;
}

std::string Format(const std::string& text, double value) {
  std::ostringstream out;
  out.precision(3);
  out << text << value;
  return out.str();
}

// Buffers for one solution at a time, created once and reused (no allocation per attempt).
struct CertifyWorkspace {
  explicit CertifyWorkspace(const Evaluator& evaluator)
      : n(evaluator.num_variables()),
        ws(evaluator.MakeWorkspace()),
        f(n),
        dx(n),
        x(n),
        jacobian(n, n),
        inverse(n, n),
        lu(n),
        unit(n),
        registers(static_cast<std::size_t>(evaluator.jacobian_register_count())),
        point(static_cast<std::size_t>(n)),
        box(static_cast<std::size_t>(n)),
        pattern(SparsePattern::FromPositions(n, evaluator.jacobian_positions())),
        product(pattern),
        mag_re(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        mag_im(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        offset_re(static_cast<std::size_t>(n)),
        offset_im(static_cast<std::size_t>(n)),
        parameters(static_cast<std::size_t>(evaluator.num_parameters())),
        values(static_cast<std::size_t>(n)),
        interval_jacobian(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        newton(static_cast<std::size_t>(n)),
        krawczyk(static_cast<std::size_t>(n)),
        radii(static_cast<std::size_t>(n)),
        ball_registers(static_cast<std::size_t>(evaluator.jacobian_register_count())),
        ball_point(static_cast<std::size_t>(n)),
        ball_parameters(static_cast<std::size_t>(evaluator.num_parameters())),
        ball_values(static_cast<std::size_t>(n)),
        ball_jacobian(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        ball_newton(static_cast<std::size_t>(n)),
        ball_krawczyk(static_cast<std::size_t>(n)),
        dd_x(static_cast<std::size_t>(n)),
        dd_lu(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        dd_inverse(static_cast<std::size_t>(n) * static_cast<std::size_t>(n)),
        dd_rhs(static_cast<std::size_t>(n)),
        dd_pivots(static_cast<std::size_t>(n)) {
    evaluator.InitializeJacobianRegisters<ComplexInterval>(registers);
    evaluator.InitializeJacobianRegisters<ComplexBall>(ball_registers);
  }

  int n;
  EvaluatorWorkspace ws;
  VectorXc f, dx, x;
  MatrixXc jacobian, inverse;
  // The project's dense LU, not Eigen's PartialPivLU: that one also computes ‖J‖₁ with
  // std::abs (hypot) per entry, a tenth of the time of certifying a point.
  DenseLuSolver lu;
  VectorXc unit;
  std::vector<ComplexInterval> registers;
  std::vector<ComplexInterval> point;  // x̃ as point intervals
  std::vector<ComplexInterval> box;    // X, rounded outward
  SparsePattern pattern;               // structural nonzeros of J: Y·J(X) costs n·nnz(J), not n³
  IdentityMinusProductWorkspace product;           // scratch of BoundIdentityMinusProduct
  std::vector<double> mag_re, mag_im;              // bounds of |Re|, |Im| of I − Y·J(X)
  std::vector<double> offset_re, offset_im;        // bounds of |Re|, |Im| of X − x̃
  std::vector<ComplexInterval> parameters;         // p as point intervals
  std::vector<ComplexInterval> values;             // F(x̃) or F(X) (discarded)
  std::vector<ComplexInterval> interval_jacobian;  // J(x̃) or J(X), column-major
  std::vector<ComplexInterval> newton;             // Y·F(x̃)
  std::vector<ComplexInterval> krawczyk;           // K(X)
  std::vector<double> radii;                       // half-widths of X per coordinate
  // The double-double retry (certify.h): the same quantities in ball arithmetic, and the
  // point x̃, the LU factors of J(x̃) and Y = J(x̃)⁻¹ (column-major) in double-double.
  std::vector<ComplexBall> ball_registers;
  std::vector<ComplexBall> ball_point;
  std::vector<ComplexBall> ball_parameters;
  std::vector<ComplexBall> ball_values;
  std::vector<ComplexBall> ball_jacobian;
  std::vector<ComplexBall> ball_newton;
  std::vector<ComplexBall> ball_krawczyk;
  std::vector<DDComplex> dd_x;
  std::vector<DDComplex> dd_lu;
  std::vector<DDComplex> dd_inverse;
  std::vector<DDComplex> dd_rhs;
  std::vector<int> dd_pivots;
};

// Factors the double Jacobian in ws.jacobian; false when a pivot is zero or not finite.
bool FactorJacobian(CertifyWorkspace& ws) {
  return AllFinite(ws.jacobian) && ws.lu.Factor(ws.jacobian);
}

enum class BoxSearch { kCertified, kTooWide, kNotContracting };

// Tries the boxes x̃ ± growthᵏ·ws.radii (per coordinate), k = 0 … max_attempts − 1, until
// K(X) ⊂ interior(X). Needs ws.point, ws.parameters, ws.newton and ws.inverse set up for x̃.
BoxSearch SearchBoxes(const Evaluator& evaluator, double growth, int max_attempts,
                      double error_bound, CertifyWorkspace& ws, SolutionCertificate& certificate) {
  const int n = ws.n;
  certificate.attempts = 0;
  for (int attempt = 1; attempt <= max_attempts; ++attempt) {
    const double widest = *std::max_element(ws.radii.begin(), ws.radii.end());
    if (!(certificate.input_distance + widest < error_bound)) {
      certificate.reason = Format("the box needed is wider than the error bound: radius ", widest) +
                           Format(", limit ", error_bound);
      return BoxSearch::kTooWide;
    }
    certificate.attempts = attempt;
    for (int i = 0; i < n; ++i) {
      const std::size_t si = static_cast<std::size_t>(i);
      ws.box[si] = ComplexInterval::Around(ws.x[i], ws.radii[si]);
    }
    evaluator.EvaluateWithJacobianGeneric(ws.box.data(), ws.parameters.data(), ws.values.data(),
                                          ws.interval_jacobian.data(), ws.registers.data());
    // K_i = x̃_i − (Y F(x̃))_i + Σ_k M_ik (X_k − x̃_k) with M = I − Y·J(X). |Re M_ik| and
    // |Im M_ik| are bounded in midpoint-radius form (interval_matrix.h); D_k = X_k − x̃_k lies
    // in the rectangle box − point, so the real part of the sum lies within ±Σ_k (|Re M_ik|·
    // |Re D_k| + |Im M_ik|·|Im D_k|) (the imaginary part pairs them the other way round).
    bool inside = BoundIdentityMinusProduct(ws.inverse, ws.interval_jacobian, ws.pattern,
                                            ws.product, ws.mag_re, ws.mag_im);
    double contraction = std::numeric_limits<double>::infinity();
    if (inside) {
      contraction = 0;
      for (int k = 0; k < n; ++k) {
        const std::size_t sk = static_cast<std::size_t>(k);
        const ComplexInterval offset = ws.box[sk] - ws.point[sk];
        ws.offset_re[sk] = offset.real().Mag();
        ws.offset_im[sk] = offset.imag().Mag();
      }
      for (int i = 0; i < n; ++i) {
        const std::size_t si = static_cast<std::size_t>(i);
        double row_norm = 0, spread_re = 0, spread_im = 0;
        for (int k = 0; k < n; ++k) {
          const std::size_t sk = static_cast<std::size_t>(k);
          const double m_re = ws.mag_re[si * static_cast<std::size_t>(n) + sk];
          const double m_im = ws.mag_im[si * static_cast<std::size_t>(n) + sk];
          row_norm = RoundUp(row_norm + RoundUp(m_re + m_im));
          spread_re = RoundUp(spread_re + RoundUp(RoundUp(m_re * ws.offset_re[sk]) +
                                                  RoundUp(m_im * ws.offset_im[sk])));
          spread_im = RoundUp(spread_im + RoundUp(RoundUp(m_re * ws.offset_im[sk]) +
                                                  RoundUp(m_im * ws.offset_re[sk])));
        }
        contraction = std::max(contraction, row_norm);
        const ComplexInterval center = ws.point[si] - ws.newton[si];
        const ComplexInterval k_i(Interval::FromBounds(RoundDown(center.real().lo() - spread_re),
                                                       RoundUp(center.real().hi() + spread_re)),
                                  Interval::FromBounds(RoundDown(center.imag().lo() - spread_im),
                                                       RoundUp(center.imag().hi() + spread_im)));
        ws.krawczyk[si] = k_i;
        // The inward-rounded box x̃ ± r: K inside it means K inside the exact box.
        const Complex c = ws.x[i];
        const double r = ws.radii[si];
        const ComplexInterval inner(
            Interval::FromBounds(RoundUp(c.real() - r), RoundDown(c.real() + r)),
            Interval::FromBounds(RoundUp(c.imag() - r), RoundDown(c.imag() + r)));
        if (!inner.InteriorContains(k_i)) inside = false;
      }
    }
    certificate.contraction = contraction;
    if (inside) {
      certificate.certified = true;
      certificate.radii.assign(ws.radii.begin(), ws.radii.end());
      certificate.radius = widest;
      certificate.enclosure.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) {
        const std::size_t si = static_cast<std::size_t>(i);
        // Never empty: K ⊂ X was just checked.
        certificate.enclosure[si] = *Intersect(ws.krawczyk[si], ws.box[si]);
      }
      certificate.reason = "certified";
      certificate.note.clear();
      return BoxSearch::kCertified;
    }
    if (attempt < max_attempts) {
      for (double& r : ws.radii) r *= growth;
    }
  }
  certificate.reason = Format("K(X) is not inside X for any of the radii tried (last ",
                              *std::max_element(ws.radii.begin(), ws.radii.end())) +
                       Format(", ||I - Y J(X)|| <= ", certificate.contraction) + ")";
  return BoxSearch::kNotContracting;
}

// Short form of why a point was not certified, for a column of solutions.csv: the condition
// number and the norm at x̃ when the test got that far (they say how hard the point is), else
// the kind of failure. No commas, so the CSV field needs no quoting.
std::string FailureNote(const SolutionCertificate& certificate) {
  char text[96];
  if (certificate.condition > 0) {
    std::snprintf(text, sizeof(text), "condition %.1e; norm %.1e", certificate.condition,
                  certificate.norm);
    return text;
  }
  if (certificate.reason.find("Newton's method moved") != std::string::npos) {
    std::snprintf(text, sizeof(text), "not a solution: Newton moves it by %.1e",
                  certificate.input_distance);
    return text;
  }
  if (certificate.reason.find("singular") != std::string::npos) return "singular Jacobian";
  if (certificate.reason.find("enclosed") != std::string::npos) return "F not enclosed";
  return "invalid input";
}

// LU factorization with partial pivoting of the n×n column-major matrix a, in place (the
// retry's J(x̃) in double-double); pivots[k] is the row swapped with row k. False when a
// pivot is zero or not finite.
bool FactorDoubleDouble(int n, std::vector<DDComplex>& a, std::vector<int>& pivots) {
  auto at = [&](int row, int col) -> DDComplex& {
    return a[static_cast<std::size_t>(row) +
             static_cast<std::size_t>(col) * static_cast<std::size_t>(n)];
  };
  for (int k = 0; k < n; ++k) {
    int pivot = k;
    for (int row = k + 1; row < n; ++row) {
      if (at(row, k).Size() > at(pivot, k).Size()) pivot = row;
    }
    pivots[static_cast<std::size_t>(k)] = pivot;
    const double size = at(pivot, k).Size();
    if (!(size > 0) || !std::isfinite(size)) return false;
    if (pivot != k) {
      for (int col = 0; col < n; ++col) std::swap(at(k, col), at(pivot, col));
    }
    for (int row = k + 1; row < n; ++row) {
      const DDComplex factor = at(row, k) / at(k, k);
      at(row, k) = factor;
      for (int col = k + 1; col < n; ++col) at(row, col) = at(row, col) - factor * at(k, col);
    }
  }
  return true;
}

// Solves (LU) y = b in place, with the factors and pivots of FactorDoubleDouble.
void SolveDoubleDouble(int n, const std::vector<DDComplex>& lu, const std::vector<int>& pivots,
                       std::vector<DDComplex>& b) {
  auto at = [&](int row, int col) -> const DDComplex& {
    return lu[static_cast<std::size_t>(row) +
              static_cast<std::size_t>(col) * static_cast<std::size_t>(n)];
  };
  for (int k = 0; k < n; ++k) {
    std::swap(b[static_cast<std::size_t>(k)],
              b[static_cast<std::size_t>(pivots[static_cast<std::size_t>(k)])]);
  }
  for (int row = 0; row < n; ++row) {
    for (int col = 0; col < row; ++col) {
      b[static_cast<std::size_t>(row)] =
          b[static_cast<std::size_t>(row)] - at(row, col) * b[static_cast<std::size_t>(col)];
    }
  }
  for (int row = n - 1; row >= 0; --row) {
    for (int col = row + 1; col < n; ++col) {
      b[static_cast<std::size_t>(row)] =
          b[static_cast<std::size_t>(row)] - at(row, col) * b[static_cast<std::size_t>(col)];
    }
    b[static_cast<std::size_t>(row)] = b[static_cast<std::size_t>(row)] / at(row, row);
  }
}

// F and J at ws.dd_x (point balls) into ws.ball_values and ws.ball_jacobian, and the
// double-double LU factors of J's midpoint into ws.dd_lu. False when J is singular.
bool EvaluateAndFactorDoubleDouble(const Evaluator& evaluator, CertifyWorkspace& ws) {
  for (int i = 0; i < ws.n; ++i) {
    ws.ball_point[static_cast<std::size_t>(i)] = ws.dd_x[static_cast<std::size_t>(i)].Point();
  }
  evaluator.EvaluateWithJacobianGeneric(ws.ball_point.data(), ws.ball_parameters.data(),
                                        ws.ball_values.data(), ws.ball_jacobian.data(),
                                        ws.ball_registers.data());
  for (std::size_t k = 0; k < ws.dd_lu.size(); ++k) ws.dd_lu[k] = Midpoint(ws.ball_jacobian[k]);
  return FactorDoubleDouble(ws.n, ws.dd_lu, ws.dd_pivots);
}

// The double-double retry of certify.h, from the double refinement in certificate.center.
// True when certified (certificate filled in); else certificate.reason says why.
bool CertifyInDoubleDouble(const Evaluator& evaluator, const VectorXc& x_input, const VectorXc& p,
                           const CertifyOptions& options, double error_bound, CertifyWorkspace& ws,
                           SolutionCertificate& certificate) {
  const int n = ws.n;
  for (int j = 0; j < p.size(); ++j) {
    ws.ball_parameters[static_cast<std::size_t>(j)] = ComplexBall(p[j]);
  }
  for (int i = 0; i < n; ++i)
    ws.dd_x[static_cast<std::size_t>(i)] = DDComplex(certificate.center[i]);
  auto x_size = [&] {
    double size = 0;
    for (const DDComplex& v : ws.dd_x) size = std::max(size, v.Size());
    return size;
  };
  // No Newton steps where the options ask to certify around x as given.
  const int newton_steps = options.newton_steps > 0 ? options.dd_newton_steps : 0;
  for (int step = 0; step < newton_steps; ++step) {
    if (!EvaluateAndFactorDoubleDouble(evaluator, ws)) {
      certificate.reason = "the Jacobian is singular in double-double";
      return false;
    }
    for (int i = 0; i < n; ++i) {
      ws.dd_rhs[static_cast<std::size_t>(i)] =
          Midpoint(ws.ball_values[static_cast<std::size_t>(i)]);
    }
    SolveDoubleDouble(n, ws.dd_lu, ws.dd_pivots, ws.dd_rhs);
    double step_size = 0;
    for (int i = 0; i < n; ++i) {
      const std::size_t si = static_cast<std::size_t>(i);
      step_size = std::max(step_size, ws.dd_rhs[si].Size());
      ws.dd_x[si] = ws.dd_x[si] - ws.dd_rhs[si];
    }
    if (!std::isfinite(step_size)) {
      certificate.reason = "Newton's method diverged in double-double";
      return false;
    }
    if (step_size <= 1e-31 * (1 + x_size())) break;
  }
  if (!EvaluateAndFactorDoubleDouble(evaluator, ws)) {
    certificate.reason = "the Jacobian is singular in double-double";
    return false;
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i)
      ws.dd_rhs[static_cast<std::size_t>(i)] = DDComplex(Complex(i == j ? 1.0 : 0.0));
    SolveDoubleDouble(n, ws.dd_lu, ws.dd_pivots, ws.dd_rhs);
    for (int i = 0; i < n; ++i) {
      ws.dd_inverse[static_cast<std::size_t>(i) +
                    static_cast<std::size_t>(j) * static_cast<std::size_t>(n)] =
          ws.dd_rhs[static_cast<std::size_t>(i)];
    }
  }
  auto inverse = [&](int i, int j) {
    return ws
        .dd_inverse[static_cast<std::size_t>(i) +
                    static_cast<std::size_t>(j) * static_cast<std::size_t>(n)]
        .Point();
  };
  // Y·F(x̃), enclosed.
  for (int i = 0; i < n; ++i) {
    ComplexBall sum;
    for (int j = 0; j < n; ++j) sum += inverse(i, j) * ws.ball_values[static_cast<std::size_t>(j)];
    ws.ball_newton[static_cast<std::size_t>(i)] = sum;
  }
  double distance = 0;
  for (int i = 0; i < n; ++i) {
    distance =
        std::max(distance, (ws.dd_x[static_cast<std::size_t>(i)] - DDComplex(x_input[i])).Size());
  }
  if (!(distance < error_bound)) {
    certificate.reason = Format("Newton's method in double-double moved x by ", distance) +
                         Format(" (limit ", error_bound) + ")";
    return false;
  }
  for (int i = 0; i < n; ++i) {
    const std::size_t si = static_cast<std::size_t>(i);
    ws.radii[si] = std::max(2 * ws.ball_newton[si].Mag(),
                            options.dd_initial_relative_radius * (1 + ws.dd_x[si].Size()));
  }
  const double growth = options.retry_radius_growth * options.retry_radius_growth;
  for (int attempt = 1; attempt <= options.dd_max_attempts; ++attempt) {
    const double widest = *std::max_element(ws.radii.begin(), ws.radii.end());
    if (!(distance + widest < error_bound)) {
      certificate.reason = Format("no box up to the error bound passed (last radius ", widest) +
                           Format(", ||I - Y J(X)|| <= ", certificate.contraction) + ")";
      return false;
    }
    ++certificate.attempts;
    for (int k = 0; k < n; ++k) {
      const std::size_t sk = static_cast<std::size_t>(k);
      ws.ball_point[sk] =
          ComplexBall(DDBall(ws.dd_x[sk].re, ws.radii[sk]), DDBall(ws.dd_x[sk].im, ws.radii[sk]));
    }
    evaluator.EvaluateWithJacobianGeneric(ws.ball_point.data(), ws.ball_parameters.data(),
                                          ws.ball_values.data(), ws.ball_jacobian.data(),
                                          ws.ball_registers.data());
    // K_i − x̃_i = −(Y F(x̃))_i + Σ_k (δ_ik − Σ_j Y_ij J_jk(X)) (X_k − x̃_k), where X_k − x̃_k
    // is the exact box [−r_k, r_k] in both parts.
    bool inside = true;
    double contraction = 0;
    for (int i = 0; i < n; ++i) {
      const std::size_t si = static_cast<std::size_t>(i);
      ComplexBall k_i = -ws.ball_newton[si];
      double row_norm = 0;
      for (int k = 0; k < n; ++k) {
        const std::size_t sk = static_cast<std::size_t>(k);
        ComplexBall entry(i == k ? 1.0 : 0.0);
        for (int e = ws.pattern.column_start[sk]; e < ws.pattern.column_start[sk + 1]; ++e) {
          const int j = ws.pattern.rows[static_cast<std::size_t>(e)];
          entry -= inverse(i, j) *
                   ws.ball_jacobian[static_cast<std::size_t>(j) + sk * static_cast<std::size_t>(n)];
        }
        row_norm += entry.real().Mag() + entry.imag().Mag();
        const DDBall offset(dd_real(0.0), ws.radii[sk]);
        k_i += entry * ComplexBall(offset, offset);
      }
      contraction = std::max(contraction, row_norm);
      ws.ball_krawczyk[si] = k_i;
      if (!(k_i.real().Mag() < ws.radii[si] && k_i.imag().Mag() < ws.radii[si])) inside = false;
    }
    certificate.contraction = contraction;
    if (inside) {
      certificate.certified = true;
      certificate.center.resize(n);
      certificate.center_low.resize(n);
      certificate.enclosure.resize(static_cast<std::size_t>(n));
      for (int i = 0; i < n; ++i) {
        const std::size_t si = static_cast<std::size_t>(i);
        certificate.center[i] = ws.dd_x[si].High();
        certificate.center_low[i] = ws.dd_x[si].Low();
        const ComplexInterval zero = (ws.dd_x[si].Point() + ws.ball_krawczyk[si]).Enclosure();
        const std::optional<ComplexInterval> tighter =
            Intersect(zero, ws.ball_point[si].Enclosure());
        certificate.enclosure[si] = tighter ? *tighter : zero;
      }
      certificate.radii.assign(ws.radii.begin(), ws.radii.end());
      certificate.radius = widest;
      certificate.input_distance = distance;
      certificate.reason = "certified";
      certificate.note.clear();
      return true;
    }
    for (double& r : ws.radii) r *= growth;
  }
  certificate.reason = Format("K(X) is not inside X for any of the radii tried (last ",
                              *std::max_element(ws.radii.begin(), ws.radii.end())) +
                       Format(", ||I - Y J(X)|| <= ", certificate.contraction) + ")";
  return false;
}

// ‖J‖∞·‖Y‖∞ with J the double Jacobian at x̃ and Y its computed inverse. |z| as
// sqrt(re² + im²), not std::abs (hypot, which guards against overflow these entries are far
// from and was a tenth of the time of a warm start).
double ConditionEstimate(const CertifyWorkspace& ws) {
  return ws.jacobian.cwiseAbs2().cwiseSqrt().rowwise().sum().maxCoeff() *
         ws.inverse.cwiseAbs2().cwiseSqrt().rowwise().sum().maxCoeff();
}

void CertifyInto(const Evaluator& evaluator, const VectorXc& x_input, const VectorXc& p,
                 const CertifyOptions& options, CertifyWorkspace& ws,
                 SolutionCertificate& certificate) {
  certificate = SolutionCertificate();
  const int n = evaluator.num_variables();
  const int m = evaluator.num_parameters();
  std::string why;
  if (!options.Validate(&why)) {
    certificate.reason = "invalid options: " + why;
    return;
  }
  if (evaluator.num_equations() != n) {
    certificate.reason = "the system is not square";
    return;
  }
  if (x_input.size() != n || p.size() != m) {
    certificate.reason = "x or p has the wrong size";
    return;
  }
  if (!AllFinite(x_input) || !AllFinite(p)) {
    certificate.reason = "x or p is not finite";
    return;
  }

  const double error_bound = options.max_relative_error * (1 + BoxNorm(x_input));
  // Where J(x̃) is singular in double the point may still be certified in double-double
  // (condition numbers from 1e16 to about 1e28); reason is why double failed.
  auto try_double_double = [&](const std::string& reason) {
    if (options.double_double_retry && AllFinite(ws.x)) {
      certificate.center = ws.x;
      certificate.input_distance = BoxNorm(ws.x - x_input);
      certificate.double_double = true;
      if (CertifyInDoubleDouble(evaluator, x_input, p, options, error_bound, ws, certificate)) {
        return;
      }
      certificate.reason = reason + "; double-double retry: " + certificate.reason;
      return;
    }
    certificate.reason = reason;
  };

  // Newton refinement in double.
  ws.x = x_input;
  for (int step = 0; step < options.newton_steps; ++step) {
    evaluator.EvaluateWithJacobian(ws.x.data(), p.data(), ws.f.data(), ws.jacobian.data(), ws.ws);
    if (!AllFinite(ws.f) || !FactorJacobian(ws)) {
      try_double_double("singular or non-finite Jacobian during Newton refinement");
      return;
    }
    ws.lu.Solve(ws.f, ws.dx);
    if (!AllFinite(ws.dx)) {
      certificate.reason = "Newton refinement diverged";
      return;
    }
    ws.x -= ws.dx;
    if (BoxNorm(ws.dx) <= 2 * kEpsilon * (1 + BoxNorm(ws.x))) break;
  }
  certificate.center = ws.x;
  certificate.input_distance = BoxNorm(ws.x - x_input);
  if (!(certificate.input_distance < error_bound)) {
    certificate.reason = Format("Newton's method moved x by ", certificate.input_distance) +
                         Format(" (limit ", error_bound) + "): not an accurate solution";
    return;
  }

  // Y ≈ J(x̃)⁻¹ in double.
  evaluator.EvaluateWithJacobian(ws.x.data(), p.data(), ws.f.data(), ws.jacobian.data(), ws.ws);
  if (!FactorJacobian(ws)) {
    try_double_double("the Jacobian at x is singular");
    return;
  }
  for (int j = 0; j < n; ++j) {
    ws.unit.setZero();
    ws.unit[j] = 1.0;
    ws.lu.Solve(ws.unit.data(), ws.inverse.col(j).data(), false);
  }
  if (!AllFinite(ws.inverse)) {
    try_double_double("the Jacobian at x is numerically singular");
    return;
  }

  // Y·F(x̃) with F(x̃) enclosed at the point x̃ (parameters are exact point intervals).
  for (int j = 0; j < m; ++j) ws.parameters[static_cast<std::size_t>(j)] = ComplexInterval(p[j]);
  for (int i = 0; i < n; ++i) ws.point[static_cast<std::size_t>(i)] = ComplexInterval(ws.x[i]);
  evaluator.EvaluateWithJacobianGeneric(ws.point.data(), ws.parameters.data(), ws.values.data(),
                                        ws.interval_jacobian.data(), ws.registers.data());
  double newton_norm = 0;
  for (int i = 0; i < n; ++i) {
    ComplexInterval sum;
    for (int j = 0; j < n; ++j) {
      sum += Scale(ws.inverse(i, j), ws.values[static_cast<std::size_t>(j)]);
    }
    ws.newton[static_cast<std::size_t>(i)] = sum;
    newton_norm = std::max(newton_norm, sum.Mag());
  }
  if (!std::isfinite(newton_norm)) {
    certificate.reason = "F(x) could not be enclosed (a division by an interval containing 0)";
    return;
  }

  const double x_norm = BoxNorm(ws.x);
  certificate.norm = x_norm;
  certificate.condition = ConditionEstimate(ws);

  // First try: one radius for every coordinate, as in Breiding–Rose–Timme.
  for (int i = 0; i < n; ++i) {
    ws.radii[static_cast<std::size_t>(i)] = std::max(options.initial_radius_factor * newton_norm,
                                                     options.min_relative_radius * (1 + x_norm));
  }
  const BoxSearch uniform = SearchBoxes(evaluator, options.radius_growth, options.max_attempts,
                                        error_bound, ws, certificate);
  if (uniform == BoxSearch::kCertified) return;
  const std::string uniform_reason = certificate.reason;

  // Retry: a radius per coordinate, proportional to that coordinate's share of the Newton
  // step. Where the coordinates differ by orders of magnitude (a pivot far away next to unit
  // joint angles), the uncertainty of Y·F(x̃) is concentrated in the large ones; one common
  // radius then makes the box needlessly wide in the small coordinates, J(X) varies too much
  // over it and ‖I − Y·J(X)‖ exceeds 1. Krawczyk's test holds for any box around x̃, so the
  // scaled box is as rigorous as the cube.
  std::string reason = uniform_reason;
  if (options.per_coordinate_retry) {
    for (int i = 0; i < n; ++i) {
      const std::size_t si = static_cast<std::size_t>(i);
      const double magnitude = std::max(std::abs(ws.x[i].real()), std::abs(ws.x[i].imag()));
      ws.radii[si] = std::max(options.retry_radius_factor * ws.newton[si].Mag(),
                              options.min_relative_radius * (1 + magnitude));
    }
    certificate.retried = true;
    const int uniform_attempts = certificate.attempts;
    const BoxSearch scaled = SearchBoxes(evaluator, options.retry_radius_growth,
                                         options.retry_max_attempts, error_bound, ws, certificate);
    certificate.attempts += uniform_attempts;
    if (scaled == BoxSearch::kCertified) return;
    reason += "; per-coordinate retry: " + certificate.reason;
  }
  // The double-double retry. The double tries' condition and norm stay in the certificate:
  // they are what the failure note reports.
  if (options.double_double_retry) {
    certificate.double_double = true;
    if (CertifyInDoubleDouble(evaluator, x_input, p, options, error_bound, ws, certificate)) {
      return;
    }
    reason += "; double-double retry: " + certificate.reason;
  }
  certificate.reason = reason;
  certificate.note = FailureNote(certificate);
}

bool BoxesOverlap(const std::vector<ComplexInterval>& a, const std::vector<ComplexInterval>& b) {
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i].DisjointFrom(b[i])) return false;
  }
  return true;
}

}  // namespace

bool CertifyOptions::Validate(std::string* why) const {
  auto fail = [why](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (!(initial_radius_factor > 1)) return fail("initial_radius_factor must be > 1");
  if (!(min_relative_radius > 0 && min_relative_radius < 1)) {
    return fail("min_relative_radius must be in (0, 1)");
  }
  if (!(radius_growth > 1 && std::isfinite(radius_growth)))
    return fail("radius_growth must be > 1");
  if (max_attempts < 1) return fail("max_attempts must be >= 1");
  if (!(retry_radius_factor > 1 && std::isfinite(retry_radius_factor))) {
    return fail("retry_radius_factor must be > 1");
  }
  if (!(retry_radius_growth > 1 && std::isfinite(retry_radius_growth))) {
    return fail("retry_radius_growth must be > 1");
  }
  if (retry_max_attempts < 1) return fail("retry_max_attempts must be >= 1");
  if (newton_steps < 0) return fail("newton_steps must be >= 0");
  if (dd_newton_steps < 0) return fail("dd_newton_steps must be >= 0");
  if (!(dd_initial_relative_radius > 0 && dd_initial_relative_radius < 1)) {
    return fail("dd_initial_relative_radius must be in (0, 1)");
  }
  if (dd_max_attempts < 1) return fail("dd_max_attempts must be >= 1");
  if (threads < 0) return fail("threads must be >= 0");
  if (!(max_relative_error > 0 && std::isfinite(max_relative_error))) {
    return fail("max_relative_error must be > 0");
  }
  return true;
}

std::vector<ComplexInterval> CertificateBox(const SolutionCertificate& certificate) {
  std::vector<ComplexInterval> box(static_cast<std::size_t>(certificate.center.size()));
  for (int i = 0; i < certificate.center.size(); ++i) {
    const std::size_t si = static_cast<std::size_t>(i);
    double radius = si < certificate.radii.size() ? certificate.radii[si] : certificate.radius;
    if (i < certificate.center_low.size()) {
      const Complex low = certificate.center_low[i];
      radius = RoundUp(radius + std::max(std::abs(low.real()), std::abs(low.imag())));
    }
    box[si] = ComplexInterval::Around(certificate.center[i], radius);
  }
  return box;
}

SolutionCertificate CertifySolution(const Evaluator& evaluator, const VectorXc& x,
                                    const VectorXc& p, const CertifyOptions& options) {
  CertifyWorkspace ws(evaluator);
  SolutionCertificate certificate;
  CertifyInto(evaluator, x, p, options, ws, certificate);
  if (!certificate.certified && certificate.note.empty())
    certificate.note = FailureNote(certificate);
  return certificate;
}

std::string CertifySummary::BriefReport() const {
  std::ostringstream out;
  out << "certify: " << certified << "/" << total << " certified";
  if (certified_on_retry > 0 || certified_in_double_double > 0) {
    out << " (";
    if (certified_on_retry > 0) out << certified_on_retry << " on the per-coordinate retry";
    if (certified_on_retry > 0 && certified_in_double_double > 0) out << ", ";
    if (certified_in_double_double > 0) out << certified_in_double_double << " in double-double";
    out << ")";
  }
  out << ", ";
  if (boxes_disjoint) {
    out << "boxes pairwise disjoint";
  } else {
    out << overlapping.size() << " overlapping pairs of boxes";
  }
  out << ", " << wall_seconds << " s";
  return out.str();
}

CertifySummary CertifySolutions(const Evaluator& evaluator, const std::vector<VectorXc>& xs,
                                const VectorXc& p, const CertifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  CertifySummary summary;
  summary.total = static_cast<int>(xs.size());
  summary.certificates.resize(xs.size());
  const int threads = std::min(ResolveThreads(options.threads), std::max(1, summary.total));
  std::vector<std::unique_ptr<CertifyWorkspace>> workspaces;
  for (int t = 0; t < threads; ++t)
    workspaces.push_back(std::make_unique<CertifyWorkspace>(evaluator));
  ParallelFor(summary.total, threads, [&](int t, int s) {
    const std::size_t k = static_cast<std::size_t>(s);
    SolutionCertificate& certificate = summary.certificates[k];
    CertifyInto(evaluator, xs[k], p, options, *workspaces[static_cast<std::size_t>(t)],
                certificate);
    if (!certificate.certified && certificate.note.empty()) {
      certificate.note = FailureNote(certificate);
    }
  });
  std::vector<int> certified;
  for (std::size_t s = 0; s < xs.size(); ++s) {
    if (summary.certificates[s].certified) certified.push_back(static_cast<int>(s));
  }
  summary.certified = static_cast<int>(certified.size());
  for (const SolutionCertificate& c : summary.certificates) {
    if (c.certified && c.retried && !c.double_double) ++summary.certified_on_retry;
    if (c.certified && c.double_double) ++summary.certified_in_double_double;
  }

  // Sweep along the coordinate part (real or imaginary part of one variable) in which the
  // centers are most spread: sort by lower bound; only boxes whose lower bound lies below
  // the current box's upper bound can overlap it.
  const int n = evaluator.num_variables();
  std::vector<std::vector<ComplexInterval>> boxes(xs.size());
  for (int s : certified)
    boxes[static_cast<std::size_t>(s)] =
        CertificateBox(summary.certificates[static_cast<std::size_t>(s)]);
  int sweep = 0;  // 2·coordinate + (0 real, 1 imaginary)
  double best_spread = -1;
  for (int part = 0; part < 2 * n && !certified.empty(); ++part) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    for (int s : certified) {
      const Complex c = summary.certificates[static_cast<std::size_t>(s)].center[part / 2];
      const double v = part % 2 == 0 ? c.real() : c.imag();
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    if (hi - lo > best_spread) {
      best_spread = hi - lo;
      sweep = part;
    }
  }
  auto sweep_interval = [&](int s) -> const Interval& {
    const ComplexInterval& z =
        boxes[static_cast<std::size_t>(s)][static_cast<std::size_t>(sweep / 2)];
    return sweep % 2 == 0 ? z.real() : z.imag();
  };
  std::sort(certified.begin(), certified.end(),
            [&](int a, int b) { return sweep_interval(a).lo() < sweep_interval(b).lo(); });
  for (std::size_t a = 0; a < certified.size(); ++a) {
    const double upper = sweep_interval(certified[a]).hi();
    for (std::size_t b = a + 1; b < certified.size() && sweep_interval(certified[b]).lo() <= upper;
         ++b) {
      if (BoxesOverlap(boxes[static_cast<std::size_t>(certified[a])],
                       boxes[static_cast<std::size_t>(certified[b])])) {
        summary.overlapping.emplace_back(std::min(certified[a], certified[b]),
                                         std::max(certified[a], certified[b]));
      }
    }
  }
  std::sort(summary.overlapping.begin(), summary.overlapping.end());
  summary.boxes_disjoint = summary.overlapping.empty();
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace synth
