#include "src/solver/parameter_homotopy.h"

#include "src/core/random.h"
#include "src/solver/evaluator.h"
#include "src/solver/expression.h"
#include "src/solver/test_systems.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace synth {
namespace {

VectorXc RandomParameters(int m, std::uint64_t stream) {
  RandomStream rng(7, stream);
  return rng.ComplexNormalVector(m);
}

TEST(ParameterHomotopy, MovesAllSolutionsOfDenseQuadraticsToNewParameters) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(4), 3);
  ASSERT_EQ(solved.solutions.size(), 16u);
  const VectorXc target = RandomParameters(solved.system.num_parameters(), 1);
  ParameterHomotopyOptions options;
  options.threads = 2;
  const ParameterHomotopyResult result = TrackParameterHomotopy(solved.system, {}, solved.solutions,
                                                                solved.parameters, target, options);
  ASSERT_TRUE(result.summary.succeeded()) << result.summary.BriefReport();
  EXPECT_EQ(result.summary.points, 16);
  EXPECT_EQ(result.summary.failed, 0);
  EXPECT_EQ(result.summary.coincident, 0);
  ASSERT_TRUE(result.solutions.has_value());
  EXPECT_EQ(result.solutions->num_classes(), 16);
  EXPECT_LT(WorstResidual(solved.system, *result.solutions, target), 1e-10);
}

TEST(ParameterHomotopy, GivesTheSameEndpointsForAnyThreadCount) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(4), 5);
  const VectorXc target = RandomParameters(solved.system.num_parameters(), 2);
  ParameterHomotopyOptions one;
  one.threads = 1;
  ParameterHomotopyOptions three = one;
  three.threads = 3;
  const ParameterHomotopyResult a =
      TrackParameterHomotopy(solved.system, {}, solved.solutions, solved.parameters, target, one);
  const ParameterHomotopyResult b =
      TrackParameterHomotopy(solved.system, {}, solved.solutions, solved.parameters, target, three);
  ASSERT_TRUE(a.summary.succeeded() && b.summary.succeeded());
  ASSERT_EQ(a.paths.size(), b.paths.size());
  for (std::size_t i = 0; i < a.paths.size(); ++i) EXPECT_EQ(a.paths[i].x, b.paths[i].x) << i;
}

TEST(ParameterHomotopy, ReportsAStartListedTwiceAsCoincidingEndpoints) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(3), 2);
  std::vector<VectorXc> starts = solved.solutions;
  starts.push_back(starts.front());
  const VectorXc target = RandomParameters(solved.system.num_parameters(), 3);
  const ParameterHomotopyResult result =
      TrackParameterHomotopy(solved.system, {}, starts, solved.parameters, target, {});
  EXPECT_EQ(result.summary.termination, ParameterHomotopyTermination::kFailed);
  EXPECT_GE(result.summary.coincident, 1);
  EXPECT_NE(result.summary.message.find("coincide"), std::string::npos);
  EXPECT_FALSE(result.solutions.has_value());
}

TEST(ParameterHomotopy, ReportsAStartThatIsNotASolution) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(3), 2);
  std::vector<VectorXc> starts = solved.solutions;
  starts.back() = starts.back() * 1.5 + VectorXc::Constant(starts.back().size(), 0.3);
  const VectorXc target = RandomParameters(solved.system.num_parameters(), 4);
  const ParameterHomotopyResult result =
      TrackParameterHomotopy(solved.system, {}, starts, solved.parameters, target, {});
  EXPECT_FALSE(result.summary.succeeded());
  EXPECT_GE(result.summary.failed + result.summary.coincident, 1);
}

// x^4 + c·x^2 − a = 0 has the symmetry x → −x: two classes of two points.
TEST(ParameterHomotopy, ClosesTheEndpointsUnderTheSymmetries) {
  PolynomialSystem system;
  system.variables = {"x"};
  system.parameters = {"a", "c"};
  system.equations = {
      ParseExpression("x^4 + c*x^2 - a", system.variables, system.parameters, *system.pool)
          .value()};
  SymmetryMap negate;
  negate.images = {system.pool->Neg(system.pool->Variable(0))};
  // At a = 4, c = 0 the solutions are ±√2 and ±i√2.
  VectorXc p0(2);
  p0 << Complex(4.0), Complex(0.0);
  VectorXc r1(1), r2(1);
  r1 << Complex(std::sqrt(2.0));
  r2 << Complex(0.0, std::sqrt(2.0));
  VectorXc p1(2);
  p1 << Complex(1.3, 0.4), Complex(-0.7, 2.1);
  const ParameterHomotopyResult result =
      TrackParameterHomotopy(system, {negate}, {r1, r2}, p0, p1, {});
  ASSERT_TRUE(result.summary.succeeded()) << result.summary.BriefReport();
  EXPECT_EQ(result.solutions->num_classes(), 2);
  EXPECT_EQ(result.summary.points, 4);
  EXPECT_LT(WorstResidual(system, *result.solutions, p1), 1e-12);
}

TEST(ParameterHomotopyOptions, ValidateNamesTheBadField) {
  ParameterHomotopyOptions options;
  std::string why;
  EXPECT_TRUE(options.Validate(&why));
  options.detours = -1;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("detours"), std::string::npos);
}

TEST(MoveSolutionSet, CarriesAWholeSetThereAndBackAndRefusesAnIncompleteOne) {
  const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(3), 5);
  ASSERT_EQ(solved.solutions.size(), 8u);
  SolutionSet set(solved.system, {}, 1e-8, 1);
  for (const VectorXc& x : solved.solutions) set.InsertClass(x, solved.parameters);
  const VectorXc there = RandomParameters(solved.system.num_parameters(), 3);
  ParameterHomotopyOptions options;
  options.threads = 2;
  const MovedSet moved = MoveSolutionSet(solved.system, {}, set, solved.parameters, there, options);
  ASSERT_TRUE(moved.set_there.has_value()) << moved.failure;
  EXPECT_EQ(moved.set_there->num_points(), 8);
  EXPECT_LT(WorstResidual(solved.system, *moved.set_there, there), 1e-10);
  // Back again: the same eight points.
  const MovedSet back =
      MoveSolutionSet(solved.system, {}, *moved.set_there, there, solved.parameters, options);
  ASSERT_TRUE(back.set_there.has_value()) << back.failure;
  for (const VectorXc& x : solved.solutions) EXPECT_GE(back.set_there->FindPoint(x), 0);
  // A set one of whose points is no solution (moved by 1e-3) is not carried: refused.
  SolutionSet doubled(solved.system, {}, 1e-8, 1);
  doubled.InsertClass(solved.solutions[0], solved.parameters);
  doubled.InsertClass(solved.solutions[1] + VectorXc::Constant(solved.solutions[1].size(), 1e-3),
                      solved.parameters);
  const MovedSet refused =
      MoveSolutionSet(solved.system, {}, doubled, solved.parameters, there, options);
  EXPECT_FALSE(refused.set_there.has_value());
  EXPECT_FALSE(refused.failure.empty());
}

}  // namespace
}  // namespace synth
