// Certificates for solutions of F(x; p) = 0: Krawczyk's method in interval arithmetic, as in
// HomotopyContinuation.jl's `certify` (Breiding, Rose, Timme 2020, "Certifying zeros of
// polynomial systems using interval arithmetic", ACM TOMS; the test goes back to Krawczyk
// 1969 and Moore 1977, with Rump's 1983 uniqueness argument).
//
// For an approximate zero x̃ (first refined by a few Newton steps in double) and a radius r,
// let X = x̃ + r·([−1, 1] + i·[−1, 1])ⁿ (real and imaginary part of every coordinate), Y ≈
// J(x̃)⁻¹ a double matrix, and
//     K(X) = x̃ − Y·F(x̃) + (I − Y·J(X))·(X − x̃),
// with F(x̃) evaluated in interval arithmetic at the point x̃ and J(X) an interval enclosure of
// the Jacobian over the box (both by running the compiled tape over ComplexInterval). If
// K(X) ⊂ interior(X), then X contains exactly one zero of F(·; p), it lies in K(X), it is
// nonsingular, and Newton's method from x̃ converges to it. Holomorphy makes the complex form
// valid: F(x) − F(x̃) = ∫₀¹ J(x̃ + t(x − x̃)) dt · (x − x̃) with the integral in the (convex)
// rectangle J(X).
//
// The radius is tried at r = initial_radius_factor·‖Y·F(x̃)‖∞ (an upper bound including the
// rounding of the interval evaluation), at least min_relative_radius·(1 + ‖x̃‖∞), and grown by
// radius_growth for up to max_attempts tries. When every one fails, the test is retried on boxes
// with a half-width per coordinate, r_i = retry_radius_factor·|(Y·F(x̃))_i| (at least
// min_relative_radius·(1 + |x̃_i|)), grown by retry_radius_growth: Krawczyk's theorem holds for
// any box around x̃, and on points whose coordinates differ by orders of magnitude the cube
// is too wide in the small ones for ‖I − Y·J(X)‖ to stay below 1. The test is run on the
// outward-rounded box and K(X) must lie inside the inward-rounded one, so the reported box
// center ± radii (exact reals) contains exactly one zero.
//
// A point that fails both tries in double, or whose Jacobian is singular in double, is retried
// in double-double (libqd) with midpoint-radius arithmetic (ball.h; see double_double_retry).
//
// What is certified: the system whose parameters are the doubles p and whose constants are
// the doubles stored in the compiled tape. Parameters enter as point intervals, i.e. they are
// taken to be exact; a decimal such as 0.1 in a system file is certified as the double nearest
// to it, not as 1/10.
//
// A set of certified solutions is a set of distinct zeros when their boxes are pairwise
// disjoint (each box holds exactly one zero); CertifySolutions checks that by a sweep over
// boxes sorted by the lower bound of one coordinate: O(N log N) when the boxes are spread
// along it, O(N²) in the worst case (fine for N ≤ 10⁴).
#pragma once

#include "src/core/types.h"
#include "src/solver/evaluator.h"
#include "src/solver/interval.h"

#include <string>
#include <utility>
#include <vector>

namespace synth {

struct CertifyOptions {
  // First radius = this × ‖Y·F(x̃)‖∞ (the Newton step, enclosed with its rounding).
  double initial_radius_factor = 8.0;
  // Radius floor relative to 1 + ‖x̃‖∞ (the box must be wider than the rounding of x̃ ± r).
  double min_relative_radius = 1e-14;
  // Factor between successive radii when K(X) ⊄ interior(X).
  double radius_growth = 8.0;
  // Radii tried before giving up.
  int max_attempts = 2;
  // Newton steps in double that refine x̃ before the test (0 = certify around x as given).
  int newton_steps = 3;
  // A certificate is issued only when the zero it proves lies within
  // max_relative_error·(1 + ‖x‖∞) of the input x in every coordinate (real and imaginary
  // parts), i.e. ‖x − center‖∞ + radius stays below that bound. A point that is not an
  // accurate solution is therefore not certified, even where a box around it (or around the
  // zero Newton's method finds from it) could be.
  double max_relative_error = 1e-6;
  // When the test fails with one radius for all coordinates, retry with a radius per
  // coordinate, scaled to that coordinate's part of the Newton step Y·F(x̃) (see CertifyInto in
  // certify.cc), on a finer schedule of radii: the first a smaller multiple of the Newton
  // step, grown in smaller factors, so that a box that fits between the step and the error
  // bound is not jumped over.
  bool per_coordinate_retry = true;
  double retry_radius_factor = 2.0;
  double retry_radius_growth = 2.0;
  int retry_max_attempts = 14;
  // When both tries in double fail, or J(x̃) is singular in double: refine x̃ by Newton's method in
  // double-double (F, J and the LU factorization of J in about 106 bits), take Y as the
  // double-double inverse, and run the test in midpoint-radius arithmetic with double-double
  // midpoints (ball.h), on boxes with a radius per coordinate from dd_initial_relative_radius·(1 +
  // |x̃_i|) (or the Newton step, if larger) up, by factors of retry_radius_growth² (no Newton steps
  // when newton_steps is 0). In double, a point whose Jacobian has a condition number near 1/u =
  // 9e15 leaves K(X) wider than any box the error bound allows; in double-double the rounding is
  // 2⁻¹⁰⁰ relative, so points up to about 1e28 pass.
  bool double_double_retry = true;
  int dd_newton_steps = 4;
  double dd_initial_relative_radius = 1e-28;
  int dd_max_attempts = 40;
  // Threads of CertifySolutions (0 = all cores); each point is certified on its own, so the
  // certificates do not depend on it.
  int threads = 1;

  // False, with the name of the first bad field in *why, when an option is out of range.
  bool Validate(std::string* why) const;
};

struct SolutionCertificate {
  bool certified = false;
  // The box center ± radii, in every coordinate's real and imaginary part, contains exactly
  // one zero (when certified). center is x refined by Newton's method; radius is the widest
  // of radii.
  VectorXc center;
  double radius = 0;
  // The half-width of the box in each coordinate (all equal to radius unless the
  // per-coordinate retry certified the point); empty when not certified.
  std::vector<double> radii;
  // K(X) ∩ X: a tighter enclosure of the zero (empty when not certified).
  std::vector<ComplexInterval> enclosure;
  // ‖x − center‖∞ (real and imaginary parts) for the input x.
  double input_distance = 0;
  // Upper bound of ‖I − Y·J(X)‖∞ on the last box tried (< 1 on a certified box).
  double contraction = 0;
  // Radii tried (both tries together).
  int attempts = 0;
  // The per-coordinate retry ran (the cube failed); with certified, it is what succeeded.
  bool retried = false;
  // The double-double retry ran (both tries in double failed); with certified, it is what
  // succeeded. Its box is center + center_low ± radii: the center is a double-double (its
  // high part in center, its low part here), because the radii can be below an ulp of it.
  bool double_double = false;
  VectorXc center_low;
  // At x̃ (0 when the test stopped before Y was formed): ‖J(x̃)‖∞·‖Y‖∞ and ‖x̃‖∞.
  double condition = 0;
  double norm = 0;
  // "certified" or why not.
  std::string reason = "not run";
  // Empty when certified; else a short reason for solutions.csv's certificate_note column,
  // e.g. "condition 1.0e+12; norm 5.0e+03" or "not a solution: Newton moves it by 1.0e-02".
  std::string note;
};

// The certificate's box, rounded outward: an enclosure of center (+ center_low) ± radii (per
// coordinate). Two certificates whose enclosures are disjoint prove distinct zeros.
std::vector<ComplexInterval> CertificateBox(const SolutionCertificate& certificate);

// Certifies one approximate solution x of F(x; p) = 0. Never throws: bad input (sizes,
// non-finite values, invalid options) gives certified = false with the reason.
SolutionCertificate CertifySolution(const Evaluator& evaluator, const VectorXc& x,
                                    const VectorXc& p, const CertifyOptions& options);

struct CertifySummary {
  int certified = 0;
  // Of those, certified by the per-coordinate retry after the cube failed.
  int certified_on_retry = 0;
  // Of those, certified by the double-double retry after both tries in double failed.
  int certified_in_double_double = 0;
  int total = 0;
  // The boxes of the certified solutions are pairwise disjoint: they hold `certified`
  // distinct zeros. False when two boxes overlap (e.g. one zero listed twice).
  bool boxes_disjoint = true;
  // Pairs of certified solutions (indices into the input) whose boxes overlap.
  std::vector<std::pair<int, int>> overlapping;
  std::vector<SolutionCertificate> certificates;  // one per input, in input order
  double wall_seconds = 0;

  // Every input certified and the boxes pairwise disjoint.
  bool AllCertifiedDistinct() const { return certified == total && boxes_disjoint; }
  std::string BriefReport() const;
};

// Certifies every solution (on options.threads threads, a workspace each) and checks that the
// certified boxes are pairwise disjoint.
CertifySummary CertifySolutions(const Evaluator& evaluator, const std::vector<VectorXc>& xs,
                                const VectorXc& p, const CertifyOptions& options);

}  // namespace synth
