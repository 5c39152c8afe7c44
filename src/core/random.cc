#include "src/core/random.h"

#include <cmath>
#include <numbers>

namespace synth {

std::uint64_t MixSeed(std::uint64_t a, std::uint64_t b) {
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

RandomStream::RandomStream(std::uint64_t seed, std::uint64_t stream_id)
    : engine_(MixSeed(seed, stream_id)), normal_(0.0, 1.0), uniform_(0.0, 1.0) {}

double RandomStream::Uniform() { return uniform_(engine_); }

double RandomStream::StandardNormal() { return normal_(engine_); }

Complex RandomStream::ComplexNormal() {
  const double re = normal_(engine_);
  const double im = normal_(engine_);
  return Complex(re, im) * std::numbers::sqrt2 * 0.5;
}

Complex RandomStream::UnitCircle() {
  return std::polar(1.0, 2.0 * std::numbers::pi * Uniform());
}

VectorXc RandomStream::ComplexNormalVector(int size) {
  VectorXc v(size);
  for (int i = 0; i < size; ++i) v[i] = ComplexNormal();
  return v;
}

}  // namespace synth
