// Seeded random streams. Every random choice in synth comes from a RandomStream derived from
// the user's seed and a stream identifier (for example the loop index), never from global
// state, so that results depend on the seed alone and not on threads or scheduling.
#pragma once

#include "src/core/types.h"

#include <cstdint>
#include <random>

namespace synth {

class RandomStream {
 public:
  // The stream for (seed, stream_id); distinct ids give statistically independent streams.
  RandomStream(std::uint64_t seed, std::uint64_t stream_id);

  double Uniform();         // in [0, 1)
  double StandardNormal();  // N(0, 1)
  // Complex normal with E|z|^2 = 1 (real and imaginary parts N(0, 1/2)).
  Complex ComplexNormal();
  // A random point on the unit circle.
  Complex UnitCircle();
  VectorXc ComplexNormalVector(int size);
  std::uint64_t NextU64() { return engine_(); }

 private:
  std::mt19937_64 engine_;
  std::normal_distribution<double> normal_;
  std::uniform_real_distribution<double> uniform_;
};

// A 64-bit mix of two values (SplitMix64 finaliser); used to derive stream seeds.
std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b);

}  // namespace synth
