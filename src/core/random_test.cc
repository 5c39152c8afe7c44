#include "src/core/random.h"

#include <gtest/gtest.h>

namespace synth {
namespace {

TEST(RandomStream, IsAFunctionOfSeedAndStreamAlone) {
  RandomStream a(7, 3), b(7, 3), c(7, 4), d(8, 3);
  const Complex za = a.ComplexNormal();
  EXPECT_EQ(za, b.ComplexNormal());
  EXPECT_NE(za, c.ComplexNormal());
  EXPECT_NE(za, d.ComplexNormal());
}

TEST(RandomStream, ComplexNormalHasUnitMeanSquare) {
  RandomStream stream(1, 0);
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) sum += std::norm(stream.ComplexNormal());
  EXPECT_NEAR(sum / n, 1.0, 0.02);
}

}  // namespace
}  // namespace synth
