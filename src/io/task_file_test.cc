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
  for (int i = 0; i < 8; ++i)
    text += "  - [" + std::to_string(i) + ", " + std::to_string(i * i) + "]\n";
  Expected<FourBarTask> task = ParseFourBarTask(text, "t.yaml");
  ASSERT_FALSE(task.has_value());
  EXPECT_EQ(task.error()[0].key, "points");
  EXPECT_NE(task.error()[0].message.find("7 points with fixed_pivots {A}"), std::string::npos);

  std::string seven = "mechanism: fourbar\nfixed_pivots: {A: [1, 2]}\npoints:\n";
  for (int i = 0; i < 7; ++i)
    seven += "  - [" + std::to_string(i) + ", " + std::to_string(i * i) + "]\n";
  Expected<FourBarTask> ok = ParseFourBarTask(seven, "t.yaml");
  ASSERT_TRUE(ok.has_value()) << ToString(ok.error());
  EXPECT_EQ(*ok->pivot_a, Eigen::Vector2d(1, 2));
}

// "points:" and n distinct points (i, i²), one per line.
std::string PointLines(int n) {
  std::string text = "points:\n";
  for (int i = 0; i < n; ++i) {
    text += "  - [" + std::to_string(i) + ", " + std::to_string(i * i) + "]\n";
  }
  return text;
}

TEST(FourBarTask, ReadsALeastSquaresTaskAndSpreadsTheDefaultSubsetOverItsPoints) {
  const std::string text = "mechanism: fourbar\nfit: least_squares\n" + PointLines(12);
  Expected<FourBarTask> task = ParseFourBarTask(text, "t.yaml");
  ASSERT_TRUE(task.has_value()) << ToString(task.error());
  EXPECT_EQ(task->fit, FourBarFit::kLeastSquares);
  EXPECT_EQ(task->points.size(), 12u);
  EXPECT_EQ(task->exact_subset, (std::vector<int>{0, 1, 3, 4, 6, 7, 8, 10, 11}));
  const FourBarTask exact = task->ExactTask();
  EXPECT_EQ(exact.fit, FourBarFit::kExact);
  ASSERT_EQ(exact.points.size(), 9u);
  EXPECT_EQ(exact.points[2], Eigen::Vector2d(3, 9));
  EXPECT_EQ(DefaultExactSubset(5, 5), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(DefaultExactSubset(8, 5), (std::vector<int>{0, 2, 4, 5, 7}));

  // A given subset is kept in its order; an exact task has no subset.
  const std::string pivots =
      "mechanism: fourbar\nfixed_pivots: {A: [0, 1], B: [5, 1]}\nfit: least_squares\n"
      "exact_subset: [7, 0, 2, 4, 6]\n" +
      PointLines(8);
  Expected<FourBarTask> given = ParseFourBarTask(pivots, "t.yaml");
  ASSERT_TRUE(given.has_value()) << ToString(given.error());
  EXPECT_EQ(given->exact_subset, (std::vector<int>{7, 0, 2, 4, 6}));
  EXPECT_EQ(given->ExactTask().points.front(), Eigen::Vector2d(7, 49));
  Expected<FourBarTask> exact_task = ParseFourBarTask(kNinePoints, "t.yaml");
  ASSERT_TRUE(exact_task.has_value());
  EXPECT_EQ(exact_task->fit, FourBarFit::kExact);
  EXPECT_TRUE(exact_task->exact_subset.empty());
}

TEST(FourBarTask, ReportsFitAndSubsetProblemsWithTheirPositions) {
  // More points than the exact problem takes, without fit.
  Expected<FourBarTask> task =
      ParseFourBarTask("mechanism: fourbar\nfixed_pivots: {A: [0, 1]}\n" + PointLines(8), "t.yaml");
  ASSERT_FALSE(task.has_value());
  ASSERT_EQ(task.error().size(), 1u) << ToString(task.error());
  EXPECT_EQ(task.error()[0].key, "points");
  EXPECT_EQ(task.error()[0].line, 4);
  EXPECT_NE(task.error()[0].message.find("8 points with pivot A is more than the exact problem "
                                         "with fixed_pivots {A} takes 7 points; add fit: "
                                         "least_squares"),
            std::string::npos)
      << task.error()[0].message;

  // An unknown method, and fit on an exact task.
  task = ParseFourBarTask("mechanism: fourbar\nfit: ransac\n" + PointLines(10), "t.yaml");
  ASSERT_FALSE(task.has_value());
  ASSERT_EQ(task.error().size(), 1u) << ToString(task.error());
  EXPECT_EQ(task.error()[0].key, "fit");
  EXPECT_EQ(task.error()[0].line, 2);
  EXPECT_EQ(task.error()[0].column, 6);
  EXPECT_NE(task.error()[0].message.find("expected least_squares"), std::string::npos);
  task = ParseFourBarTask(std::string(kNinePoints) + "fit: least_squares\n", "t.yaml");
  ASSERT_FALSE(task.has_value());
  ASSERT_EQ(task.error().size(), 1u) << ToString(task.error());
  EXPECT_EQ(task.error()[0].key, "fit");
  EXPECT_EQ(task.error()[0].line, 13);
  EXPECT_NE(task.error()[0].message.find("fit needs more points than the exact problem without "
                                         "fixed_pivots takes 9 points"),
            std::string::npos)
      << task.error()[0].message;

  // A subset of the wrong size with a duplicate, an index out of range and a non-integer.
  task = ParseFourBarTask(
      "mechanism: fourbar\nfit: least_squares\nexact_subset: [0, 1, 1, 12, 2.5, 3, 4, 5]\n" +
          PointLines(12),
      "t.yaml");
  ASSERT_FALSE(task.has_value());
  const ErrorList& errors = task.error();
  ASSERT_EQ(errors.size(), 4u) << ToString(errors);
  EXPECT_EQ(errors[0].key, "exact_subset");
  EXPECT_EQ(errors[0].line, 3);
  EXPECT_EQ(errors[0].column, 15);
  EXPECT_NE(errors[0].message.find("expected 9 indices"), std::string::npos);
  EXPECT_NE(errors[0].message.find("got 8"), std::string::npos);
  EXPECT_EQ(errors[1].key, "exact_subset[2]");
  EXPECT_EQ(errors[1].column, 22);
  EXPECT_NE(errors[1].message.find("duplicate of exact_subset[1]"), std::string::npos);
  EXPECT_EQ(errors[2].key, "exact_subset[3]");
  EXPECT_NE(errors[2].message.find("out of range: the task has 12 points, 0..11"),
            std::string::npos);
  EXPECT_EQ(errors[3].key, "exact_subset[4]");
  EXPECT_NE(errors[3].message.find("expected a point index"), std::string::npos);

  // A subset without fit.
  task = ParseFourBarTask(std::string(kNinePoints) + "exact_subset: [0, 1, 2, 3, 4, 5, 6, 7, 8]\n",
                          "t.yaml");
  ASSERT_FALSE(task.has_value());
  ASSERT_EQ(task.error().size(), 1u) << ToString(task.error());
  EXPECT_EQ(task.error()[0].key, "exact_subset");
  EXPECT_NE(task.error()[0].message.find("needs fit: least_squares"), std::string::npos);
}

TEST(FourBarTask, ReadsDesignFilters) {
  std::string text = kNinePoints;
  text +=
      "filters:\n"
      "  ground_pivot_region: {x: [-50, 50], y: [-10, 10.5]}\n"
      "  link_length: [0.5, 80]\n"
      "  grashof: [crank_rocker, double_crank]\n"
      "  min_transmission_deg: 30\n"
      "  defect_free: true\n";
  Expected<FourBarTask> task = ParseFourBarTask(text, "t.yaml");
  ASSERT_TRUE(task.has_value()) << ToString(task.error());
  const FourBarFilters& filters = task->filters;
  ASSERT_TRUE(filters.pivot_x && filters.pivot_y && filters.link_length);
  EXPECT_EQ(filters.pivot_x->min, -50);
  EXPECT_EQ(filters.pivot_x->max, 50);
  EXPECT_EQ(filters.pivot_y->max, 10.5);
  EXPECT_EQ(filters.link_length->min, 0.5);
  EXPECT_TRUE(filters.link_length->Contains(80));
  EXPECT_FALSE(filters.link_length->Contains(80.1));
  EXPECT_EQ(filters.grashof, (std::vector<std::string>{"crank_rocker", "double_crank"}));
  EXPECT_EQ(filters.min_transmission_deg, 30);
  EXPECT_TRUE(filters.defect_free);
  EXPECT_FALSE(filters.empty());

  // Without the key nothing is filtered; a region may limit one axis only.
  Expected<FourBarTask> plain = ParseFourBarTask(kNinePoints, "t.yaml");
  ASSERT_TRUE(plain.has_value());
  EXPECT_TRUE(plain->filters.empty());
  Expected<FourBarTask> one_axis = ParseFourBarTask(
      std::string(kNinePoints) + "filters: {ground_pivot_region: {y: [0, 1]}}\n", "t.yaml");
  ASSERT_TRUE(one_axis.has_value()) << ToString(one_axis.error());
  EXPECT_FALSE(one_axis->filters.pivot_x.has_value());
  EXPECT_TRUE(one_axis->filters.pivot_y.has_value());
}

TEST(FourBarTask, ReportsBadFilterValuesWithTheirPositions) {
  std::string text = kNinePoints;  // 12 lines
  text +=
      "filters:\n"
      "  ground_pivot_region: {x: [5, -5], z: [0, 1]}\n"
      "  link_length: [-1, 3]\n"
      "  grashof: [crank_rocker, crank_slider, crank_rocker]\n"
      "  min_transmission_deg: 120\n"
      "  defect_free: maybe\n"
      "  colour: red\n";
  Expected<FourBarTask> task = ParseFourBarTask(text, "t.yaml");
  ASSERT_FALSE(task.has_value());
  const ErrorList& errors = task.error();
  ASSERT_EQ(errors.size(), 8u) << ToString(errors);
  EXPECT_EQ(errors[0].key, "filters.colour");
  EXPECT_EQ(errors[0].line, 19);
  EXPECT_EQ(errors[1].key, "filters.ground_pivot_region.z");
  EXPECT_EQ(errors[1].line, 14);
  EXPECT_EQ(errors[2].key, "filters.ground_pivot_region.x");
  EXPECT_NE(errors[2].message.find("min must not exceed max"), std::string::npos);
  EXPECT_EQ(errors[2].column, 28);
  EXPECT_EQ(errors[3].key, "filters.link_length[0]");
  EXPECT_EQ(errors[3].line, 15);
  EXPECT_EQ(errors[3].column, 17);
  EXPECT_EQ(errors[4].key, "filters.grashof[1]");
  EXPECT_NE(errors[4].message.find("double_rocker"), std::string::npos);
  EXPECT_EQ(errors[5].key, "filters.grashof[2]");
  EXPECT_NE(errors[5].message.find("twice"), std::string::npos);
  EXPECT_EQ(errors[6].key, "filters.min_transmission_deg");
  EXPECT_EQ(errors[6].line, 17);
  EXPECT_EQ(errors[7].key, "filters.defect_free");
  EXPECT_EQ(errors[7].line, 18);
  EXPECT_EQ(errors[7].column, 16);
}

const char* kSixPoses =
    "mechanism: watt1\n"
    "units: mm\n"
    "poses:\n"
    "  - {x: 0.0, y: 0.0, theta: 0}\n"
    "  - {x: 12.5, y: 3.0, theta: 15}\n"
    "  - {x: 20, y: 8, theta: 30}\n"
    "  - {x: 24, y: 15, theta: 50}\n"
    "  - {x: 22, y: 22, theta: 70}\n"
    "  - {x: 15, y: 27, theta: 90}\n"
    "fixed_pivots:\n"
    "  A: [-40.0, -10.0]\n"
    "  B: [35.0, -12.0]\n";

TEST(Watt1Task, ReadsSixPosesInDegrees) {
  Expected<Watt1Task> task = ParseWatt1Task(kSixPoses, "w.yaml");
  ASSERT_TRUE(task.has_value()) << ToString(task.error());
  ASSERT_EQ(task->poses.size(), 6u);
  EXPECT_EQ(task->units, "mm");
  EXPECT_EQ(task->poses[1].position, Eigen::Vector2d(12.5, 3.0));
  EXPECT_NEAR(task->poses[1].angle, 15.0 * 3.14159265358979323846 / 180.0, 1e-15);
  EXPECT_EQ(*task->pivot_b, Eigen::Vector2d(35.0, -12.0));

  std::string radians = kSixPoses;
  radians.replace(radians.find("units: mm"), 9, "angles: rad");
  Expected<Watt1Task> rad = ParseWatt1Task(radians, "w.yaml");
  ASSERT_TRUE(rad.has_value()) << ToString(rad.error());
  EXPECT_DOUBLE_EQ(rad->poses[1].angle, 15.0);
}

TEST(Watt1Task, ReportsEveryProblemWithItsPosition) {
  const char* text =
      "mechanism: fourbar\n"
      "angles: grad\n"
      "poses:\n"
      "  - {x: 0, y: 0, theta: 0}\n"
      "  - {x: 1, y: q, theta: 5}\n"
      "  - {x: 0, y: 0, theta: 360}\n"
      "  - {x: 2, theta: 5, phi: 1}\n";
  Expected<Watt1Task> task = ParseWatt1Task(text, "w.yaml");
  ASSERT_FALSE(task.has_value());
  const ErrorList& errors = task.error();
  ASSERT_EQ(errors.size(), 6u) << ToString(errors);
  EXPECT_EQ(errors[0].key, "mechanism");
  EXPECT_EQ(errors[1].key, "angles");
  EXPECT_EQ(errors[1].line, 2);
  EXPECT_EQ(errors[2].key, "poses[1].y");
  EXPECT_EQ(errors[2].line, 5);
  EXPECT_EQ(errors[2].column, 15);
  EXPECT_EQ(errors[3].key, "poses[2]");  // the same pose as poses[0], turned by 360°
  EXPECT_NE(errors[3].message.find("duplicate of poses[0]"), std::string::npos);
  EXPECT_EQ(errors[4].key, "poses[3].phi");
  EXPECT_EQ(errors[5].key, "poses[3].y");
  EXPECT_NE(errors[5].message.find("missing"), std::string::npos);
}

TEST(Watt1Task, NamesTheValidPoseAndPivotCombinations) {
  std::string text = kSixPoses;
  text.replace(text.find("  B: [35.0, -12.0]\n"), 19, "");
  Expected<Watt1Task> task = ParseWatt1Task(text, "w.yaml");
  ASSERT_FALSE(task.has_value());
  ASSERT_EQ(task.error().size(), 1u) << ToString(task.error());
  EXPECT_EQ(task.error()[0].key, "poses");
  EXPECT_NE(task.error()[0].message.find("6 poses with pivot A is not an exact problem"),
            std::string::npos);
  EXPECT_NE(task.error()[0].message.find("7 poses with fixed_pivots {A}"), std::string::npos);
}

// Hostile or careless task files: each refused with a message that names the cause.
bool HasErrorWith(const ErrorList& errors, const std::string& key, const std::string& text) {
  for (const Error& e : errors) {
    if (e.key == key && e.message.find(text) != std::string::npos) return true;
  }
  return false;
}

TEST(TaskFileLimits, RefusesRepeatedKeysInsteadOfLettingOneWin) {
  const std::string twice_b = std::string(kSixPoses) + "  B: [1.0, 2.0]\n";
  Expected<Watt1Task> pivots = ParseWatt1Task(twice_b, "w.yaml");
  ASSERT_FALSE(pivots.has_value());
  EXPECT_TRUE(HasErrorWith(pivots.error(), "fixed_pivots.B", "duplicate key 'B'"))
      << ToString(pivots.error());

  const std::string twice_mechanism = std::string(kNinePoints) + "mechanism: fourbar\n";
  Expected<FourBarTask> top = ParseFourBarTask(twice_mechanism, "t.yaml");
  ASSERT_FALSE(top.has_value());
  EXPECT_TRUE(HasErrorWith(top.error(), "mechanism", "duplicate key 'mechanism'"))
      << ToString(top.error());

  std::string twice_theta = kSixPoses;
  twice_theta.replace(twice_theta.find("theta: 15}"), 10, "theta: 15, theta: 16}");
  Expected<Watt1Task> pose = ParseWatt1Task(twice_theta, "w.yaml");
  ASSERT_FALSE(pose.has_value());
  EXPECT_TRUE(HasErrorWith(pose.error(), "poses[1].theta", "duplicate key 'theta'"))
      << ToString(pose.error());
}

TEST(TaskFileLimits, RefusesHugeCoordinatesAndAngles) {
  std::string far = kNinePoints;
  far.replace(far.find("[1, 0.5]"), 8, "[1e308, 1e308]");
  Expected<FourBarTask> points = ParseFourBarTask(far, "t.yaml");
  ASSERT_FALSE(points.has_value());
  EXPECT_TRUE(HasErrorWith(points.error(), "points[1][0]", "magnitude above 1e+12"))
      << ToString(points.error());
  EXPECT_EQ(points.error()[0].line, 5);
  for (const Error& e : points.error()) EXPECT_EQ(e.message.find("duplicate"), std::string::npos);

  std::string spin = kSixPoses;
  spin.replace(spin.find("theta: 15"), 9, "theta: 1e300");
  Expected<Watt1Task> angle = ParseWatt1Task(spin, "w.yaml");
  ASSERT_FALSE(angle.has_value());
  EXPECT_TRUE(HasErrorWith(angle.error(), "poses[1].theta", "angle of magnitude above 1e+06"))
      << ToString(angle.error());

  std::string pivot = kSixPoses;
  pivot.replace(pivot.find("[35.0, -12.0]"), 13, "[2e12, 0]");
  Expected<Watt1Task> b = ParseWatt1Task(pivot, "w.yaml");
  ASSERT_FALSE(b.has_value());
  EXPECT_TRUE(HasErrorWith(b.error(), "fixed_pivots.B[0]", "magnitude above"))
      << ToString(b.error());

  std::string nan = kNinePoints;
  nan.replace(nan.find("[1, 0.5]"), 8, "[.nan, 0.5]");
  EXPECT_FALSE(ParseFourBarTask(nan, "t.yaml").has_value());
}

TEST(TaskFileLimits, RefusesCoincidentPivotsBeforeAnySolving) {
  std::string same = kSixPoses;
  same.replace(same.find("[35.0, -12.0]"), 13, "[-40.0, -10.0]");
  Expected<Watt1Task> watt = ParseWatt1Task(same, "w.yaml");
  ASSERT_FALSE(watt.has_value());
  EXPECT_TRUE(HasErrorWith(watt.error(), "fixed_pivots", "pivots A and B coincide"))
      << ToString(watt.error());

  std::string fourbar = "mechanism: fourbar\nfixed_pivots: {A: [1, 2], B: [1, 2]}\npoints:\n";
  for (int i = 0; i < 5; ++i) {
    fourbar += "  - [" + std::to_string(i) + ", " + std::to_string(i * i) + "]\n";
  }
  Expected<FourBarTask> task = ParseFourBarTask(fourbar, "t.yaml");
  ASSERT_FALSE(task.has_value());
  EXPECT_TRUE(HasErrorWith(task.error(), "fixed_pivots", "pivots A and B coincide"))
      << ToString(task.error());
}

TEST(TaskFileLimits, RefusesDeepNestingAndTooManyPoints) {
  const std::string deep =
      "mechanism: fourbar\npoints: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  Expected<FourBarTask> nested = ParseFourBarTask(deep, "t.yaml");
  ASSERT_FALSE(nested.has_value());
  EXPECT_NE(nested.error()[0].message.find("nested too deep"), std::string::npos)
      << ToString(nested.error());

  std::string many = "mechanism: fourbar\nfit: least_squares\npoints:\n";
  for (int i = 0; i < 10000; ++i) {
    many += "  - [" + std::to_string(i) + ", " + std::to_string(i % 7) + "]\n";
  }
  Expected<FourBarTask> fit = ParseFourBarTask(many, "t.yaml");
  ASSERT_FALSE(fit.has_value());
  EXPECT_TRUE(HasErrorWith(fit.error(), "points", "10000 points; the limit is 1000"))
      << ToString(fit.error());
}

}  // namespace
}  // namespace synth

namespace synth {
namespace {

TEST(Watt1Task, ReadsFiltersWithTheirLinesAndRefusesMalformedOnes) {
  const std::string text = std::string(kSixPoses) +
                           "filters:\n"
                           "  - longest_link < 200\n"
                           "  - grashof_ACDB = crank_rocker\n";
  Expected<Watt1Task> task = ParseWatt1Task(text, "w.yaml");
  ASSERT_TRUE(task.has_value()) << ToString(task.error());
  ASSERT_EQ(task->filters.size(), 2u);
  EXPECT_EQ(task->filters[0].expression, "longest_link < 200");
  EXPECT_EQ(task->filters[0].line, 14);
  EXPECT_EQ(task->filters[1].line, 15);
  const std::string bad = std::string(kSixPoses) + "filters:\n  - longest_link\n";
  Expected<Watt1Task> refused = ParseWatt1Task(bad, "w.yaml");
  ASSERT_FALSE(refused.has_value());
  EXPECT_EQ(ToString(refused.error()).rfind("w.yaml:14:5: filters[0]: expected COLUMN OP VALUE", 0),
            0u)
      << ToString(refused.error());
}

}  // namespace
}  // namespace synth
