// Four-bar path synthesis: a four-bar linkage whose coupler point passes through N given points.
//
// Linkage: ground pivots A, B; moving pivots C (crank AC) and D (rocker BD); coupler triangle
// C D P with coupler point P. Configuration 0 puts P at the first point P0; configuration j puts
// P at P_j with the coupler turned by θ_j relative to configuration 0.
//
// Isotropic coordinates (docs/formulations.md#conventions): every planar vector z is carried as a
// pair (z, z̄) of independent complex numbers; a configuration is real exactly when z̄ = conj(z).
// Everything is relative to P0:
//   a = A − P0, b = B − P0, x = C0 − P0, y = D0 − P0, δ_j = P_j − P0, γ_j = θ_j − 1.
//
// Equations, for j = 1..N−1 (Wampler, Morgan & Sommese 1992;
// docs/formulations.md#four-bar-equations):
//   f_j: γ_j·x·(ā − δ̄_j) + γ̄_j·x̄·(a − δ_j) + δ_j·(ā − x̄) + δ̄_j·(a − x) − δ_j·δ̄_j = 0
//   g_j: γ_j·y·(b̄ − δ̄_j) + γ̄_j·ȳ·(b − δ_j) + δ_j·(b̄ − ȳ) + δ̄_j·(b − y) − δ_j·δ̄_j = 0
//   h_j: γ_j + γ̄_j + γ_j·γ̄_j = 0                                   (θ_j·θ̄_j = 1)
// f_j is −[(δ_j + θ_j x − a)(δ̄_j + θ̄_j x̄ − ā) − (x − a)(x̄ − ā)] reduced with θ_j θ̄_j = 1:
// the crank length |C_j − A| stays |C0 − A|. g_j is the same for the rocker BD. Equations are
// stored per point: equations[3(j−1) + 0, 1, 2] = f_j, g_j, h_j. They involve the pivot
// unknowns and the point's own (γ_j, γ̄_j), which are adjacent in the unknowns, so the system
// declares a block-arrow Jacobian (one block per point, the pivots shared).
//
// Variants (unknown order = variable order of the system; names in parentheses):
//   kNinePoint (Alt 1923; Wampler, Morgan & Sommese 1992): 9 points, 24 unknowns
//     x, x̄, a, ā, y, ȳ, b, b̄, γ_1, γ̄_1, .., γ_8, γ̄_8   (x xb a ab y yb b bb g1 gb1 .. g8 gb8)
//     16 parameters δ_1..δ_8, δ̄_1..δ̄_8               (d1..d8 db1..db8)
//     8652 nonsingular solutions = 1442 orbits of size 6 under ⟨σ, ρ⟩ ≅ S3.
//   kSevenPointPivotA: 7 points, A given; 18 unknowns
//     x, x̄, y, ȳ, b, b̄, γ_1, γ̄_1, .., γ_6, γ̄_6     (x xb y yb b bb g1 gb1 .. g6 gb6)
//     14 parameters δ_1..δ_6, δ̄_1..δ̄_6, a, ā         (d1..d6 db1..db6 a ab)
//     486 solutions (a regression count from one monodromy run) = 243 orbits under σ∘ρ.
//   kFivePointPivotsAB (Morgan & Wampler 1990): 5 points, A and B given; 12 unknowns
//     x, x̄, y, ȳ, γ_1, γ̄_1, .., γ_4, γ̄_4             (x xb y yb g1 gb1 .. g4 gb4)
//     12 parameters δ_1..δ_4, δ̄_1..δ̄_4, a, ā, b, b̄   (d1..d4 db1..db4 a ab b bb)
//     36 solutions; no symmetry.
//
// Symmetries (holomorphic maps of solutions to solutions at the same parameters):
//   σ (order 2): swap (x, x̄, a, ā) ↔ (y, ȳ, b, b̄), the γ's unchanged (relabels the dyads).
//   ρ (order 3, Roberts 1875 cognates): with θ_j = 1 + γ_j and the crank rotations
//     λ_j = (δ_j + θ_j x − a)/(x − a), the image is
//     x' = y(x − a)/(x − y), a' = (b x − a y)/(x − y), y' = a − x, b' = a, γ'_j = λ_j − 1,
//     and the same with every symbol barred. The three ground pivots A, B, A' form a triangle
//     directly similar to the coupler triangle C D P.
//   σ∘ρ (ρ first) keeps A: the involution used for kSevenPointPivotA.
//
// References: H. Alt, ZAMM 3(1), 1923; S. Roberts, "On three-bar motion in plane space",
// Proc. London Math. Soc. 7, 1875; A. P. Morgan, C. W. Wampler, "Solving a planar four-bar
// design problem using continuation", ASME J. Mech. Design 112, 1990; C. W. Wampler,
// A. P. Morgan, A. J. Sommese, "Complete solution of the nine-point path synthesis problem for
// four-bar linkages", ASME J. Mech. Design 114(1), 1992.
#pragma once

#include "src/core/random.h"
#include "src/core/types.h"
#include "src/solver/start_pair.h"  // StartPair {x, p}
#include "src/solver/system.h"

#include <Eigen/Core>

#include <optional>
#include <span>
#include <string_view>
#include <vector>

namespace synth {

enum class FourBarVariant {
  kNinePoint,          // 9 points, 24 unknowns, parameters δ, δ̄
  kSevenPointPivotA,   // 7 points, A given, 18 unknowns, parameters δ, δ̄, a, ā
  kFivePointPivotsAB,  // 5 points, A and B given, 12 unknowns, parameters δ, δ̄, a, ā, b, b̄
};

// "nine_point", "seven_point_pivot_a", "five_point_pivots_ab".
std::string_view ToString(FourBarVariant variant);
bool FourBarVariantFromString(std::string_view text, FourBarVariant* variant);

// Number of task points N (9, 7, 5) and of given ground pivots (0, 1, 2).
int FourBarNumPoints(FourBarVariant variant);
int FourBarNumGivenPivots(FourBarVariant variant);

struct FourBarProblem {
  FourBarVariant variant = FourBarVariant::kNinePoint;
  PolynomialSystem system;
  // kNinePoint: {σ, ρ}; kSevenPointPivotA: {σ∘ρ}; kFivePointPivotsAB: none.
  std::vector<SymmetryMap> symmetries;
  // Size of a generic orbit of the group the symmetries generate: 6, 2, 1.
  int orbit_size = 1;
};

FourBarProblem BuildFourBarProblem(FourBarVariant variant);

// The parameter vector for real task points (world frame; points[0] is P0):
// δ_j = P_j − P0 as complex numbers, δ̄_j = conj(δ_j), then for the fixed-pivot variants the
// given pivots relative to P0 with their conjugates (pivots = {A} or {A, B}, world frame).
// Aborts when the number of points or pivots does not match the variant.
VectorXc FourBarParameters(FourBarVariant variant, const std::vector<Eigen::Vector2d>& points,
                           const std::vector<Eigen::Vector2d>& pivots = {});

// The explicit start pair (StartPair of src/solver/start_pair.h: x solves F(x; p) = 0 and
// ∂F/∂x is nonsingular there) of docs/formulations.md#four-bar-start-pair: x, x̄, a, ā, y, ȳ,
// b, b̄ complex normal; θ_j = exp(i·u_j + 0.3·w_j) (u_j uniform on [0, 2π), w_j complex normal),
// θ̄_j = 1/θ_j; f_j − g_j is linear in (δ_j, δ̄_j) and gives δ̄_j = α δ_j + β, which turns f_j into a
// quadratic in δ_j, of which one root is taken. For the fixed-pivot variants the drawn pivots
// become parameters.
StartPair MakeFourBarStartPair(FourBarVariant variant, RandomStream& rng);

// The coupler rotations θ_j = 1 + γ_j, j = 1..N−1, of a solution (any variant).
std::vector<Complex> FourBarCouplerRotations(FourBarVariant variant, const VectorXc& solution);

// A physical four-bar in the world frame, in configuration 0 (coupler point at P0).
struct FourBarLinkage {
  Eigen::Vector2d A, B, C, D, P;
  double len_AC = 0, len_BD = 0, len_CD = 0, len_CP = 0, len_DP = 0, len_AB = 0;
};

// The four-bar of a solution when it is real (docs/formulations.md#four-bar-real-solutions): with
// bound = tolerance·(1 + ‖solution‖), |x̄ − conj x|, |ā − conj a|, |ȳ − conj y|, |b̄ − conj b|,
// |γ̄_j − conj γ_j| and ||1 + γ_j| − 1| must all be ≤ bound (given pivots are taken from the
// parameters and tested the same way). Otherwise nullopt. Coordinates are the averages
// (z + conj z̄)/2, placed in the world frame by adding P0.
std::optional<FourBarLinkage> DecodeRealFourBar(FourBarVariant variant, const VectorXc& solution,
                                                const VectorXc& parameters, Eigen::Vector2d P0,
                                                double tolerance = 1e-7);

// Degenerate families of docs/formulations.md#four-bar-degenerate-families, tested in this order
// (the first that holds is reported). "Small" means ≤ tolerance·scale, scale = the largest modulus
// among the pivot coordinates (x, x̄, a, ā, y, ȳ, b, b̄) and the δ's (1 when all are 0).
enum class FourBarDegeneracy {
  kNone,
  kNotFinite,               // a coordinate is NaN or infinite
  kDiverging,               // ‖solution‖ > max_norm
  kCoincidentDyads,         // ‖(x − y, x̄ − ȳ, a − b, ā − b̄)‖ small (f_j ≡ g_j)
  kCoincidentMovingPivots,  // |x − y| or |x̄ − ȳ| small (ρ undefined)
  kCoincidentGroundPivots,  // |a − b| or |ā − b̄| small
  kZeroLengthCrank,         // |x − a| or |x̄ − ā| small
  kZeroLengthRocker,        // |y − b| or |ȳ − b̄| small
  kMovingPivotOnCouplerPoint,  // |x|, |x̄|, |y| or |ȳ| small (P moves on a circle)
  kIsotropicLink,              // |u·ū| ≤ tolerance·scale² for a link u (AC, BD, CD, CP, DP,
                               // AB) whose factors are not small (complex only)
  kSingular,                   // condition > max_condition
};

std::string_view ToString(FourBarDegeneracy degeneracy);

struct FourBarDegeneracyOptions {
  // Relative size below which a difference counts as zero.
  double tolerance = 1e-8;
  // Solutions with a larger norm are diverging endpoints.
  double max_norm = 1e8;
  // Endpoints with a larger Jacobian condition estimate are singular (monodromy's cap).
  double max_condition = 1e12;
};

// `condition` is a condition estimate of ∂F/∂x at the solution (PathResult::condition), or 0
// when unknown (the singular test is then skipped).
FourBarDegeneracy ClassifyFourBarDegeneracy(FourBarVariant variant, const VectorXc& solution,
                                            const VectorXc& parameters, double condition = 0.0,
                                            const FourBarDegeneracyOptions& options = {});
bool IsDegenerateFourBar(FourBarVariant variant, const VectorXc& solution,
                         const VectorXc& parameters, double condition = 0.0,
                         const FourBarDegeneracyOptions& options = {});

// A real four-bar given by its joints in configuration 0 (world frame); P0 is the coupler point.
struct MadeUpFourBar {
  Eigen::Vector2d A, B, C0, D0, P0;
};

MadeUpFourBar ToMadeUpFourBar(const FourBarLinkage& linkage);

// Forward kinematics. For each crank angle t (the crank's rotation from configuration 0:
// C = A + e^{it}(C0 − A)), D is found by intersecting the circles |D − B| = |D0 − B| and
// |D − C| = |D0 − C0| on the same branch as configuration 0 (the same orientation of the
// triangle C D B), and P = C + θ(P0 − C0) with θ = (D − C)/(D0 − C0) the coupler rotation.
// Returns the coupler points, and the rotations θ in *coupler_rotations when it is not null.
// Stops at the first angle at which the linkage cannot be assembled, so the result is then
// shorter than crank_angles. An angle of 0 gives P0 and θ = 1.
std::vector<Eigen::Vector2d> SampleCouplerPoints(const MadeUpFourBar& linkage,
                                                 const std::vector<double>& crank_angles,
                                                 std::vector<Complex>* coupler_rotations);

// Inverse kinematics for one coupler point: the rotation θ of an assembly (either branch) that
// puts the coupler point at `point`, or nullopt when there is none within
// tolerance·(1 + |D0 − B|) in the rocker length.
std::optional<Complex> FindCouplerRotation(const MadeUpFourBar& linkage,
                                           const Eigen::Vector2d& point, double tolerance = 1e-9);

// The solution vector of `variant` for a real four-bar: x = C0 − P0, a = A − P0, y = D0 − P0,
// b = B − P0 (as complex numbers, bars = conjugates; given pivots are left out), and
// γ_j = θ_j − 1, γ̄_j = conj(θ_j) − 1 for the coupler rotations θ_1..θ_{N−1} of configurations
// 1..N−1 (configuration 0 excluded). Aborts when the number of rotations is not N − 1.
VectorXc EncodeFourBar(FourBarVariant variant, const MadeUpFourBar& linkage,
                       std::span<const Complex> coupler_rotations);

}  // namespace synth
