#include "src/solver/test_systems.h"

#include "src/solver/evaluator.h"
#include "src/solver/start_pair.h"

#include <algorithm>

namespace synth {
namespace {

std::string Name(const char* prefix, int i) { return prefix + std::to_string(i); }

}  // namespace

PolynomialSystem DenseQuadraticFamily(int n) {
  PolynomialSystem system;
  for (int i = 0; i < n; ++i) system.variables.push_back(Name("x", i));
  ExpressionPool& pool = *system.pool;
  std::vector<ExprId> monomials = {pool.One()};
  for (int j = 0; j < n; ++j) monomials.push_back(pool.Variable(j));
  for (int j = 0; j < n; ++j) {
    for (int k = j; k < n; ++k) monomials.push_back(pool.Mul(pool.Variable(j), pool.Variable(k)));
  }
  for (int i = 0; i < n; ++i) {
    ExprId eq = pool.Zero();
    for (std::size_t k = 0; k < monomials.size(); ++k) {
      const int index = static_cast<int>(system.parameters.size());
      system.parameters.push_back("c" + std::to_string(i) + "_" + std::to_string(k));
      eq = pool.Add(eq, pool.Mul(pool.Parameter(index), monomials[k]));
    }
    system.equations.push_back(eq);
  }
  return system;
}

VectorXc DenseQuadraticStartParameters(int n, Complex gamma) {
  const int per_equation = 1 + n + n * (n + 1) / 2;
  VectorXc p = VectorXc::Zero(n * per_equation);
  for (int i = 0; i < n; ++i) {
    p[i * per_equation] = -gamma;
    // Index of x_i^2 among the quadratic monomials x_j x_k, j <= k.
    int index = 1 + n;
    for (int j = 0; j < i; ++j) index += n - j;
    p[i * per_equation + index] = gamma;
  }
  return p;
}

std::vector<VectorXc> DenseQuadraticStartSolutions(int n) {
  std::vector<VectorXc> solutions;
  for (int mask = 0; mask < (1 << n); ++mask) {
    VectorXc x(n);
    for (int i = 0; i < n; ++i) x[i] = (mask >> i) & 1 ? -1.0 : 1.0;
    solutions.push_back(x);
  }
  return solutions;
}

PolynomialSystem KatsuraFamily(int n) {
  // u_{-k} = u_k and u_k = 0 for |k| > n.
  PolynomialSystem system;
  for (int i = 0; i <= n; ++i) system.variables.push_back(Name("u", i));
  ExpressionPool& pool = *system.pool;
  auto u = [&](int k) {
    k = std::abs(k);
    return k > n ? pool.Zero() : pool.Variable(k);
  };
  for (int m = 0; m <= n; ++m) {
    system.parameters.push_back(Name("k", m));
    ExprId eq = pool.Parameter(m);
    if (m < n) {
      for (int l = -n; l <= n; ++l) eq = pool.Add(eq, pool.Mul(u(l), u(m - l)));
      eq = pool.Sub(eq, u(m));
    } else {
      for (int l = -n; l <= n; ++l) eq = pool.Add(eq, u(l));
      eq = pool.Sub(eq, pool.One());
    }
    system.equations.push_back(eq);
  }
  // Re-order so the linear equation is first (as usually written); the set is the same.
  std::rotate(system.equations.begin(), system.equations.end() - 1, system.equations.end());
  return system;
}

PolynomialSystem KatsuraCoefficientFamily(int n) {
  PolynomialSystem system;
  for (int i = 0; i <= n; ++i) system.variables.push_back(Name("u", i));
  ExpressionPool& pool = *system.pool;
  auto coefficient = [&]() {
    const int index = static_cast<int>(system.parameters.size());
    system.parameters.push_back(Name("c", index));
    return pool.Parameter(index);
  };
  auto u = [&](int k) { return pool.Variable(std::abs(k)); };
  // The linear equation first (as KatsuraFamily orders them).
  ExprId linear = coefficient();
  for (int k = 0; k <= n; ++k) linear = pool.Add(linear, pool.Mul(coefficient(), u(k)));
  system.equations.push_back(linear);
  for (int m = 0; m < n; ++m) {
    // The products u_i·u_j (i <= j) that occur in Σ_l u_|l|·u_|m−l|, |l|, |m−l| <= n.
    std::vector<std::pair<int, int>> products;
    for (int l = -n; l <= n; ++l) {
      if (std::abs(m - l) > n) continue;
      const std::pair<int, int> product = std::minmax(std::abs(l), std::abs(m - l));
      if (std::find(products.begin(), products.end(), product) == products.end()) {
        products.push_back(product);
      }
    }
    ExprId eq = pool.Mul(coefficient(), u(m));
    for (const auto& [i, j] : products) {
      eq = pool.Add(eq, pool.Mul(coefficient(), pool.Mul(u(i), u(j))));
    }
    system.equations.push_back(eq);
  }
  return system;
}

PolynomialSystem EvenQuadraticFamily(int n) {
  PolynomialSystem system;
  for (int i = 0; i < n; ++i) system.variables.push_back(Name("x", i));
  ExpressionPool& pool = *system.pool;
  for (int i = 0; i < n; ++i) {
    ExprId eq = pool.Zero();
    auto add_term = [&](ExprId monomial) {
      const int index = static_cast<int>(system.parameters.size());
      system.parameters.push_back(Name("c", index));
      eq = pool.Add(eq, pool.Mul(pool.Parameter(index), monomial));
    };
    add_term(pool.One());
    for (int j = 0; j < n; ++j) {
      for (int k = j; k < n; ++k) add_term(pool.Mul(pool.Variable(j), pool.Variable(k)));
    }
    system.equations.push_back(eq);
  }
  return system;
}

SymmetryMap NegationSymmetry(const PolynomialSystem& system) {
  SymmetryMap negate;
  for (int i = 0; i < system.num_variables(); ++i) {
    negate.images.push_back(system.pool->Neg(system.pool->Variable(i)));
  }
  return negate;
}

PolynomialSystem DecoupledSquaresFamily(int n) {
  PolynomialSystem system;
  ExpressionPool& pool = *system.pool;
  for (int i = 0; i < n; ++i) {
    system.variables.push_back(Name("x", i));
    system.parameters.push_back(Name("p", i));
    system.equations.push_back(pool.Sub(pool.Pow(pool.Variable(i), 2), pool.Parameter(i)));
  }
  return system;
}

PolynomialSystem SquareRootTowerFamily(int n) {
  PolynomialSystem system;
  ExpressionPool& pool = *system.pool;
  for (int i = 0; i < n; ++i) {
    system.variables.push_back(Name("x", i));
    system.parameters.push_back(Name("p", i));
    ExprId eq = pool.Sub(pool.Pow(pool.Variable(i), 2), pool.Parameter(i));
    if (i > 0) eq = pool.Sub(eq, pool.Variable(i - 1));
    system.equations.push_back(eq);
  }
  return system;
}

PolynomialSystem QuadraticExampleFamily() {
  PolynomialSystem system;
  system.variables = {"x", "y"};
  system.parameters = {"a", "b"};
  ExpressionPool& pool = *system.pool;
  const ExprId x = pool.Variable(0);
  const ExprId y = pool.Variable(1);
  system.equations.push_back(
      pool.Sub(pool.Add(pool.Pow(x, 2), pool.Mul(pool.Parameter(0), y)), pool.One()));
  system.equations.push_back(pool.Add(pool.Sub(pool.Pow(y, 2), pool.Mul(pool.Parameter(1), x)),
                                      pool.Constant(Complex(0.0, 2.0))));
  return system;
}

PolynomialSystem CyclicFamily(int n) {
  PolynomialSystem system;
  for (int i = 0; i < n; ++i) system.variables.push_back(Name("z", i));
  ExpressionPool& pool = *system.pool;
  auto coefficient = [&]() {
    const int index = static_cast<int>(system.parameters.size());
    system.parameters.push_back(Name("c", index));
    return pool.Parameter(index);
  };
  for (int length = 1; length < n; ++length) {
    ExprId eq = pool.Zero();
    for (int start = 0; start < n; ++start) {
      ExprId term = coefficient();
      for (int k = 0; k < length; ++k) term = pool.Mul(term, pool.Variable((start + k) % n));
      eq = pool.Add(eq, term);
    }
    system.equations.push_back(eq);
  }
  ExprId product = coefficient();
  for (int k = 0; k < n; ++k) product = pool.Mul(product, pool.Variable(k));
  system.equations.push_back(pool.Add(product, coefficient()));
  return system;
}

PolynomialSystem SparseChainFamily(int n) {
  PolynomialSystem system;
  for (int i = 0; i < n; ++i) system.variables.push_back(Name("x", i));
  ExpressionPool& pool = *system.pool;
  for (int i = 0; i < n; ++i) {
    const int base = static_cast<int>(system.parameters.size());
    for (const char* name : {"a", "b", "c", "d"}) system.parameters.push_back(Name(name, i));
    const ExprId xi = pool.Variable(i);
    const ExprId xj = pool.Variable((i + 1) % n);
    const ExprId xk = pool.Variable((i + 2) % n);
    ExprId eq = pool.Mul(pool.Parameter(base), pool.Mul(xi, xi));
    eq = pool.Add(eq, pool.Mul(pool.Parameter(base + 1), pool.Mul(xj, xk)));
    eq = pool.Add(eq, pool.Mul(pool.Parameter(base + 2), xj));
    eq = pool.Add(eq, pool.Parameter(base + 3));
    system.equations.push_back(eq);
  }
  return system;
}

SolvedFamily SolveFamilyByMonodromy(PolynomialSystem system, std::uint64_t seed, int threads) {
  SolvedFamily solved;
  solved.system = std::move(system);
  const Evaluator evaluator(solved.system);
  RandomStream rng(seed, 99);
  StartPair pair;
  if (!MakeAffineStartPair(solved.system, evaluator, rng, &pair, nullptr)) {
    solved.summary.termination = MonodromyTermination::kFailed;
    solved.summary.message = "no start pair";
    return solved;
  }
  MonodromyOptions options;
  options.seed = seed;
  options.threads = threads;
  MonodromySolver solver(solved.system, {}, options);
  solved.summary = solver.Solve(pair.p, {pair.x}, {});
  solved.parameters = pair.p;
  for (int i = 0; i < solver.solutions().num_points(); ++i) {
    solved.solutions.push_back(solver.solutions().point(i));
  }
  return solved;
}

double WorstResidual(const PolynomialSystem& system, const SolutionSet& set, const VectorXc& p) {
  const Evaluator evaluator(system);
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  VectorXc f(system.num_equations());
  double worst = 0;
  for (int i = 0; i < set.num_points(); ++i) {
    evaluator.Evaluate(set.point(i).data(), p.data(), f.data(), ws);
    worst = std::max(worst, f.cwiseAbs().maxCoeff());
  }
  return worst;
}

}  // namespace synth
