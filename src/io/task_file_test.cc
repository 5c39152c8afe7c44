#include "src/io/task_file.h"

#include <gtest/gtest.h>

namespace synth {
namespace {

const char* kNinePoints =
    "mechanism: fourbar\n"
    "units: mm\n"
    "points:\n"
    "  - [0, 0]\n  - [1, 0.5]\n  - [2, 1.2]\n  - [3, 1.1]\n  - [4, 0.4]\n"
    "  - [3.5, -1]\n  - [2, -1.5]\n  - [1, -1.2]\n  - [0.2, -0.6]\n";

TEST(FourBarTask, ReadsNinePoints) {
  Expected<FourBarTask> task = ParseFourBarTask(kNinePoints, "t.yaml");
  ASSERT_TRUE(task.has_value()) << ToString(task.error());
  EXPECT_EQ(task->points.size(), 9u);
  EXPECT_EQ(task->units, "mm");
  EXPECT_EQ(task->points[2], Eigen::Vector2d(2, 1.2));
  EXPECT_FALSE(task->pivot_a.has_value());
}

TEST(FourBarTask, ReportsEveryProblemWithItsPosition) {
  const char* text =
      "mechanism: watt1\n"
      "colour: red\n"
      "points:\n"
      "  - [0, 0]\n"
      "  - [1, x]\n"
      "  - [0, 0]\n";
  Expected<FourBarTask> task = ParseFourBarTask(text, "t.yaml");
  ASSERT_FALSE(task.has_value());
  const ErrorList& errors = task.error();
  ASSERT_EQ(errors.size(), 4u) << ToString(errors);
  EXPECT_EQ(errors[0].ToString().substr(0, 9), "t.yaml:2:");  // unknown key colour
  EXPECT_EQ(errors[0].key, "colour");
  EXPECT_EQ(errors[1].key, "mechanism");
  EXPECT_EQ(errors[1].line, 1);
  EXPECT_EQ(errors[1].column, 12);
  EXPECT_EQ(errors[2].key, "points[1][1]");
  EXPECT_EQ(errors[2].line, 5);
  EXPECT_EQ(errors[2].column, 9);
  EXPECT_EQ(errors[3].key, "points[2]");
  EXPECT_NE(errors[3].message.find("duplicate of points[0]"), std::string::npos);
}

TEST(FourBarTask, RejectsPointCountsThatAreNotAnExactProblem) {
  std::string text = "mechanism: fourbar\npoints:\n";
  for (int i = 0; i < 8; ++i) text += "  - [" + std::to_string(i) + ", " + std::to_string(i * i) + "]\n";
  Expected<FourBarTask> task = ParseFourBarTask(text, "t.yaml");
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error()[0].key, "points");
  EXPECT_NE(task.error()[0].message.find("7 points with fixed_pivots {A}"), std::string::npos);

  std::string seven = "mechanism: fourbar\nfixed_pivots: {A: [1, 2]}\npoints:\n";
  for (int i = 0; i < 7; ++i) seven += "  - [" + std::to_string(i) + ", " + std::to_string(i * i) + "]\n";
  Expected<FourBarTask> ok = ParseFourBarTask(seven, "t.yaml");
  ASSERT_TRUE(ok.has_value()) << ToString(ok.error());
  EXPECT_EQ(*ok->pivot_a, Eigen::Vector2d(1, 2));
}

}  // namespace
}  // namespace synth
