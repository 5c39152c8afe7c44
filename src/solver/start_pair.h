// Generic start pairs (x0, p0) with F(x0; p0) = 0 and ∂F/∂x(x0; p0) nonsingular, for systems
// that are affine in the parameters: F(x; p) = A(x)·p + b(x). Draw x0 at random, then take the
// least-norm solution of A(x0)·p = −b(x0) plus a random null-space component, so that p0 is a
// generic point of the solution fibre (algorithms.md §3).
#pragma once

#include "src/core/random.h"
#include "src/core/types.h"
#include "src/solver/evaluator.h"
#include "src/solver/system.h"

#include <string>

namespace synth {

struct StartPair {
  VectorXc x;
  VectorXc p;
};

// True when every equation has degree <= 1 in the parameters.
bool IsAffineInParameters(const PolynomialSystem& system);

// Returns false with a reason when the system is not affine in its parameters or no
// nonsingular start pair was found in a few attempts.
bool MakeAffineStartPair(const PolynomialSystem& system, const Evaluator& evaluator,
                         RandomStream& rng, StartPair* pair, std::string* why);

}  // namespace synth
