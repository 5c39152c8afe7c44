// Midpoint–radius ("ball") arithmetic with double-double midpoints, for the double-double
// retry of Krawczyk's method (certify.h), and plain complex double-double numbers for the
// Newton steps and LU factorization of that retry.
//
// A DDBall [m, r] stands for every real x with |x − m| ≤ r: m is a double-double (libqd's
// dd_real, about 106 bits), r a double. Every operation returns a ball that contains the exact
// result for all pairs of enclosed reals. The radius of a result is the propagated radius
// (|a|·r_b + r_a·|b| + r_a·r_b for a product) plus a bound on the rounding of the double-double
// midpoint operation, and is then rounded up. Rounding bounds, with u = 2⁻⁵³:
//  - libqd's sum (sloppy_add, the default build) is exact up to a few u²·(|a| + |b|), and its
//    product (QD_SLOPPY_MUL) up to a few u²·|a|·|b| (M. Joldes, J.-M. Muller, V. Popescu 2017,
//    "Tight and rigorous error bounds for basic building blocks of double-word arithmetic",
//    ACM TOMS 44(2)); a bound of 64u² = 2⁻¹⁰⁰ times those is used for both, and 2⁻⁹⁶ for the
//    quotient;
//  - the radius arithmetic in double rounds to nearest; all its terms are nonnegative, so at
//    most a handful of roundings make it at most (1 + 8u) too small, and each radius is
//    multiplied by 1 + 2⁻⁴⁸ and moved one ulp up;
//  - an absolute 2⁻¹⁰⁰⁰ covers the underflow of the error terms of tiny products.
// This needs round-to-nearest, no -ffast-math and no contraction of a·b + c into a fused
// multiply-add in libqd's error-free transformations (certify.cc is built with
// -ffp-contract=off). A bound that is not finite makes the ball the whole line.
//
// Midpoint-radius arithmetic keeps the midpoint's precision where intervals in double would
// round their bounds to 53 bits: a ball of radius 1e-25 around a double-double point is
// representable, an interval of that width around a number of size 1 is not.
// Reference: S. M. Rump, "Fast and parallel interval arithmetic", BIT 39 (1999), for
// midpoint-radius arithmetic; Y. Hida, X. S. Li, D. H. Bailey 2001, "Algorithms for
// quad-double precision floating point arithmetic" (libqd).
#pragma once

#include "src/core/types.h"
#include "src/solver/interval.h"

#include <qd/dd_real.h>

#include <cmath>
#include <limits>

namespace synth {

namespace ball_detail {

inline constexpr double kSumError = 0x1p-100;
inline constexpr double kProductError = 0x1p-100;
inline constexpr double kQuotientError = 0x1p-96;
inline constexpr double kUnderflow = 0x1p-1000;
inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// r rounded up (see the header comment); NaN becomes +∞.
inline double Widen(double r) {
  if (!(r < kInfinity)) return kInfinity;
  return RoundUp(r + r * 0x1p-48);
}
// A positive v rounded down the same way (for denominators).
inline double Shrink(double v) {
  if (!(v > 0)) return 0;
  return RoundDown(v - v * 0x1p-48);
}
// An upper bound of |m| for a double-double m = hi + lo.
inline double AbsUpper(const dd_real& m) { return RoundUp(std::abs(m.x[0]) + std::abs(m.x[1])); }
// A lower bound of |m| (0 when it cannot be bounded away from 0).
inline double AbsLower(const dd_real& m) {
  return std::max(0.0, RoundDown(std::abs(m.x[0]) - std::abs(m.x[1])));
}

}  // namespace ball_detail

class DDBall {
 public:
  DDBall() : mid_(0.0) {}
  // The point v; a NaN or infinite v gives the whole line.
  explicit DDBall(double v) : mid_(std::isfinite(v) ? v : 0.0) {
    if (!std::isfinite(v)) rad_ = ball_detail::kInfinity;
  }
  // Every x with |x − mid| ≤ rad (rad ≥ 0; NaN or ∞ gives the whole line).
  DDBall(const dd_real& mid, double rad) : mid_(mid), rad_(rad) {
    if (!(rad_ < ball_detail::kInfinity) || !std::isfinite(mid_.x[0])) *this = Entire();
  }
  static DDBall Entire() {
    DDBall b;
    b.rad_ = ball_detail::kInfinity;
    return b;
  }

  const dd_real& mid() const { return mid_; }
  double rad() const { return rad_; }
  bool IsBounded() const { return rad_ < ball_detail::kInfinity; }
  // An upper bound of |x| over the ball.
  double Mag() const { return RoundUp(ball_detail::AbsUpper(mid_) + rad_); }
  // The smallest double interval that contains the ball (rounded outward).
  Interval Enclosure() const {
    if (!IsBounded()) return Interval::Entire();
    const double spread = RoundUp(std::abs(mid_.x[1]) + rad_);
    return Interval::FromBounds(RoundDown(mid_.x[0] - spread), RoundUp(mid_.x[0] + spread));
  }

  DDBall operator-() const { return DDBall(-mid_, rad_); }
  DDBall& operator+=(const DDBall& b) { return *this = *this + b; }
  DDBall& operator-=(const DDBall& b) { return *this = *this - b; }

  friend DDBall operator+(const DDBall& a, const DDBall& b) {
    using namespace ball_detail;
    const double rounding = kSumError * (AbsUpper(a.mid_) + AbsUpper(b.mid_)) + kUnderflow;
    return DDBall(a.mid_ + b.mid_, Widen(a.rad_ + b.rad_ + rounding));
  }
  friend DDBall operator-(const DDBall& a, const DDBall& b) { return a + (-b); }
  friend DDBall operator*(const DDBall& a, const DDBall& b) {
    using namespace ball_detail;
    const double am = AbsUpper(a.mid_);
    const double bm = AbsUpper(b.mid_);
    const double rad =
        am * b.rad_ + a.rad_ * bm + a.rad_ * b.rad_ + kProductError * am * bm + kUnderflow;
    return DDBall(a.mid_ * b.mid_, Widen(rad));
  }
  // x/y − ma/mb = ((x − ma)·mb − ma·(y − mb)) / (y·mb), with |y| ≥ |mb| − r_b > 0.
  friend DDBall operator/(const DDBall& a, const DDBall& b) {
    using namespace ball_detail;
    const double b_low = AbsLower(b.mid_);
    const double y_low = std::max(0.0, RoundDown(b_low - b.rad_));
    if (!(y_low > 0) || !a.IsBounded()) return Entire();
    const double am = AbsUpper(a.mid_);
    const double bm = AbsUpper(b.mid_);
    const double propagated = Widen(a.rad_ * bm + am * b.rad_) / Shrink(y_low * b_low);
    const double rounding = kQuotientError * Widen(am / Shrink(b_low)) + kUnderflow;
    return DDBall(a.mid_ / b.mid_, Widen(propagated + rounding));
  }

 private:
  dd_real mid_;
  double rad_ = 0;
};

// A rectangle re + i·im of two balls: the scalar type of the retry's evaluation of F and J
// (Evaluator::EvaluateWithJacobianGeneric: +, −, ×, ÷, unary minus, T(0.0), T(Complex)).
class ComplexBall {
 public:
  ComplexBall() = default;
  explicit ComplexBall(double v) : re_(v), im_(0.0) {}
  explicit ComplexBall(Complex z) : re_(z.real()), im_(z.imag()) {}
  ComplexBall(const DDBall& re, const DDBall& im) : re_(re), im_(im) {}

  const DDBall& real() const { return re_; }
  const DDBall& imag() const { return im_; }
  // An upper bound of max(|Re|, |Im|) over the rectangle.
  double Mag() const { return std::max(re_.Mag(), im_.Mag()); }
  ComplexInterval Enclosure() const { return {re_.Enclosure(), im_.Enclosure()}; }

  ComplexBall operator-() const { return {-re_, -im_}; }
  ComplexBall& operator+=(const ComplexBall& b) { return *this = *this + b; }
  ComplexBall& operator-=(const ComplexBall& b) { return *this = *this - b; }

  friend ComplexBall operator+(const ComplexBall& a, const ComplexBall& b) {
    return {a.re_ + b.re_, a.im_ + b.im_};
  }
  friend ComplexBall operator-(const ComplexBall& a, const ComplexBall& b) {
    return {a.re_ - b.re_, a.im_ - b.im_};
  }
  friend ComplexBall operator*(const ComplexBall& a, const ComplexBall& b) {
    return {a.re_ * b.re_ - a.im_ * b.im_, a.re_ * b.im_ + a.im_ * b.re_};
  }
  friend ComplexBall operator/(const ComplexBall& a, const ComplexBall& b) {
    const DDBall norm2 = b.re_ * b.re_ + b.im_ * b.im_;
    const ComplexBall numerator = a * ComplexBall(b.re_, -b.im_);
    return {numerator.re_ / norm2, numerator.im_ / norm2};
  }

 private:
  DDBall re_;
  DDBall im_;
};

// A complex double-double number without error bounds: the retry's Newton steps and its
// approximate inverse Y, whose errors Krawczyk's test accounts for.
struct DDComplex {
  dd_real re{0.0};
  dd_real im{0.0};

  DDComplex() = default;
  DDComplex(const dd_real& r, const dd_real& i) : re(r), im(i) {}
  explicit DDComplex(Complex z) : re(z.real()), im(z.imag()) {}

  // The nearest complex double, and what it leaves out (exactly, for normalized
  // double-doubles).
  Complex High() const { return {re.x[0], im.x[0]}; }
  Complex Low() const { return {re.x[1], im.x[1]}; }
  // max(|Re|, |Im|), in double.
  double Size() const { return std::max(std::abs(re.x[0]), std::abs(im.x[0])); }
  ComplexBall Point() const { return {DDBall(re, 0.0), DDBall(im, 0.0)}; }

  DDComplex operator-() const { return {-re, -im}; }
  friend DDComplex operator+(const DDComplex& a, const DDComplex& b) {
    return {a.re + b.re, a.im + b.im};
  }
  friend DDComplex operator-(const DDComplex& a, const DDComplex& b) {
    return {a.re - b.re, a.im - b.im};
  }
  friend DDComplex operator*(const DDComplex& a, const DDComplex& b) {
    return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
  }
  friend DDComplex operator/(const DDComplex& a, const DDComplex& b) {
    const dd_real norm2 = b.re * b.re + b.im * b.im;
    return {(a.re * b.re + a.im * b.im) / norm2, (a.im * b.re - a.re * b.im) / norm2};
  }
};

inline DDComplex Midpoint(const ComplexBall& b) { return {b.real().mid(), b.imag().mid()}; }

}  // namespace synth
