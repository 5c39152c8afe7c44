#include "src/solver/evaluator.h"

#include "src/core/random.h"

#include "src/core/allocation_counter.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace synth {
namespace {

// A random system of `n` equations of degree <= max_degree in n variables and m parameters:
// each equation is a sum of random monomials with random complex coefficients, some of which
// multiply a parameter.
PolynomialSystem RandomSystem(int n, int m, int max_degree, int terms, RandomStream& rng) {
  PolynomialSystem system;
  for (int i = 0; i < n; ++i) system.variables.push_back("x" + std::to_string(i));
  for (int j = 0; j < m; ++j) system.parameters.push_back("p" + std::to_string(j));
  ExpressionPool& pool = *system.pool;
  for (int i = 0; i < n; ++i) {
    ExprId eq = pool.Constant(rng.ComplexNormal());
    for (int t = 0; t < terms; ++t) {
      ExprId term = pool.Constant(rng.ComplexNormal());
      const int degree = 1 + static_cast<int>(rng.Uniform() * max_degree);
      for (int d = 0; d < degree; ++d) {
        term = pool.Mul(term, pool.Variable(static_cast<int>(rng.Uniform() * n)));
      }
      if (m > 0 && rng.Uniform() < 0.5) {
        term = pool.Mul(term, pool.Parameter(static_cast<int>(rng.Uniform() * m)));
      }
      eq = pool.Add(eq, term);
    }
    system.equations.push_back(eq);
  }
  return system;
}

double RelativeError(Complex approx, Complex exact, double scale) {
  return std::abs(approx - exact) / std::max(scale, 1e-300);
}

TEST(Evaluator, DerivativesAgreeWithCentralDifferences) {
  RandomStream rng(42, 0);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + static_cast<int>(rng.Uniform() * 30);
    const int m = static_cast<int>(rng.Uniform() * 6);
    const int degree = 1 + trial % 4;
    const PolynomialSystem system = RandomSystem(n, m, degree, 3 * n, rng);
    const Evaluator evaluator(system);
    EvaluatorWorkspace ws = evaluator.MakeWorkspace();
    const VectorXc x = rng.ComplexNormalVector(n) * 0.5;
    const VectorXc p = rng.ComplexNormalVector(m);
    VectorXc f(n);
    MatrixXc jac(n, n);
    MatrixXc jac_p(n, std::max(m, 1));
    evaluator.EvaluateWithJacobian(x.data(), p.data(), f.data(), jac.data(), ws);
    evaluator.EvaluateParameterJacobian(x.data(), p.data(), jac_p.data(), ws);

    const double h = 1e-5;
    VectorXc fp(n), fm(n);
    for (int j = 0; j < n; ++j) {
      VectorXc xp = x, xm = x;
      xp[j] += h;
      xm[j] -= h;
      evaluator.Evaluate(xp.data(), p.data(), fp.data(), ws);
      evaluator.Evaluate(xm.data(), p.data(), fm.data(), ws);
      const VectorXc fd = (fp - fm) / (2 * h);
      const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
      for (int i = 0; i < n; ++i) {
        EXPECT_LT(RelativeError(jac(i, j), fd[i], scale), 1e-6) << "trial " << trial;
      }
    }
    for (int j = 0; j < m; ++j) {
      VectorXc pp = p, pm = p;
      pp[j] += h;
      pm[j] -= h;
      evaluator.Evaluate(x.data(), pp.data(), fp.data(), ws);
      evaluator.Evaluate(x.data(), pm.data(), fm.data(), ws);
      const VectorXc fd = (fp - fm) / (2 * h);
      const double scale = std::max(1.0, fd.cwiseAbs().maxCoeff());
      for (int i = 0; i < n; ++i) {
        EXPECT_LT(RelativeError(jac_p(i, j), fd[i], scale), 1e-6) << "trial " << trial;
      }
    }
    // F itself against the reference evaluation of the expression DAG.
    const std::vector<Complex> xv(x.data(), x.data() + n), pv(p.data(), p.data() + m);
    for (int i = 0; i < n; ++i) {
      EXPECT_LT(std::abs(f[i] - system.pool->Evaluate(system.equations[i], xv, pv)),
                1e-12 * std::max(1.0, std::abs(f[i])));
    }
  }
}

TEST(Evaluator, TaylorCoefficientsMatchTheSeriesOfAKnownPath) {
  // Along x(s) = x0 + x1 s + x2 s^2 + x3 s^3 and p(s) = p0 + dp s, the k-th Taylor
  // coefficient of F(x(s); p(s)) with x truncated below order k equals, by central
  // differences of the truncated composition g(s) = F(x_<k(s); p(s)), g^(k)(0)/k!.
  RandomStream rng(5, 1);
  const int n = 6, m = 3;
  const PolynomialSystem system = RandomSystem(n, m, 4, 12, rng);
  const Evaluator evaluator(system);
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  std::vector<VectorXc> xs;
  for (int k = 0; k < 4; ++k) xs.push_back(rng.ComplexNormalVector(n) * 0.4);
  const VectorXc p0 = rng.ComplexNormalVector(m);
  const VectorXc dp = rng.ComplexNormalVector(m);
  const Complex* coeffs[4] = {xs[0].data(), xs[1].data(), xs[2].data(), xs[3].data()};
  for (int order = 1; order <= 3; ++order) {
    VectorXc taylor(n);
    evaluator.TaylorCoefficient(order, coeffs, p0.data(), dp.data(), taylor.data(), ws);
    // Exact k-th coefficient by Cauchy's integral over a circle of radius r: average of
    // g(r e^{iθ}) e^{-ikθ} / r^k over equally spaced θ (exact for polynomials of degree < N).
    const int samples = 64;
    const double r = 0.5;
    VectorXc sum = VectorXc::Zero(n);
    VectorXc g(n);
    for (int q = 0; q < samples; ++q) {
      const Complex s = std::polar(r, 2 * M_PI * q / samples);
      VectorXc x = VectorXc::Zero(n);
      Complex power = 1.0;
      for (int k = 0; k < order; ++k) {
        x += power * xs[k];
        power *= s;
      }
      const VectorXc p = p0 + s * dp;
      evaluator.Evaluate(x.data(), p.data(), g.data(), ws);
      sum += g * std::pow(s, -order);
    }
    sum /= samples;
    for (int i = 0; i < n; ++i) {
      EXPECT_LT(std::abs(taylor[i] - sum[i]), 1e-10 * std::max(1.0, std::abs(sum[i])))
          << "order " << order;
    }
  }
}

TEST(Evaluator, EvaluationAllocatesNothing) {
  RandomStream rng(3, 3);
  const PolynomialSystem system = RandomSystem(20, 4, 4, 40, rng);
  const Evaluator evaluator(system);
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  const VectorXc x = rng.ComplexNormalVector(20);
  const VectorXc p = rng.ComplexNormalVector(4);
  VectorXc f(20);
  MatrixXc jac(20, 20), jac_p(20, 4);
  const Complex* coeffs[4] = {x.data(), x.data(), x.data(), x.data()};
  const long before = test_util::allocations.load();
  for (int rep = 0; rep < 10; ++rep) {
    evaluator.Evaluate(x.data(), p.data(), f.data(), ws);
    evaluator.EvaluateWithJacobian(x.data(), p.data(), f.data(), jac.data(), ws);
    evaluator.EvaluateParameterJacobian(x.data(), p.data(), jac_p.data(), ws);
    for (int order = 1; order <= 4; ++order) {
      evaluator.TaylorCoefficient(order, coeffs, p.data(), p.data(), f.data(), ws);
    }
  }
  EXPECT_EQ(test_util::allocations.load() - before, 0);
}

}  // namespace
}  // namespace synth
