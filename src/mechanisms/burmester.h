// Four-bar motion generation through five task poses (Burmester's problem): every dyad
// (ground pivot G, moving pivot Z fixed to the coupler) whose moving pivot stays on a circle
// about G while the coupler takes the five poses, and every four-bar made of two such dyads.
// docs/burmester.md describes the task file, the formulation, the counts and the outputs.
//
// Poses and the normalised frame (as for Watt I): pose j puts the task frame origin at P_j with
// orientation θ_j; T(w) = Q̄₁(w − P₁) with Q_j = e^{iθ_j} makes pose 1 the identity, so pose j
// is p_j = Q̄₁(P_j − P₁), r_j = Q̄₁Q_j, and a coupler point z (pose-1 coordinates) is at
// p_j + r_j·z in pose j.
//
// Equations, isotropic coordinates (z, z̄, g, ḡ), for j = 2..5: the crank length is the same
// at pose j and at pose 1, |p_j + r_j z − g|² = |z − g|², with r̄_j = 1/r_j substituted and the
// whole multiplied by r_j (the z z̄ and g ḡ terms cancel):
//   E_j = ḡ·(r_j z − r_j² z − r_j p_j) + g·(r_j z̄ − z̄ − r_j p̄_j)
//         + r_j p_j p̄_j + p_j z̄ + r_j² p̄_j z = 0.
// Unknowns z, z̄, g, ḡ (z zb g gb); parameters per pose j = 2..5: p_j, p̄_j, r_j
// (p_j pb_j r_j), 12 in all.
//
// Counts: E_j is linear in (g, ḡ, 1) with coefficients affine in (z, z̄), so a solution is a
// point where the 4×3 coefficient matrix drops rank. That locus of a 4×3 matrix of linear forms
// on the projective (z, z̄) plane has degree C(4, 2) = 6; two of its points are the circular
// points at infinity (z = 0 or z̄ = 0 there makes a whole column vanish), which leaves 4 finite
// solutions: the classical four center–circle point pairs of five poses (Burmester 1888), of
// which 0, 2 or 4 are real. burmester_test.cc checks the count three ways: monodromy stops at
// 4, the trace test certifies those 4 complete (and fails on 3), and a total-degree homotopy
// (16 paths) ends at the same 4 finite solutions.
//
// References: L. Burmester, Lehrbuch der Kinematik, 1888; J. M. McCarthy, G. S. Soh, Geometric
// Design of Linkages, 2nd ed., Springer 2011, ch. 5; C. W. Wampler, "Isotropic coordinates,
// circularity and Bezout numbers: planar kinematics from a new perspective", ASME DETC 1996.
#pragma once

#include "src/analysis/linkage_analysis.h"
#include "src/core/error.h"
#include "src/core/random.h"
#include "src/core/types.h"
#include "src/mechanisms/fourbar.h"
#include "src/mechanisms/ranking.h"
#include "src/refine/refine.h"
#include "src/solver/start_pair.h"
#include "src/solver/system.h"

#include <Eigen/Core>

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace synth {

inline constexpr int kBurmesterNumPoses = 5;

// `synth burmester` task files (docs/burmester.md):
//
//   mechanism: burmester
//   units: mm              # optional; reported in summary.json
//   angles: deg            # deg (default) | rad
//   poses:                 # exactly 5 poses of the coupler's task frame
//     - {x: 0.0, y: 0.0, theta: 0}
struct BurmesterTask {
  std::string path;
  std::string units;  // empty when not given
  bool angles_in_degrees = true;
  std::vector<Pose2> poses;  // angles in radians, whatever the file's unit
};

// Every problem is reported in one pass with file:line:column and the key path.
Expected<BurmesterTask> ParseBurmesterTask(std::string_view yaml_text, const std::string& path);
Expected<BurmesterTask> ReadBurmesterTask(const std::string& path);

// The square system of the file comment (4 unknowns, 4 equations, 12 parameters). No
// symmetry: the four solutions are four different dyads.
PolynomialSystem BuildBurmesterSystem();

// The parameters p_j, p̄_j, r_j (j = 2..5) of five real poses (world frame). Aborts on another
// number of poses.
VectorXc BurmesterParameters(const std::vector<Pose2>& poses);

// A random start pair: z, z̄, g, ḡ and p_j complex normal, r_j = exp(i·u_j + 0.3·w_j) (u_j
// uniform on [0, 2π), w_j complex normal); E_j is then linear in p̄_j, which it gives.
StartPair MakeBurmesterStartPair(RandomStream& rng);

// One dyad in the world frame: the ground pivot and the moving pivot at pose 1.
struct BurmesterDyad {
  Eigen::Vector2d ground = Eigen::Vector2d::Zero();
  Eigen::Vector2d moving = Eigen::Vector2d::Zero();
};

// The solution vector (z, z̄, g, ḡ) of a real dyad for these poses.
VectorXc EncodeBurmesterDyad(const BurmesterDyad& dyad, const std::vector<Pose2>& poses);

// The dyad of a solution when it is real: |z̄ − conj z| and |ḡ − conj g| at most
// tolerance·(1 + ‖solution‖); coordinates are the averages (w + conj w̄)/2 mapped back to the
// world frame. nullopt otherwise, and for a non-finite solution.
std::optional<BurmesterDyad> DecodeRealBurmesterDyad(const VectorXc& solution,
                                                     const std::vector<Pose2>& poses,
                                                     double tolerance = 1e-7);

// The moving pivot of `dyad` in pose j (0-based): P_j + e^{i(θ_j − θ₁)}(Z − P₁).
Eigen::Vector2d MovingPivotAt(const BurmesterDyad& dyad, const std::vector<Pose2>& poses, int j);

// Largest ||Z_j − G| − |Z_1 − G|| over the poses (world length units).
double DyadLengthError(const BurmesterDyad& dyad, const std::vector<Pose2>& poses);

struct BurmesterDyadRefineResult {
  BurmesterDyad dyad;
  RefineSummary summary;  // max_residual: DyadLengthError of the answer
  int solution = -1;      // SynthesizeBurmester: the index of the solution it came from
};

// Levenberg–Marquardt (Ceres) on the real equations |Z_j − G| − |Z_1 − G| = 0, j = 2..5, in
// coordinates centred on the task origins and scaled by their spread (4 unknowns, 4 residuals).
BurmesterDyadRefineResult RefineBurmesterDyad(const BurmesterDyad& initial,
                                              const std::vector<Pose2>& poses,
                                              const RefineOptions& options = {});

// The four-bar with crank (A, C) = `input` and rocker (B, D) = `output` at pose 1; the coupler
// point is the task frame origin P₁.
MadeUpFourBar FourBarOfDyads(const BurmesterDyad& input, const BurmesterDyad& output,
                             const std::vector<Pose2>& poses);

// A refined, analysed four-bar of two dyads.
struct BurmesterCandidate {
  int input_dyad = 0;  // indices into BurmesterSynthesis::dyads (crank A C, rocker B D)
  int output_dyad = 0;
  MadeUpFourBar linkage;
  GrashofType grashof = GrashofType::kInvalid;
  TransmissionAngleRange transmission;
  FourBarDefects defects;  // at the task origins P_j
  // The same four-bar driven from B D instead (its Grashof type and defects).
  GrashofType other_input_grashof = GrashofType::kInvalid;
  FourBarDefects other_input_defects;
  // Largest |coupler rotation − (θ_j − θ₁)| over the assemblies of `defects` (radians).
  double worst_angle_error = 0;
  double refine_residual = 0;  // the larger DyadLengthError of the two dyads
  double footprint = 0;        // FootprintOf the circuit through the first pose
  std::string refine_status;   // the worse termination of the two dyad refinements

  bool defect_free() const { return !defects.circuit && !defects.branch && !defects.order; }
  // min(μ_min, 180° − μ_max) in degrees.
  double TransmissionMarginDegrees() const;
  // The longest of |AC|, |BD|, |CD|, |CP|, |DP|, |AB|.
  double LongestLink() const;
  // What the shared ranking compares (src/mechanisms/ranking.h), for a task of this span.
  RankingKey Key(double task_span) const;
};

struct BurmesterSynthesisOptions {
  // Solutions with an imaginary part above this (relative, DecodeRealBurmesterDyad) are complex.
  double real_tolerance = 1e-7;
  // Refined dyads with a DyadLengthError above this times the task extent are discarded.
  double max_residual = 1e-8;
  // Two dyads closer than this times the task extent are one.
  double same_dyad = 1e-7;
  RefineOptions refine;
};

struct BurmesterSynthesis {
  std::int64_t real_solutions = 0;
  // Refined and distinct, sorted by ground pivot (x, then y), then moving pivot.
  std::vector<BurmesterDyad> dyads;
  std::vector<int> dyad_solutions;       // for each dyad, the index of the solution it came from
  std::map<std::string, int> discarded;  // reason → count, for dyads
  std::vector<BurmesterCandidate> linkages;  // ranked (src/mechanisms/ranking.h)
};

// Decodes the real solutions, refines each dyad (twice, the second time from a rounded start),
// pairs every two distinct dyads into a four-bar (the labelling whose crank turns fully when
// only one does, else the dyad that comes first in `dyads` as crank), analyses the four-bars
// at the task poses and ranks them with the shared ranking (src/mechanisms/ranking.h).
BurmesterSynthesis SynthesizeBurmester(const std::vector<VectorXc>& solutions,
                                       const std::vector<Pose2>& poses,
                                       const BurmesterSynthesisOptions& options = {});

// The task's span: twice the largest distance of a task origin from their centroid (floored
// at 2e-300). Ratios and the ranking measure linkages against it.
double BurmesterTaskSpan(const std::vector<Pose2>& poses);

// linkages.csv of docs/burmester.md: the four-bar's columns (joints, lengths, size, Grashof type,
// defects and transmission for both inputs, task error, refinement), then task_angle_error_deg
// and the dyads used.
std::vector<std::string> BurmesterCsvHeader();
// `certified`: the column of that name (CandidateOptions::CertifiedColumn of both dyads).
std::vector<std::string> BurmesterCsvRow(int candidate, const BurmesterCandidate& linkage,
                                         double task_span, const std::string& certified = "");

}  // namespace synth
