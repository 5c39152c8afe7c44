#include "src/solver/expression.h"

#include <gtest/gtest.h>

#include <vector>

namespace synth {
namespace {

const std::vector<std::string> kVars = {"x", "y"};
const std::vector<std::string> kParams = {"a", "b"};

Complex Eval(std::string_view text, Complex x, Complex y, Complex a, Complex b) {
  ExpressionPool pool;
  auto e = ParseExpression(text, kVars, kParams, pool);
  EXPECT_TRUE(e.has_value()) << (e ? "" : e.error().message);
  const std::vector<Complex> vars = {x, y};
  const std::vector<Complex> params = {a, b};
  return pool.Evaluate(*e, vars, params);
}

TEST(ParseExpression, FollowsOperatorPrecedence) {
  const Complex x(0.3, -0.2), y(1.1, 0.4), a(-0.7, 0.5), b(2.0, 0.0);
  EXPECT_NEAR(std::abs(Eval("x^2 + a*y - 1", x, y, a, b) - (x * x + a * y - 1.0)), 0, 1e-15);
  EXPECT_NEAR(std::abs(Eval("-x^2", x, y, a, b) + x * x), 0, 1e-15);
  EXPECT_NEAR(std::abs(Eval("(x - y)/(a + b)*2", x, y, a, b) - (x - y) / (a + b) * 2.0), 0, 1e-15);
  EXPECT_NEAR(std::abs(Eval("y^2 - b*x + 2*I", x, y, a, b) - (y * y - b * x + 2.0 * kI)), 0,
              1e-15);
  EXPECT_NEAR(std::abs(Eval("x**3 - 2.5e-1*y", x, y, a, b) - (x * x * x - 0.25 * y)), 0, 1e-15);
  EXPECT_NEAR(std::abs(Eval("1 - 2 - 3", x, y, a, b) - Complex(-4.0)), 0, 1e-15);
}

TEST(ParseExpression, ReportsThePositionOfAnError) {
  ExpressionPool pool;
  auto unknown = ParseExpression("x^2 + z*y", kVars, kParams, pool);
  ASSERT_FALSE(unknown.has_value());
  EXPECT_EQ(unknown.error().position, 6u);
  EXPECT_NE(unknown.error().message.find("'z'"), std::string::npos);

  auto dangling = ParseExpression("x + ", kVars, kParams, pool);
  ASSERT_FALSE(dangling.has_value());
  EXPECT_EQ(dangling.error().position, 4u);

  auto unclosed = ParseExpression("(x + y", kVars, kParams, pool);
  ASSERT_FALSE(unclosed.has_value());
  EXPECT_EQ(unclosed.error().position, 0u);

  auto implicit = ParseExpression("2x", kVars, kParams, pool);
  ASSERT_FALSE(implicit.has_value());
  EXPECT_EQ(implicit.error().position, 1u);

  auto fractional = ParseExpression("x^1.5", kVars, kParams, pool);
  ASSERT_FALSE(fractional.has_value());
  EXPECT_EQ(fractional.error().position, 2u);

  auto junk = ParseExpression("x $ y", kVars, kParams, pool);
  ASSERT_FALSE(junk.has_value());
  EXPECT_EQ(junk.error().position, 2u);
  EXPECT_FALSE(ParseExpression("", kVars, kParams, pool).has_value());
}

TEST(ExpressionPool, SharesCommonSubexpressions) {
  ExpressionPool pool;
  auto e1 = ParseExpression("x*y + a", kVars, kParams, pool);
  const int size = pool.size();
  auto e2 = ParseExpression("y*x + a", kVars, kParams, pool);
  EXPECT_EQ(*e1, *e2);
  EXPECT_EQ(pool.size(), size);
}

TEST(ExpressionPool, DifferentiatesSymbolically) {
  ExpressionPool pool;
  auto e = ParseExpression("x^3*y - a*x/(y + b) + 4", kVars, kParams, pool);
  const ExprId dx = pool.DifferentiateByVariable(*e, 0);
  const ExprId db = pool.DifferentiateByParameter(*e, 1);
  const std::vector<Complex> v = {Complex(0.3, 0.1), Complex(-0.4, 0.9)};
  const std::vector<Complex> p = {Complex(1.2, -0.3), Complex(0.5, 0.5)};
  const Complex x = v[0], y = v[1], a = p[0], b = p[1];
  EXPECT_NEAR(std::abs(pool.Evaluate(dx, v, p) - (3.0 * x * x * y - a / (y + b))), 0, 1e-14);
  EXPECT_NEAR(std::abs(pool.Evaluate(db, v, p) - (a * x / ((y + b) * (y + b)))), 0, 1e-14);
}

TEST(ExpressionPool, ComputesDegrees) {
  ExpressionPool pool;
  auto e = ParseExpression("x^2*y*a + b*a - 3", kVars, kParams, pool);
  EXPECT_EQ(pool.DegreeInVariables(*e), 3);
  EXPECT_EQ(pool.DegreeInParameters(*e), 2);
  auto r = ParseExpression("x/y", kVars, kParams, pool);
  EXPECT_EQ(pool.DegreeInVariables(*r), -1);
  auto q = ParseExpression("x/a", kVars, kParams, pool);
  EXPECT_EQ(pool.DegreeInVariables(*q), 1);
}

TEST(ExpressionPool, SubstitutesAndPrintsParseableText) {
  ExpressionPool pool;
  auto e = ParseExpression("x^2 + a*y - (0.5 - 2*I)", kVars, kParams, pool);
  const std::vector<ExprId> swap = {pool.Variable(1), pool.Variable(0)};
  const ExprId swapped = pool.Substitute(*e, swap, {});
  const std::vector<Complex> v = {Complex(0.3, 0.1), Complex(-0.4, 0.9)};
  const std::vector<Complex> w = {v[1], v[0]};
  const std::vector<Complex> p = {Complex(1.2, -0.3), Complex(0.5, 0.5)};
  EXPECT_NEAR(std::abs(pool.Evaluate(swapped, v, p) - pool.Evaluate(*e, w, p)), 0, 1e-15);

  const std::string text = pool.ToString(*e, kVars, kParams);
  ExpressionPool other;
  auto reparsed = ParseExpression(text, kVars, kParams, other);
  ASSERT_TRUE(reparsed.has_value()) << text;
  EXPECT_EQ(other.Evaluate(*reparsed, v, p), pool.Evaluate(*e, v, p));
}

}  // namespace
}  // namespace synth
