// Parameterized systems with known generic solution counts, used by tests and benchmarks.
#pragma once

#include "src/core/random.h"
#include "src/solver/monodromy.h"
#include "src/solver/system.h"

#include <vector>

namespace synth {

// n dense quadratics in n unknowns, every coefficient a parameter: 2^n solutions generically.
// Parameters are ordered equation by equation, monomials 1, x_j (j < n), x_j x_k (j <= k).
PolynomialSystem DenseQuadraticFamily(int n);

// The parameters for which the family is gamma·(x_i^2 - 1) = 0, whose 2^n solutions are the
// sign vectors (±1, ..., ±1): the start system of a total-degree homotopy.
VectorXc DenseQuadraticStartParameters(int n, Complex gamma);
std::vector<VectorXc> DenseQuadraticStartSolutions(int n);

// Katsura-n (n+1 unknowns u_0..u_n) with a parameter added to every equation's constant
// term: 2^n solutions for generic parameters (Bezout's bound, attained).
PolynomialSystem KatsuraFamily(int n);

// Katsura-n (n+1 unknowns) with every coefficient a parameter, as cyclic-n below: equation
// m < n is Σ_l c·u_|l|·u_|m−l| − c·u_m (one parameter per monomial, the terms of equal
// monomials collected), the last Σ_l c·u_|l| + c. 2^n solutions at a generic point, not all
// on the component of I through a random start pair: for n = 6, 54 of the 64 lie on it, the
// others on coordinate subspaces.
PolynomialSystem KatsuraCoefficientFamily(int n);

// Small families with imprimitive monodromy groups, for the stopping rule:
// x_i² − p_i = 0 for i < n: 2^n solutions, group (Z/2)^n.
PolynomialSystem DecoupledSquaresFamily(int n);
// The tower x_0² − p_0 = 0, x_i² − x_{i−1} − p_i = 0 (0 < i < n): 2^n solutions, group the
// iterated wreath product of Z/2 (blocks: the values of x_0, x_1, ...).
PolynomialSystem SquareRootTowerFamily(int n);
// The system of tasks/quadratic.yaml: x² + a·y − 1 = 0, y² − b·x + 2i = 0, 4 solutions.
PolynomialSystem QuadraticExampleFamily();

// n equations in the monomials of degree 0 and 2 only (x_j·x_k, j ≤ k, and 1), every
// coefficient a parameter: 2^n solutions in classes of 2 under x ↦ −x (NegationSymmetry).
PolynomialSystem EvenQuadraticFamily(int n);
SymmetryMap NegationSymmetry(const PolynomialSystem& system);

// Cyclic-n with every coefficient a parameter (generic coefficients on cyclic-n's supports).
// Cyclic-5 has 70 solutions, its mixed volume.
PolynomialSystem CyclicFamily(int n);

// A sparse system with 24 unknowns for benchmarks: a chain of bilinear couplings
// x_i x_{i+1} + a_i x_i^2 + b_i = 0 closed cyclically, with random-coefficient parameters.
PolynomialSystem SparseChainFamily(int n);

// A family solved completely from an automatic start pair (MakeAffineStartPair) by
// monodromy with default options: the base parameters and every solution point found.
struct SolvedFamily {
  PolynomialSystem system;
  VectorXc parameters;
  std::vector<VectorXc> solutions;
  MonodromySummary summary;
};
SolvedFamily SolveFamilyByMonodromy(PolynomialSystem system, std::uint64_t seed, int threads = 2);

// max over the set's points of ‖F(x; p)‖∞.
double WorstResidual(const PolynomialSystem& system, const SolutionSet& set, const VectorXc& p);

}  // namespace synth
