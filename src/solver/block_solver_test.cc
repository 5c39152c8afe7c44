#include "src/solver/block_solver.h"

#include "src/core/random.h"
#include "src/solver/evaluator.h"
#include "src/solver/expression.h"

#include <gtest/gtest.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace synth {
namespace {

// Sizes of a block-arrow test matrix: per block (equations, own variables); where the shared
// variables sit among the variables; whether blocks hold random zeros; the spread of row
// scales (rows multiplied by 10^u, u uniform in [−spread, spread]).
struct Shape {
  std::vector<std::pair<int, int>> blocks;
  int shared_slot = 0;  // the shared range comes after this many blocks' variables
  bool sparse = false;
  double row_spread = 0.0;
  // Sparse D_b with one pattern for all blocks of the same size (and dense borders), so that
  // the solver factors them together in the lanes of a vector.
  bool repeat_pattern = false;
};

// Column-major positions of the nonzero entries.
std::vector<int> Positions(const MatrixXc& a) {
  std::vector<int> positions;
  const int n = static_cast<int>(a.rows());
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      if (a(i, j) != Complex(0.0)) positions.push_back(i + n * j);
    }
  }
  return positions;
}

struct TestMatrix {
  BlockStructure structure;
  MatrixXc a;
  std::vector<int> positions;  // column-major, sorted
};

// A random matrix with the block-arrow pattern of `shape`. The equation ranges are laid out in
// reverse block order and the shared variables in the middle, so that nothing relies on the
// Watt I layout. Sparse blocks keep a diagonal in D_b and one distinct shared column in each
// further row, so that the matrix stays structurally regular.
TestMatrix RandomBlockArrow(const Shape& shape, RandomStream& rng) {
  TestMatrix t;
  int s = 0, n = 0;
  for (const auto& [m, c] : shape.blocks) {
    s += m - c;
    n += m;
  }
  t.structure.num_shared = s;
  int next_variable = 0, next_equation = n;
  for (std::size_t b = 0; b < shape.blocks.size(); ++b) {
    if (static_cast<int>(b) == shape.shared_slot) {
      t.structure.first_shared = next_variable;
      next_variable += s;
    }
    const auto [m, c] = shape.blocks[b];
    next_equation -= m;
    t.structure.blocks.push_back({next_equation, m, next_variable, c});
    next_variable += c;
  }
  if (shape.shared_slot >= static_cast<int>(shape.blocks.size())) {
    t.structure.first_shared = next_variable;
  }
  t.a = MatrixXc::Zero(n, n);
  int reduced = 0;  // rows i ≥ num_variables of the blocks keep shared column reduced + i − c
  std::vector<std::pair<std::pair<int, int>, std::vector<char>>> own_masks;  // by block size
  for (const EquationBlock& block : t.structure.blocks) {
    const std::pair<int, int> size = {block.num_equations, block.num_variables};
    std::vector<char> own_mask;
    for (const auto& [known, mask] : own_masks) {
      if (known == size) own_mask = mask;
    }
    if (own_mask.empty()) {
      for (int i = 0; i < block.num_equations; ++i) {
        for (int k = 0; k < block.num_variables; ++k) {
          own_mask.push_back(k == i || rng.Uniform() < 0.4 ? 1 : 0);
        }
      }
      own_masks.emplace_back(size, own_mask);
    }
    for (int i = 0; i < block.num_equations; ++i) {
      const int row = block.first_equation + i;
      const double scale = std::pow(10.0, shape.row_spread * (2.0 * rng.Uniform() - 1.0));
      auto fill = [&](int column, bool keep) {
        if (keep || !shape.sparse || rng.Uniform() < 0.4) {
          t.a(row, column) = scale * rng.ComplexNormal();
        }
      };
      for (int k = 0; k < block.num_variables; ++k) {
        if (shape.repeat_pattern) {
          const bool nonzero = own_mask[static_cast<std::size_t>(i * block.num_variables + k)];
          if (nonzero) t.a(row, block.first_variable + k) = scale * rng.ComplexNormal();
          continue;
        }
        fill(block.first_variable + k, k == i);
      }
      if (shape.repeat_pattern) {
        for (int k = 0; k < s; ++k)
          t.a(row, t.structure.first_shared + k) = scale * rng.ComplexNormal();
        continue;
      }
      for (int k = 0; k < s; ++k) {
        fill(t.structure.first_shared + k, reduced + i - block.num_variables == k);
      }
    }
    reduced += block.num_equations - block.num_variables;
  }
  t.positions = Positions(t.a);
  return t;
}

double RelativeError(const VectorXc& x, const VectorXc& reference) {
  return (x - reference).norm() / reference.norm();
}

std::vector<Shape> Shapes() {
  return {
      {{{10, 8}, {10, 8}, {10, 8}, {10, 8}, {10, 8}}, 0, false, 0.0},  // Watt I, six poses
      {{{10, 8}, {10, 8}, {10, 8}, {10, 8}, {10, 8}, {10, 8}, {10, 8}}, 0, true, 0.0},
      {{{3, 1}, {5, 4}, {2, 0}, {6, 6}, {4, 2}}, 2, false, 0.0},
      {{{4, 3}, {4, 3}, {4, 3}}, 3, true, 0.0},
      {{{7, 7}, {1, 0}}, 1, false, 0.0},
      {{{9, 5}}, 0, false, 0.0},
      {{{5, 5}, {6, 6}}, 1, true, 0.0},  // no shared unknowns
      {{{10, 8}, {10, 8}, {10, 8}, {10, 8}, {10, 8}}, 0, true, 6.0},
      {{{6, 2}, {3, 3}, {8, 5}}, 1, false, 8.0},
      // Nine blocks of one pattern (two vectors of four and one of a single block) and two
      // others, badly scaled.
      {{{6, 4}, {6, 4}, {6, 4}, {5, 5}, {6, 4}, {6, 4}, {6, 4}, {6, 4}, {6, 4}, {3, 1}, {6, 4}},
       4,
       true,
       3.0,
       true},
  };
}

TEST(BlockSolver, SolvesRandomBlockArrowSystemsLikeFullPivotingLu) {
  RandomStream rng(7, 0);
  for (const Shape& shape : Shapes()) {
    for (int trial = 0; trial < 4; ++trial) {
      const TestMatrix t = RandomBlockArrow(shape, rng);
      const int n = static_cast<int>(t.a.rows());
      const VectorXc x_true = rng.ComplexNormalVector(n);
      const VectorXc b = t.a * x_true;
      const Eigen::FullPivLU<MatrixXc> full(t.a);
      const VectorXc x_full = full.solve(b);
      for (const bool with_pattern : {false, true}) {
        BlockSolver solver(
            t.structure, n,
            with_pattern ? std::span<const int>(t.positions) : std::span<const int>());
        const std::string context = "blocks " + std::to_string(shape.blocks.size()) + ", trial " +
                                    std::to_string(trial) + (with_pattern ? ", pattern" : "");
        ASSERT_TRUE(solver.Factor(t.a)) << context << ", rank " << full.rank();
        VectorXc x(n);
        solver.Solve(b, x);
        // The known answer: row scaling changes neither x nor, thanks to the equilibration,
        // the accuracy of the block solver.
        EXPECT_LT(RelativeError(x, x_true), 1e-10) << context;
        if (shape.row_spread == 0.0) {
          EXPECT_LT(RelativeError(x, x_full), 1e-10) << context;
          const VectorXc x_partial = Eigen::PartialPivLU<MatrixXc>(t.a).solve(b);
          EXPECT_LT(RelativeError(x, x_partial), 1e-10) << context;
        }
      }
    }
  }
}

TEST(BlockSolver, SolveNegatedIsMinusSolveAndArgumentsMayAlias) {
  RandomStream rng(8, 0);
  const TestMatrix t = RandomBlockArrow(Shapes()[2], rng);
  const int n = static_cast<int>(t.a.rows());
  BlockSolver solver(t.structure, n, t.positions);
  ASSERT_TRUE(solver.Factor(t.a));
  const VectorXc b = rng.ComplexNormalVector(n);
  VectorXc x(n), minus_x(n);
  solver.Solve(b, x);
  solver.SolveNegated(b, minus_x);
  EXPECT_EQ((x + minus_x).cwiseAbs().maxCoeff(), 0.0);
  VectorXc in_place = b;
  solver.Solve(in_place.data(), in_place.data(), false);
  EXPECT_EQ((in_place - x).cwiseAbs().maxCoeff(), 0.0);
  // And the factorization is reusable: the residual of another right-hand side.
  const VectorXc b2 = rng.ComplexNormalVector(n);
  solver.Solve(b2, x);
  EXPECT_LT((t.a * x - b2).norm() / b2.norm(), 1e-12);
}

TEST(BlockSolver, AdjointSolveAndProductAgreeWithTheMatrix) {
  RandomStream rng(9, 0);
  for (const Shape& shape : Shapes()) {
    const TestMatrix t = RandomBlockArrow(shape, rng);
    const int n = static_cast<int>(t.a.rows());
    BlockSolver solver(t.structure, n, t.positions);
    ASSERT_TRUE(solver.Factor(t.a));
    const VectorXc v = rng.ComplexNormalVector(n);
    VectorXc y(n);
    solver.Multiply(v.data(), y.data());
    const VectorXc a_v = t.a * v;
    EXPECT_LT(RelativeError(y, a_v), 1e-12);
    const VectorXc b = t.a.adjoint() * v;
    solver.SolveAdjoint(b.data(), y.data());
    // Rows scaled apart scale the columns of Aᴴ: a small backward error, then, but not a small
    // forward error in the components that a large scale multiplies.
    const double backward = (t.a.adjoint() * y - b).norm() / (t.a.cwiseAbs().maxCoeff() * y.norm());
    EXPECT_LT(backward, 1e-14);
    if (shape.row_spread == 0.0) {
      EXPECT_LT(RelativeError(y, v), 1e-10);
    }
  }
}

TEST(BlockSolver, FactorReportsSingularMatrices) {
  RandomStream rng(10, 0);
  const Shape shape = Shapes()[0];
  const TestMatrix t = RandomBlockArrow(shape, rng);
  const int n = static_cast<int>(t.a.rows());
  const EquationBlock& second = t.structure.blocks[1];
  BlockSolver solver(t.structure, n);
  ASSERT_TRUE(solver.Factor(t.a));

  MatrixXc a = t.a;
  a.col(second.first_variable + 3).setZero();  // a column of D_2 without entries
  EXPECT_FALSE(solver.Factor(a));
  EXPECT_EQ(solver.ReciprocalCondition(), 0.0);

  a = t.a;
  a.col(t.structure.first_shared + 1).setZero();  // a zero shared column: Z singular
  EXPECT_FALSE(solver.Factor(a));

  a = t.a;
  a.row(second.first_equation + 4).setZero();
  EXPECT_FALSE(solver.Factor(a));

  a = t.a;
  a(second.first_equation + 4, t.structure.first_shared) = Complex(std::nan(""), 0.0);
  EXPECT_FALSE(solver.Factor(a));

  ASSERT_TRUE(solver.Factor(t.a));  // and recovers
  EXPECT_GT(solver.ReciprocalCondition(), 0.0);
}

// 1 / (‖A‖₁ ‖A⁻¹‖₁) from the explicit inverse. (PartialPivLU: FullPivLU takes pivots below
// its rank threshold for zeros and returns no inverse for the worst of these matrices.)
double TrueReciprocalCondition(const MatrixXc& a) {
  const MatrixXc inverse = Eigen::PartialPivLU<MatrixXc>(a).inverse();
  auto norm1 = [](const MatrixXc& m) { return m.cwiseAbs().colwise().sum().maxCoeff(); };
  return 1.0 / (norm1(a) * norm1(inverse));
}

TEST(BlockSolver, ReciprocalConditionIsWithinAFactorOfTenOfTheTrueOne) {
  RandomStream rng(11, 0);
  for (const Shape& shape : Shapes()) {
    for (int trial = 0; trial < 3; ++trial) {
      TestMatrix t = RandomBlockArrow(shape, rng);
      const int n = static_cast<int>(t.a.rows());
      if (trial == 1) t.a.col(n / 2) *= 1e-7;  // ill-conditioned by a column
      if (trial == 2) {
        // Nearly singular: a shared column almost a combination of two others.
        if (t.structure.num_shared >= 3) {
          const int f = t.structure.first_shared;
          t.a.col(f) = t.a.col(f + 1) - 0.5 * t.a.col(f + 2) + 1e-9 * t.a.col(f);
        } else {
          t.a.row(t.structure.blocks[0].first_equation) *= 1e-9;
        }
        t.positions = Positions(t.a);
      }
      BlockSolver solver(t.structure, n, t.positions);
      ASSERT_TRUE(solver.Factor(t.a));
      const double estimate = solver.ReciprocalCondition();
      const double truth = TrueReciprocalCondition(t.a);
      EXPECT_GT(estimate, truth / 10.0) << "trial " << trial << ", n " << n;
      EXPECT_LT(estimate, truth * 10.0) << "trial " << trial << ", n " << n;
    }
  }
}

TEST(BlockSolver, WithoutSharedUnknownsOrOwnColumnsItStillSolves) {
  RandomStream rng(12, 0);
  for (const Shape& shape : {Shape{{{4, 4}}, 0, false, 0.0}, Shape{{{5, 0}}, 0, false, 0.0}}) {
    const TestMatrix t = RandomBlockArrow(shape, rng);
    const int n = static_cast<int>(t.a.rows());
    BlockSolver solver(t.structure, n, t.positions);
    ASSERT_TRUE(solver.Factor(t.a));
    const VectorXc x_true = rng.ComplexNormalVector(n);
    VectorXc x(n);
    solver.Solve(VectorXc(t.a * x_true), x);
    EXPECT_LT(RelativeError(x, x_true), 1e-12);
  }
}

TEST(CheckBlockStructure, AcceptsTheDeclaredPatternAndRejectsWrongDeclarations) {
  RandomStream rng(13, 0);
  const TestMatrix t = RandomBlockArrow(Shapes()[2], rng);
  const int n = static_cast<int>(t.a.rows());
  std::string why;
  EXPECT_TRUE(CheckBlockStructure(t.structure, n, n, t.positions, &why)) << why;

  BlockStructure wrong = t.structure;
  wrong.blocks[0].num_equations -= 1;  // an equation in no block
  EXPECT_FALSE(ValidateBlockStructure(wrong, n, n, &why));
  EXPECT_NE(why.find("in no block"), std::string::npos) << why;

  wrong = t.structure;
  wrong.blocks[1].first_variable = wrong.blocks[0].first_variable;  // overlapping variables
  EXPECT_FALSE(ValidateBlockStructure(wrong, n, n, &why));

  wrong = t.structure;
  wrong.num_shared -= 1;  // a variable neither shared nor in a block
  EXPECT_FALSE(ValidateBlockStructure(wrong, n, n, &why));

  EXPECT_FALSE(ValidateBlockStructure(t.structure, n, n + 1, &why));  // not square
  EXPECT_FALSE(ValidateBlockStructure(BlockStructure{}, n, n, &why));

  // The sizes are right but two blocks swap their variables: the pattern contradicts it.
  wrong = t.structure;
  wrong.blocks = {{0, 4, 0, 2}, {4, 4, 2, 2}};
  wrong.first_shared = 4;
  wrong.num_shared = 4;
  BlockStructure swapped = wrong;
  std::swap(swapped.blocks[0].first_variable, swapped.blocks[1].first_variable);
  std::vector<int> positions;
  for (const EquationBlock& block : wrong.blocks) {
    for (int i = 0; i < 4; ++i) {
      for (int j : {block.first_variable, block.first_variable + 1, 4 + i}) {
        positions.push_back(block.first_equation + i + 8 * j);
      }
    }
  }
  EXPECT_TRUE(CheckBlockStructure(wrong, 8, 8, positions, &why)) << why;
  EXPECT_FALSE(CheckBlockStructure(swapped, 8, 8, positions, &why));
  EXPECT_NE(why.find("depends on variable"), std::string::npos) << why;
}

TEST(Evaluator, KeepsAValidBlockStructureAndDropsAWrongOne) {
  // Two blocks: x0 with equations 0 and 1, x1 with equation 2 and 3; shared y0, y1.
  PolynomialSystem system;
  system.variables = {"y0", "x0", "y1", "x1"};
  system.parameters = {"p"};
  for (const char* text : {"x0^2 + y0 - p", "x0*y1 + 1", "x1*y0 - 2", "x1 + y1^2 - p"}) {
    auto equation = ParseExpression(text, system.variables, system.parameters, *system.pool);
    ASSERT_TRUE(equation.has_value());
    system.equations.push_back(*equation);
  }
  system.block_structure.blocks = {{0, 2, 1, 1}, {2, 2, 3, 1}};
  system.block_structure.first_shared = 0;
  system.block_structure.num_shared = 2;
  // The shared range must be contiguous: [0, 2) holds y0 and x0, so this is wrong.
  const Evaluator wrong(system);
  EXPECT_TRUE(wrong.block_structure().empty());
  EXPECT_FALSE(wrong.block_structure_error().empty());

  system.variables = {"y0", "y1", "x0", "x1"};
  system.equations.clear();
  for (const char* text : {"x0^2 + y0 - p", "x0*y1 + 1", "x1*y0 - 2", "x1 + y1^2 - p"}) {
    auto equation = ParseExpression(text, system.variables, system.parameters, *system.pool);
    ASSERT_TRUE(equation.has_value());
    system.equations.push_back(*equation);
  }
  system.block_structure.blocks = {{0, 2, 2, 1}, {2, 2, 3, 1}};
  const Evaluator right(system);
  EXPECT_FALSE(right.block_structure().empty()) << right.block_structure_error();
  // Equation 1 depends on x1 instead: the pattern no longer fits.
  auto coupled = ParseExpression("x1*y1 + 1", system.variables, system.parameters, *system.pool);
  ASSERT_TRUE(coupled.has_value());
  system.equations[1] = *coupled;
  const Evaluator broken(system);
  EXPECT_TRUE(broken.block_structure().empty());
  EXPECT_NE(broken.block_structure_error().find("depends on variable"), std::string::npos);
}

}  // namespace
}  // namespace synth
