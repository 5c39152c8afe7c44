#include "src/solver/certify.h"

#include "src/core/random.h"
#include "src/solver/ball.h"
#include "src/solver/interval.h"
#include "src/solver/interval_matrix.h"
#include "src/solver/monodromy.h"
#include "src/solver/start_pair.h"
#include "src/solver/test_systems.h"

#include <gtest/gtest.h>
#include <qd/qd_real.h>

#include <bit>
#include <cmath>
#include <complex>
#include <cstdint>
#include <limits>
#include <random>

namespace synth {
namespace {

using LongComplex = std::complex<long double>;

// A double m·2^e with m uniform in ±[1, 2) and e uniform in [−max_exponent, max_exponent].
double RandomDouble(RandomStream& rng, int max_exponent) {
  const double mantissa = 1.0 + rng.Uniform();
  const int exponent =
      static_cast<int>(std::floor(rng.Uniform() * (2 * max_exponent + 1))) - max_exponent;
  const double v = std::ldexp(mantissa, exponent);
  return rng.Uniform() < 0.5 ? -v : v;
}

bool ContainsLong(const Interval& a, long double v) {
  return static_cast<long double>(a.lo()) <= v && v <= static_cast<long double>(a.hi());
}

bool ContainsLong(const ComplexInterval& a, LongComplex v) {
  return ContainsLong(a.real(), v.real()) && ContainsLong(a.imag(), v.imag());
}

// A random interval around a random double, with relative width up to 2^-20.
Interval RandomInterval(RandomStream& rng) {
  const double c = RandomDouble(rng, 20);
  return Interval::Around(c, std::abs(c) * std::ldexp(rng.Uniform(), -20));
}

double PointIn(const Interval& a, double t) {
  return std::clamp(a.lo() + t * (a.hi() - a.lo()), a.lo(), a.hi());
}

TEST(Interval, PointProductsEncloseTheExactProduct) {
  RandomStream rng(11, 1);
  for (int trial = 0; trial < 100000; ++trial) {
    const double a = RandomDouble(rng, 60);
    const double b = RandomDouble(rng, 60);
    const Interval product = Interval(a) * Interval(b);
    const double p = a * b;
    ASSERT_TRUE(product.Contains(p));
    // a·b = p + e exactly (error-free transformation); lo − p and hi − p are exact too.
    const double e = std::fma(a, b, -p);
    ASSERT_LE(product.lo() - p, e) << a << " * " << b;
    ASSERT_GE(product.hi() - p, e) << a << " * " << b;
    ASSERT_TRUE(ContainsLong(product, static_cast<long double>(a) * b));
    ASSERT_LT(product.lo(), product.hi());  // outward: never collapsed to the rounded value
  }
}

TEST(Interval, PointQuotientsSumsAndDifferencesEncloseTheExactResult) {
  RandomStream rng(12, 1);
  for (int trial = 0; trial < 100000; ++trial) {
    const double a = RandomDouble(rng, 60);
    const double b = RandomDouble(rng, 60);
    const Interval quotient = Interval(a) / Interval(b);
    ASSERT_TRUE(quotient.Contains(a / b));
    ASSERT_TRUE(ContainsLong(quotient, static_cast<long double>(a) / b)) << a << " / " << b;
    // The remainder a − q·b is exact; its sign says on which side of q the exact quotient is.
    const double q = a / b;
    const double r = std::fma(-q, b, a);
    if (r != 0 && (r > 0) == (b > 0)) {
      ASSERT_LT(q, quotient.hi());
    } else if (r != 0) {
      ASSERT_GT(q, quotient.lo());
    }

    const double c = RandomDouble(rng, 4);
    const double d = RandomDouble(rng, 4);
    const Interval sum = Interval(c) + Interval(d);
    const Interval difference = Interval(c) - Interval(d);
    ASSERT_TRUE(ContainsLong(sum, static_cast<long double>(c) + d));  // exact in long double
    ASSERT_TRUE(ContainsLong(difference, static_cast<long double>(c) - d));
  }
}

TEST(Interval, ProductsAndQuotientsOfIntervalsEncloseEverySampledResult) {
  RandomStream rng(13, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const Interval a = RandomInterval(rng);
    const Interval b = RandomInterval(rng);
    const Interval product = a * b;
    const Interval quotient = a / b;
    for (int sample = 0; sample < 4; ++sample) {
      const long double s = PointIn(a, rng.Uniform());
      const long double t = PointIn(b, rng.Uniform());
      ASSERT_TRUE(ContainsLong(product, s * t));
      ASSERT_TRUE(ContainsLong(quotient, s / t));
    }
    ASSERT_TRUE(ContainsLong(product, static_cast<long double>(a.lo()) * b.hi()));
  }
}

// The inline one-ulp steps are std::nextafter towards ±∞, bit for bit, on every kind of
// double: zeros, subnormals, the largest finite, infinities, powers of two and random values.
TEST(Interval, RoundUpAndDownAreNextafterTowardsInfinity) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {0.0,
                                -0.0,
                                std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(),
                                -std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(),
                                kInf,
                                -kInf,
                                1.0,
                                -1.0,
                                0.5,
                                -2.0,
                                1e-310,
                                -1e-310};
  std::mt19937_64 engine(7);
  std::uniform_real_distribution<double> exponent(-300, 300), sign(-1, 1);
  for (int i = 0; i < 2000; ++i)
    values.push_back(std::copysign(std::pow(10.0, exponent(engine)), sign(engine)));
  for (double v : values) {
    const double up = RoundUp(v), down = RoundDown(v);
    EXPECT_EQ(std::bit_cast<std::uint64_t>(up),
              std::bit_cast<std::uint64_t>(std::nextafter(v, kInf)))
        << v;
    EXPECT_EQ(std::bit_cast<std::uint64_t>(down),
              std::bit_cast<std::uint64_t>(std::nextafter(v, -kInf)))
        << v;
  }
  EXPECT_TRUE(std::isnan(RoundUp(std::nan(""))));
  EXPECT_TRUE(std::isnan(RoundDown(std::nan(""))));
}

TEST(Interval, RoundsEveryComputedBoundOutward) {
  const Interval tenth_plus_fifth = Interval(0.1) + Interval(0.2);
  EXPECT_LT(tenth_plus_fifth.lo(), 0.1 + 0.2);
  EXPECT_GT(tenth_plus_fifth.hi(), 0.1 + 0.2);
  // Tight: one ulp either side of the rounded sum.
  EXPECT_EQ(tenth_plus_fifth.lo(), std::nextafter(0.1 + 0.2, 0.0));
  EXPECT_EQ(tenth_plus_fifth.hi(), std::nextafter(0.1 + 0.2, 1.0));
  const Interval third = Interval(1.0) / Interval(3.0);
  EXPECT_LT(static_cast<long double>(third.lo()) * 3.0L, 1.0L);
  EXPECT_GT(static_cast<long double>(third.hi()) * 3.0L, 1.0L);
  // Tight: two ulps around the rounded quotient.
  EXPECT_EQ(third.lo(), std::nextafter(1.0 / 3.0, 0.0));
  EXPECT_EQ(third.hi(), std::nextafter(1.0 / 3.0, 1.0));
  // Underflow: the exact product 1e-400 > 0 is not lost.
  const Interval tiny = Interval(1e-200) * Interval(1e-200);
  EXPECT_LT(tiny.lo(), 0.0);
  EXPECT_GT(tiny.hi(), 0.0);
  // Overflow: the upper bound becomes +∞, the lower bound the largest double.
  const Interval huge = Interval(1e200) * Interval(1e200);
  EXPECT_EQ(huge.lo(), std::numeric_limits<double>::max());
  EXPECT_EQ(huge.hi(), std::numeric_limits<double>::infinity());
  // Around() rounds outward too.
  const Interval around = Interval::Around(1.0, 1e-17);
  EXPECT_LT(around.lo(), 1.0);
  EXPECT_GT(around.hi(), 1.0);
  // Squares of intervals containing 0 start at 0.
  const Interval square = Sqr(Interval::FromBounds(-1.0, 2.0));
  EXPECT_EQ(square.lo(), 0.0);
  EXPECT_GE(square.hi(), 4.0);
}

TEST(Interval, DivisionByAnIntervalContainingZeroIsUnboundedAndNeverNaN) {
  const Interval one_two = Interval::FromBounds(1.0, 2.0);
  EXPECT_TRUE((one_two / Interval::FromBounds(-1.0, 1.0)).IsEntire());
  EXPECT_TRUE((one_two / Interval::FromBounds(0.0, 1.0)).IsEntire());
  EXPECT_TRUE((one_two / Interval(0.0)).IsEntire());
  const Interval entire = Interval::Entire();
  const Interval results[] = {entire * Interval(0.0), entire - entire, entire + entire,
                              entire / entire,        entire * entire, entire / one_two,
                              Interval(std::nan("")), Sqr(entire)};
  for (const Interval& r : results) {
    EXPECT_FALSE(std::isnan(r.lo()));
    EXPECT_FALSE(std::isnan(r.hi()));
    EXPECT_LE(r.lo(), r.hi());
    EXPECT_FALSE(std::isnan(r.Midpoint()));
  }
  EXPECT_TRUE((entire * Interval(0.0)).Contains(0.0));
  EXPECT_TRUE((entire - entire).IsEntire());
  EXPECT_TRUE((entire / one_two).IsEntire());
  EXPECT_EQ(entire.Midpoint(), 0.0);

  const ComplexInterval z(Complex(1.0, 1.0));
  const ComplexInterval around_zero = ComplexInterval::Around(Complex(0.1, -0.2), 0.5);
  const ComplexInterval quotient = z / around_zero;
  EXPECT_TRUE(quotient.IsEntire());
  EXPECT_FALSE(quotient.IsBounded());
  const ComplexInterval after = quotient * ComplexInterval(Complex(2.0, 3.0)) - z;
  EXPECT_FALSE(std::isnan(after.real().lo()) || std::isnan(after.imag().hi()));
  EXPECT_TRUE(after.Contains(Complex(1e300, -1e300)));
  // A rectangle that avoids 0 divides to a bounded result even when one part contains 0.
  const ComplexInterval off_axis = ComplexInterval::Around(Complex(0.0, 2.0), 0.5);
  EXPECT_TRUE((z / off_axis).IsBounded());
}

TEST(ComplexInterval, ProductsAndQuotientsEncloseTheLongDoubleResults) {
  RandomStream rng(14, 1);
  auto random_rectangle = [&rng]() {
    return ComplexInterval(RandomInterval(rng), RandomInterval(rng));
  };
  for (int trial = 0; trial < 20000; ++trial) {
    const Complex a(RandomDouble(rng, 30), RandomDouble(rng, 30));
    const Complex b(RandomDouble(rng, 30), RandomDouble(rng, 30));
    const LongComplex la(a.real(), a.imag());
    const LongComplex lb(b.real(), b.imag());
    const ComplexInterval product = ComplexInterval(a) * ComplexInterval(b);
    const ComplexInterval quotient = ComplexInterval(a) / ComplexInterval(b);
    ASSERT_TRUE(product.Contains(a * b));
    ASSERT_TRUE(ContainsLong(product, la * lb));
    ASSERT_TRUE(quotient.Contains(a / b)) << a << " / " << b;
    ASSERT_TRUE(ContainsLong(quotient, la / lb)) << a << " / " << b;
    ASSERT_TRUE((ComplexInterval(a) + ComplexInterval(b)).Contains(a + b));
    ASSERT_TRUE((ComplexInterval(a) - ComplexInterval(b)).Contains(a - b));

    const ComplexInterval x = random_rectangle();
    const ComplexInterval y = random_rectangle();
    const ComplexInterval xy = x * y;
    const ComplexInterval x_over_y = x / y;
    for (int sample = 0; sample < 4; ++sample) {
      const LongComplex s(PointIn(x.real(), rng.Uniform()), PointIn(x.imag(), rng.Uniform()));
      const LongComplex t(PointIn(y.real(), rng.Uniform()), PointIn(y.imag(), rng.Uniform()));
      ASSERT_TRUE(ContainsLong(xy, s * t));
      ASSERT_TRUE(ContainsLong(x_over_y, s / t));
    }
  }
}

TEST(ComplexInterval, ScaleGivesTheBoundsOfTheProductWithAPointInterval) {
  RandomStream rng(15, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const Complex y(trial % 7 == 0 ? 0.0 : RandomDouble(rng, 30), RandomDouble(rng, 30));
    const ComplexInterval b(RandomInterval(rng),
                            trial % 5 == 0 ? Interval::Entire() : RandomInterval(rng));
    ASSERT_EQ(Scale(y, b), ComplexInterval(y) * b) << y;
  }
  EXPECT_TRUE(Scale(std::numeric_limits<double>::infinity(), Interval(1.0)).IsEntire());
}

TEST(ComplexInterval, HullIntersectionContainmentMidpointAndRadius) {
  const ComplexInterval a = ComplexInterval::Around(Complex(1.0, 2.0), 0.5);
  const ComplexInterval b = ComplexInterval::Around(Complex(1.4, 2.2), 0.5);
  const ComplexInterval c = ComplexInterval::Around(Complex(3.0, 2.0), 0.5);
  EXPECT_TRUE(a.Contains(Complex(1.25, 1.75)));
  EXPECT_FALSE(a.Contains(Complex(1.6, 2.0)));
  EXPECT_TRUE(Hull(a, c).Contains(a));
  EXPECT_TRUE(Hull(a, c).Contains(c));
  EXPECT_TRUE(Hull(a, c).Contains(Complex(2.0, 2.0)));
  EXPECT_FALSE(a.DisjointFrom(b));
  EXPECT_TRUE(a.DisjointFrom(c));
  EXPECT_FALSE(Intersect(a, c).has_value());
  const std::optional<ComplexInterval> ab = Intersect(a, b);
  ASSERT_TRUE(ab.has_value());
  EXPECT_TRUE(a.Contains(*ab));
  EXPECT_TRUE(b.Contains(*ab));
  EXPECT_TRUE(ab->Contains(Complex(1.2, 2.1)));
  EXPECT_TRUE(a.InteriorContains(ComplexInterval::Around(Complex(1.0, 2.0), 0.25)));
  EXPECT_FALSE(a.InteriorContains(a));
  EXPECT_NEAR(a.Midpoint().real(), 1.0, 1e-15);
  EXPECT_NEAR(a.Midpoint().imag(), 2.0, 1e-15);
  EXPECT_GE(a.Radius(), 0.5);
  EXPECT_TRUE(ComplexInterval::Around(a.Midpoint(), a.Radius()).Contains(a));
  const ComplexInterval point(Complex(0.1, -0.3));
  EXPECT_TRUE(point.Contains(Complex(0.1, -0.3)));
  EXPECT_EQ(point.Radius(), 0.0);
}

TEST(ComplexInterval, RunsTheCompiledTapeAndEnclosesThePointEvaluations) {
  const PolynomialSystem system = CyclicFamily(4);
  const Evaluator evaluator(system);
  const int n = evaluator.num_variables();
  RandomStream rng(15, 1);
  const VectorXc x = rng.ComplexNormalVector(n);
  const VectorXc p = rng.ComplexNormalVector(evaluator.num_parameters());
  std::vector<ComplexInterval> registers(
      static_cast<std::size_t>(evaluator.jacobian_register_count()));
  evaluator.InitializeJacobianRegisters<ComplexInterval>(registers);
  std::vector<ComplexInterval> box(static_cast<std::size_t>(n)), pi;
  for (int j = 0; j < p.size(); ++j) pi.emplace_back(p[j]);
  for (int i = 0; i < n; ++i)
    box[static_cast<std::size_t>(i)] = ComplexInterval::Around(x[i], 1e-3);
  std::vector<ComplexInterval> f(static_cast<std::size_t>(n)),
      jacobian(static_cast<std::size_t>(n * n));
  evaluator.EvaluateWithJacobianGeneric(box.data(), pi.data(), f.data(), jacobian.data(),
                                        registers.data());
  EvaluatorWorkspace ws = evaluator.MakeWorkspace();
  VectorXc fy(n);
  MatrixXc jy(n, n);
  for (int sample = 0; sample < 50; ++sample) {
    VectorXc y = x;
    for (int i = 0; i < n; ++i) {
      y[i] += Complex(2e-3 * (rng.Uniform() - 0.5), 2e-3 * (rng.Uniform() - 0.5));
    }
    evaluator.EvaluateWithJacobian(y.data(), p.data(), fy.data(), jy.data(), ws);
    for (int i = 0; i < n; ++i) EXPECT_TRUE(f[static_cast<std::size_t>(i)].Contains(fy[i]));
    for (int k = 0; k < n * n; ++k) {
      EXPECT_TRUE(jacobian[static_cast<std::size_t>(k)].Contains(jy.data()[k]));
    }
  }
}

// Solved once and shared by the tests below (monodromy takes about a second).
const SolvedFamily& DenseQuadraticsSix() {
  static const SolvedFamily solved = SolveFamilyByMonodromy(DenseQuadraticFamily(6), 1);
  return solved;
}

void ExpectAllCertifiedAndDistinct(const SolvedFamily& solved, std::size_t expected_count) {
  ASSERT_EQ(solved.solutions.size(), expected_count);
  const Evaluator evaluator(solved.system);
  const CertifySummary summary =
      CertifySolutions(evaluator, solved.solutions, solved.parameters, CertifyOptions());
  EXPECT_EQ(summary.total, static_cast<int>(expected_count));
  EXPECT_EQ(summary.certified, static_cast<int>(expected_count)) << summary.BriefReport();
  EXPECT_TRUE(summary.boxes_disjoint) << summary.BriefReport();
  EXPECT_TRUE(summary.AllCertifiedDistinct());
  for (std::size_t s = 0; s < summary.certificates.size(); ++s) {
    const SolutionCertificate& c = summary.certificates[s];
    EXPECT_TRUE(c.certified) << "solution " << s << ": " << c.reason;
    if (!c.certified) continue;
    const double scale = 1 + solved.solutions[s].cwiseAbs().maxCoeff();
    EXPECT_LT(c.radius, 1e-10 * scale);
    EXPECT_LT(c.input_distance, 1e-8 * scale);
    EXPECT_LT(c.contraction, 1.0);
    const std::vector<ComplexInterval> box = CertificateBox(c);
    ASSERT_EQ(c.enclosure.size(), box.size());
    for (std::size_t i = 0; i < box.size(); ++i) EXPECT_TRUE(box[i].Contains(c.enclosure[i]));
  }
}

TEST(Certify, CertifiesAllSixtyFourSolutionsOfDenseQuadraticsSixWithDisjointBoxes) {
  ExpectAllCertifiedAndDistinct(DenseQuadraticsSix(), 64);
}

TEST(Certify, CertifiesAllSeventySolutionsOfCyclicFiveWithDisjointBoxes) {
  ExpectAllCertifiedAndDistinct(SolveFamilyByMonodromy(CyclicFamily(5), 2), 70);
}

TEST(Certify, ThreeThreadsGiveTheCertificatesOfOne) {
  const SolvedFamily& solved = DenseQuadraticsSix();
  const Evaluator evaluator(solved.system);
  std::vector<VectorXc> points = solved.solutions;
  points.push_back(points[5]);  // listed twice: the overlap must be found by both
  points[9][0] += 1e-3;         // not a solution: refused by both
  CertifyOptions serial;
  CertifyOptions threaded;
  threaded.threads = 3;
  const CertifySummary one = CertifySolutions(evaluator, points, solved.parameters, serial);
  const CertifySummary three = CertifySolutions(evaluator, points, solved.parameters, threaded);
  EXPECT_EQ(one.certified, 64);
  EXPECT_EQ(three.certified, one.certified);
  EXPECT_FALSE(three.boxes_disjoint);
  EXPECT_EQ(three.overlapping, one.overlapping);
  ASSERT_EQ(three.certificates.size(), one.certificates.size());
  for (std::size_t s = 0; s < one.certificates.size(); ++s) {
    EXPECT_EQ(three.certificates[s].certified, one.certificates[s].certified) << s;
    EXPECT_EQ(three.certificates[s].center, one.certificates[s].center) << s;
    EXPECT_EQ(three.certificates[s].radius, one.certificates[s].radius) << s;
  }
}

// The solution of smallest ∞-norm, so that 1e-3 is large relative to it.
std::size_t SmallestSolution(const SolvedFamily& solved) {
  std::size_t best = 0;
  for (std::size_t s = 1; s < solved.solutions.size(); ++s) {
    if (solved.solutions[s].cwiseAbs().maxCoeff() < solved.solutions[best].cwiseAbs().maxCoeff()) {
      best = s;
    }
  }
  return best;
}

TEST(Certify, DoesNotCertifyASolutionPerturbedByOneThousandth) {
  const SolvedFamily& solved = DenseQuadraticsSix();
  ASSERT_FALSE(solved.solutions.empty());
  const Evaluator evaluator(solved.system);
  const VectorXc& exact = solved.solutions[SmallestSolution(solved)];
  ASSERT_LT(exact.cwiseAbs().maxCoeff(), 100.0);
  VectorXc perturbed = exact;
  perturbed[2] += 1e-3;

  const SolutionCertificate original =
      CertifySolution(evaluator, exact, solved.parameters, CertifyOptions());
  EXPECT_TRUE(original.certified) << original.reason;

  // With Newton refinement: the zero found is 1e-3 away from the input.
  const SolutionCertificate refined =
      CertifySolution(evaluator, perturbed, solved.parameters, CertifyOptions());
  EXPECT_FALSE(refined.certified);
  EXPECT_NEAR(refined.input_distance, 1e-3, 1e-6);
  EXPECT_NE(refined.reason.find("not an accurate solution"), std::string::npos) << refined.reason;

  // Without refinement: the box around the input would have to be ~1e-2 wide.
  CertifyOptions no_newton;
  no_newton.newton_steps = 0;
  const SolutionCertificate raw =
      CertifySolution(evaluator, perturbed, solved.parameters, no_newton);
  EXPECT_FALSE(raw.certified);
  EXPECT_NE(raw.reason.find("wider than the error bound"), std::string::npos) << raw.reason;
}

TEST(Certify, ALooseErrorBoundCertifiesABoxAroundThePerturbedPointThatHoldsTheZero) {
  const SolvedFamily& solved = DenseQuadraticsSix();
  ASSERT_FALSE(solved.solutions.empty());
  const Evaluator evaluator(solved.system);
  const VectorXc& exact = solved.solutions[SmallestSolution(solved)];
  VectorXc perturbed = exact;
  perturbed[2] += 1e-5;
  CertifyOptions options;
  options.newton_steps = 0;
  options.max_relative_error = 1e-2;
  const SolutionCertificate c = CertifySolution(evaluator, perturbed, solved.parameters, options);
  ASSERT_TRUE(c.certified) << c.reason;
  EXPECT_EQ(c.center, perturbed);
  EXPECT_GT(c.radius, 1e-5);
  const std::vector<ComplexInterval> box = CertificateBox(c);
  for (int i = 0; i < exact.size(); ++i) {
    EXPECT_TRUE(box[static_cast<std::size_t>(i)].Contains(exact[i]));
    EXPECT_TRUE(c.enclosure[static_cast<std::size_t>(i)].Contains(exact[i])) << i;
  }
}

TEST(Certify, OneSolutionListedTwiceGivesOverlappingBoxes) {
  const SolvedFamily& solved = DenseQuadraticsSix();
  ASSERT_EQ(solved.solutions.size(), 64u);
  std::vector<VectorXc> listed = solved.solutions;
  VectorXc copy = listed[5];
  copy[0] += Complex(1e-13, -1e-13);  // the same zero, approximated a little differently
  listed.push_back(copy);
  const Evaluator evaluator(solved.system);
  const CertifySummary summary =
      CertifySolutions(evaluator, listed, solved.parameters, CertifyOptions());
  EXPECT_EQ(summary.certified, 65);
  EXPECT_FALSE(summary.boxes_disjoint);
  ASSERT_EQ(summary.overlapping.size(), 1u);
  EXPECT_EQ(summary.overlapping[0], std::make_pair(5, 64));
  EXPECT_FALSE(summary.AllCertifiedDistinct());
}

PolynomialSystem OneVariable(const char* equation) {
  PolynomialSystem system;
  system.variables = {"x"};
  system.equations = {
      *ParseExpression(equation, system.variables, system.parameters, *system.pool)};
  return system;
}

TEST(Certify, CertifiesTheBoxAroundTheSquareRootOfTwo) {
  const Evaluator evaluator(OneVariable("x^2 - 2"));
  const VectorXc no_parameters(0);
  const long double sqrt2 = std::sqrt(2.0L);
  for (int newton_steps : {3, 0}) {
    CertifyOptions options;
    options.newton_steps = newton_steps;
    const SolutionCertificate c =
        CertifySolution(evaluator, VectorXc::Constant(1, 1.41421356), no_parameters, options);
    ASSERT_TRUE(c.certified) << c.reason;
    const ComplexInterval box = CertificateBox(c)[0];
    EXPECT_TRUE(ContainsLong(box, LongComplex(sqrt2, 0.0L)));
    EXPECT_TRUE(ContainsLong(c.enclosure[0], LongComplex(sqrt2, 0.0L)));
    EXPECT_FALSE(box.Contains(Complex(-std::sqrt(2.0), 0.0)));
    EXPECT_LE(c.radius, 1e-6);
    if (newton_steps == 0) {
      EXPECT_EQ(c.center[0], Complex(1.41421356));
      EXPECT_GT(c.radius, static_cast<double>(sqrt2 - 1.41421356L));
    } else {
      EXPECT_LT(c.radius, 1e-13);
    }
  }
  const SolutionCertificate negative =
      CertifySolution(evaluator, VectorXc::Constant(1, Complex(-1.41421356, 1e-9)), no_parameters,
                      CertifyOptions());
  ASSERT_TRUE(negative.certified) << negative.reason;
  EXPECT_TRUE(ContainsLong(CertificateBox(negative)[0], LongComplex(-sqrt2, 0.0L)));
}

TEST(Certify, DoesNotCertifyPointsFarFromAZeroOrSingularZeros) {
  const Evaluator square_root(OneVariable("x^2 - 2"));
  const VectorXc none(0);
  for (int newton_steps : {0, 3}) {
    CertifyOptions options;
    options.newton_steps = newton_steps;
    EXPECT_FALSE(CertifySolution(square_root, VectorXc::Constant(1, 5.0), none, options).certified);
    EXPECT_FALSE(CertifySolution(square_root, VectorXc::Constant(1, 0.0), none, options).certified);
  }
  // A double zero: the Jacobian vanishes there.
  const Evaluator double_root(OneVariable("x^2 - 2*x + 1"));
  const SolutionCertificate c =
      CertifySolution(double_root, VectorXc::Constant(1, 1.0), none, CertifyOptions());
  EXPECT_FALSE(c.certified);
  EXPECT_NE(c.reason.find("singular"), std::string::npos) << c.reason;
  // Wrong sizes are reported, not crashed on.
  EXPECT_FALSE(
      CertifySolution(square_root, VectorXc::Constant(2, 1.0), none, CertifyOptions()).certified);
}

TEST(Certify, NeverCertifiesABoxThatHoldsTwoZeros) {
  // From x = 0.1 the Newton step is ~10, so every box tried holds both ±sqrt(2): Krawczyk's
  // test must fail even though the error bound allows such boxes, in double and in
  // double-double.
  const Evaluator evaluator(OneVariable("x^2 - 2"));
  CertifyOptions options;
  options.newton_steps = 0;
  options.max_relative_error = 1e6;
  options.double_double_retry = false;
  const SolutionCertificate c =
      CertifySolution(evaluator, VectorXc::Constant(1, 0.1), VectorXc(0), options);
  EXPECT_FALSE(c.certified);
  EXPECT_TRUE(c.retried);  // the cube and then the per-coordinate box, every radius of each
  EXPECT_FALSE(c.double_double);
  EXPECT_EQ(c.attempts, options.max_attempts + options.retry_max_attempts);
  EXPECT_GE(c.contraction, 1.0);
  EXPECT_NE(c.reason.find("K(X) is not inside X"), std::string::npos) << c.reason;

  options.double_double_retry = true;
  const SolutionCertificate dd =
      CertifySolution(evaluator, VectorXc::Constant(1, 0.1), VectorXc(0), options);
  EXPECT_FALSE(dd.certified);
  EXPECT_TRUE(dd.double_double);
  EXPECT_GT(dd.attempts, c.attempts);
  EXPECT_GE(dd.contraction, 1.0);
  EXPECT_NE(dd.reason.find("double-double retry"), std::string::npos) << dd.reason;
}

// A double-double with a random high part (exponents up to ±max_exponent) and a low part
// below its last bit.
dd_real RandomDoubleDouble(RandomStream& rng, int max_exponent) {
  const double hi = RandomDouble(rng, max_exponent);
  return dd_real::add(hi, std::ldexp(rng.Uniform() - 0.5, -53) * std::abs(hi));
}

// A ball around a random double-double: radius 0 (a point) a third of the time, else down to
// 2⁻¹¹⁰ of the midpoint.
DDBall RandomBall(RandomStream& rng, int max_exponent) {
  const dd_real mid = RandomDoubleDouble(rng, max_exponent);
  const double u = rng.Uniform();
  if (u < 1.0 / 3) return DDBall(mid, 0.0);
  return DDBall(mid, std::abs(mid.x[0]) * std::ldexp(1.0, -static_cast<int>(10 + 100 * u)));
}

// A point of the ball, in quad-double: mid + t·rad with t ∈ {−1, 1, random}.
qd_real PointOf(const DDBall& b, RandomStream& rng) {
  const double u = rng.Uniform();
  const double t = u < 0.25 ? -1.0 : u < 0.5 ? 1.0 : 2 * rng.Uniform() - 1;
  return qd_real(b.mid()) + qd_real(t) * qd_real(b.rad());
}

bool BallContains(const DDBall& b, const qd_real& v) {
  return abs(v - qd_real(b.mid())) <= qd_real(b.rad());
}

// The exact max |Re M_ik| and |Im M_ik| over the interval matrix, M = I − Y·J, in quad-double:
// each term is linear in one entry, so the range is |part of (δ − Σ Y·mid)| + Σ |Y|·half-width.
void ExactIdentityMinusProduct(const MatrixXc& y, const std::vector<ComplexInterval>& jacobian,
                               const SparsePattern& pattern, int i, int k, qd_real* re,
                               qd_real* im) {
  const std::size_t un = static_cast<std::size_t>(pattern.n);
  qd_real sum_re(i == k ? 1.0 : 0.0), sum_im(0.0), rad_re(0.0), rad_im(0.0);
  for (int e = pattern.column_start[static_cast<std::size_t>(k)];
       e < pattern.column_start[static_cast<std::size_t>(k) + 1]; ++e) {
    const int j = pattern.rows[static_cast<std::size_t>(e)];
    const ComplexInterval& entry =
        jacobian[static_cast<std::size_t>(j) + static_cast<std::size_t>(k) * un];
    const qd_real mid_re = (qd_real(entry.real().lo()) + entry.real().hi()) / 2.0;
    const qd_real mid_im = (qd_real(entry.imag().lo()) + entry.imag().hi()) / 2.0;
    const qd_real half_re = (qd_real(entry.real().hi()) - entry.real().lo()) / 2.0;
    const qd_real half_im = (qd_real(entry.imag().hi()) - entry.imag().lo()) / 2.0;
    const qd_real yr(y(i, j).real()), yi(y(i, j).imag());
    sum_re -= yr * mid_re - yi * mid_im;
    sum_im -= yr * mid_im + yi * mid_re;
    rad_re += abs(yr) * half_re + abs(yi) * half_im;
    rad_im += abs(yr) * half_im + abs(yi) * half_re;
  }
  *re = abs(sum_re) + rad_re;
  *im = abs(sum_im) + rad_im;
}

TEST(IdentityMinusProduct, BoundsTheExactRangeTightlyAlsoUnderCancellation) {
  RandomStream rng(23, 1);
  const int n = 7;
  int checked = 0, cancelling = 0;
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<int> positions;
    for (int k = 0; k < n; ++k) {
      for (int j = 0; j < n; ++j) {
        if (j == k || rng.Uniform() < 0.5) positions.push_back(j + k * n);
      }
    }
    const SparsePattern pattern = SparsePattern::FromPositions(n, positions);
    ASSERT_EQ(pattern.rows.size(), positions.size());
    MatrixXc centers = MatrixXc::Zero(n, n);
    for (int position : positions) {
      centers(position % n, position / n) = Complex(RandomDouble(rng, 12), RandomDouble(rng, 12));
    }
    // Half the trials take Y as the computed inverse of the centers, as Krawczyk's method
    // does: then M is about u·cond and its double sums cancel.
    const bool inverse = trial % 2 == 0;
    MatrixXc y(n, n);
    if (inverse) {
      y = centers.inverse();
    } else {
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) y(i, j) = Complex(RandomDouble(rng, 12), RandomDouble(rng, 12));
      }
    }
    std::vector<ComplexInterval> jacobian(static_cast<std::size_t>(n * n));
    for (int position : positions) {
      const Complex c = centers(position % n, position / n);
      const double width = trial % 3 == 0 ? 0.0 : std::ldexp(rng.Uniform(), -30);
      jacobian[static_cast<std::size_t>(position)] =
          ComplexInterval(Interval::Around(c.real(), width * std::abs(c.real())),
                          Interval::Around(c.imag(), width * std::abs(c.imag())));
    }
    IdentityMinusProductWorkspace workspace(pattern);
    std::vector<double> mag_re(static_cast<std::size_t>(n * n)), mag_im(mag_re.size());
    ASSERT_TRUE(BoundIdentityMinusProduct(y, jacobian, pattern, workspace, mag_re, mag_im));
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < n; ++k) {
        qd_real re, im;
        ExactIdentityMinusProduct(y, jacobian, pattern, i, k, &re, &im);
        const std::size_t at = static_cast<std::size_t>(i * n + k);
        ASSERT_GE(qd_real(mag_re[at]), re) << trial << " " << i << " " << k;
        ASSERT_GE(qd_real(mag_im[at]), im) << trial << " " << i << " " << k;
        // Tight: over the exact range by no more than the rounding of the terms.
        const double scale = y.row(i).cwiseAbs().maxCoeff() * centers.col(k).cwiseAbs().maxCoeff();
        EXPECT_LE(mag_re[at], to_double(re) + 1e-13 * (1 + scale) * n);
        EXPECT_LE(mag_im[at], to_double(im) + 1e-13 * (1 + scale) * n);
        if (inverse && to_double(re) < 1e-6) ++cancelling;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 400 * n * n);
  EXPECT_GT(cancelling, 1000);

  // An unbounded entry of the pattern is refused; entries outside the pattern are ignored.
  const SparsePattern diagonal = SparsePattern::FromPositions(2, std::vector<int>{0, 3});
  IdentityMinusProductWorkspace workspace(diagonal);
  std::vector<double> mag_re(4), mag_im(4);
  std::vector<ComplexInterval> jacobian(4, ComplexInterval(1.0));
  jacobian[1] = ComplexInterval::Entire();
  const MatrixXc identity = MatrixXc::Identity(2, 2);
  ASSERT_TRUE(BoundIdentityMinusProduct(identity, jacobian, diagonal, workspace, mag_re, mag_im));
  EXPECT_LT(mag_re[0], 1e-15);  // 1 − 1·1 = 0, up to the a-priori rounding bound
  EXPECT_LT(mag_re[1], 1e-300);
  jacobian[3] = ComplexInterval::Entire();
  EXPECT_FALSE(BoundIdentityMinusProduct(identity, jacobian, diagonal, workspace, mag_re, mag_im));
}

TEST(DDBall, SumsProductsAndQuotientsEncloseTheQuadDoubleResults) {
  RandomStream rng(17, 1);
  for (int trial = 0; trial < 50000; ++trial) {
    const DDBall a = RandomBall(rng, 40);
    DDBall b = RandomBall(rng, 40);
    // A quarter of the sums cancel to the last bits of the midpoints.
    if (trial % 4 == 0) {
      b = DDBall(-a.mid() + dd_real(std::ldexp(a.mid().x[0], -100)), b.rad() * 1e-20);
    }
    const qd_real x = PointOf(a, rng);
    const qd_real y = PointOf(b, rng);
    ASSERT_TRUE(BallContains(a + b, x + y)) << trial;
    ASSERT_TRUE(BallContains(a - b, x - y)) << trial;
    ASSERT_TRUE(BallContains(a * b, x * y)) << trial;
    const DDBall q = a / b;
    if (q.IsBounded()) {
      ASSERT_TRUE(BallContains(q, x / y)) << trial;
    }
  }
  // Radii propagate: [1 ± 0.5] · [2 ± 0.25] holds 1.5 · 2.25 and 0.5 · 1.75, and its
  // radius is at most the exact 1·0.25 + 0.5·2 + 0.5·0.25 plus rounding.
  const DDBall product = DDBall(dd_real(1.0), 0.5) * DDBall(dd_real(2.0), 0.25);
  EXPECT_TRUE(BallContains(product, qd_real(1.5) * qd_real(2.25)));
  EXPECT_TRUE(BallContains(product, qd_real(0.5) * qd_real(1.75)));
  EXPECT_LT(product.rad(), 1.375 * (1 + 1e-14));
  // A divisor ball around 0 gives the whole line, never a finite wrong answer.
  EXPECT_FALSE((DDBall(1.0) / DDBall(dd_real(0.1), 0.2)).IsBounded());
  EXPECT_FALSE((DDBall(1.0) / DDBall(0.0)).IsBounded());
  // The enclosure in double contains every point of the ball.
  for (int trial = 0; trial < 1000; ++trial) {
    const DDBall c = RandomBall(rng, 40);
    const Interval enclosure = c.Enclosure();
    const qd_real v = PointOf(c, rng);
    ASSERT_LE(qd_real(enclosure.lo()), v);
    ASSERT_GE(qd_real(enclosure.hi()), v);
  }
}

TEST(ComplexBall, ProductsAndQuotientsEncloseTheQuadDoubleResults) {
  RandomStream rng(19, 1);
  for (int trial = 0; trial < 20000; ++trial) {
    const ComplexBall a(RandomBall(rng, 20), RandomBall(rng, 20));
    const ComplexBall b(RandomBall(rng, 20), RandomBall(rng, 20));
    const qd_real ar = PointOf(a.real(), rng), ai = PointOf(a.imag(), rng);
    const qd_real br = PointOf(b.real(), rng), bi = PointOf(b.imag(), rng);
    const ComplexBall p = a * b;
    ASSERT_TRUE(BallContains(p.real(), ar * br - ai * bi));
    ASSERT_TRUE(BallContains(p.imag(), ar * bi + ai * br));
    const ComplexBall q = a / b;
    const qd_real norm2 = br * br + bi * bi;
    if (q.real().IsBounded()) {
      ASSERT_TRUE(BallContains(q.real(), (ar * br + ai * bi) / norm2));
    }
    if (q.imag().IsBounded()) {
      ASSERT_TRUE(BallContains(q.imag(), (ai * br - ar * bi) / norm2));
    }
  }
}

PolynomialSystem TwoVariables(const char* first, const char* second) {
  PolynomialSystem system;
  system.variables = {"x", "y"};
  for (const char* equation : {first, second}) {
    system.equations.push_back(
        *ParseExpression(equation, system.variables, system.parameters, *system.pool));
  }
  return system;
}

TEST(Certify, APerCoordinateBoxCertifiesWhereTheCubeHoldsTwoZeros) {
  // x ≈ 1.4e8 carries a rounding noise of ~1e-8 in its Newton step; y ≈ 1e-8 is a simple zero
  // of y² − 1e-16 whose neighbour −1e-8 lies 2e-8 away. Every cube wide enough for x holds
  // both zeros in y, so the first try must fail; the box scaled per coordinate is ~1e-14 wide
  // in y and certifies.
  const Evaluator evaluator(TwoVariables("x^2 - 2e16", "y^2 - 1e-16"));
  VectorXc x(2);
  x << Complex(std::sqrt(2e16)), Complex(1e-8);
  CertifyOptions cube_only;
  cube_only.per_coordinate_retry = false;
  cube_only.double_double_retry = false;
  const SolutionCertificate cube = CertifySolution(evaluator, x, VectorXc(0), cube_only);
  EXPECT_FALSE(cube.certified);
  EXPECT_FALSE(cube.retried);
  EXPECT_NE(cube.note.find("condition"), std::string::npos) << cube.note;
  EXPECT_GT(cube.norm, 1e8);

  const SolutionCertificate c = CertifySolution(evaluator, x, VectorXc(0), CertifyOptions());
  ASSERT_TRUE(c.certified) << c.reason;
  EXPECT_TRUE(c.retried);
  EXPECT_TRUE(c.note.empty()) << c.note;
  EXPECT_GT(c.attempts, cube_only.max_attempts);
  ASSERT_EQ(c.radii.size(), 2u);
  EXPECT_LT(c.radii[1], 1e-9);  // far below the distance 2e-8 to the other zero in y
  const std::vector<ComplexInterval> box = CertificateBox(c);
  const long double root = std::sqrt(2e16L);
  EXPECT_TRUE(ContainsLong(box[0], LongComplex(root, 0.0L)));
  EXPECT_TRUE(ContainsLong(c.enclosure[0], LongComplex(root, 0.0L)));
  EXPECT_TRUE(ContainsLong(box[1], LongComplex(1e-8L, 0.0L)));
  EXPECT_FALSE(box[1].Contains(Complex(-1e-8)));
  EXPECT_FALSE(box[1].Contains(Complex(0.0)));

  // Both zeros with y < 0 and y > 0: distinct boxes, and the summary counts the retries.
  VectorXc other = x;
  other[1] = Complex(-1e-8);
  const CertifySummary summary =
      CertifySolutions(evaluator, {x, other}, VectorXc(0), CertifyOptions());
  EXPECT_EQ(summary.certified, 2);
  EXPECT_EQ(summary.certified_on_retry, 2);
  EXPECT_TRUE(summary.AllCertifiedDistinct());
  EXPECT_NE(summary.BriefReport().find("2 on the per-coordinate retry"), std::string::npos);
}

TEST(Certify, AFailedPointGetsAShortNote) {
  const Evaluator evaluator(OneVariable("x^2 - 2"));
  CertifyOptions options;
  options.newton_steps = 0;
  options.max_relative_error = 1e6;
  const SolutionCertificate far =
      CertifySolution(evaluator, VectorXc::Constant(1, 0.1), VectorXc(0), options);
  EXPECT_FALSE(far.certified);
  EXPECT_TRUE(far.retried);
  EXPECT_EQ(far.note.rfind("condition ", 0), 0u) << far.note;
  EXPECT_EQ(far.note.find(','), std::string::npos);  // a CSV field without quoting
  const SolutionCertificate moved =
      CertifySolution(evaluator, VectorXc::Constant(1, 1.5), VectorXc(0), CertifyOptions());
  EXPECT_FALSE(moved.certified);
  EXPECT_EQ(moved.note.rfind("not a solution", 0), 0u) << moved.note;
  const SolutionCertificate good =
      CertifySolution(evaluator, VectorXc::Constant(1, 1.41421356), VectorXc(0), CertifyOptions());
  EXPECT_TRUE(good.certified);
  EXPECT_TRUE(good.note.empty());
}

TEST(Certify, DoubleDoubleCertifiesAZeroWhoseJacobianIsSingularInDouble) {
  // At (1, 1) the Jacobian is [[1, 1], [1, 1 + d]] with the parameter d = 1e-18 (a parameter,
  // so that 1 + d is not folded into 1 when the tape is compiled): singular once rounded to
  // double (condition 4e18), well conditioned enough for double-double. The point given is
  // off by 1e-10 along the nearly null direction.
  PolynomialSystem linear;
  linear.variables = {"x", "y"};
  linear.parameters = {"d"};
  for (const char* equation : {"x + y - 2", "x + y - 2 + d*(y - 1)"}) {
    linear.equations.push_back(
        *ParseExpression(equation, linear.variables, linear.parameters, *linear.pool));
  }
  const Evaluator evaluator(linear);
  const VectorXc d = VectorXc::Constant(1, 1e-18);
  VectorXc x(2);
  x << Complex(1 + 1e-10), Complex(1 - 1e-10);
  CertifyOptions double_only;
  double_only.double_double_retry = false;
  const SolutionCertificate in_double = CertifySolution(evaluator, x, d, double_only);
  EXPECT_FALSE(in_double.certified);
  EXPECT_FALSE(in_double.double_double);

  const SolutionCertificate c = CertifySolution(evaluator, x, d, CertifyOptions());
  ASSERT_TRUE(c.certified) << c.reason;
  EXPECT_TRUE(c.double_double);
  ASSERT_EQ(c.center_low.size(), 2);
  const std::vector<ComplexInterval> box = CertificateBox(c);
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(box[static_cast<std::size_t>(i)].Contains(Complex(1.0))) << i;
    EXPECT_TRUE(c.enclosure[static_cast<std::size_t>(i)].Contains(Complex(1.0))) << i;
  }
  // The box is as wide as the condition number times the double-double rounding of F
  // (4e18 · 1e-30), far tighter than the point given.
  EXPECT_LT(c.radius, 1e-10);
  EXPECT_FALSE(box[0].Contains(x[0]));
  const CertifySummary summary = CertifySolutions(evaluator, {x}, d, CertifyOptions());
  EXPECT_EQ(summary.certified_in_double_double, 1);
  EXPECT_EQ(summary.certified_on_retry, 0);
  EXPECT_NE(summary.BriefReport().find("1 in double-double"), std::string::npos)
      << summary.BriefReport();

  // A zero that is singular in exact arithmetic stays uncertified in double-double too.
  const Evaluator singular(TwoVariables("x + y - 2", "x + y - 2 + (y - 1)^2"));
  const SolutionCertificate no = CertifySolution(singular, x, VectorXc(0), CertifyOptions());
  EXPECT_FALSE(no.certified);
  EXPECT_TRUE(no.double_double);
  EXPECT_FALSE(no.note.empty());
}

TEST(CertifyOptions, ValidateNamesTheBadField) {
  std::string why;
  EXPECT_TRUE(CertifyOptions().Validate(&why));
  CertifyOptions options;
  options.max_attempts = 0;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("max_attempts"), std::string::npos);
  options = CertifyOptions();
  options.initial_radius_factor = 0.5;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("initial_radius_factor"), std::string::npos);
  options = CertifyOptions();
  options.retry_radius_factor = 1.0;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("retry_radius_factor"), std::string::npos);
  options = CertifyOptions();
  options.retry_max_attempts = 0;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("retry_max_attempts"), std::string::npos);
  options = CertifyOptions();
  options.max_relative_error = std::nan("");
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("max_relative_error"), std::string::npos);
  options = CertifyOptions();
  options.threads = -1;
  EXPECT_FALSE(options.Validate(&why));
  EXPECT_NE(why.find("threads"), std::string::npos);
  options.max_relative_error = std::nan("");
  const Evaluator evaluator(OneVariable("x^2 - 2"));
  const SolutionCertificate c =
      CertifySolution(evaluator, VectorXc::Constant(1, 1.4142135623730951), VectorXc(0), options);
  EXPECT_FALSE(c.certified);
  EXPECT_NE(c.reason.find("invalid options"), std::string::npos);
}

}  // namespace
}  // namespace synth
