#pragma once
/// @file
/// A real ball [m +- r] of Arb (F. Johansson, "Arb: efficient arbitrary-precision
/// midpoint-radius interval arithmetic", IEEE Trans. Computers 66(8), 2017; the `arb_t` type
/// of https://arblib.org/arb.html): every operation returns a ball that contains the exact
/// result for every point of its arguments (outward rounding of the midpoint's error into the
/// radius, rigorous error bounds for sin, cos, exp, tanh, sqrt). Used for the rigorous
/// enclosures of the two-link arm (robot/two_link_enclosure.hpp).
///
/// The working precision (bits of the midpoint) is per thread: 64 by default, enough for
/// enclosures whose width is dominated by the boxes' widths; ScopedBallPrecision raises it
/// for an independent high-precision check (tests evaluate at 256 bits).
///
/// Internal: not part of the public API (arb.h stays a private dependency of the library).
/// What is inline here uses only Arb's inline functions and macros (arb_init, arb_swap, the
/// fields of arb_struct); everything that calls into Arb is defined in ball.cpp, so code that
/// includes this header needs Arb's headers but never links Arb itself.

#include <arb.h>

namespace fzlmi::internal {

/// Bits of the midpoints of Ball results on this thread (64 unless a ScopedBallPrecision
/// is alive).
long BallPrecision();

/// Sets the Ball precision of this thread for its lifetime, then restores the previous one.
class ScopedBallPrecision {
 public:
  explicit ScopedBallPrecision(long bits);
  ~ScopedBallPrecision();
  ScopedBallPrecision(const ScopedBallPrecision&) = delete;
  ScopedBallPrecision& operator=(const ScopedBallPrecision&) = delete;

 private:
  long previous_;
};

class Ball {
 public:
  /// The exact point 0.
  Ball() { arb_init(x_); }
  /// The exact point x (a double is exactly representable; NaN gives a non-finite ball).
  explicit Ball(double x);
  /// A ball containing every real of [lo, hi] (lo <= hi, both finite); the point lo when
  /// lo == hi. The radius is rounded up to Arb's 30-bit magnitudes, so the ball may reach a
  /// little beyond [lo, hi] (relatively 2^-30 of the half width; not at all when the half
  /// width has at most 30 bits, as for [0, 2]), never less than [lo, hi]. Not finite for
  /// lo > hi, NaN or infinite ends.
  static Ball FromInterval(double lo, double hi);

  Ball(const Ball& other);
  Ball(Ball&& other) noexcept {
    arb_init(x_);
    arb_swap(x_, other.x_);
  }
  Ball& operator=(const Ball& other);
  Ball& operator=(Ball&& other) noexcept {
    arb_swap(x_, other.x_);
    return *this;
  }
  /// arb_clear, whose work (freeing limbs or big exponents) a ball of working precision
  /// rarely has: the test is inline, the call only when there is something to free.
  ~Ball() {
    if (ARF_HAS_PTR(arb_midref(x_)) || COEFF_IS_MPZ(ARF_EXP(arb_midref(x_))) || COEFF_IS_MPZ(MAG_EXP(arb_radref(x_))))
      Clear();
  }

  Ball& operator+=(const Ball& y);
  Ball& operator-=(const Ball& y);
  Ball& operator*=(const Ball& y);
  Ball& operator/=(const Ball& y);

  /// Largest double <= every point of the ball (arb_get_lbound_arf, then arf_get_d with
  /// ARF_RND_FLOOR); -inf for a ball that is not finite.
  double Lower() const;
  /// Smallest double >= every point of the ball (arb_get_ubound_arf, ARF_RND_CEIL); +inf for
  /// a ball that is not finite.
  double Upper() const;
  /// A double >= |x| for every point x of the ball (arb_get_abs_ubound_arf, rounded up).
  double MaxAbs() const;
  /// The midpoint, rounded to the nearest double (not rigorous: for starting points only).
  double Mid() const;
  /// An upper bound of the radius as a double.
  double Radius() const;
  bool Contains(double x) const;
  /// Every point of y is in this ball (arb_contains).
  bool Contains(const Ball& y) const;
  /// True when midpoint and radius are finite (arb_is_finite).
  bool IsFinite() const;
  bool ContainsZero() const;
  bool IsExact() const;
  /// Every point >= 0 (arb_is_nonnegative), resp. <= 0.
  bool IsNonnegative() const;
  bool IsNonpositive() const;

  arb_struct* get() { return x_; }
  const arb_struct* get() const { return x_; }

 private:
  void Clear();
  arb_t x_;
};

Ball operator-(const Ball& x);
Ball operator+(const Ball& x, const Ball& y);
Ball operator-(const Ball& x, const Ball& y);
Ball operator*(const Ball& x, const Ball& y);
Ball operator/(const Ball& x, const Ball& y);
// The left operand as a temporary: its storage is reused (no new ball per intermediate).
Ball operator+(Ball&& x, const Ball& y);
Ball operator-(Ball&& x, const Ball& y);
Ball operator*(Ball&& x, const Ball& y);
Ball operator/(Ball&& x, const Ball& y);
// With an exact double (converted exactly, then a rigorous operation).
Ball operator+(const Ball& x, double y);
Ball operator+(double x, const Ball& y);
Ball operator-(const Ball& x, double y);
Ball operator-(double x, const Ball& y);
Ball operator*(const Ball& x, double y);
Ball operator*(double x, const Ball& y);
Ball operator/(const Ball& x, double y);
Ball operator/(double x, const Ball& y);

/// x y for balls of positive reals, from their ends: [lo_x lo_y, hi_x hi_y], rounded outward
/// at the working precision. The midpoint-radius product Arb's arb_mul gives reaches 2 r_x r_y
/// below that (so a product of several wide positive balls, a determinant, can hold 0 when
/// the product does not); for balls that are not both positive, x * y.
Ball MulPositive(const Ball& x, const Ball& y);
/// The part of x in [0, inf) (arb_nonnegative_part), for a quantity known to be >= 0 whose
/// ball reaches below 0.
Ball NonnegativePart(const Ball& x);
/// x^2, intersected with [0, inf) (arb_nonnegative_part): x*x of a ball that contains 0
/// would reach below 0, which no square does.
Ball Sqr(const Ball& x);
Ball Sin(const Ball& x);
Ball Cos(const Ball& x);
/// sin and cos of the same ball in one call (arb_sin_cos).
void SinCos(const Ball& x, Ball* s, Ball* c);
Ball Exp(const Ball& x);
Ball Tanh(const Ball& x);
/// sqrt of the non-negative part of x (arb_sqrtpos: for quantities known to be >= 0 whose
/// ball reaches below 0 by rounding).
Ball Sqrt(const Ball& x);
/// An enclosure of sign(x) over the ball, with sign(0) = 0: the exact point 0 gives 0; a
/// ball of one strict sign gives +-1; a ball that contains 0 and has a radius gives [0, 1]
/// when it holds no negative point, [-1, 0] when it holds no positive point, [-1, 1]
/// otherwise.
Ball SignEnclosure(const Ball& x);
/// The smallest ball Arb finds that contains both (arb_union).
Ball Union(const Ball& x, const Ball& y);
inline Ball Hull(const Ball& x, const Ball& y) { return Union(x, y); }

}  // namespace fzlmi::internal
