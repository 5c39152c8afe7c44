#include "src/mechanisms/burmester.h"

#include "src/core/random.h"
#include "src/io/csv.h"
#include "src/mechanisms/mechanism.h"
#include "src/mechanisms/mechanism_test_util.h"
#include "src/solver/evaluator.h"
#include "src/solver/monodromy.h"
#include "src/solver/trace_certificate.h"
#include "src/solver/tracker.h"

#include "src/io/file_util.h"

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

namespace synth {
namespace {

using test_util::InverseCondition;
using test_util::Residual;

// The crank-rocker of tasks/burmester-five-poses.yaml (docs/burmester.md): ground 4, crank 1,
// coupler 3.5, rocker 3; the coupler point P0 sits 2.5 from C, 40° off the line C D.
MadeUpFourBar CrankRocker() {
  MadeUpFourBar m;
  m.A = {0.0, 0.0};
  m.B = {4.0, 0.0};
  m.C0 = m.A + Eigen::Vector2d(std::cos(std::numbers::pi / 3), std::sin(std::numbers::pi / 3));
  // D0 on the circles |D − C0| = 3.5 and |D − B| = 3, above the line C0 B.
  const Eigen::Vector2d cb = m.B - m.C0;
  const double d = cb.norm(), along = (3.5 * 3.5 - 3.0 * 3.0 + d * d) / (2.0 * d);
  const double across = std::sqrt(3.5 * 3.5 - along * along);
  const Eigen::Vector2d u = cb / d, normal(-u.y(), u.x());
  m.D0 = m.C0 + along * u + across * normal;
  const Eigen::Vector2d cd = (m.D0 - m.C0).normalized();
  const double phi = 40.0 * std::numbers::pi / 180.0;
  m.P0 = m.C0 + 2.5 * Eigen::Vector2d(std::cos(phi) * cd.x() - std::sin(phi) * cd.y(),
                                      std::sin(phi) * cd.x() + std::cos(phi) * cd.y());
  return m;
}

// Five poses of the coupler frame (origin P, first angle 20°) at crank angles 0, 50°, .., 200°.
std::vector<Pose2> PosesOf(const MadeUpFourBar& m) {
  std::vector<double> angles;
  for (int k = 0; k < kBurmesterNumPoses; ++k) angles.push_back(k * 50.0 * std::numbers::pi / 180);
  std::vector<Complex> rotations;
  const std::vector<Eigen::Vector2d> points = SampleCouplerPoints(m, angles, &rotations);
  EXPECT_EQ(points.size(), angles.size());
  const double first_angle = 20.0 * std::numbers::pi / 180.0;
  std::vector<Pose2> poses;
  for (std::size_t j = 0; j < points.size(); ++j) {
    poses.push_back({points[j], first_angle + std::arg(rotations[j])});
  }
  return poses;
}

std::vector<VectorXc> SolveByMonodromy(const PolynomialSystem& system, std::uint64_t seed,
                                       VectorXc* parameters) {
  RandomStream rng(seed, 1);
  const StartPair start = MakeBurmesterStartPair(rng);
  MonodromyOptions options;
  options.seed = seed;
  options.threads = 2;
  MonodromySolver solver(system, {}, options);
  solver.Solve(start.p, {start.x}, {});
  *parameters = start.p;
  std::vector<VectorXc> points;
  for (int i = 0; i < solver.solutions().num_points(); ++i) {
    points.push_back(solver.solutions().point(i));
  }
  return points;
}

TEST(BurmesterSystem, HasFourUnknownsFourEquationsAndThreeParametersPerDisplacedPose) {
  const PolynomialSystem system = BuildBurmesterSystem();
  EXPECT_EQ(system.num_variables(), 4);
  EXPECT_EQ(system.num_equations(), 4);
  EXPECT_EQ(system.num_parameters(), 12);
  EXPECT_EQ(system.variables[3], "gb");
  EXPECT_EQ(system.parameters[11], "r_5");
}

// E_j is r_j·(|Z_j − G|² − |Z − G|²) in the normalised frame, for any real dyad and poses.
TEST(BurmesterSystem, EquationsAreTheCrankLengthDifferencesTimesTheRotation) {
  const Evaluator evaluator(BuildBurmesterSystem());
  RandomStream rng(3, 4);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Pose2> poses;
    for (int j = 0; j < kBurmesterNumPoses; ++j) {
      poses.push_back({{rng.StandardNormal(), rng.StandardNormal()}, 6.0 * rng.Uniform()});
    }
    const BurmesterDyad dyad{{rng.StandardNormal(), rng.StandardNormal()},
                             {rng.StandardNormal(), rng.StandardNormal()}};
    const VectorXc x = EncodeBurmesterDyad(dyad, poses);
    const VectorXc p = BurmesterParameters(poses);
    EvaluatorWorkspace ws = evaluator.MakeWorkspace();
    VectorXc f(4);
    evaluator.Evaluate(x.data(), p.data(), f.data(), ws);
    const double first = (dyad.moving - dyad.ground).squaredNorm();
    for (int j = 1; j < kBurmesterNumPoses; ++j) {
      const double moved = (MovingPivotAt(dyad, poses, j) - dyad.ground).squaredNorm();
      const Complex r = p[3 * (j - 1) + 2];
      EXPECT_LT(std::abs(f[j - 1] - r * (moved - first)), 1e-12) << "pose " << j;
      EXPECT_NEAR(std::abs(r), 1.0, 1e-15);
    }
  }
}

TEST(BurmesterStartPair, IsANonsingularSolutionForEverySeed) {
  const Evaluator evaluator(BuildBurmesterSystem());
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    RandomStream rng(seed, 2);
    const StartPair pair = MakeBurmesterStartPair(rng);
    EXPECT_LT(Residual(evaluator, pair.x, pair.p), 1e-12) << "seed " << seed;
    EXPECT_GT(InverseCondition(evaluator, pair.x, pair.p), 1e-8) << "seed " << seed;
  }
}

// The classical count (header comment): 4 complex solutions for generic poses. Monodromy
// stops at 4 for several seeds, the trace test certifies the set complete, and it fails once a
// solution is left out (so the 4 are not a lucky stop).
TEST(BurmesterCount, MonodromyFindsFourSolutionsAndTheTraceTestCertifiesThem) {
  const PolynomialSystem system = BuildBurmesterSystem();
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    VectorXc p;
    const std::vector<VectorXc> solutions = SolveByMonodromy(system, seed, &p);
    ASSERT_EQ(solutions.size(), 4u) << "seed " << seed;
    TraceTestOptions options;
    options.seed = seed;
    options.monodromy.seed = seed;
    options.monodromy.threads = 2;
    const TraceTestResult complete = RunTraceTest(system, p, solutions, options);
    EXPECT_TRUE(complete.passed) << "seed " << seed << ": " << complete.message;
    const std::vector<VectorXc> three(solutions.begin(), solutions.end() - 1);
    const TraceTestResult short_set = RunTraceTest(system, p, three, options);
    EXPECT_FALSE(short_set.passed) << "seed " << seed << " residual " << short_set.residual;
  }
}

// An independent count: the total-degree homotopy γ(1 − t)·(x_i² − 1) + t·E_i(x; p) from the
// 2⁴ = 16 solutions x ∈ {±1}⁴, with E_i written out again here. Exactly 4 paths end at finite
// regular solutions, the 4 monodromy found; the other 12 go to infinity (the Bezout number 16
// minus the 4 finite solutions).
TEST(BurmesterCount, TheTotalDegreeHomotopyEndsAtTheSameFourFiniteSolutions) {
  VectorXc p;
  const std::vector<VectorXc> monodromy = SolveByMonodromy(BuildBurmesterSystem(), 7, &p);
  ASSERT_EQ(monodromy.size(), 4u);
  PolynomialSystem homotopy;
  homotopy.variables = {"z", "zb", "g", "gb"};
  homotopy.parameters = {"a", "b"};
  ExpressionPool& pool = *homotopy.pool;
  const ExprId z = pool.Variable(0), zb = pool.Variable(1), g = pool.Variable(2),
               gb = pool.Variable(3);
  for (int i = 0; i < 4; ++i) {
    const ExprId pj = pool.Constant(p[3 * i]), pb = pool.Constant(p[3 * i + 1]),
                 r = pool.Constant(p[3 * i + 2]);
    // |p + r z − g|² − |z − g|² times r, with r̄ = 1/r, expanded by hand.
    const ExprId lhs = pool.Mul(pool.Sub(pool.Add(pj, pool.Mul(r, z)), g),
                                pool.Sub(pool.Add(pool.Mul(r, pb), zb), pool.Mul(r, gb)));
    const ExprId rhs = pool.Mul(r, pool.Mul(pool.Sub(z, g), pool.Sub(zb, gb)));
    const ExprId target = pool.Sub(lhs, rhs);
    const ExprId x = pool.Variable(i);
    const ExprId start = pool.Sub(pool.Mul(x, x), pool.One());
    homotopy.equations.push_back(
        pool.Add(pool.Mul(pool.Parameter(0), start), pool.Mul(pool.Parameter(1), target)));
  }
  const Evaluator evaluator(homotopy);
  Tracker tracker(evaluator);
  VectorXc from(2), to(2);
  from << Complex(0.6, 0.8) * 1.3, 0.0;
  to << 0.0, 1.0;
  int finite = 0;
  for (int signs = 0; signs < 16; ++signs) {
    VectorXc x(4);
    for (int k = 0; k < 4; ++k) x[k] = (signs >> k) & 1 ? 1.0 : -1.0;
    const PathResult path = tracker.Track(x, from, to);
    if (path.status != PathStatus::kSuccess || path.x.norm() > 1e6) continue;
    ++finite;
    double nearest = 1e300;
    for (const VectorXc& m : monodromy)
      nearest = std::min(nearest, test_util::RelativeDistance(m, path.x));
    EXPECT_LT(nearest, 1e-8) << "path " << signs;
  }
  EXPECT_EQ(finite, 4);
}

// Random real tasks: the 4 solutions tracked from a complex instance are all regular and
// distinct, and 0, 2 or 4 of them are real (complex ones come in conjugate pairs).
TEST(BurmesterCount, RandomRealTasksHaveFourSolutionsOfWhichAnEvenNumberAreReal) {
  const PolynomialSystem system = BuildBurmesterSystem();
  VectorXc start_p;
  const std::vector<VectorXc> start = SolveByMonodromy(system, 6, &start_p);
  ASSERT_EQ(start.size(), 4u);
  const Evaluator evaluator(system);
  Tracker tracker(evaluator);
  RandomStream rng(6, 9);
  std::array<int, 5> histogram{};
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<Pose2> poses;
    for (int j = 0; j < kBurmesterNumPoses; ++j) {
      poses.push_back({{rng.StandardNormal(), rng.StandardNormal()}, 6.0 * rng.Uniform()});
    }
    const VectorXc target = BurmesterParameters(poses);
    std::vector<VectorXc> ends;
    int real = 0;
    for (const VectorXc& x : start) {
      const PathResult path = tracker.Track(x, start_p, target);
      ASSERT_EQ(path.status, PathStatus::kSuccess) << "trial " << trial;
      for (const VectorXc& e : ends) {
        EXPECT_GT(test_util::RelativeDistance(e, path.x), 1e-6) << "trial " << trial;
      }
      ends.push_back(path.x);
      real += DecodeRealBurmesterDyad(path.x, poses).has_value() ? 1 : 0;
    }
    ++histogram[static_cast<std::size_t>(real)];
  }
  EXPECT_EQ(histogram[1] + histogram[3], 0);
  std::printf("real dyads of 40 random tasks: 0: %d, 2: %d, 4: %d\n", histogram[0], histogram[2],
              histogram[4]);
}

// Every solution makes the 4×3 matrix of coefficients of (ḡ, g, 1) drop rank: the
// determinantal description the count comes from.
TEST(BurmesterCount, EverySolutionIsARankDropOfTheCoefficientMatrix) {
  VectorXc p;
  const std::vector<VectorXc> solutions = SolveByMonodromy(BuildBurmesterSystem(), 5, &p);
  ASSERT_EQ(solutions.size(), 4u);
  for (const VectorXc& x : solutions) {
    Eigen::Matrix<Complex, 4, 3> m;
    for (int i = 0; i < 4; ++i) {
      const Complex pj = p[3 * i], pb = p[3 * i + 1], r = p[3 * i + 2];
      m(i, 0) = r * x[0] - r * r * x[0] - r * pj;
      m(i, 1) = r * x[1] - x[1] - r * pb;
      m(i, 2) = r * pj * pb + pj * x[1] + r * r * pb * x[0];
    }
    const Eigen::JacobiSVD<Eigen::Matrix<Complex, 4, 3>> svd(m);
    EXPECT_LT(svd.singularValues()[2], 1e-10 * svd.singularValues()[0]);
  }
}

// The acceptance round trip: the five coupler poses of a made-up crank-rocker, solved by
// tracking the four solutions of a random instance to them, give back both of its dyads and
// the four-bar itself among the candidates.
TEST(BurmesterRoundTrip, RecoversTheMadeUpCrankRockerFromItsFivePoses) {
  const MadeUpFourBar truth = CrankRocker();
  const std::vector<Pose2> poses = PosesOf(truth);
  const PolynomialSystem system = BuildBurmesterSystem();
  VectorXc start_p;
  const std::vector<VectorXc> start = SolveByMonodromy(system, 2, &start_p);
  ASSERT_EQ(start.size(), 4u);
  const Evaluator evaluator(system);
  Tracker tracker(evaluator);
  const VectorXc target = BurmesterParameters(poses);
  std::vector<VectorXc> solutions;
  for (const VectorXc& x : start) {
    const PathResult path = tracker.Track(x, start_p, target);
    ASSERT_EQ(path.status, PathStatus::kSuccess) << ToString(path.status);
    solutions.push_back(path.x);
  }
  const BurmesterSynthesis synthesis = SynthesizeBurmester(solutions, poses);
  EXPECT_LE(synthesis.real_solutions, 4);
  EXPECT_EQ(synthesis.real_solutions % 2, 0);  // complex solutions come in conjugate pairs
  ASSERT_GE(synthesis.dyads.size(), 2u);
  auto close = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return (u - v).norm() < 1e-8;
  };
  int found = 0;
  for (const BurmesterCandidate& c : synthesis.linkages) {
    const MadeUpFourBar& m = c.linkage;
    EXPECT_LT(c.refine_residual, 1e-10);
    const bool same = close(m.A, truth.A) && close(m.C0, truth.C0) && close(m.B, truth.B) &&
                      close(m.D0, truth.D0);
    const bool swapped = close(m.A, truth.B) && close(m.C0, truth.D0) && close(m.B, truth.A) &&
                         close(m.D0, truth.C0);
    if (!same && !swapped) continue;
    ++found;
    EXPECT_TRUE(same) << "the crank-rocker is listed with its crank as input";
    EXPECT_EQ(c.grashof, GrashofType::kCrankRocker);
    EXPECT_TRUE(c.defect_free());
    EXPECT_LT(c.defects.worst_task_error, 1e-8);
    EXPECT_LT(c.worst_angle_error, 1e-8);
  }
  EXPECT_EQ(found, 1);
  const int n = static_cast<int>(synthesis.dyads.size());
  EXPECT_EQ(
      static_cast<int>(synthesis.linkages.size()) + (synthesis.discarded.count("flat_four_bar")
                                                         ? synthesis.discarded.at("flat_four_bar")
                                                         : 0),
      n * (n - 1) / 2);
  std::printf("crank-rocker task: %lld real solutions, %d dyads, %zu four-bars\n",
              static_cast<long long>(synthesis.real_solutions), n, synthesis.linkages.size());
}

// As `synth burmester` runs it: one start pair tracked to the real task, monodromy there.
TEST(BurmesterRoundTrip, MonodromyAtTheRealTaskFindsTheFourRealDyads) {
  const MadeUpFourBar truth = CrankRocker();
  const std::vector<Pose2> poses = PosesOf(truth);
  const PolynomialSystem system = BuildBurmesterSystem();
  const Evaluator evaluator(system);
  Tracker tracker(evaluator);
  RandomStream rng(4, 1);
  const StartPair start = MakeBurmesterStartPair(rng);
  const VectorXc target = BurmesterParameters(poses);
  const PathResult first = tracker.Track(start.x, start.p, target);
  ASSERT_EQ(first.status, PathStatus::kSuccess);
  MonodromyOptions options;
  options.seed = 4;
  options.threads = 2;
  MonodromySolver solver(system, {}, options);
  solver.Solve(target, {first.x}, {});
  ASSERT_EQ(solver.solutions().num_points(), 4);
  std::vector<VectorXc> solutions;
  for (int i = 0; i < 4; ++i) solutions.push_back(solver.solutions().point(i));
  const BurmesterSynthesis synthesis = SynthesizeBurmester(solutions, poses);
  EXPECT_EQ(synthesis.real_solutions, 4);
  ASSERT_EQ(synthesis.dyads.size(), 4u);
  int found = 0;
  for (const BurmesterDyad& d : synthesis.dyads) {
    for (const BurmesterDyad& wanted :
         {BurmesterDyad{truth.A, truth.C0}, BurmesterDyad{truth.B, truth.D0}}) {
      if ((d.ground - wanted.ground).norm() < 1e-8 && (d.moving - wanted.moving).norm() < 1e-8) {
        ++found;
      }
    }
  }
  EXPECT_EQ(found, 2);
}

// The candidates do not depend on the order of the solutions (nor on which seed found them).
TEST(BurmesterRoundTrip, TheCandidatesDoNotDependOnTheOrderOfTheSolutions) {
  const std::vector<Pose2> poses = PosesOf(CrankRocker());
  const PolynomialSystem system = BuildBurmesterSystem();
  VectorXc start_p;
  const std::vector<VectorXc> start = SolveByMonodromy(system, 3, &start_p);
  ASSERT_EQ(start.size(), 4u);
  const Evaluator evaluator(system);
  Tracker tracker(evaluator);
  std::vector<VectorXc> solutions;
  for (const VectorXc& x : start) {
    solutions.push_back(tracker.Track(x, start_p, BurmesterParameters(poses)).x);
  }
  const BurmesterSynthesis forward = SynthesizeBurmester(solutions, poses);
  std::reverse(solutions.begin(), solutions.end());
  const BurmesterSynthesis backward = SynthesizeBurmester(solutions, poses);
  ASSERT_EQ(forward.linkages.size(), backward.linkages.size());
  ASSERT_FALSE(forward.linkages.empty());
  for (std::size_t k = 0; k < forward.linkages.size(); ++k) {
    const std::vector<std::string> u = BurmesterCsvRow(int(k), forward.linkages[k], 1.0);
    const std::vector<std::string> v = BurmesterCsvRow(int(k), backward.linkages[k], 1.0);
    ASSERT_EQ(u.size(), v.size());
    for (std::size_t i = 1; i < 9; ++i) {  // the joint columns, to 1e-9
      EXPECT_NEAR(std::stod(u[i]), std::stod(v[i]), 1e-9) << "row " << k << " column " << i;
    }
    EXPECT_EQ(u[31], v[31]);  // input_dyad
    EXPECT_EQ(u[32], v[32]);  // output_dyad
  }
}

// The registry's burmester: its task, family and candidate tables, the way `synth burmester`
// calls them, from monodromy with the given seed.
std::vector<OutputTable> MechanismTables(std::uint64_t seed) {
  const Mechanism* burmester = FindMechanism("burmester");
  EXPECT_NE(burmester, nullptr);
  if (!burmester) return {};
  const std::string path = std::string(SYNTH_SOURCE_DIR) + "/tasks/burmester-five-poses.yaml";
  const Expected<std::string> text = ReadTextFile(path);
  EXPECT_TRUE(text.has_value());
  if (!text) return {};
  const auto task = burmester->ParseTask(*text, path);
  EXPECT_TRUE(task.has_value());
  if (!task) return {};
  const MechanismFamily family = burmester->Family(**task);
  EXPECT_TRUE(family.symmetries.empty());
  EXPECT_LT((family.target - BurmesterParameters(PosesOf(CrankRocker()))).norm(), 1e-13);
  RandomStream rng(seed, 1);
  const StartPair start = family.make_start_pair(rng);
  const Evaluator evaluator(family.system);
  Tracker tracker(evaluator);
  const PathResult first = tracker.Track(start.x, start.p, family.target);
  EXPECT_EQ(first.status, PathStatus::kSuccess);
  MonodromyOptions options;
  options.seed = seed;
  options.threads = 2;
  MonodromySolver solver(family.system, family.symmetries, options);
  solver.Solve(family.target, {first.x}, {});
  EXPECT_EQ(solver.solutions().num_points(), 4);
  return burmester->FindCandidates(**task, solver.solutions(), solver.base_parameters(), {}).tables;
}

TEST(BurmesterMechanism, TablesListTheCrankRockerFirstAndDoNotDependOnTheSeed) {
  const std::vector<OutputTable> one = MechanismTables(1);
  ASSERT_EQ(one.size(), 2u);
  EXPECT_EQ(one[0].file_name, "linkages.csv");
  EXPECT_EQ(one[0].table.header, BurmesterCsvHeader());
  ASSERT_EQ(one[0].table.rows.size(), 6u);
  const std::vector<std::string>& top = one[0].table.rows[0];
  const MadeUpFourBar truth = CrankRocker();
  const std::array<double, 8> joints = {truth.A.x(),  truth.A.y(),  truth.B.x(),  truth.B.y(),
                                        truth.C0.x(), truth.C0.y(), truth.D0.x(), truth.D0.y()};
  for (std::size_t k = 0; k < joints.size(); ++k) {
    EXPECT_NEAR(std::stod(top[k + 1]), joints[k], 1e-8) << one[0].table.header[k + 1];
  }
  EXPECT_EQ(top[static_cast<std::size_t>(one[0].table.Column("grashof"))], "crank_rocker");
  EXPECT_EQ(one[1].file_name, "configurations.csv");
  EXPECT_EQ(one[1].table.rows.size(), 6u * kBurmesterNumPoses);
  for (std::uint64_t seed : {2, 3}) {
    const std::vector<OutputTable> other = MechanismTables(seed);
    ASSERT_EQ(other.size(), one.size());
    for (std::size_t t = 0; t < one.size(); ++t) {
      EXPECT_EQ(FormatCsv(one[t].table), FormatCsv(other[t].table))
          << one[t].file_name << " seed " << seed;
    }
  }
}

TEST(BurmesterDyad, RefinementReturnsAPerturbedDyadToTheExactOne) {
  const MadeUpFourBar truth = CrankRocker();
  const std::vector<Pose2> poses = PosesOf(truth);
  const BurmesterDyad exact{truth.B, truth.D0};
  EXPECT_LT(DyadLengthError(exact, poses), 1e-12);
  const BurmesterDyad perturbed{truth.B + Eigen::Vector2d(1e-3, -2e-3),
                                truth.D0 + Eigen::Vector2d(-1e-3, 1e-3)};
  EXPECT_GT(DyadLengthError(perturbed, poses), 1e-4);
  const BurmesterDyadRefineResult refined = RefineBurmesterDyad(perturbed, poses);
  EXPECT_TRUE(refined.summary.converged()) << refined.summary.message;
  EXPECT_LT(refined.summary.max_residual, 1e-12);
  EXPECT_LT((refined.dyad.ground - exact.ground).norm(), 1e-9);
  EXPECT_LT((refined.dyad.moving - exact.moving).norm(), 1e-9);
}

TEST(BurmesterDyad, DecodeRejectsComplexSolutionsAndRoundTripsRealOnes) {
  const MadeUpFourBar truth = CrankRocker();
  const std::vector<Pose2> poses = PosesOf(truth);
  const BurmesterDyad dyad{truth.A, truth.C0};
  VectorXc x = EncodeBurmesterDyad(dyad, poses);
  const std::optional<BurmesterDyad> decoded = DecodeRealBurmesterDyad(x, poses);
  ASSERT_TRUE(decoded.has_value());
  EXPECT_LT((decoded->ground - dyad.ground).norm(), 1e-14);
  EXPECT_LT((decoded->moving - dyad.moving).norm(), 1e-14);
  x[1] += Complex(0.0, 1e-3);
  EXPECT_FALSE(DecodeRealBurmesterDyad(x, poses).has_value());
}

// The shipped example holds the five poses of this crank-rocker (docs/burmester.md).
TEST(BurmesterTask, TheShippedExampleIsTheMadeUpCrankRocker) {
  const Expected<BurmesterTask> task =
      ReadBurmesterTask(std::string(SYNTH_SOURCE_DIR) + "/tasks/burmester-five-poses.yaml");
  ASSERT_TRUE(task.has_value()) << ToString(task.error());
  const std::vector<Pose2> poses = PosesOf(CrankRocker());
  ASSERT_EQ(task->poses.size(), poses.size());
  for (std::size_t j = 0; j < poses.size(); ++j) {
    EXPECT_LT((task->poses[j].position - poses[j].position).norm(), 1e-14) << "pose " << j;
    EXPECT_NEAR(task->poses[j].angle, poses[j].angle, 1e-14) << "pose " << j;
  }
}

// ---- Task file -------------------------------------------------------------------------------

std::string TaskWithPoses(int count, const char* angles = "deg") {
  std::string text =
      "mechanism: burmester\nunits: mm\nangles: " + std::string(angles) + "\nposes:\n";
  for (int k = 0; k < count; ++k) {
    text += "  - {x: " + std::to_string(k) + ", y: " + std::to_string(k * k) +
            ", theta: " + std::to_string(10 * k) + "}\n";
  }
  return text;
}

TEST(BurmesterTask, ReadsFivePosesInDegreesOrRadians) {
  const Expected<BurmesterTask> deg = ParseBurmesterTask(TaskWithPoses(5), "t.yaml");
  ASSERT_TRUE(deg.has_value()) << ToString(deg.error());
  ASSERT_EQ(deg->poses.size(), 5u);
  EXPECT_EQ(deg->units, "mm");
  EXPECT_DOUBLE_EQ(deg->poses[4].position.y(), 16.0);
  EXPECT_DOUBLE_EQ(deg->poses[4].angle, 40.0 * std::numbers::pi / 180.0);
  const Expected<BurmesterTask> rad = ParseBurmesterTask(TaskWithPoses(5, "rad"), "t.yaml");
  ASSERT_TRUE(rad.has_value());
  EXPECT_DOUBLE_EQ(rad->poses[4].angle, 40.0);
}

TEST(BurmesterTask, FourOrSixPosesAreAnErrorNamingTheValidCount) {
  for (int count : {4, 6}) {
    const Expected<BurmesterTask> task = ParseBurmesterTask(TaskWithPoses(count), "t.yaml");
    ASSERT_FALSE(task.has_value());
    ASSERT_EQ(task.error().size(), 1u);
    const Error& error = task.error().front();
    EXPECT_EQ(error.file, "t.yaml");
    EXPECT_EQ(error.key, "poses");
    EXPECT_EQ(error.line, 5);
    EXPECT_NE(error.message.find("exactly 5 poses"), std::string::npos) << error.message;
    EXPECT_NE(error.message.find(std::to_string(count) + " poses"), std::string::npos);
    std::printf("%s\n", error.ToString().c_str());
  }
}

TEST(BurmesterTask, ReportsEveryProblemWithItsKey) {
  const std::string text =
      "mechanism: fourbar\nangles: grad\nposes:\n  - {x: 0, y: 0, theta: 0}\n"
      "  - {x: 1, y: a, theta: 0}\n  - {x: 2, y: 0}\n  - {x: 3, y: 0, theta: 0, z: 1}\n"
      "  - {x: 0, y: 0, theta: 0}\nextra: 1\n";
  const Expected<BurmesterTask> task = ParseBurmesterTask(text, "t.yaml");
  ASSERT_FALSE(task.has_value());
  std::vector<std::string> keys;
  for (const Error& error : task.error()) keys.push_back(error.key);
  const std::vector<std::string> expected = {"extra",      "mechanism",      "angles",
                                             "poses[1].y", "poses[2].theta", "poses[3].z"};
  EXPECT_EQ(keys, expected) << ToString(task.error());
}

}  // namespace
}  // namespace synth
