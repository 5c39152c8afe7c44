// Interval arithmetic with outward rounding, real and complex (rectangular), for the
// certificates of certify.h.
//
// Interval [lo, hi] encloses a set of reals. Every operation computes its bounds in
// round-to-nearest and then moves each bound one ulp outward with std::nextafter, so the
// result encloses the exact result of the operation on every pair of enclosed reals:
// a round-to-nearest result is within half an ulp of the exact value, and one ulp outward
// always covers that (also at powers of two, where the lower ulp is half the size, and on
// underflow, where 0 becomes [−denorm_min, denorm_min]). This needs IEEE-754 round-to-nearest
// (the default mode) and no -ffast-math; it does not depend on fesetround, so the rounding
// mode of other threads or libraries does not matter. Bounds are not always the tightest
// possible (exact operations are widened by one ulp too): correctness before tightness.
//
// Unbounded values: a division by an interval that contains 0 gives the whole line
// [−∞, +∞] (Interval::Entire()); a bound that would be NaN (∞ − ∞, ∞/∞, 0·∞ through an
// unbounded operand) also makes the result entire, so NaN never appears as a bound and every
// later operation stays an enclosure. In products 0·(±∞) counts as 0, because the bounds of
// an interval stand for real numbers.
//
// ComplexInterval is a rectangle re + i·im. Products use (a+bi)(c+di) = (ac − bd) + (ad + bc)i
// in interval arithmetic; quotients x/y = x · conj(y)/(|y|²) with |y|² = re(y)² + im(y)²; a
// divisor rectangle that contains 0 (or whose |y|² enclosure does) gives the whole plane.
// Both satisfy the inclusion property: the result contains x∘y for all x, y in the operands.
// ComplexInterval is a scalar for Evaluator::EvaluateWithJacobianGeneric: it has +, −, ×, ÷,
// unary minus, T(0.0) and T(Complex) (a point interval: doubles are exact).
//
// Reference: R. E. Moore, R. B. Kearfott, M. J. Cloud, "Introduction to Interval Analysis",
// SIAM 2009; the use follows Breiding, Rose, Timme 2020, "Certifying zeros of polynomial
// systems using interval arithmetic" (HomotopyContinuation.jl's `certify`).
#pragma once

#include "src/core/types.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>

namespace synth {

// Next double above v, as std::nextafter(v, +∞) (+∞ and NaN stay put), inline: the library
// call was a third of the time of Krawczyk's method. Stepping the bit pattern by one moves a
// finite double one ulp away from zero (v > 0) or towards it (v < 0).
inline double RoundUp(double v) {
  if (!(v < std::numeric_limits<double>::infinity())) return v;
  if (v == 0) return std::numeric_limits<double>::denorm_min();
  const std::uint64_t bits = std::bit_cast<std::uint64_t>(v);
  return std::bit_cast<double>(v > 0 ? bits + 1 : bits - 1);
}
// Next double below v, as std::nextafter(v, −∞).
inline double RoundDown(double v) { return -RoundUp(-v); }

class Interval {
 public:
  // [0, 0].
  constexpr Interval() = default;
  // The point interval [v, v]; a NaN or infinite v gives the whole line.
  explicit Interval(double v) {
    if (std::isfinite(v)) {
      lo_ = v;
      hi_ = v;
    } else {
      *this = Entire();
    }
  }
  // [lo, hi] as given (no rounding); NaN bounds give the whole line. Requires lo <= hi.
  static Interval FromBounds(double lo, double hi) {
    Interval r;
    if (std::isnan(lo) || std::isnan(hi)) return Entire();
    r.lo_ = lo;
    r.hi_ = hi;
    return r;
  }
  // [c − r, c + r] rounded outward (contains the exact real interval).
  static Interval Around(double center, double radius) {
    return FromBounds(RoundDown(center - radius), RoundUp(center + radius));
  }
  static Interval Entire() {
    Interval r;
    r.lo_ = -std::numeric_limits<double>::infinity();
    r.hi_ = std::numeric_limits<double>::infinity();
    return r;
  }

  double lo() const { return lo_; }
  double hi() const { return hi_; }
  bool IsBounded() const { return std::isfinite(lo_) && std::isfinite(hi_); }
  bool IsEntire() const {
    return lo_ == -std::numeric_limits<double>::infinity() &&
           hi_ == std::numeric_limits<double>::infinity();
  }
  bool IsPoint() const { return lo_ == hi_; }

  // A double in [lo, hi] near the centre (0 for the whole line, ±max for half lines).
  double Midpoint() const {
    if (IsEntire()) return 0.0;
    if (lo_ == -std::numeric_limits<double>::infinity()) return -std::numeric_limits<double>::max();
    if (hi_ == std::numeric_limits<double>::infinity()) return std::numeric_limits<double>::max();
    return std::clamp(0.5 * lo_ + 0.5 * hi_, lo_, hi_);
  }
  // An upper bound r with [Midpoint() − r, Midpoint() + r] ⊇ [lo, hi].
  double Radius() const {
    if (lo_ == hi_) return 0.0;
    const double m = Midpoint();
    return std::max(RoundUp(m - lo_), RoundUp(hi_ - m));
  }
  // An upper bound of hi − lo.
  double Width() const { return RoundUp(hi_ - lo_); }
  // max |v| over the interval (exact: a bound).
  double Mag() const { return std::max(std::abs(lo_), std::abs(hi_)); }
  // min |v| over the interval (exact: a bound).
  double Mig() const {
    if (lo_ <= 0.0 && 0.0 <= hi_) return 0.0;
    return std::min(std::abs(lo_), std::abs(hi_));
  }

  bool Contains(double v) const { return lo_ <= v && v <= hi_; }
  bool Contains(const Interval& other) const { return lo_ <= other.lo_ && other.hi_ <= hi_; }
  // other ⊂ interior of this: lo < other.lo and other.hi < hi.
  bool InteriorContains(const Interval& other) const { return lo_ < other.lo_ && other.hi_ < hi_; }
  bool ContainsZero() const { return lo_ <= 0.0 && 0.0 <= hi_; }
  // Closed intervals that share no point (touching intervals are not disjoint).
  bool DisjointFrom(const Interval& other) const { return hi_ < other.lo_ || other.hi_ < lo_; }

  Interval operator-() const { return FromBounds(-hi_, -lo_); }
  Interval& operator+=(const Interval& b) { return *this = *this + b; }
  Interval& operator-=(const Interval& b) { return *this = *this - b; }
  Interval& operator*=(const Interval& b) { return *this = *this * b; }
  Interval& operator/=(const Interval& b) { return *this = *this / b; }

  friend Interval operator+(const Interval& a, const Interval& b) {
    return FromBounds(RoundDown(a.lo_ + b.lo_), RoundUp(a.hi_ + b.hi_));
  }
  friend Interval operator-(const Interval& a, const Interval& b) {
    return FromBounds(RoundDown(a.lo_ - b.hi_), RoundUp(a.hi_ - b.lo_));
  }
  friend Interval operator*(const Interval& a, const Interval& b) {
    const double p1 = Product(a.lo_, b.lo_);
    const double p2 = Product(a.lo_, b.hi_);
    const double p3 = Product(a.hi_, b.lo_);
    const double p4 = Product(a.hi_, b.hi_);
    return FromBounds(RoundDown(std::min({p1, p2, p3, p4})), RoundUp(std::max({p1, p2, p3, p4})));
  }
  // The whole line when b contains 0.
  friend Interval operator/(const Interval& a, const Interval& b) {
    if (b.ContainsZero()) return Entire();
    const double q1 = a.lo_ / b.lo_;
    const double q2 = a.lo_ / b.hi_;
    const double q3 = a.hi_ / b.lo_;
    const double q4 = a.hi_ / b.hi_;
    if (std::isnan(q1) || std::isnan(q2) || std::isnan(q3) || std::isnan(q4)) return Entire();
    return FromBounds(RoundDown(std::min({q1, q2, q3, q4})), RoundUp(std::max({q1, q2, q3, q4})));
  }
  // {v² : v in a}, tighter than a·a when a contains 0.
  friend Interval Sqr(const Interval& a) {
    const double l = a.lo_ * a.lo_;
    const double h = a.hi_ * a.hi_;
    if (a.lo_ >= 0.0) return FromBounds(RoundDown(l), RoundUp(h));
    if (a.hi_ <= 0.0) return FromBounds(RoundDown(h), RoundUp(l));
    return FromBounds(0.0, RoundUp(std::max(l, h)));
  }
  // Smallest interval containing both.
  friend Interval Hull(const Interval& a, const Interval& b) {
    return FromBounds(std::min(a.lo_, b.lo_), std::max(a.hi_, b.hi_));
  }
  // a ∩ b, or nothing when they are disjoint.
  friend std::optional<Interval> Intersect(const Interval& a, const Interval& b) {
    if (a.DisjointFrom(b)) return std::nullopt;
    return FromBounds(std::max(a.lo_, b.lo_), std::min(a.hi_, b.hi_));
  }
  // a·x for an exact double a: the bounds of [a, a]·x (the same doubles) from two products
  // instead of four. A non-finite a gives the whole line, as Interval(a) would.
  friend Interval Scale(double a, const Interval& x) {
    if (!std::isfinite(a)) return Entire();
    if (a == 0.0) return Interval();
    const double p = Product(a, x.lo_);
    const double q = Product(a, x.hi_);
    return a > 0.0 ? FromBounds(RoundDown(p), RoundUp(q)) : FromBounds(RoundDown(q), RoundUp(p));
  }
  friend bool operator==(const Interval& a, const Interval& b) = default;

 private:
  // Round-to-nearest product with 0·(±∞) = 0 (bounds are reals).
  static double Product(double x, double y) { return (x == 0.0 || y == 0.0) ? 0.0 : x * y; }

  double lo_ = 0.0;
  double hi_ = 0.0;
};

class ComplexInterval {
 public:
  // 0.
  constexpr ComplexInterval() = default;
  // Point intervals (a double is exact).
  explicit ComplexInterval(double v) : re_(v), im_(0.0) {}
  explicit ComplexInterval(Complex z) : re_(z.real()), im_(z.imag()) {}
  ComplexInterval(const Interval& re, const Interval& im) : re_(re), im_(im) {}
  // {z : |Re z − Re c| <= r, |Im z − Im c| <= r}, rounded outward.
  static ComplexInterval Around(Complex center, double radius) {
    return {Interval::Around(center.real(), radius), Interval::Around(center.imag(), radius)};
  }
  static ComplexInterval Entire() { return {Interval::Entire(), Interval::Entire()}; }

  const Interval& real() const { return re_; }
  const Interval& imag() const { return im_; }
  bool IsBounded() const { return re_.IsBounded() && im_.IsBounded(); }
  bool IsEntire() const { return re_.IsEntire() && im_.IsEntire(); }

  Complex Midpoint() const { return {re_.Midpoint(), im_.Midpoint()}; }
  // An upper bound r with Around(Midpoint(), r) ⊇ this (∞-norm over real and imaginary parts).
  double Radius() const { return std::max(re_.Radius(), im_.Radius()); }
  // max(|Re z|, |Im z|) over the rectangle (a bound).
  double Mag() const { return std::max(re_.Mag(), im_.Mag()); }

  bool Contains(Complex z) const { return re_.Contains(z.real()) && im_.Contains(z.imag()); }
  bool Contains(const ComplexInterval& other) const {
    return re_.Contains(other.re_) && im_.Contains(other.im_);
  }
  bool InteriorContains(const ComplexInterval& other) const {
    return re_.InteriorContains(other.re_) && im_.InteriorContains(other.im_);
  }
  bool ContainsZero() const { return re_.ContainsZero() && im_.ContainsZero(); }
  bool DisjointFrom(const ComplexInterval& other) const {
    return re_.DisjointFrom(other.re_) || im_.DisjointFrom(other.im_);
  }

  ComplexInterval operator-() const { return {-re_, -im_}; }
  ComplexInterval& operator+=(const ComplexInterval& b) { return *this = *this + b; }
  ComplexInterval& operator-=(const ComplexInterval& b) { return *this = *this - b; }
  ComplexInterval& operator*=(const ComplexInterval& b) { return *this = *this * b; }
  ComplexInterval& operator/=(const ComplexInterval& b) { return *this = *this / b; }

  friend ComplexInterval operator+(const ComplexInterval& a, const ComplexInterval& b) {
    return {a.re_ + b.re_, a.im_ + b.im_};
  }
  friend ComplexInterval operator-(const ComplexInterval& a, const ComplexInterval& b) {
    return {a.re_ - b.re_, a.im_ - b.im_};
  }
  friend ComplexInterval operator*(const ComplexInterval& a, const ComplexInterval& b) {
    return {a.re_ * b.re_ - a.im_ * b.im_, a.re_ * b.im_ + a.im_ * b.re_};
  }
  // y·b for an exact complex y: ComplexInterval(y)·b (the same doubles) without the
  // interval products of the point's bounds with themselves.
  friend ComplexInterval Scale(Complex y, const ComplexInterval& b) {
    return {Scale(y.real(), b.re_) - Scale(y.imag(), b.im_),
            Scale(y.real(), b.im_) + Scale(y.imag(), b.re_)};
  }
  // The whole plane when b (or the enclosure of |b|²) contains 0.
  friend ComplexInterval operator/(const ComplexInterval& a, const ComplexInterval& b) {
    if (b.ContainsZero()) return Entire();
    const Interval norm2 = Sqr(b.re_) + Sqr(b.im_);
    if (norm2.ContainsZero()) return Entire();
    const ComplexInterval inverse(b.re_ / norm2, -b.im_ / norm2);
    return a * inverse;
  }
  friend ComplexInterval Hull(const ComplexInterval& a, const ComplexInterval& b) {
    return {Hull(a.re_, b.re_), Hull(a.im_, b.im_)};
  }
  friend std::optional<ComplexInterval> Intersect(const ComplexInterval& a,
                                                  const ComplexInterval& b) {
    const std::optional<Interval> re = Intersect(a.re_, b.re_);
    const std::optional<Interval> im = Intersect(a.im_, b.im_);
    if (!re || !im) return std::nullopt;
    return ComplexInterval(*re, *im);
  }
  friend bool operator==(const ComplexInterval& a, const ComplexInterval& b) = default;

 private:
  Interval re_;
  Interval im_;
};

}  // namespace synth
