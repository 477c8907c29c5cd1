#pragma once
/// @file
/// Forward-mode differentiation on balls: a value and its partial derivatives, each a Ball,
/// propagated by the chain rule through + - * /, Sqr, sin, cos, tanh (the scalar type of
/// robot/two_link_terms.hpp). Over a box, the partials enclose the gradient at every point
/// of the box, which is what the monotonicity test of the branch and bound needs (E. Hansen
/// and G. W. Walster, "Global Optimization Using Interval Analysis", 2nd ed., 2004, sec.
/// 12.4: where a partial derivative has one sign over the box, the maximum lies on one face).
///
/// At most kMaxPartials partials; `n` of them are in use (the box's wide dimensions).

#include <cmath>
#include <utility>

#include "core/ball.hpp"

namespace fzlmi::internal {

/// Calls f(k) for every bit k set in mask.
template <class F>
inline void ForEachBit(unsigned mask, F&& f) {
  while (mask) {
    const int k = __builtin_ctz(mask);
    f(k);
    mask &= mask - 1;
  }
}

template <int kMaxPartials>
class BallGradient {
  static_assert(kMaxPartials <= 32, "the mask of nonzero partials is 32 bits");

 public:
  BallGradient() = default;
  // Copies move the partials in use only (the others hold 0 in every gradient).
  BallGradient(const BallGradient& o) : v(o.v), mask(o.mask) {
    ForEachBit(mask, [&](int k) { d[k] = o.d[k]; });
  }
  BallGradient(BallGradient&& o) noexcept : v(std::move(o.v)), mask(o.mask) {
    ForEachBit(mask, [&](int k) { d[k] = std::move(o.d[k]); });
  }
  BallGradient& operator=(const BallGradient& o) {
    if (this == &o) return *this;
    v = o.v;
    ForEachBit(mask & ~o.mask, [&](int k) { d[k] = Ball(); });
    ForEachBit(o.mask, [&](int k) { d[k] = o.d[k]; });
    mask = o.mask;
    return *this;
  }
  BallGradient& operator=(BallGradient&& o) noexcept {
    v = std::move(o.v);
    ForEachBit(mask & ~o.mask, [&](int k) { d[k] = Ball(); });
    ForEachBit(o.mask, [&](int k) { d[k] = std::move(o.d[k]); });
    mask = o.mask;
    return *this;
  }
  ~BallGradient() = default;
  /// A constant (every partial 0).
  explicit BallGradient(double x) : v(x) {}
  explicit BallGradient(const Ball& x) : v(x) {}
  /// The independent variable `index` (its partial is 1).
  static BallGradient Variable(const Ball& x, int index) {
    BallGradient g(x);
    g.d[index] = Ball(1.0);
    g.mask = 1u << index;
    return g;
  }

  Ball v;
  Ball d[kMaxPartials];  ///< d[k] holds 0 exactly unless bit k of mask is set
  unsigned mask = 0;
};

template <int K>
BallGradient<K> operator-(const BallGradient<K>& a) {
  BallGradient<K> r(-a.v);
  r.mask = a.mask;
  ForEachBit(a.mask, [&](int k) { r.d[k] = -a.d[k]; });
  return r;
}

template <int K>
BallGradient<K> operator+(const BallGradient<K>& a, const BallGradient<K>& b) {
  BallGradient<K> r(a.v + b.v);
  r.mask = a.mask | b.mask;
  ForEachBit(r.mask, [&](int k) { r.d[k] = a.d[k] + b.d[k]; });
  return r;
}

template <int K>
BallGradient<K> operator-(const BallGradient<K>& a, const BallGradient<K>& b) {
  BallGradient<K> r(a.v - b.v);
  r.mask = a.mask | b.mask;
  ForEachBit(r.mask, [&](int k) { r.d[k] = a.d[k] - b.d[k]; });
  return r;
}

template <int K>
BallGradient<K> operator*(const BallGradient<K>& a, const BallGradient<K>& b) {
  BallGradient<K> r(a.v * b.v);
  r.mask = a.mask | b.mask;
  ForEachBit(r.mask, [&](int k) {
    const bool ia = a.mask >> k & 1u, ib = b.mask >> k & 1u;
    if (ia && ib)
      r.d[k] = a.d[k] * b.v + a.v * b.d[k];
    else if (ia)
      r.d[k] = a.d[k] * b.v;
    else
      r.d[k] = a.v * b.d[k];
  });
  return r;
}

template <int K>
BallGradient<K> operator/(const BallGradient<K>& a, const BallGradient<K>& b) {
  const Ball q = a.v / b.v;
  BallGradient<K> r(q);
  r.mask = a.mask | b.mask;
  // (a / b)' = (a' - q b') / b.
  ForEachBit(r.mask, [&](int k) { r.d[k] = (a.d[k] - q * b.d[k]) / b.v; });
  return r;
}

template <int K>
BallGradient<K> operator+(const BallGradient<K>& a, double c) {
  BallGradient<K> r(a);
  r.v = a.v + c;
  return r;
}
template <int K>
BallGradient<K> operator+(double c, const BallGradient<K>& a) {
  return a + c;
}
template <int K>
BallGradient<K> operator-(const BallGradient<K>& a, double c) {
  BallGradient<K> r(a);
  r.v = a.v - c;
  return r;
}
template <int K>
BallGradient<K> operator-(double c, const BallGradient<K>& a) {
  return -a + c;
}
template <int K>
BallGradient<K> operator*(const BallGradient<K>& a, double c) {
  BallGradient<K> r(a.v * c);
  r.mask = a.mask;
  ForEachBit(a.mask, [&](int k) { r.d[k] = a.d[k] * c; });
  return r;
}
template <int K>
BallGradient<K> operator*(double c, const BallGradient<K>& a) {
  return a * c;
}
template <int K>
BallGradient<K> operator/(const BallGradient<K>& a, double c) {
  BallGradient<K> r(a.v / c);
  r.mask = a.mask;
  ForEachBit(a.mask, [&](int k) { r.d[k] = a.d[k] / c; });
  return r;
}
template <int K>
BallGradient<K> operator/(double c, const BallGradient<K>& b) {
  return BallGradient<K>(c) / b;
}

/// The chain rule for an elementary function with value fv and derivative fd at a.v.
template <int K>
BallGradient<K> Chain(const BallGradient<K>& a, Ball fv, const Ball& fd) {
  BallGradient<K> r(std::move(fv));
  r.mask = a.mask;
  ForEachBit(a.mask, [&](int k) { r.d[k] = fd * a.d[k]; });
  return r;
}

template <int K>
BallGradient<K> Sqr(const BallGradient<K>& a) {
  return Chain(a, Sqr(a.v), 2.0 * a.v);
}
template <int K>
void SinCos(const BallGradient<K>& a, BallGradient<K>* s, BallGradient<K>* c) {
  Ball sv, cv;
  SinCos(a.v, &sv, &cv);
  *c = Chain(a, cv, -sv);
  *s = Chain(a, std::move(sv), cv);
}
template <int K>
BallGradient<K> Sin(const BallGradient<K>& a) {
  Ball sv, cv;
  SinCos(a.v, &sv, &cv);
  return Chain(a, std::move(sv), cv);
}
template <int K>
BallGradient<K> Tanh(const BallGradient<K>& a) {
  Ball t = Tanh(a.v);
  const Ball fd = 1.0 - Sqr(t);
  return Chain(a, std::move(t), fd);
}
/// The product of positive factors (core/ball.hpp's MulPositive for the value).
template <int K>
BallGradient<K> MulPositive(const BallGradient<K>& a, const BallGradient<K>& b) {
  BallGradient<K> r = a * b;
  r.v = MulPositive(a.v, b.v);
  return r;
}
/// A quantity known to be >= 0: its value clipped at 0, its partials unchanged.
template <int K>
BallGradient<K> NonnegativePart(const BallGradient<K>& a) {
  BallGradient<K> r(a);
  r.v = NonnegativePart(a.v);
  return r;
}
/// sign(a) has partial 0 where it is constant; where the ball holds 0 and more, the jump
/// has no derivative: every partial a depends on is then unbounded (no monotonicity
/// conclusion can be drawn across it).
template <int K>
BallGradient<K> SignEnclosure(const BallGradient<K>& a) {
  Ball s = SignEnclosure(a.v);
  BallGradient<K> r(s);
  if (!s.IsExact()) {
    r.mask = a.mask;
    ForEachBit(a.mask, [&](int k) { r.d[k] = Ball::FromInterval(NAN, NAN); });
  }
  return r;
}

}  // namespace fzlmi::internal
