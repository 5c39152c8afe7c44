// Watt I six-bar motion generation: a Watt I six-bar whose end-effector link passes through N
// given task poses (docs/formulations.md#watt-i-six-bar-motion-generation).
//
// Topology (links and joints):
//   0 ground A B · 1 crank A C E (ternary) · 2 rocker B D · 3 coupler C D F (ternary)
//   4 dyad link E G · 5 end effector F G (carries the task frame)
// The four-bar A-C-D-B plus the dyad E-G-F joining the crank (at E) to the coupler (at F).
//
// Task data are normalised by T(z) = Q̄₁(z − P₁): pose 1 is the identity, P_j and R_j = Q̄₁Q_j
// are the normalised position and rotation of pose j, and a point X of link 5 (pose-1
// coordinates) sits at P_j + R_j·X in pose j. Joints are carried in isotropic coordinates
// (z, z̄) at pose 1; Θ_kj, Θ̄_kj is the rotation of link k from pose 1 to pose j.
//
// Equations, per displaced pose j = 2..N (10 each, stored pose by pose in this order):
//   L1:  A + Θ₁(C − A) + Θ₃(F − C) − P − R·F = 0
//   L2:  B + Θ₂(D − B) + Θ₃(F − D) − P − R·F = 0
//   L3:  A + Θ₁(E − A) + Θ₄(G − E) − P − R·G = 0
//   L1̄·R, L2̄·R, L3̄·R: the bar copies with R̄ = 1/R substituted and multiplied by R, e.g.
//        R·(Ā + Θ̄₁(C̄ − Ā) + Θ̄₃(F̄ − C̄) − P̄) − F̄ = 0
//   U_k: Θ_k·Θ̄_k − 1 = 0, k = 1..4
// The substitution keeps straight parameter segments on the complexified circle R·R̄ = 1 of
// real rotations (docs/formulations.md#watt-i-unknowns-and-parameters).
//
// Unknowns (names in parentheses): the joints that are not prescribed, in the order
// A, B, C, D, E, F, G, each with its bar (a ab b bb c cb d db e eb f fb g gb), then per pose
// j = 2..N the rotations (t1_j t1b_j t2_j t2b_j t3_j t3b_j t4_j t4b_j). Parameters: the
// prescribed pivots with their bars (a ab, b bb), then per pose j = 2..N: P_j, P̄_j, R_j
// (p_j pb_j r_j).
//
// Variants and counts (Plecnik, McCarthy & Wampler 2014; Hauenstein & Sherman 2020):
//   6 poses, A and B given: 50 unknowns, 5754 solutions, no known symmetry.
//   7 poses, A given:       60 unknowns, orbits of the cognate Ω; about 2 × 17,400 by this
//                           project's estimates (docs/watt1-runs.md), no known count.
//   7 poses, B given:       60 unknowns, 198,614 (Ω does not act); the count the literature
//                           gives for "pivot A fixed" matches this variant.
//   8 poses:                70 unknowns, about 1.68 million = 2 × ≈840,300 (orbits of Ω).
//
// The cognate Ω (docs/formulations.md#watt-i-cognate; Sherman, Hauenstein & Wampler 2021), with
// κ = (F − C)/(D − C), α = (E − A)/(E − C), β = (A − C)/(E − C):
//   A' = A, B' = A + κ(B − A), C' = A + F − C, D' = A + κ(D − A), E' = A + α(F − C), F' = F,
//   G' = α·F + β·G, (Θ₁', Θ₂', Θ₃', Θ₄') = (Θ₃, Θ₂, Θ₁, Θ₄), bars alike.
// Ω keeps A and moves B, so it is a symmetry when B is not prescribed.
#pragma once

#include "src/core/random.h"
#include "src/core/types.h"
#include "src/solver/start_pair.h"
#include "src/solver/system.h"

#include <Eigen/Core>

#include <array>
#include <optional>
#include <string_view>
#include <vector>

namespace synth {

enum class Watt1Variant {
  kSixPosesPivotsAB,  // 6 poses, A and B given
  kSevenPosesPivotA,  // 7 poses, A (the ternary crank's pivot) given
  kSevenPosesPivotB,  // 7 poses, B given
  kEightPoses,        // 8 poses, no pivot given
};

// "six_poses_pivots_ab", "seven_poses_pivot_a", "seven_poses_pivot_b", "eight_poses".
std::string_view ToString(Watt1Variant variant);
int Watt1NumPoses(Watt1Variant variant);
bool Watt1PivotAGiven(Watt1Variant variant);
bool Watt1PivotBGiven(Watt1Variant variant);
// The variant for a pose count and prescribed pivots; nullopt when the system is not square.
std::optional<Watt1Variant> Watt1VariantFor(int num_poses, bool pivot_a, bool pivot_b);

// Joint indices into the arrays below.
enum Watt1Joint { kJointA = 0, kJointB, kJointC, kJointD, kJointE, kJointF, kJointG };
inline constexpr int kWatt1NumJoints = 7;
inline constexpr int kWatt1EquationsPerPose = 10;
inline constexpr int kWatt1RotationsPerPose = 8;

struct Watt1Problem {
  Watt1Variant variant = Watt1Variant::kSixPosesPivotsAB;
  PolynomialSystem system;
  std::vector<SymmetryMap> symmetries;  // {Ω} when B is free, else none
  int orbit_size = 1;
  // Index of the first rotation unknown; the rotations of pose j (j = 2..N) are the 8
  // unknowns from first_rotation + 8(j − 2), and its equations are rows 10(j − 2) .. +9.
  int first_rotation = 0;
};

Watt1Problem BuildWatt1Problem(Watt1Variant variant);

// The rigid map of docs/formulations.md#watt-i-normalisation taking world coordinates to the
// normalised frame (pose 1 at the origin with zero angle), and back.
struct Watt1Frame {
  Complex origin{0.0, 0.0};    // P₁
  Complex rotation{1.0, 0.0};  // Q₁
  Complex ToNormalised(const Eigen::Vector2d& world) const;
  Eigen::Vector2d ToWorld(Complex normalised) const;
};
Watt1Frame Watt1FrameOf(const std::vector<Pose2>& poses);

// The parameter vector for real task poses and prescribed pivots (world frame; pivots holds
// A when given, then B when given). Aborts when the counts do not match the variant.
VectorXc Watt1Parameters(Watt1Variant variant, const std::vector<Pose2>& poses,
                         const std::vector<Eigen::Vector2d>& pivots = {});

// The random start pair of docs/formulations.md#watt-i-start-pair (complexified forward
// kinematics): joints complex normal, Θ₁ = exp(i·u + 0.3·w), the four-bar and dyad closures
// solved as quadratics (one root each at random), P_j from the dyad. Prescribed pivots become
// parameters.
StartPair MakeWatt1StartPair(Watt1Variant variant, RandomStream& rng);

// A physical six-bar in the world frame at pose 1.
struct Watt1Linkage {
  std::array<Eigen::Vector2d, kWatt1NumJoints> joints{};  // A, B, C, D, E, F, G
  // len_AB, len_AC, len_AE, len_CE, len_BD, len_CD, len_CF, len_DF, len_EG, len_FG
  std::array<double, 10> lengths{};
  // Rotation angle (radians) of links 1–4 from pose 1 to pose j, j = 1..N (pose 1: zeros).
  std::vector<std::array<double, 4>> rotation_angles;
};
inline constexpr std::array<const char*, 10> kWatt1LengthNames = {
    "len_AB", "len_AC", "len_AE", "len_CE", "len_BD",
    "len_CD", "len_CF", "len_DF", "len_EG", "len_FG"};

Watt1Linkage MakeWatt1Linkage(const std::array<Eigen::Vector2d, kWatt1NumJoints>& joints);

// The six-bar of a solution when it is real: z̄ ≈ conj z for every joint (prescribed pivots
// from the parameters), Θ̄ ≈ conj Θ and |Θ| ≈ 1, each within tolerance·(1 + ‖solution‖).
std::optional<Watt1Linkage> DecodeRealWatt1(Watt1Variant variant, const VectorXc& solution,
                                            const VectorXc& parameters, const Watt1Frame& frame,
                                            double tolerance = 1e-7);

// The joints of a solution at pose 1 in normalised isotropic coordinates, z and z̄.
struct Watt1Joints {
  std::array<Complex, kWatt1NumJoints> z{}, zb{};
};
Watt1Joints Watt1JointsOf(Watt1Variant variant, const VectorXc& solution,
                          const VectorXc& parameters);

// The cognate Ω of a six-bar given by its joints at pose 1 (any frame): the six-bar with the
// same end-effector motion, the same A and another B. nullopt when κ or α is undefined.
std::optional<std::array<Eigen::Vector2d, kWatt1NumJoints>> Watt1Cognate(
    const std::array<Eigen::Vector2d, kWatt1NumJoints>& joints);

// Degenerate families of docs/formulations.md#watt-i-degenerate-families, tested in this order.
enum class Watt1Degeneracy {
  kNone,
  kNotFinite,
  kDiverging,           // ‖solution‖ > max_norm
  kZeroLengthLink,      // C = A, E = A, D = B, G = E, D = C, F = C, F = D or F = G
  kDyadOnCouplerJoint,  // E = C
  kCoincidentPivots,    // A = B
  kIsotropicLink,       // (z − w)(z̄ − w̄) ≈ 0 for a link with z ≠ w (complex only)
  kSingular,            // condition > max_condition
};
std::string_view ToString(Watt1Degeneracy degeneracy);

struct Watt1DegeneracyOptions {
  double tolerance = 1e-8;      // relative size below which a difference counts as zero
  double max_norm = 1e8;        // larger solutions are diverging endpoints
  double max_condition = 1e12;  // larger condition estimates are singular (monodromy's cap)
};
Watt1Degeneracy ClassifyWatt1Degeneracy(Watt1Variant variant, const VectorXc& solution,
                                        const VectorXc& parameters, double condition = 0.0,
                                        const Watt1DegeneracyOptions& options = {});

// Real forward kinematics: the crank (link 1) turned by each angle in crank_angles (radians,
// from pose 1), the four-bar A-C-D-B and the dyad E-G-F closed on the assembly branch that is
// continuous with pose 1 along the given sequence of angles (consecutive angles should be
// close, or each closure takes the root nearest the previous one). Returns the task poses
// (frame on link 5: pose 1 has position F... in the frame given by frame_origin, frame_angle
// at pose 1) and the rotations Θ₁..Θ₄ per angle in *rotations when not null. Stops early when
// the linkage cannot be assembled.
std::vector<Pose2> SampleWatt1Poses(const std::array<Eigen::Vector2d, kWatt1NumJoints>& joints,
                                    const std::vector<double>& crank_angles,
                                    const Pose2& frame_at_first_angle,
                                    std::vector<std::array<Complex, 4>>* rotations = nullptr);

// The solution vector of `variant` for a real six-bar: joints in the normalised frame of the
// poses, rotations Θ_kj for j = 2..N (rotations[0] belongs to pose 1 and is skipped).
VectorXc EncodeWatt1(Watt1Variant variant,
                     const std::array<Eigen::Vector2d, kWatt1NumJoints>& joints,
                     const std::vector<Pose2>& poses,
                     const std::vector<std::array<Complex, 4>>& rotations);

}  // namespace synth
