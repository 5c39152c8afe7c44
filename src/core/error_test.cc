#include "src/core/error.h"

#include <gtest/gtest.h>

namespace synth {
namespace {

TEST(Error, FormatsFileLineColumnKeyAndMessage) {
  Error error{"tasks.yaml", 4, 7, "points[2]", "expected a number"};
  EXPECT_EQ(error.ToString(), "tasks.yaml:4:7: points[2]: expected a number");
}

TEST(Error, LeavesOutUnknownParts) {
  EXPECT_EQ((Error{"", 0, 0, "", "boom"}).ToString(), "boom");
  EXPECT_EQ((Error{"f.yaml", 3, 0, "", "bad"}).ToString(), "f.yaml:3: bad");
  ErrorList list{{"a", 1, 2, "k", "x"}, {"b", 0, 0, "", "y"}};
  EXPECT_EQ(ToString(list), "a:1:2: k: x\nb: y");
}

}  // namespace
}  // namespace synth
