// Analysis of a physical four-bar linkage: Grashof type, transmission angle, the assembly at each
// task point, and circuit / branch / order defects over a task.
//
// Notation (the joints of fourbar.h): ground pivots A, B; crank AC (the input) and rocker BD
// (the output); coupler triangle C D P. Lengths: ground g = |AB|, crank a = |AC|,
// coupler c = |CD|, rocker b = |BD|. Angles are in radians. The crank angle t of a configuration
// is the rotation of the crank from configuration 0, C = A + e^{it}(C0 − A), as in
// SampleCouplerPoints; the absolute crank angle is φ = φ0 + t, the angle from B − A to C − A.
//
// Assembly: at a crank angle the diagonal d = |BC| satisfies d² = a² + g² − 2ag·cos φ, and D is
// one of the two intersections of the circles |D − C| = c and |D − B| = b. The assembly sign
// σ = sign((D − C) × (B − C)) picks one (σ of configuration 0 is +1 when the cross product is 0).
// The linkage assembles when |b − c| ≤ d ≤ b + c; where d reaches |b − c| or b + c, C, D and B are
// collinear: a toggle (dead-centre) of the crank, at which the two assemblies meet and the crank
// cannot drive the linkage (its angle is stationary there).
//
// Motion as seen from the crank (Chase & Mirth 1993): the feasible crank angles form one full
// turn or one or two closed intervals. Every interval, cut at its toggles, gives branches
// (a piece × an assembly sign) on which the crank drives the linkage without a toggle. A circuit
// is a connected set of configurations, reachable without taking the linkage apart: the two
// assemblies over an interval that ends in toggles are one circuit; over a full turn without a
// toggle they are two circuits (the two assembly modes of a Grashof crank); over a full turn
// with toggles (a change-point linkage, where both assemblies touch) they are one.
//
// References: F. Grashof, Theoretische Maschinenlehre, 1883; R. L. Norton, Design of Machinery
// (Grashof types, transmission angle); J. M. McCarthy, G. S. Soh, Geometric Design of Linkages,
// 2nd ed., Springer 2011; T. R. Chase, J. A. Mirth, "Circuits and branches of single-degree-of-
// freedom planar linkages", ASME J. Mech. Design 115(2), 1993; S. S. Balli, S. Chand, "Defects
// in link mechanisms and solution rectification", Mech. Mach. Theory 37, 2002.
#pragma once

#include "src/mechanisms/fourbar.h"

#include <Eigen/Core>

#include <string>
#include <string_view>
#include <vector>

namespace synth {

struct LinkageAnalysisOptions {
  // Lengths closer than length_tolerance · (longest link) are equal: ties of the Grashof sums
  // (change points) and the diagonal touching |b − c| or b + c inside the motion.
  double length_tolerance = 1e-9;
  // Crank angles closer than this (radians) are equal in the order comparison.
  double angle_tolerance = 1e-9;
  // Crank-angle samples per interval and assembly sign in the search for the assembly nearest to
  // a task point (the best samples are then refined by golden-section search).
  int num_samples = 720;

  bool Validate(std::string* why) const;
};

// The four link lengths of a loop.
struct FourBarLengths {
  double ground = 0;   // g = |AB|
  double crank = 0;    // a = |AC|, the input
  double coupler = 0;  // c = |CD|
  double rocker = 0;   // b = |BD|, the output
};

// The lengths of a made-up four-bar in configuration 0.
FourBarLengths LengthsOf(const MadeUpFourBar& linkage);

// Grashof type. With s the shortest, l the longest and p, q the other two lengths, the loop is
// Grashof when s + l < p + q; the shortest link then turns fully relative to both neighbours:
enum class GrashofType {
  kCrankRocker,   // "crank_rocker": the crank a is shortest
  kDoubleCrank,   // "double_crank" (drag link): the ground g is shortest
  kRockerCrank,   // "rocker_crank": the rocker b is shortest (the output turns fully)
  kDoubleRocker,  // "double_rocker" (Grashof double rocker): the coupler c is shortest
  kChangePoint,   // "change_point": |s + l − (p + q)| ≤ length_tolerance · l
  kNonGrashof,    // "non_grashof" (triple rocker): s + l > p + q
  kInvalid,       // "invalid": a length is not finite or ≤ length_tolerance · l, or
                  // l ≥ s + p + q − length_tolerance · l (no assembly, or only a flat one)
};

std::string_view ToString(GrashofType type);
bool GrashofTypeFromString(std::string_view text, GrashofType* type);

GrashofType ClassifyGrashof(const FourBarLengths& lengths,
                            const LinkageAnalysisOptions& options = {});
GrashofType ClassifyGrashof(const MadeUpFourBar& linkage,
                            const LinkageAnalysisOptions& options = {});

// The transmission angle μ ∈ [0, π] at D between the coupler D→C and the rocker D→B,
// cos μ = (c² + b² − |BC|²)/(2cb), computed from the joints as atan2(|u × v|, u · v).
double TransmissionAngle(const Eigen::Vector2d& B, const Eigen::Vector2d& C,
                         const Eigen::Vector2d& D);

// One interval of feasible crank angles (crank angles t from configuration 0).
struct CrankInterval {
  double begin = 0;  // begin ≤ end; end − begin ≤ 2π
  double end = 0;
  bool full_turn = false;  // the crank turns fully (end = begin + 2π, the same crank position)
  // Crank angles of the toggles in [begin, end], sorted; both ends when the interval is not a
  // full turn; empty for a full turn without toggles. Pieces between toggles are branches.
  std::vector<double> toggles;
};

// The motion of the linkage driven by its crank. intervals[0] contains configuration 0 (t = 0);
// circuit 0 and the numbering below start from configuration 0's.
struct FourBarCrankMotion {
  std::vector<CrankInterval> intervals;
  int num_circuits = 0;  // 1 or 2 per interval, as in the file comment
  int num_branches = 0;  // 2 per piece between toggles (the two assembly signs)
};

// Aborts when a link length (g, a, b, c) is not positive and finite or the options are invalid;
// the same holds for every function below that takes a MadeUpFourBar.
FourBarCrankMotion DescribeCrankMotion(const MadeUpFourBar& linkage,
                                       const LinkageAnalysisOptions& options = {});

// Extremes of the transmission angle over the interval of crank angles of configuration 0 (both
// assemblies: μ depends only on |BC|). μ grows with |BC| and |BC| with |φ| ∈ [0, π], so the
// extremes lie at the interval's ends (toggles: μ = 0 at |BC| = |b − c|, π at |BC| = b + c) or
// where the crank is collinear with the ground (φ = 0: |BC| = |g − a|; φ = π: |BC| = g + a);
// these candidates are evaluated exactly. For a Grashof crank-rocker or double crank:
// cos μ_min = (b² + c² − (g − a)²)/(2bc), cos μ_max = (b² + c² − (g + a)²)/(2bc).
struct TransmissionAngleRange {
  double min_angle = 0;           // μ_min
  double max_angle = 0;           // μ_max
  double crank_angle_at_min = 0;  // t where μ_min is attained, in (−π, π]
  double crank_angle_at_max = 0;
};

TransmissionAngleRange FindTransmissionAngleRange(const MadeUpFourBar& linkage,
                                                  const LinkageAnalysisOptions& options = {});

// An assembly of the linkage (joints in the world frame).
struct FourBarPose {
  Eigen::Vector2d A, B, C, D, P;
  double crank_angle = 0;  // t in (−π, π]
  int assembly_sign = 1;   // σ = sign((D − C) × (B − C)), ±1
  int circuit = 0;         // index into the circuits of DescribeCrankMotion
  int branch = 0;          // index into its branches
  double residual = 0;     // |P − task point|
};

// The assembly at crank angle t (from configuration 0) with assembly sign σ (±1, as in
// FourBarPose), with its circuit and branch; a t outside the motion is moved to the nearest
// feasible crank angle first. residual is 0. Aborts as DescribeCrankMotion does.
FourBarPose AssembleFourBar(const MadeUpFourBar& linkage, double crank_angle, int assembly_sign,
                            const LinkageAnalysisOptions& options = {});

// The assembly sign of configuration 0 (+1 when C, D, B are collinear there).
int AssemblySignOf(const MadeUpFourBar& linkage);

// For each task point, the assembly whose coupler point is nearest to it: exact inverse
// kinematics (C on the circles |C − A| = a and |C − T| = |P0 − C0|, both signs) and a sampled
// search over the whole motion refined by golden-section search; every candidate is
// re-assembled from its crank angle and sign, so the link lengths hold exactly. Ties (residuals
// within length_tolerance · l) go to the candidate nearest to the previous task's assembly
// (configuration 0 for the first task): the same sign first, then the nearer crank angle.
// Aborts when a task point is not finite.
std::vector<FourBarPose> SolveFourBarPoses(const MadeUpFourBar& linkage,
                                           const std::vector<Eigen::Vector2d>& tasks,
                                           const LinkageAnalysisOptions& options = {});

// The largest residual of SolveFourBarPoses (0 for no tasks).
double WorstTaskError(const MadeUpFourBar& linkage, const std::vector<Eigen::Vector2d>& tasks,
                      const LinkageAnalysisOptions& options = {});

// Defects of a linkage over its task points, evaluated on the poses of SolveFourBarPoses (see
// worst_task_error for how well they fit):
//   circuit: some task lies on another circuit than task 0 (it cannot be reached from task 0
//     without taking the linkage apart).
//   branch: two consecutive tasks lie on the same circuit but on different branches: between
//     them the linkage passes a toggle, where the crank cannot drive it.
//   order: driving the crank monotonically from task 0, in either direction, does not meet the
//     crank angles of the tasks in the given order. Compared are crank angles only: over a full
//     turn unwrapped into [0, 2π) in the direction of motion, over an interval by their position
//     in it (a task in another interval cannot be reached); equal angles count as in order.
struct FourBarDefects {
  bool circuit = false;
  bool branch = false;
  bool order = false;
  std::vector<FourBarPose> poses;  // one per task
  int num_circuits = 0;            // of the linkage (DescribeCrankMotion)
  int first_circuit_task = -1;     // first task off task 0's circuit, or −1
  int first_branch_task = -1;      // j such that a toggle lies between tasks j and j + 1, or −1
  // The direction of t that meets the order: +1 (tried first) or −1; 0 when `order`.
  int order_direction = 0;
  double worst_task_error = 0;  // largest pose residual
};

FourBarDefects FindFourBarDefects(const MadeUpFourBar& linkage,
                                  const std::vector<Eigen::Vector2d>& tasks,
                                  const LinkageAnalysisOptions& options = {});

}  // namespace synth
