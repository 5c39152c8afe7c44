// Real refinement of synthesized linkages with Ceres, and approximate (least-squares) four-bar
// path synthesis.
//
// The homotopy solver returns candidates accurate to its tracking tolerance, in isotropic
// coordinates; a candidate that is real is polished here on the real task equations with
// Levenberg–Marquardt (Ceres, automatic differentiation, dense QR). Every problem is solved in
// normalised coordinates z' = (z − c)/s, with c the centroid of the task points and s the
// radius about c of the smallest disc holding the task points and the initial joints, and the
// answers are mapped back; residuals are reported in world length units and divided by s.
//
// RefineFourBar: four-bar path synthesis (fourbar.h;
// docs/formulations.md#four-bar-path-synthesis). Unknowns: the pivots A, B, C0, D0 that are not
// fixed, and one coupler angle φ_j per task point j = 1..N−1. Configuration 0 puts the coupler
// point at the first task point P0; configuration j turns the coupler by φ_j and puts the
// coupler point at P_j, so C_j = P_j + e^{iφ_j}(C0 − P0) and
// D_j = P_j + e^{iφ_j}(D0 − P0). Residuals, for j = 1..N−1:
//   r_j = |C_j − A| − |C0 − A|,   s_j = |D_j − B| − |D0 − B|     (crank and rocker lengths).
// This is the real form of f_j, g_j of fourbar.h divided by |C_j − A| + |C0 − A| (resp. for
// BD): the residual is a length, so it reads directly as "how far the linkage is from closing",
// and long and short dyads weigh the same. Square (an exact problem) for N = 9, 7, 5 with 0, 1,
// 2 fixed pivots; more points make it a least-squares problem on these residuals.
//
// FitFourBar: approximate path synthesis through N points (more than the exact count). Unknowns:
// A, B, C0, D0, P0 (configuration 0 = the configuration fitted to the first point) and per task
// j = 1..N−1 the crank angle t_j and the coupler angle φ_j:
//   C_j = A + e^{it_j}(C0 − A),  D_j = C_j + e^{iφ_j}(D0 − C0),  P_j = C_j + e^{iφ_j}(P0 − C0).
// Residuals: P0 − X_0 and P_j − X_j (the task points X_j), and the rocker closure
// w·(|D_j − B| − |D0 − B|). The crank is closed by construction and the rocker by a penalty of
// weight w (FourBarFitOptions::closure_weight) far above the weight 1 of the point residuals,
// so the closure error at the optimum is of order (point error)/w². A large weight from the
// start makes Levenberg–Marquardt creep along the curved valley of the penalty, so w is raised
// in stages (initial_closure_weight, times closure_weight_growth, up to closure_weight), each
// stage starting from the last one's answer. Fixing configuration 0 at the first task
// (t_0 = φ_0 = 0) removes the freedom to slide the reference configuration along the motion,
// so the problem is well posed: 10 + 2(N−1) unknowns, 3N − 1 residuals. Note that path
// synthesis is ill-conditioned: the coupler curve is fitted to the noise level, but the joints
// can be off by 10–1000 times the point noise, depending on the linkage.
//
// RefineWatt1: Watt I six-bar motion generation
// (docs/formulations.md#watt-i-six-bar-motion-generation). Unknowns: the joints A..G at pose 1
// that are not fixed, and per pose j = 2..N the rotation angles θ_kj of links k = 1..4 from
// pose 1. A point X of link 5 (pose-1 world position) is at P_j + R_j(X − P_1) in pose j,
// R_j = e^{i(φ_j − φ_1)}. Residuals are the three vector loops of
// docs/formulations.md#watt-i-equations in real coordinates (6 per pose):
//   L1_j = A + e^{iθ1j}(C − A) + e^{iθ3j}(F − C) − P_j − R_j(F − P_1)
//   L2_j = B + e^{iθ2j}(D − B) + e^{iθ3j}(F − D) − P_j − R_j(F − P_1)
//   L3_j = A + e^{iθ1j}(E − A) + e^{iθ4j}(G − E) − P_j − R_j(G − P_1)
// Square for N = 6 with A and B fixed (30 unknowns, 30 residuals).
//
// References: S. Agarwal, K. Mierle et al., Ceres Solver; C. W. Wampler, A. P. Morgan,
// A. J. Sommese, ASME J. Mech. Design 114(1), 1992; G. S. Soh, J. M. McCarthy, "The synthesis
// of six-bar linkages as constrained planar 3R chains", Mech. Mach. Theory 43(2), 2008.
#pragma once

#include <ceres/types.h>

namespace ceres {
class Problem;
}  // namespace ceres

#include "src/core/types.h"
#include "src/mechanisms/fourbar.h"
#include "src/mechanisms/watt1.h"

#include <Eigen/Core>

#include <array>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

// Which ground pivots are given (kept as they are in the initial linkage) rather than refined.
struct FixedPivots {
  bool A = false;
  bool B = false;
  int count() const { return (A ? 1 : 0) + (B ? 1 : 0); }
};

struct RefineOptions {
  // Most Levenberg–Marquardt iterations (successful and unsuccessful steps).
  int max_iterations = 100;
  // Ceres stops when a step changes the cost by less than this fraction of it.
  double function_tolerance = 1e-15;
  // Ceres stops when the max norm of the gradient (normalised units) is below this.
  double gradient_tolerance = 1e-15;
  // Ceres stops when a step is shorter than parameter_tolerance·(‖x‖ + parameter_tolerance).
  double parameter_tolerance = 1e-14;
  // Threads for residual and Jacobian evaluation; the result does not depend on it.
  int num_threads = 1;

  bool Validate(std::string* why) const;
};

struct FourBarFitOptions {
  // Weight w of the rocker closure residual relative to the point residuals (both lengths).
  double closure_weight = 1e3;
  // The weight of the first stage (at most closure_weight) and the factor between stages (> 1).
  double initial_closure_weight = 1;
  double closure_weight_growth = 30;
  RefineOptions solver;

  bool Validate(std::string* why) const;
};

// How a refinement ended: Ceres' termination types, kFailure also for bad input or options,
// kNotRun before a solve.
enum class RefineTermination {
  kNotRun,
  kConvergence,    // a tolerance was met
  kNoConvergence,  // the iteration limit was reached first
  kFailure,
  kUserSuccess,
  kUserFailure,
};

// "NOT_RUN", "CONVERGENCE", "NO_CONVERGENCE", "FAILURE", "USER_SUCCESS", "USER_FAILURE" (the
// refine_status column of linkages.csv).
std::string_view ToString(RefineTermination termination);

// The termination of a Ceres solve.
RefineTermination RefineTerminationOf(ceres::TerminationType type);

struct RefineSummary {
  RefineTermination termination = RefineTermination::kNotRun;
  std::string message;
  int iterations = 0;      // Levenberg–Marquardt steps, successful and unsuccessful
  int num_parameters = 0;  // free real unknowns
  int num_residuals = 0;
  // Largest |residual| at the start and at the end, in world length units (RefineFourBar,
  // RefineWatt1: the equation residuals; FitFourBar: the largest point distance).
  double initial_max_residual = std::numeric_limits<double>::infinity();
  double max_residual = std::numeric_limits<double>::infinity();
  // max_residual / scale, with scale the normalisation radius s (header comment).
  double relative_residual = std::numeric_limits<double>::infinity();
  double scale = 0;
  double initial_cost = 0;  // Ceres costs ½‖r‖², normalised units
  double final_cost = 0;
  double seconds = 0;

  // The solve ended by meeting a tolerance (CONVERGENCE or USER_SUCCESS).
  bool converged() const;
  std::string BriefReport() const;
};

struct FourBarRefineResult {
  // The refined linkage; P0 is the first task point.
  MadeUpFourBar linkage;
  // Coupler rotations θ_j = e^{iφ_j} of configurations 1..N−1 (as EncodeFourBar takes them).
  std::vector<Complex> coupler_rotations;
  RefineSummary summary;
};

// Refines `initial` so that its coupler point passes through `points` (world frame, points[0]
// = P0; at least 2). Fixed pivots are taken from `initial`. Initial coupler rotations are
// `initial_rotations` (N−1 of them, only their arguments are used) when given; otherwise, per
// point, FindCouplerRotation of `initial` with the assembly that best closes the rocker, or
// when the point is out of reach, the best of a scan of the crank angle.
FourBarRefineResult RefineFourBar(const MadeUpFourBar& initial,
                                  const std::vector<Eigen::Vector2d>& points,
                                  FixedPivots fixed = {}, const RefineOptions& options = {},
                                  std::span<const Complex> initial_rotations = {});

struct FourBarFitResult {
  // The fitted linkage in configuration 0 (the configuration fitted to points[0]).
  MadeUpFourBar linkage;
  // Per task point j = 0..N−1: crank angle t_j and coupler rotation θ_j from configuration 0
  // (t_0 = 0, θ_0 = 1), and the distance |P_j − X_j| from the fitted coupler point to X_j.
  std::vector<double> crank_angles;
  std::vector<Complex> coupler_rotations;
  std::vector<double> errors;
  double rms_error = 0;
  double max_error = 0;
  // Largest rocker closure error ||D_j − B| − |D0 − B|| (world length units).
  double max_closure_error = 0;
  // Solves run, one per closure weight; the summary adds up their iterations and times and
  // has the termination of the last.
  int stages = 0;
  RefineSummary summary;
};

// Least-squares four-bar through `points` (world frame): minimises Σ|P_j − X_j|² with the
// rocker closure as a weighted residual (header comment). Needs at least 9 − 2·fixed.count()
// points. The start is `initial` with per-point configurations from inverse kinematics of
// `initial` (as RefineFourBar finds them) converted to crank angles.
FourBarFitResult FitFourBar(const MadeUpFourBar& initial,
                            const std::vector<Eigen::Vector2d>& points, FixedPivots fixed = {},
                            const FourBarFitOptions& options = {});

// Joints of a Watt I six-bar at pose 1, world frame, in the order A, B, C, D, E, F, G
// (watt1.h; docs/formulations.md#watt-i-topology): ground A B; link 1 A C E; link 2 B D;
// link 3 C D F; link 4 E G; link 5 = end effector F G.
using Watt1JointPositions = std::array<Eigen::Vector2d, kWatt1NumJoints>;
// Rotation angles (radians) of links 1, 2, 3, 4 from pose 1 (the arguments of the Θ_k of
// SampleWatt1Poses and the entries of Watt1Linkage::rotation_angles).
using Watt1Rotations = std::array<double, 4>;

struct Watt1RefineResult {
  Watt1JointPositions joints;
  std::vector<Watt1Rotations> rotations;  // per pose; pose 1 is zeros
  RefineSummary summary;
};

// Refines a Watt I whose link 5 should reach `poses` (world frame, at least 2; the joints are
// at pose 1). Fixed pivots stay as in `joints`. `initial_rotations` has one entry per pose
// (the first, for pose 1, is ignored and reported as zeros).
Watt1RefineResult RefineWatt1(const Watt1JointPositions& joints, const std::vector<Pose2>& poses,
                              FixedPivots fixed,
                              const std::vector<Watt1Rotations>& initial_rotations,
                              const RefineOptions& options = {});

// Solves `problem` with Levenberg–Marquardt (dense QR, silent) under `options` and copies
// Ceres' report into `summary` (termination, message, iterations, sizes, costs, time); the
// residuals are the caller's to fill in.
void SolveRefinement(const RefineOptions& options, ceres::Problem& problem, RefineSummary& summary);

// `options` with the stopping rules of a refinement that starts next to a solution (the
// canonical second refinement of the mechanisms): at least 200 iterations and tolerances of
// 1e-20 (cost and gradient) and 1e-18 (step), so that it runs to the last bits instead of
// stopping at once.
RefineOptions PolishingOptions(RefineOptions options = {});

}  // namespace synth
