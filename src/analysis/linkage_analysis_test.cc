#include "src/analysis/linkage_analysis.h"

#include "src/mechanisms/fourbar.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

namespace synth {
namespace {

constexpr double kPi = std::numbers::pi;

double Cross(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  return u.x() * v.y() - u.y() * v.x();
}

double Wrap(double angle) { return std::remainder(angle, 2.0 * kPi); }

// A four-bar with the given lengths, placed with the ground AB along direction 0.4 rad from
// A = (0.3, −0.2); the crank at absolute angle phi0 from B − A; D0 on the side `sigma` of
// (D0 − C0) × (B − C0); the coupler point off the line CD.
MadeUpFourBar MakeFourBar(double g, double a, double c, double b, double phi0, int sigma) {
  const Eigen::Vector2d origin(0.3, -0.2);
  const double heading = 0.4;
  const Eigen::Vector2d ground(std::cos(heading), std::sin(heading));
  MadeUpFourBar m;
  m.A = origin;
  m.B = origin + g * ground;
  m.C0 = origin + a * Eigen::Vector2d(std::cos(heading + phi0), std::sin(heading + phi0));
  const Eigen::Vector2d e = m.B - m.C0;
  const double d = e.norm();
  const double along = (c * c - b * b + d * d) / (2.0 * d);
  const double h = std::sqrt(c * c - along * along);
  const Eigen::Vector2d u = e / d, n(-u.y(), u.x());
  m.D0 = m.C0 + along * u + h * n;
  if ((Cross(m.D0 - m.C0, m.B - m.C0) > 0) != (sigma > 0)) m.D0 = m.C0 + along * u - h * n;
  // P0 = C0 + 0.8·R(0.6)(D0 − C0).
  const Eigen::Vector2d cd = m.D0 - m.C0;
  m.P0 = m.C0 + 0.8 * Eigen::Vector2d(std::cos(0.6) * cd.x() - std::sin(0.6) * cd.y(),
                                      std::sin(0.6) * cd.x() + std::cos(0.6) * cd.y());
  return m;
}

// The same physical linkage in its other assembly mode: D0 reflected across the line C0 B and the
// coupler triangle carried along rigidly.
MadeUpFourBar OtherAssembly(const MadeUpFourBar& m) {
  MadeUpFourBar other = m;
  const Eigen::Vector2d u = (m.B - m.C0).normalized();
  const Eigen::Vector2d cd = m.D0 - m.C0;
  other.D0 = m.C0 + 2.0 * cd.dot(u) * u - cd;
  const std::complex<double> rotation =
      std::complex<double>((other.D0 - m.C0).x(), (other.D0 - m.C0).y()) /
      std::complex<double>(cd.x(), cd.y());
  const std::complex<double> cp =
      rotation * std::complex<double>((m.P0 - m.C0).x(), (m.P0 - m.C0).y());
  other.P0 = m.C0 + Eigen::Vector2d(cp.real(), cp.imag());
  return other;
}

std::vector<Eigen::Vector2d> Sample(const MadeUpFourBar& m, const std::vector<double>& angles) {
  const std::vector<Eigen::Vector2d> points = SampleCouplerPoints(m, angles, nullptr);
  EXPECT_EQ(points.size(), angles.size());
  return points;
}

// Transmission angles at `angles` from the joints of SampleCouplerPoints' assemblies.
std::vector<double> SampledTransmissionAngles(const MadeUpFourBar& m,
                                              const std::vector<double>& angles) {
  std::vector<Complex> rotations;
  SampleCouplerPoints(m, angles, &rotations);
  std::vector<double> mu;
  for (std::size_t k = 0; k < rotations.size(); ++k) {
    const Complex c = Complex(m.A.x(), m.A.y()) +
                      std::polar(1.0, angles[k]) * Complex((m.C0 - m.A).x(), (m.C0 - m.A).y());
    const Complex d = c + rotations[k] * Complex((m.D0 - m.C0).x(), (m.D0 - m.C0).y());
    mu.push_back(TransmissionAngle(m.B, {c.real(), c.imag()}, {d.real(), d.imag()}));
  }
  return mu;
}

// Crank-rocker: g = 5, a = 2, c = 5, b = 4. s + l = 2 + 5 = 7 < p + q = 5 + 4 = 9, the crank is
// shortest.
MadeUpFourBar CrankRocker() { return MakeFourBar(5, 2, 5, 4, 0.7, 1); }
// Grashof double rocker: g = 5, a = 4, c = 2, b = 4.5. s + l = 2 + 5 = 7 < 4 + 4.5 = 8.5, the
// coupler is shortest.
MadeUpFourBar DoubleRocker() { return MakeFourBar(5, 4, 2, 4.5, 1.0, 1); }
// Non-Grashof: g = 4, a = 3, c = 3, b = 3.5. s + l = 3 + 4 = 7 > 3 + 3.5 = 6.5.
MadeUpFourBar TripleRocker() { return MakeFourBar(4, 3, 3, 3.5, 0.5, 1); }

TEST(ClassifyGrashof, NamesTheTypeByTheShortestLink) {
  struct Case {
    FourBarLengths lengths;  // ground, crank, coupler, rocker
    GrashofType expected;
  };
  const Case cases[] = {
      {{5, 2, 5, 4}, GrashofType::kCrankRocker},     // 2 + 5 < 5 + 4, crank shortest
      {{2, 4, 5, 4.5}, GrashofType::kDoubleCrank},   // 2 + 5 < 4 + 4.5, ground shortest
      {{4, 3, 3.5, 1}, GrashofType::kRockerCrank},   // 1 + 4 < 3 + 3.5, rocker shortest
      {{5, 4, 2, 4.5}, GrashofType::kDoubleRocker},  // 2 + 5 < 4 + 4.5, coupler shortest
      {{5, 2, 4, 3}, GrashofType::kChangePoint},     // 2 + 5 = 4 + 3
      {{4, 3, 3, 3.5}, GrashofType::kNonGrashof},    // 3 + 4 > 3 + 3.5
      {{1, 1, 1, 5}, GrashofType::kInvalid},         // 5 > 1 + 1 + 1: no assembly
      {{1, 0, 1, 1}, GrashofType::kInvalid},         // zero-length crank
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(std::string(ToString(c.expected)));
    EXPECT_EQ(ClassifyGrashof(c.lengths), c.expected);
    GrashofType parsed = GrashofType::kInvalid;
    ASSERT_TRUE(GrashofTypeFromString(ToString(c.expected), &parsed));
    EXPECT_EQ(parsed, c.expected);
  }
  EXPECT_EQ(ToString(GrashofType::kDoubleCrank), "double_crank");
  EXPECT_EQ(ToString(GrashofType::kRockerCrank), "rocker_crank");
  GrashofType unused;
  EXPECT_FALSE(GrashofTypeFromString("crank rocker", &unused));
  EXPECT_EQ(ClassifyGrashof(CrankRocker()), GrashofType::kCrankRocker);
  EXPECT_EQ(ClassifyGrashof(DoubleRocker()), GrashofType::kDoubleRocker);
  EXPECT_EQ(ClassifyGrashof(TripleRocker()), GrashofType::kNonGrashof);
}

TEST(LinkageAnalysisOptions, NamesTheBadField) {
  LinkageAnalysisOptions options;
  std::string why;
  EXPECT_TRUE(options.Validate(&why));
  options.num_samples = 2;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("num_samples"), std::string::npos);
}

TEST(TransmissionAngle, OfACrankRockerIsExtremeWithTheCrankAlongTheGround) {
  const MadeUpFourBar m = CrankRocker();
  const TransmissionAngleRange range = FindTransmissionAngleRange(m);
  // Crank along the ground, φ = 0: |BC| = g − a = 3, cos μ = (16 + 25 − 9)/40 = 0.8
  // (μ = 36.87°), at t = −φ0 = −0.7.
  EXPECT_NEAR(range.min_angle, std::acos(0.8), 1e-12);
  EXPECT_NEAR(range.crank_angle_at_min, -0.7, 1e-12);
  // φ = π: |BC| = g + a = 7, cos μ = (16 + 25 − 49)/40 = −0.2 (μ = 101.54°), at t = π − 0.7.
  EXPECT_NEAR(range.max_angle, std::acos(-0.2), 1e-12);
  EXPECT_NEAR(range.crank_angle_at_max, kPi - 0.7, 1e-12);

  const FourBarCrankMotion motion = DescribeCrankMotion(m);
  ASSERT_EQ(motion.intervals.size(), 1u);
  EXPECT_TRUE(motion.intervals[0].full_turn);
  EXPECT_TRUE(motion.intervals[0].toggles.empty());
  EXPECT_EQ(motion.num_circuits, 2);
  EXPECT_EQ(motion.num_branches, 2);

  // A full turn in 3600 steps stays inside the range and comes within 1e-5 of both ends.
  std::vector<double> angles;
  for (int k = 0; k < 3600; ++k) angles.push_back(2.0 * kPi * k / 3600.0);
  const std::vector<double> mu = SampledTransmissionAngles(m, angles);
  ASSERT_EQ(mu.size(), angles.size());
  const auto [lo, hi] = std::minmax_element(mu.begin(), mu.end());
  EXPECT_GE(*lo, range.min_angle - 1e-12);
  EXPECT_LE(*hi, range.max_angle + 1e-12);
  EXPECT_LT(*lo - range.min_angle, 1e-5);
  EXPECT_LT(range.max_angle - *hi, 1e-5);
}

TEST(TransmissionAngle, OfADoubleRockerRunsFromToggleToToggle) {
  const MadeUpFourBar m = DoubleRocker();
  // |BC|² = a² + g² − 2ag cos φ = 41 − 40 cos φ must lie in [(b − c)², (b + c)²] = [6.25, 42.25]:
  // cos φ ∈ [(41 − 42.25)/40, (41 − 6.25)/40] = [−0.03125, 0.86875], two intervals ±[φ_lo, φ_hi].
  const double phi_lo = std::acos(0.86875);   // 29.69°, |BC| = b − c: μ = 0
  const double phi_hi = std::acos(-0.03125);  // 91.79°, |BC| = b + c: μ = π
  const double phi0 = 1.0;
  const FourBarCrankMotion motion = DescribeCrankMotion(m);
  ASSERT_EQ(motion.intervals.size(), 2u);
  EXPECT_EQ(motion.num_circuits, 2);
  EXPECT_EQ(motion.num_branches, 4);
  const CrankInterval& own = motion.intervals[0];
  EXPECT_FALSE(own.full_turn);
  EXPECT_NEAR(own.begin, phi_lo - phi0, 1e-12);
  EXPECT_NEAR(own.end, phi_hi - phi0, 1e-12);
  ASSERT_EQ(own.toggles.size(), 2u);
  const CrankInterval& mirror = motion.intervals[1];
  EXPECT_NEAR(mirror.begin, -phi_hi - phi0, 1e-12);
  EXPECT_NEAR(mirror.end, -phi_lo - phi0, 1e-12);

  const TransmissionAngleRange range = FindTransmissionAngleRange(m);
  EXPECT_NEAR(range.min_angle, 0.0, 1e-12);
  EXPECT_NEAR(range.crank_angle_at_min, phi_lo - phi0, 1e-12);
  EXPECT_NEAR(range.max_angle, kPi, 1e-12);
  EXPECT_NEAR(range.crank_angle_at_max, phi_hi - phi0, 1e-12);

  // Sampled inside the interval, μ stays within the range and nears both toggles.
  std::vector<double> angles;
  const double lo = own.begin + 1e-9, hi = own.end - 1e-9;
  for (int k = 0; k <= 3600; ++k) angles.push_back(lo + (hi - lo) * k / 3600.0);
  const std::vector<double> mu = SampledTransmissionAngles(m, angles);
  ASSERT_EQ(mu.size(), angles.size());
  const auto [low, high] = std::minmax_element(mu.begin(), mu.end());
  EXPECT_LT(*low, 1e-3);
  EXPECT_GT(*high, kPi - 1e-3);
}

TEST(TransmissionAngle, OfATripleRockerIsSmallestWithTheCrankAlongTheGround) {
  const MadeUpFourBar m = TripleRocker();
  // |BC|² = 9 + 16 − 24 cos φ ≤ (b + c)² = 42.25 needs cos φ ≥ (25 − 42.25)/24 = −0.71875; the
  // lower bound (b − c)² = 0.25 < (g − a)² = 1 never binds: one interval [−φ_hi, φ_hi].
  const double phi_hi = std::acos(-0.71875);  // 136.0°
  const double phi0 = 0.5;
  const FourBarCrankMotion motion = DescribeCrankMotion(m);
  ASSERT_EQ(motion.intervals.size(), 1u);
  EXPECT_NEAR(motion.intervals[0].begin, -phi_hi - phi0, 1e-12);
  EXPECT_NEAR(motion.intervals[0].end, phi_hi - phi0, 1e-12);
  EXPECT_EQ(motion.num_circuits, 1);
  EXPECT_EQ(motion.num_branches, 2);

  const TransmissionAngleRange range = FindTransmissionAngleRange(m);
  // φ = 0: |BC| = g − a = 1, cos μ = (12.25 + 9 − 1)/21 = 20.25/21 (μ = 15.36°), at t = −0.5.
  EXPECT_NEAR(range.min_angle, std::acos(20.25 / 21.0), 1e-12);
  EXPECT_NEAR(range.crank_angle_at_min, -phi0, 1e-12);
  // The toggles |BC| = b + c: μ = π.
  EXPECT_NEAR(range.max_angle, kPi, 1e-12);
  EXPECT_NEAR(std::abs(range.crank_angle_at_max + phi0), phi_hi, 1e-12);
}

TEST(DescribeCrankMotion, JoinsBothAssembliesAtTheToggleOfAChangePointLinkage) {
  // g = 5, a = 2, c = 4, b = 3: s + l = 2 + 5 = 4 + 3, and a + g = b + c = 7, so at φ = π the
  // diagonal |BC| = 7 = b + c touches the bound inside a full turn (|BC| ∈ [3, 7] ⊂ [1, 7]).
  const MadeUpFourBar m = MakeFourBar(5, 2, 4, 3, 0.3, 1);
  EXPECT_EQ(ClassifyGrashof(m), GrashofType::kChangePoint);
  const FourBarCrankMotion motion = DescribeCrankMotion(m);
  ASSERT_EQ(motion.intervals.size(), 1u);
  const CrankInterval& turn = motion.intervals[0];
  EXPECT_TRUE(turn.full_turn);
  // The toggle at t = π − 0.3, shifted into (−2π, 0]: π − 0.3 − 2π.
  ASSERT_EQ(turn.toggles.size(), 2u);
  EXPECT_NEAR(turn.begin, -kPi - 0.3, 1e-12);
  EXPECT_NEAR(turn.end, kPi - 0.3, 1e-12);
  EXPECT_EQ(motion.num_circuits, 1);
  EXPECT_EQ(motion.num_branches, 2);
  // μ: φ = 0 gives |BC| = 3, cos μ = (9 + 16 − 9)/24 = 2/3; φ = π gives |BC| = 7 = b + c, μ = π.
  const TransmissionAngleRange range = FindTransmissionAngleRange(m);
  EXPECT_NEAR(range.min_angle, std::acos(2.0 / 3.0), 1e-12);
  EXPECT_NEAR(range.max_angle, kPi, 1e-7);
}

TEST(SolveFourBarPoses, ReproducesTheTaskPointsWithTheLinkLengths) {
  const MadeUpFourBar m = CrankRocker();
  const std::vector<double> angles = {0.0, 0.9, 1.8, 2.7, 3.6, 4.5};
  const std::vector<Eigen::Vector2d> tasks = Sample(m, angles);
  const std::vector<FourBarPose> poses = SolveFourBarPoses(m, tasks);
  ASSERT_EQ(poses.size(), tasks.size());
  const FourBarLengths lengths = LengthsOf(m);
  const double side_cp = (m.P0 - m.C0).norm(), side_dp = (m.P0 - m.D0).norm();
  for (std::size_t k = 0; k < poses.size(); ++k) {
    SCOPED_TRACE("task " + std::to_string(k));
    const FourBarPose& pose = poses[k];
    EXPECT_LT(pose.residual, 1e-9);
    EXPECT_LT((pose.P - tasks[k]).norm(), 1e-9);
    EXPECT_NEAR(Wrap(pose.crank_angle - angles[k]), 0.0, 1e-9);
    EXPECT_EQ(pose.assembly_sign, 1);
    EXPECT_EQ(pose.circuit, 0);
    EXPECT_EQ((pose.A - m.A).norm(), 0.0);
    EXPECT_EQ((pose.B - m.B).norm(), 0.0);
    EXPECT_NEAR((pose.C - pose.A).norm(), lengths.crank, 1e-12);
    EXPECT_NEAR((pose.D - pose.C).norm(), lengths.coupler, 1e-12);
    EXPECT_NEAR((pose.D - pose.B).norm(), lengths.rocker, 1e-12);
    EXPECT_NEAR((pose.P - pose.C).norm(), side_cp, 1e-12);
    EXPECT_NEAR((pose.P - pose.D).norm(), side_dp, 1e-12);
    EXPECT_GT(Cross(pose.D - pose.C, pose.B - pose.C), 0.0);
  }
  EXPECT_LT(WorstTaskError(m, tasks), 1e-9);
}

TEST(WorstTaskError, IsTheDistanceToTheNearestCouplerPoint) {
  // Coupler point at D: the coupler curve lies on the circle |P − B| = b = 4. A task 0.1 outside
  // the circle, radially from a reachable D, is 0.1 from the curve.
  MadeUpFourBar m = CrankRocker();
  m.P0 = m.D0;
  std::vector<Eigen::Vector2d> tasks = Sample(m, {0.0, 1.0, 2.0});
  EXPECT_LT(WorstTaskError(m, tasks), 1e-9);
  tasks[2] = m.B + (4.0 + 0.1) / 4.0 * (tasks[2] - m.B);
  EXPECT_NEAR(WorstTaskError(m, tasks), 0.1, 1e-9);
}

TEST(FindFourBarDefects, PassesTasksInOrderOnOneCircuit) {
  const MadeUpFourBar m = CrankRocker();
  const FourBarDefects defects = FindFourBarDefects(m, Sample(m, {0.0, 0.8, 1.6, 2.4, 3.2, 4.0}));
  EXPECT_FALSE(defects.circuit);
  EXPECT_FALSE(defects.branch);
  EXPECT_FALSE(defects.order);
  EXPECT_EQ(defects.order_direction, 1);
  EXPECT_EQ(defects.num_circuits, 2);
  EXPECT_LT(defects.worst_task_error, 1e-9);
}

TEST(FindFourBarDefects, FlagsTasksOnBothAssemblyModesOfACrankRocker) {
  const MadeUpFourBar m = CrankRocker();
  // Tasks 0–2 on m's circuit, 3–4 on the other assembly mode (the same crank positions).
  std::vector<Eigen::Vector2d> tasks = Sample(m, {0.0, 0.8, 1.6});
  for (const Eigen::Vector2d& p : Sample(OtherAssembly(m), {2.4, 3.2})) tasks.push_back(p);
  const FourBarDefects defects = FindFourBarDefects(m, tasks);
  EXPECT_TRUE(defects.circuit);
  EXPECT_EQ(defects.first_circuit_task, 3);
  EXPECT_FALSE(defects.branch);  // a Grashof crank has no toggle
  ASSERT_EQ(defects.poses.size(), 5u);
  EXPECT_EQ(defects.poses[2].assembly_sign, 1);
  EXPECT_EQ(defects.poses[3].assembly_sign, -1);
  EXPECT_EQ(defects.poses[3].circuit, 1);
  EXPECT_LT(defects.worst_task_error, 1e-9);
}

TEST(FindFourBarDefects, FlagsTasksOutOfOrderButNotInReverseOrder) {
  const MadeUpFourBar m = CrankRocker();
  // +: 0, 1.6, 0.8 decreases; −: 2π − 1.6, 2π − 0.8, 2π − 2.4 decreases at the end.
  const FourBarDefects shuffled = FindFourBarDefects(m, Sample(m, {0.0, 1.6, 0.8, 2.4}));
  EXPECT_TRUE(shuffled.order);
  EXPECT_EQ(shuffled.order_direction, 0);
  EXPECT_FALSE(shuffled.circuit);
  EXPECT_FALSE(shuffled.branch);
  // −: 2π − 2.4 < 2π − 1.6 < 2π − 0.8, met by turning the crank backwards.
  const FourBarDefects reversed = FindFourBarDefects(m, Sample(m, {0.0, 2.4, 1.6, 0.8}));
  EXPECT_FALSE(reversed.order);
  EXPECT_EQ(reversed.order_direction, -1);
}

TEST(FindFourBarDefects, FlagsAToggleBetweenTheAssembliesOfATripleRocker) {
  const MadeUpFourBar m = TripleRocker();
  // One circuit; its two assemblies meet at the toggles ±φ_hi, so going from task 1 (σ = +1)
  // to task 2 (σ = −1) passes one.
  std::vector<Eigen::Vector2d> tasks = Sample(m, {0.0, 0.4});
  for (const Eigen::Vector2d& p : Sample(OtherAssembly(m), {0.8})) tasks.push_back(p);
  const FourBarDefects defects = FindFourBarDefects(m, tasks);
  EXPECT_FALSE(defects.circuit);
  EXPECT_TRUE(defects.branch);
  EXPECT_EQ(defects.first_branch_task, 1);
  EXPECT_FALSE(defects.order);
  ASSERT_EQ(defects.poses.size(), 3u);
  EXPECT_EQ(defects.poses[2].assembly_sign, -1);
  EXPECT_LT(defects.worst_task_error, 1e-9);
  // On one assembly there is no toggle between the tasks.
  EXPECT_FALSE(FindFourBarDefects(m, Sample(m, {0.0, 0.4, 0.8})).branch);
}

}  // namespace
}  // namespace synth
