#include "core/ball.hpp"

#include <cmath>
#include <limits>
#include <utility>

namespace fzlmi::internal {

namespace {

thread_local slong g_precision = 64;

/// An arf_t holding a double exactly (53 bits fit any precision; no allocation).
class ExactDouble {
 public:
  explicit ExactDouble(double x) {
    arf_init(v_);
    arf_set_d(v_, x);
  }
  ~ExactDouble() { arf_clear(v_); }
  ExactDouble(const ExactDouble&) = delete;
  ExactDouble& operator=(const ExactDouble&) = delete;
  const arf_struct* get() const { return v_; }

 private:
  arf_t v_;
};

double ToDouble(const arf_t a, arf_rnd_t rnd) { return arf_get_d(a, rnd); }

/// x := a ball holding [lo, hi] (lo <= hi, finite). The midpoint (lo + hi) / 2 is exact
/// unless the ends' exponents are far apart (then rounded, its error covered by the radius);
/// the radius is the larger distance to an end, rounded up to the 30 bits of Arb's
/// magnitudes only when it has more (arb_set_interval_arf and arf_get_mag round up even an
/// exact one, so [0, 2] would reach below 0).
void SetInterval(arb_t x, const arf_t lo, const arf_t hi) {
  const slong prec = g_precision < 128 ? 128 : g_precision;
  arf_t m, r, t;
  arf_init(m), arf_init(r), arf_init(t);
  arf_add(m, lo, hi, prec, ARF_RND_NEAR);
  arf_mul_2exp_si(m, m, -1);
  arf_sub(r, hi, m, MAG_BITS, ARF_RND_UP);
  arf_sub(t, m, lo, MAG_BITS, ARF_RND_UP);
  if (arf_cmp(t, r) > 0) arf_swap(t, r);
  mag_t mr;
  mag_init(mr);
  arf_get_mag_lower(mr, r);
  arf_set_mag(t, mr);
  if (!arf_equal(t, r)) arf_get_mag(mr, r);  // not exact in 30 bits: round up
  arb_set_arf(x, m);
  mag_swap(arb_radref(x), mr);
  mag_clear(mr);
  arf_clear(m), arf_clear(r), arf_clear(t);
}

}  // namespace

long BallPrecision() { return static_cast<long>(g_precision); }

ScopedBallPrecision::ScopedBallPrecision(long bits) : previous_(static_cast<long>(g_precision)) {
  g_precision = static_cast<slong>(bits < 2 ? 2 : bits);
}
ScopedBallPrecision::~ScopedBallPrecision() { g_precision = static_cast<slong>(previous_); }

Ball::Ball(double x) {
  arb_init(x_);
  arb_set_d(x_, x);
}

Ball Ball::FromInterval(double lo, double hi) {
  Ball b;
  if (!(lo <= hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    arb_indeterminate(b.x_);  // [nan +- inf]: IsFinite() is false, nothing passes for a value
    return b;
  }
  if (lo == hi) {
    arb_set_d(b.x_, lo);
    return b;
  }
  ExactDouble a(lo), c(hi);
  SetInterval(b.x_, a.get(), c.get());
  return b;
}

Ball::Ball(const Ball& other) {
  arb_init(x_);
  arb_set(x_, other.x_);
}

Ball& Ball::operator=(const Ball& other) {
  if (this != &other) arb_set(x_, other.x_);
  return *this;
}

void Ball::Clear() { arb_clear(x_); }

Ball& Ball::operator+=(const Ball& y) {
  arb_add(x_, x_, y.x_, g_precision);
  return *this;
}
Ball& Ball::operator-=(const Ball& y) {
  arb_sub(x_, x_, y.x_, g_precision);
  return *this;
}
Ball& Ball::operator*=(const Ball& y) {
  arb_mul(x_, x_, y.x_, g_precision);
  return *this;
}
Ball& Ball::operator/=(const Ball& y) {
  arb_div(x_, x_, y.x_, g_precision);
  return *this;
}

double Ball::Lower() const {
  if (!arb_is_finite(x_)) return -std::numeric_limits<double>::infinity();
  arf_t t;
  arf_init(t);
  arb_get_lbound_arf(t, x_, g_precision);
  const double v = ToDouble(t, ARF_RND_FLOOR);
  arf_clear(t);
  return v;
}

double Ball::Upper() const {
  if (!arb_is_finite(x_)) return std::numeric_limits<double>::infinity();
  arf_t t;
  arf_init(t);
  arb_get_ubound_arf(t, x_, g_precision);
  const double v = ToDouble(t, ARF_RND_CEIL);
  arf_clear(t);
  return v;
}

double Ball::MaxAbs() const {
  if (!arb_is_finite(x_)) return std::numeric_limits<double>::infinity();
  arf_t t;
  arf_init(t);
  arb_get_abs_ubound_arf(t, x_, g_precision);
  const double v = ToDouble(t, ARF_RND_CEIL);
  arf_clear(t);
  return v;
}

double Ball::Mid() const { return ToDouble(arb_midref(x_), ARF_RND_NEAR); }

double Ball::Radius() const {
  arf_t t;
  arf_init(t);
  arf_set_mag(t, arb_radref(x_));
  const double v = ToDouble(t, ARF_RND_CEIL);
  arf_clear(t);
  return v;
}

bool Ball::Contains(double x) const {
  if (std::isnan(x)) return false;
  ExactDouble v(x);
  return arb_contains_arf(x_, v.get()) != 0;
}

bool Ball::Contains(const Ball& y) const { return arb_contains(x_, y.x_) != 0; }

bool Ball::IsFinite() const { return arb_is_finite(x_) != 0; }
bool Ball::ContainsZero() const { return arb_contains_zero(x_) != 0; }
bool Ball::IsExact() const { return arb_is_exact(x_) != 0; }
bool Ball::IsNonnegative() const { return arb_is_nonnegative(x_) != 0; }
bool Ball::IsNonpositive() const { return arb_is_nonpositive(x_) != 0; }

Ball operator-(const Ball& x) {
  Ball r;
  arb_neg(r.get(), x.get());
  return r;
}

Ball operator+(const Ball& x, const Ball& y) {
  Ball r;
  arb_add(r.get(), x.get(), y.get(), BallPrecision());
  return r;
}
Ball operator-(const Ball& x, const Ball& y) {
  Ball r;
  arb_sub(r.get(), x.get(), y.get(), BallPrecision());
  return r;
}
Ball operator*(const Ball& x, const Ball& y) {
  Ball r;
  arb_mul(r.get(), x.get(), y.get(), BallPrecision());
  return r;
}
Ball operator/(const Ball& x, const Ball& y) {
  Ball r;
  arb_div(r.get(), x.get(), y.get(), BallPrecision());
  return r;
}

// Arb allows the output to alias an input.
Ball operator+(Ball&& x, const Ball& y) {
  arb_add(x.get(), x.get(), y.get(), BallPrecision());
  return std::move(x);
}
Ball operator-(Ball&& x, const Ball& y) {
  arb_sub(x.get(), x.get(), y.get(), BallPrecision());
  return std::move(x);
}
Ball operator*(Ball&& x, const Ball& y) {
  arb_mul(x.get(), x.get(), y.get(), BallPrecision());
  return std::move(x);
}
Ball operator/(Ball&& x, const Ball& y) {
  arb_div(x.get(), x.get(), y.get(), BallPrecision());
  return std::move(x);
}

Ball operator+(const Ball& x, double y) {
  Ball r;
  ExactDouble v(y);
  arb_add_arf(r.get(), x.get(), v.get(), BallPrecision());
  return r;
}
Ball operator+(double x, const Ball& y) { return y + x; }
Ball operator-(const Ball& x, double y) {
  Ball r;
  ExactDouble v(y);
  arb_sub_arf(r.get(), x.get(), v.get(), BallPrecision());
  return r;
}
Ball operator-(double x, const Ball& y) {
  Ball r;
  ExactDouble v(x);
  arb_sub_arf(r.get(), y.get(), v.get(), BallPrecision());
  arb_neg(r.get(), r.get());
  return r;
}
Ball operator*(const Ball& x, double y) {
  Ball r;
  ExactDouble v(y);
  arb_mul_arf(r.get(), x.get(), v.get(), BallPrecision());
  return r;
}
Ball operator*(double x, const Ball& y) { return y * x; }
Ball operator/(const Ball& x, double y) {
  Ball r;
  ExactDouble v(y);
  arb_div_arf(r.get(), x.get(), v.get(), BallPrecision());
  return r;
}
Ball operator/(double x, const Ball& y) {
  Ball r(x);
  arb_div(r.get(), r.get(), y.get(), BallPrecision());
  return r;
}

Ball MulPositive(const Ball& x, const Ball& y) {
  if (!arb_is_positive(x.get()) || !arb_is_positive(y.get())) return x * y;
  const slong prec = BallPrecision();
  arf_t xl, yl, xh, yh;
  arf_init(xl), arf_init(yl), arf_init(xh), arf_init(yh);
  arb_get_lbound_arf(xl, x.get(), prec);
  arb_get_lbound_arf(yl, y.get(), prec);
  arb_get_ubound_arf(xh, x.get(), prec);
  arb_get_ubound_arf(yh, y.get(), prec);
  arf_mul(xl, xl, yl, prec, ARF_RND_FLOOR);
  arf_mul(xh, xh, yh, prec, ARF_RND_CEIL);
  Ball r;
  SetInterval(r.get(), xl, xh);
  arf_clear(xl), arf_clear(yl), arf_clear(xh), arf_clear(yh);
  return r;
}

Ball NonnegativePart(const Ball& x) {
  Ball r(x);
  if (arb_contains_negative(r.get())) arb_nonnegative_part(r.get(), r.get());
  return r;
}

Ball Sqr(const Ball& x) {
  Ball r;
  arb_mul(r.get(), x.get(), x.get(), BallPrecision());
  // Arb: "the intersection of x with [0, inf)"; exact copy when already non-negative.
  if (arb_contains_negative(r.get())) arb_nonnegative_part(r.get(), r.get());
  return r;
}

Ball Sin(const Ball& x) {
  Ball r;
  arb_sin(r.get(), x.get(), BallPrecision());
  return r;
}

Ball Cos(const Ball& x) {
  Ball r;
  arb_cos(r.get(), x.get(), BallPrecision());
  return r;
}

void SinCos(const Ball& x, Ball* s, Ball* c) { arb_sin_cos(s->get(), c->get(), x.get(), BallPrecision()); }

Ball Exp(const Ball& x) {
  Ball r;
  arb_exp(r.get(), x.get(), BallPrecision());
  return r;
}

Ball Tanh(const Ball& x) {
  Ball r;
  arb_tanh(r.get(), x.get(), BallPrecision());
  return r;
}

Ball Sqrt(const Ball& x) {
  Ball r;
  arb_sqrtpos(r.get(), x.get(), BallPrecision());
  return r;
}

Ball SignEnclosure(const Ball& x) {
  if (!x.IsFinite()) {
    Ball r;
    arb_indeterminate(r.get());
    return r;
  }
  if (arb_is_zero(x.get())) return Ball(0.0);
  if (arb_is_positive(x.get())) return Ball(1.0);
  if (arb_is_negative(x.get())) return Ball(-1.0);
  // The ball holds 0 and has a radius: sign takes 0 and one or both of +-1 on it.
  if (x.IsNonnegative()) return Ball::FromInterval(0.0, 1.0);
  if (x.IsNonpositive()) return Ball::FromInterval(-1.0, 0.0);
  return Ball::FromInterval(-1.0, 1.0);
}

Ball Union(const Ball& x, const Ball& y) {
  Ball r;
  arb_union(r.get(), x.get(), y.get(), BallPrecision());
  return r;
}

}  // namespace fzlmi::internal
