// The block-arrow structure of the Watt I systems and the block solver on them: the declared
// structure holds, the block solver agrees with dense LU on the Jacobians and along whole
// paths, and it allocates nothing.
#include "src/core/random.h"
#include "src/mechanisms/watt1.h"
#include "src/solver/block_solver.h"
#include "src/solver/evaluator.h"
#include "src/solver/tracker.h"

#include "src/core/allocation_counter.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <string>

namespace synth {
namespace {

constexpr Watt1Variant kAllVariants[] = {
    Watt1Variant::kSixPosesPivotsAB, Watt1Variant::kSevenPosesPivotA,
    Watt1Variant::kSevenPosesPivotB, Watt1Variant::kEightPoses};

TEST(Watt1Blocks, TheDeclaredStructureHoldsForEveryVariant) {
  for (const Watt1Variant variant : kAllVariants) {
    const Watt1Problem problem = BuildWatt1Problem(variant);
    const Evaluator evaluator(problem.system);
    const BlockStructure& structure = evaluator.block_structure();
    ASSERT_FALSE(structure.empty())
        << ToString(variant) << ": " << evaluator.block_structure_error();
    EXPECT_EQ(structure.num_shared, problem.first_rotation);
    EXPECT_EQ(static_cast<int>(structure.blocks.size()), Watt1NumPoses(variant) - 1);
    Tracker tracker(evaluator);
    EXPECT_EQ(tracker.linear_solver(), LinearSolverType::kBlock);
  }
}

TEST(Watt1Blocks, BlockSolverAgreesWithDenseLuOnTheJacobians) {
  RandomStream rng(21, 0);
  for (const Watt1Variant variant : kAllVariants) {
    const Watt1Problem problem = BuildWatt1Problem(variant);
    const Evaluator evaluator(problem.system);
    EvaluatorWorkspace ws = evaluator.MakeWorkspace();
    const int n = evaluator.num_variables();
    BlockSolver block(evaluator.block_structure(), n, evaluator.jacobian_positions());
    DenseLuSolver dense(n);
    for (int trial = 0; trial < 3; ++trial) {
      const StartPair pair = MakeWatt1StartPair(variant, rng);
      VectorXc f(n);
      MatrixXc jacobian(n, n);
      evaluator.EvaluateWithJacobian(pair.x.data(), pair.p.data(), f.data(), jacobian.data(), ws);
      ASSERT_TRUE(block.Factor(jacobian));
      ASSERT_TRUE(dense.Factor(jacobian));
      const VectorXc b = rng.ComplexNormalVector(n);
      VectorXc x_block(n), x_dense(n);
      block.SolveNegated(b, x_block);
      dense.SolveNegated(b, x_dense);
      EXPECT_LT((x_block - x_dense).norm() / x_dense.norm(), 1e-10) << ToString(variant);
      const double ratio = block.ReciprocalCondition() / dense.ReciprocalCondition();
      EXPECT_GT(ratio, 0.1) << ToString(variant);
      EXPECT_LT(ratio, 10.0) << ToString(variant);
    }
  }
}

// Paths from one start pair's parameters to another's, tracked with dense and with block
// linear algebra: the same endpoints.
void ExpectSameEndpoints(Watt1Variant variant, int paths, std::uint64_t seed) {
  const Watt1Problem problem = BuildWatt1Problem(variant);
  const Evaluator evaluator(problem.system);
  TrackerOptions dense_options, block_options;
  dense_options.linear_solver = LinearSolverType::kDense;
  block_options.linear_solver = LinearSolverType::kBlock;
  Tracker dense(evaluator, dense_options), block(evaluator, block_options);
  ASSERT_EQ(dense.linear_solver(), LinearSolverType::kDense);
  ASSERT_EQ(block.linear_solver(), LinearSolverType::kBlock);
  RandomStream rng(seed, 5);
  int compared = 0;
  for (int k = 0; k < paths; ++k) {
    const StartPair start = MakeWatt1StartPair(variant, rng);
    const VectorXc target = MakeWatt1StartPair(variant, rng).p;
    const PathResult a = dense.Track(start.x, start.p, target);
    const PathResult b = block.Track(start.x, start.p, target);
    EXPECT_EQ(a.status, b.status) << ToString(variant) << " path " << k;
    if (a.status != PathStatus::kSuccess || b.status != PathStatus::kSuccess) continue;
    ++compared;
    EXPECT_LT((a.x - b.x).norm() / std::max(1.0, a.x.norm()), 1e-8)
        << ToString(variant) << " path " << k;
    // As accurate as the dense endpoint (residuals are absolute, so scale with ‖x‖).
    EXPECT_LT(b.residual, std::max(10.0 * a.residual, 1e-12 * (1.0 + a.x.squaredNorm())))
        << ToString(variant) << " path " << k << ", dense residual " << a.residual;
  }
  EXPECT_GE(compared, paths * 3 / 4) << ToString(variant);
}

TEST(Watt1Blocks, DenseAndBlockTrackersReachTheSameEndpointsForSixPoses) {
  ExpectSameEndpoints(Watt1Variant::kSixPosesPivotsAB, 12, 1);
}

TEST(Watt1Blocks, DenseAndBlockTrackersReachTheSameEndpointsForSevenAndEightPoses) {
  ExpectSameEndpoints(Watt1Variant::kSevenPosesPivotA, 4, 2);
  ExpectSameEndpoints(Watt1Variant::kEightPoses, 4, 3);
}

TEST(Watt1Blocks, FactorSolveAndTrackingAllocateNothing) {
  const Watt1Variant variant = Watt1Variant::kSixPosesPivotsAB;
  const Watt1Problem problem = BuildWatt1Problem(variant);
  const Evaluator evaluator(problem.system);
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  const int n = evaluator.num_variables();
  RandomStream rng(22, 0);
  const StartPair pair = MakeWatt1StartPair(variant, rng);
  const VectorXc target = MakeWatt1StartPair(variant, rng).p;
  VectorXc f(n), x(n);
  MatrixXc jacobian(n, n);
  evaluator.EvaluateWithJacobian(pair.x.data(), pair.p.data(), f.data(), jacobian.data(), ws);
  BlockSolver solver(evaluator.block_structure(), n, evaluator.jacobian_positions());
  Tracker tracker(evaluator);
  PathResult result;
  tracker.Track(pair.x, pair.p, target, result);  // sizes result.x

  const long before = test_util::allocations.load();
  for (int r = 0; r < 10; ++r) {
    ASSERT_TRUE(solver.Factor(jacobian));
    solver.Solve(f, x);
    solver.SolveNegated(f, x);
  }
  const double rcond = solver.ReciprocalCondition();
  tracker.Track(pair.x, pair.p, target, result);
  EXPECT_EQ(test_util::allocations.load() - before, 0);
  EXPECT_GT(rcond, 0.0);
  EXPECT_EQ(result.status, PathStatus::kSuccess);
}

}  // namespace
}  // namespace synth
