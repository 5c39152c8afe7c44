#include "src/refine/refine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <vector>

namespace synth {
namespace {

// A crank-rocker: crank |AC| = 1 is the shortest link, ground |AB| = 4, coupler |CD| ≈ 4.17,
// rocker |BD| ≈ 2.91 (1 + 4.17 < 4 + 2.91), coupler point P off the line CD.
MadeUpFourBar TestCrankRocker() {
  MadeUpFourBar m;
  m.A = {0.0, 0.0};
  m.B = {4.0, 0.0};
  m.C0 = {0.6, 0.8};
  m.D0 = {4.2, 2.9};
  m.P0 = {2.0, 3.2};
  return m;
}

std::vector<double> SpreadAngles(int count, double step) {
  std::vector<double> angles;
  for (int k = 0; k < count; ++k) angles.push_back(step * k);
  return angles;
}

Eigen::Vector2d Jitter(std::mt19937_64& rng, double sigma) {
  std::normal_distribution<double> normal(0.0, sigma);
  const double x = normal(rng);
  const double y = normal(rng);
  return {x, y};
}

double MaxJointError(const MadeUpFourBar& a, const MadeUpFourBar& b, bool with_p0) {
  double e = std::max(
      {(a.A - b.A).norm(), (a.B - b.B).norm(), (a.C0 - b.C0).norm(), (a.D0 - b.D0).norm()});
  if (with_p0) e = std::max(e, (a.P0 - b.P0).norm());
  return e;
}

// Samples num_points coupler points of the crank-rocker, perturbs the pivots that are not
// fixed by `sigma` and refines; the true linkage and rotations must come back.
void ExpectRefinementRecoversTheLinkage(int num_points, FixedPivots fixed, double step) {
  const MadeUpFourBar truth = TestCrankRocker();
  std::vector<Complex> rotations;
  const std::vector<Eigen::Vector2d> points =
      SampleCouplerPoints(truth, SpreadAngles(num_points, step), &rotations);
  ASSERT_EQ(static_cast<int>(points.size()), num_points);

  std::mt19937_64 rng(7 + num_points);
  MadeUpFourBar start = truth;
  if (!fixed.A) start.A += Jitter(rng, 1e-4);
  if (!fixed.B) start.B += Jitter(rng, 1e-4);
  start.C0 += Jitter(rng, 1e-4);
  start.D0 += Jitter(rng, 1e-4);
  start.P0 += Jitter(rng, 1e-4);
  ASSERT_GT(MaxJointError(start, truth, true), 1e-5);

  const FourBarRefineResult result = RefineFourBar(start, points, fixed);
  const RefineSummary& summary = result.summary;
  SCOPED_TRACE(summary.BriefReport());
  testing::Test::RecordProperty("summary", summary.BriefReport());
  EXPECT_TRUE(summary.converged());
  EXPECT_EQ(summary.num_parameters, summary.num_residuals);
  EXPECT_GT(summary.initial_max_residual, 1e-6);
  EXPECT_LT(summary.max_residual, 1e-10);
  EXPECT_LT(summary.relative_residual, 1e-10);
  EXPECT_LT(MaxJointError(result.linkage, truth, true), 1e-8);
  ASSERT_EQ(result.coupler_rotations.size(), points.size() - 1);
  for (std::size_t j = 1; j < points.size(); ++j) {
    EXPECT_LT(std::abs(result.coupler_rotations[j - 1] - rotations[j]), 1e-8) << "point " << j;
  }
}

TEST(RefineFourBar, RecoversTheNinePointLinkageFromAPerturbedStart) {
  ExpectRefinementRecoversTheLinkage(9, {}, 0.7);
}

TEST(RefineFourBar, RecoversTheSevenPointLinkageWithPivotAFixed) {
  ExpectRefinementRecoversTheLinkage(7, {.A = true}, 0.9);
}

TEST(RefineFourBar, RecoversTheFivePointLinkageWithBothPivotsFixed) {
  ExpectRefinementRecoversTheLinkage(5, {.A = true, .B = true}, 1.2);
}

TEST(RefineFourBar, ReportsBadInputAsAFailure) {
  const MadeUpFourBar m = TestCrankRocker();
  const std::vector<Complex> rotations(3, Complex(1.0));
  const FourBarRefineResult result =
      RefineFourBar(m, {m.P0, m.P0 + Eigen::Vector2d(0.1, 0)}, {}, {}, rotations);
  EXPECT_EQ(result.summary.termination, RefineTermination::kFailure);
  EXPECT_NE(result.summary.message.find("initial rotations"), std::string::npos);
  EXPECT_FALSE(result.summary.converged());
}

TEST(RefineOptions, ValidateNamesTheBadField) {
  std::string why;
  EXPECT_TRUE(RefineOptions{}.Validate(&why));
  RefineOptions options;
  options.max_iterations = 0;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("max_iterations"), std::string::npos);
  FourBarFitOptions fit;
  fit.closure_weight = -1;
  EXPECT_FALSE(fit.Validate(&why));
  EXPECT_NE(why.find("closure_weight"), std::string::npos);
  fit = FourBarFitOptions{};
  fit.solver.parameter_tolerance = -1;
  EXPECT_FALSE(fit.Validate(&why));
  EXPECT_EQ(why.find("solver.parameter_tolerance"), 0u);
}

TEST(FitFourBar, RecoversTheLinkageFromExactPointsBeyondTheNineNeeded) {
  const MadeUpFourBar truth = TestCrankRocker();
  const std::vector<Eigen::Vector2d> points =
      SampleCouplerPoints(truth, SpreadAngles(12, 2 * std::numbers::pi / 12), nullptr);
  ASSERT_EQ(points.size(), 12u);
  std::mt19937_64 rng(11);
  MadeUpFourBar start = truth;
  for (Eigen::Vector2d* p : {&start.A, &start.B, &start.C0, &start.D0, &start.P0}) {
    *p += Jitter(rng, 1e-2);
  }
  const FourBarFitResult fit = FitFourBar(start, points);
  SCOPED_TRACE(fit.summary.BriefReport());
  testing::Test::RecordProperty("summary", fit.summary.BriefReport());
  EXPECT_TRUE(fit.summary.converged());
  EXPECT_LT(fit.max_error, 1e-10);
  EXPECT_LT(fit.max_closure_error, 1e-10);
  EXPECT_LT(MaxJointError(fit.linkage, truth, true), 1e-8);
}

// A crank-rocker whose joints are comparatively well determined by a noisy coupler curve:
// crank |AC| ≈ 2.42 shortest, ground 3.7, rocker ≈ 4.33, coupler ≈ 3.51.
MadeUpFourBar TestFitCrankRocker() {
  MadeUpFourBar m;
  m.A = {0.0, 0.0};
  m.B = {3.7, 0.0};
  m.C0 = {-0.3, 2.4};
  m.D0 = {3.0, 3.6};
  m.P0 = {0.8, 4.8};
  return m;
}

// The largest distance from a point of `truth`'s coupler curve (360 crank angles) to the
// nearest of 3600 points of `other`'s curve.
double CouplerCurveDeviation(const MadeUpFourBar& truth, const MadeUpFourBar& other) {
  const std::vector<Eigen::Vector2d> curve =
      SampleCouplerPoints(truth, SpreadAngles(360, 2 * std::numbers::pi / 360), nullptr);
  const std::vector<Eigen::Vector2d> dense =
      SampleCouplerPoints(other, SpreadAngles(3600, 2 * std::numbers::pi / 3600), nullptr);
  if (dense.size() < 3600) return std::numeric_limits<double>::infinity();
  double worst = 0;
  for (const Eigen::Vector2d& p : curve) {
    double nearest = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& q : dense) nearest = std::min(nearest, (p - q).norm());
    worst = std::max(worst, nearest);
  }
  return worst;
}

// Path synthesis amplifies point noise in the joints: over 40 noise seeds at σ = 1e-3 the fitted
// joints of TestFitCrankRocker are off by 1.6e-2 (median) to 4.7e-2 (max), those of
// TestCrankRocker by 0.3 to 3.6, while the fitted coupler curve stays within about 5σ of the
// true one for both. So the curve is held to 10σ and the joints to 5e-2.
TEST(FitFourBar, FitsTwelveNoisyPointsWithErrorsOfTheNoiseLevel) {
  const MadeUpFourBar truth = TestFitCrankRocker();
  constexpr double kNoise = 1e-3;
  const std::vector<Eigen::Vector2d> exact =
      SampleCouplerPoints(truth, SpreadAngles(12, 2 * std::numbers::pi / 12), nullptr);
  ASSERT_EQ(exact.size(), 12u);
  std::mt19937_64 rng(20240501);
  std::vector<Eigen::Vector2d> points;
  double noise_squares = 0;  // Σ|X_j − true P_j|², which the least-squares fit cannot exceed
  for (const Eigen::Vector2d& p : exact) {
    const Eigen::Vector2d noise = Jitter(rng, kNoise);
    noise_squares += noise.squaredNorm();
    points.push_back(p + noise);
  }
  MadeUpFourBar start = truth;
  for (Eigen::Vector2d* p : {&start.A, &start.B, &start.C0, &start.D0, &start.P0}) {
    *p += Jitter(rng, 1e-2);
  }

  const FourBarFitResult fit = FitFourBar(start, points);
  SCOPED_TRACE(fit.summary.BriefReport());
  testing::Test::RecordProperty("summary", fit.summary.BriefReport());
  EXPECT_TRUE(fit.summary.converged());
  ASSERT_EQ(fit.errors.size(), points.size());
  ASSERT_EQ(fit.crank_angles.size(), points.size());
  double fit_squares = 0;
  for (double e : fit.errors) fit_squares += e * e;
  EXPECT_LE(fit_squares, noise_squares * (1 + 1e-6));
  EXPECT_GT(fit.rms_error, 0.1 * kNoise);
  EXPECT_LT(fit.rms_error, 2 * kNoise);
  EXPECT_LT(fit.max_error, 3 * kNoise);
  EXPECT_LT(fit.max_closure_error, 1e-6);
  const double curve_error = CouplerCurveDeviation(truth, fit.linkage);
  const double joint_error = MaxJointError(fit.linkage, truth, true);
  testing::Test::RecordProperty("curve_error", std::to_string(curve_error));
  testing::Test::RecordProperty("joint_error", std::to_string(joint_error));
  testing::Test::RecordProperty("rms_error", std::to_string(fit.rms_error));
  EXPECT_LT(curve_error, 10 * kNoise);
  EXPECT_LT(joint_error, 5e-2);
  // The same optimum from the true linkage as start: the answer does not depend on the start.
  const FourBarFitResult from_truth = FitFourBar(truth, points);
  EXPECT_LT(MaxJointError(fit.linkage, from_truth.linkage, true), 1e-6);
  // The fitted crank angles follow the sampled ones (steps of 2π/12 from configuration 0).
  for (std::size_t j = 1; j < fit.crank_angles.size(); ++j) {
    const double expected = 2 * std::numbers::pi * static_cast<double>(j) / 12;
    EXPECT_LT(std::abs(std::remainder(fit.crank_angles[j] - expected, 2 * std::numbers::pi)), 5e-2)
        << "point " << j;
  }
}

// A Watt I whose four-bar A-C-D-B is a crank-rocker (crank 1, ground 3, coupler ≈ 3.05, rocker
// ≈ 2.24), with E on the crank, F on the coupler and the dyad E-G-F.
Watt1JointPositions TestWatt1() {
  return {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(3.0, 0.0),  Eigen::Vector2d(0.8, 0.6),
          Eigen::Vector2d(3.4, 2.2), Eigen::Vector2d(-0.5, 0.9), Eigen::Vector2d(2.2, 3.0),
          Eigen::Vector2d(0.6, 3.2)};
}

// The task frame at pose 1 (world frame); it rides on link 5.
const Pose2 kTestFrame{Eigen::Vector2d(2.5, 3.4), 0.2};

// A sampled motion with the rotations as angles, the form RefineWatt1 takes.
struct SampledMotion {
  std::vector<Pose2> poses;
  std::vector<Watt1Rotations> rotations;
};

SampledMotion SampleMotion(const Watt1JointPositions& joints, const std::vector<double>& angles) {
  SampledMotion motion;
  std::vector<std::array<Complex, 4>> thetas;
  motion.poses = SampleWatt1Poses(joints, angles, kTestFrame, &thetas);
  for (const std::array<Complex, 4>& theta : thetas) {
    motion.rotations.push_back(
        {std::arg(theta[0]), std::arg(theta[1]), std::arg(theta[2]), std::arg(theta[3])});
  }
  return motion;
}

TEST(RefineWatt1, FindsNothingToRefineOnASampledMotion) {
  const Watt1JointPositions joints = TestWatt1();
  const SampledMotion motion = SampleMotion(joints, SpreadAngles(6, 0.3));
  ASSERT_EQ(motion.poses.size(), 6u);
  ASSERT_EQ(motion.rotations.size(), 6u);
  for (double r : motion.rotations[0]) EXPECT_NEAR(r, 0.0, 1e-14);
  // The loop equations hold at the sampled motion.
  const Watt1RefineResult exact =
      RefineWatt1(joints, motion.poses, {.A = true, .B = true}, motion.rotations);
  SCOPED_TRACE(exact.summary.BriefReport());
  EXPECT_LT(exact.summary.initial_max_residual, 1e-13);
  EXPECT_EQ(exact.summary.num_parameters, 30);
  EXPECT_EQ(exact.summary.num_residuals, 30);
}

TEST(RefineWatt1, RecoversTheSixBarFromAPerturbedStartWithBothPivotsFixed) {
  const Watt1JointPositions truth = TestWatt1();
  const SampledMotion motion = SampleMotion(truth, SpreadAngles(6, 0.3));
  ASSERT_EQ(motion.poses.size(), 6u);
  std::mt19937_64 rng(31);
  Watt1JointPositions start = truth;
  for (std::size_t k = 2; k < start.size(); ++k) start[k] += Jitter(rng, 1e-5);
  std::vector<Watt1Rotations> rotations = motion.rotations;
  std::normal_distribution<double> normal(0.0, 1e-5);
  for (std::size_t j = 1; j < rotations.size(); ++j) {
    for (double& r : rotations[j]) r += normal(rng);
  }

  const Watt1RefineResult result =
      RefineWatt1(start, motion.poses, {.A = true, .B = true}, rotations);
  const RefineSummary& summary = result.summary;
  SCOPED_TRACE(summary.BriefReport());
  testing::Test::RecordProperty("summary", summary.BriefReport());
  EXPECT_TRUE(summary.converged());
  EXPECT_GT(summary.initial_max_residual, 1e-7);
  EXPECT_LT(summary.max_residual, 1e-10);
  EXPECT_LT(summary.relative_residual, 1e-10);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_LT((result.joints[k] - truth[k]).norm(), 1e-8) << "joint "
                                                          << "ABCDEFG"[k];
  }
  EXPECT_EQ(result.joints[0], truth[0]);
  EXPECT_EQ(result.joints[1], truth[1]);
  ASSERT_EQ(result.rotations.size(), motion.rotations.size());
  for (std::size_t j = 0; j < rotations.size(); ++j) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_LT(std::abs(std::remainder(result.rotations[j][k] - motion.rotations[j][k],
                                        2 * std::numbers::pi)),
                1e-8)
          << "pose " << j + 1 << " link " << k + 1;
    }
  }
}

TEST(RefineWatt1, ReportsAMissingRotationEntryAsAFailure) {
  const Watt1JointPositions joints = TestWatt1();
  const SampledMotion motion = SampleMotion(joints, SpreadAngles(3, 0.3));
  ASSERT_EQ(motion.poses.size(), 3u);
  const std::vector<Watt1Rotations> too_few(motion.rotations.begin(), motion.rotations.end() - 1);
  const Watt1RefineResult result = RefineWatt1(joints, motion.poses, {}, too_few);
  EXPECT_EQ(result.summary.termination, RefineTermination::kFailure);
  EXPECT_NE(result.summary.message.find("rotation"), std::string::npos);
}

}  // namespace
}  // namespace synth
