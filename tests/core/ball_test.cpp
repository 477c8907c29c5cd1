#include "core/ball.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <utility>

namespace fzlmi::internal {
namespace {

// Sampled points of [lo, hi] and the double value of f there must lie in the ball of f over
// the interval; the ball is much wider than the doubles' rounding (widths >= 1e-3).
template <class BallF, class DoubleF>
void ExpectEncloses(BallF ball_f, DoubleF double_f, double lo, double hi) {
  const Ball b = ball_f(Ball::FromInterval(lo, hi));
  ASSERT_TRUE(b.IsFinite());
  for (int k = 0; k <= 200; ++k) {
    const double x = lo + (hi - lo) * k / 200.0;
    EXPECT_TRUE(b.Contains(double_f(x))) << "x = " << x << " in [" << lo << ", " << hi << "]: " << double_f(x)
                                         << " not in [" << b.Lower() << ", " << b.Upper() << "]";
  }
}

TEST(Ball, FromIntervalHoldsTheIntervalAndPointsAreExact) {
  const Ball b = Ball::FromInterval(0.1, 0.7);
  EXPECT_LE(b.Lower(), 0.1);
  EXPECT_GE(b.Upper(), 0.7);
  EXPECT_TRUE(b.Contains(0.1));
  EXPECT_TRUE(b.Contains(0.7));
  EXPECT_FALSE(b.Contains(0.70001));
  // Outward by no more than the radius' rounding (2^-30 of the half width); exact where the
  // half width has at most 30 bits.
  EXPECT_GT(b.Lower(), 0.1 - 1e-9);
  EXPECT_LT(b.Upper(), 0.7 + 1e-9);
  EXPECT_EQ(Ball::FromInterval(0.0, 2.0).Lower(), 0.0);
  EXPECT_EQ(Ball::FromInterval(-1.0, 1.0).Upper(), 1.0);
  const Ball p = Ball::FromInterval(0.3, 0.3);
  EXPECT_TRUE(p.IsExact());
  EXPECT_EQ(p.Lower(), 0.3);
  EXPECT_EQ(p.Upper(), 0.3);
  EXPECT_FALSE(Ball::FromInterval(1.0, 0.0).IsFinite());
  EXPECT_FALSE(Ball::FromInterval(NAN, 1.0).IsFinite());
  EXPECT_FALSE(Ball::FromInterval(0.0, INFINITY).IsFinite());
  EXPECT_EQ(Ball::FromInterval(1.0, 0.0).Lower(), -std::numeric_limits<double>::infinity());
}

TEST(Ball, BoundsAreRoundedOutward) {
  // 1/3 is no double: the ball's ends must bracket it strictly, as doubles next to it.
  const Ball third = Ball(1.0) / Ball(3.0);
  const long double exact = 1.0L / 3.0L;
  EXPECT_LT(static_cast<long double>(third.Lower()), exact);
  EXPECT_GT(static_cast<long double>(third.Upper()), exact);
  EXPECT_LE(third.Upper() - third.Lower(), 2.0 * std::numeric_limits<double>::epsilon());
  EXPECT_GE(third.MaxAbs(), third.Upper());
  const Ball neg = -third;
  EXPECT_LT(static_cast<long double>(neg.Lower()), -exact);
  EXPECT_GT(static_cast<long double>(neg.Upper()), -exact);
  EXPECT_GE(neg.MaxAbs(), -neg.Lower());
}

TEST(Ball, ArithmeticEnclosesEveryPointOfItsArguments) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    double a = u(rng), b = u(rng), c = u(rng), d = u(rng);
    if (a > b) std::swap(a, b);
    if (c > d) std::swap(c, d);
    if (c <= 0.0 && d >= 0.0) c = 0.1, d = 0.1 + std::abs(d);  // a divisor away from 0
    const Ball x = Ball::FromInterval(a, b), y = Ball::FromInterval(c, d);
    const Ball sum = x + y, diff = x - y, prod = x * y, quot = x / y, s = x * 2.5 + 1.25 / y - 0.5;
    for (int k = 0; k < 20; ++k) {
      const double xs = a + (b - a) * k / 19.0, ys = c + (d - c) * ((k * 7) % 20) / 19.0;
      EXPECT_TRUE(sum.Contains(xs + ys));
      EXPECT_TRUE(diff.Contains(xs - ys));
      EXPECT_TRUE(prod.Contains(xs * ys));
      EXPECT_TRUE(quot.Contains(xs / ys));
      EXPECT_TRUE(s.Contains(xs * 2.5 + 1.25 / ys - 0.5));
    }
  }
}

TEST(Ball, ElementaryFunctionsEncloseTheirRanges) {
  const std::pair<double, double> ranges[] = {{-0.6, 0.6}, {1.0, 1.001}, {-4.0, 3.0}, {0.2, 2.5}, {-30.0, -29.0}};
  for (const auto& [lo, hi] : ranges) {
    ExpectEncloses([](const Ball& b) { return Sin(b); }, [](double x) { return std::sin(x); }, lo, hi);
    ExpectEncloses([](const Ball& b) { return Cos(b); }, [](double x) { return std::cos(x); }, lo, hi);
    ExpectEncloses([](const Ball& b) { return Exp(b); }, [](double x) { return std::exp(x); }, lo, hi);
    ExpectEncloses([](const Ball& b) { return Tanh(b); }, [](double x) { return std::tanh(x); }, lo, hi);
    ExpectEncloses([](const Ball& b) { return Sqr(b); }, [](double x) { return x * x; }, lo, hi);
    if (lo >= 0.0) ExpectEncloses([](const Ball& b) { return Sqrt(b); }, [](double x) { return std::sqrt(x); }, lo, hi);
    Ball s, c;
    SinCos(Ball::FromInterval(lo, hi), &s, &c);
    EXPECT_TRUE(s.Contains(Sin(Ball::FromInterval(lo, hi)).Mid()));
    EXPECT_TRUE(c.Contains(std::cos(0.5 * (lo + hi))));
  }
  // Enclosures, not loose bounds: sin over [1, 1.001] is about 5.4e-4 wide.
  const Ball s = Sin(Ball::FromInterval(1.0, 1.001));
  EXPECT_LT(s.Upper() - s.Lower(), 6e-4);
}

TEST(Ball, SquareOfABallAroundZeroIsNonNegative) {
  const Ball x = Ball::FromInterval(-0.5, 1.0);
  EXPECT_LT((x * x).Lower(), 0.0);  // the ball product does not know x*x is a square
  const Ball s = Sqr(x);
  EXPECT_GE(s.Lower(), 0.0);
  EXPECT_GE(s.Upper(), 1.0);
  EXPECT_TRUE(Sqrt(Ball::FromInterval(-1e-20, 4.0)).Contains(2.0));
}

TEST(Ball, MulPositiveIsTheProductOfTheEnds) {
  const Ball x = Ball::FromInterval(0.5, 2.0), y = Ball::FromInterval(0.25, 3.0);
  const Ball p = MulPositive(x, y);
  // The ends' product, rounded outward (the radius to 30 bits: 2^-30 of the half width).
  EXPECT_LE(p.Lower(), 0.125);
  EXPECT_GT(p.Lower(), 0.125 - 1e-8);
  EXPECT_GE(p.Upper(), 6.0);
  EXPECT_LT(p.Upper(), 6.0 + 1e-8);
  EXPECT_LT((x * y).Lower(), 0.0);  // the midpoint-radius product reaches below 0
  // Not both positive: the plain product.
  const Ball z = Ball::FromInterval(-1.0, 2.0);
  EXPECT_TRUE(MulPositive(x, z).Contains(-2.0));
  EXPECT_TRUE(MulPositive(x, z).Contains(4.0));
}

TEST(Ball, SignEnclosure) {
  auto interval = [](const Ball& b) { return std::make_pair(b.Lower(), b.Upper()); };
  EXPECT_TRUE(SignEnclosure(Ball(0.0)).IsExact());
  EXPECT_EQ(SignEnclosure(Ball(0.0)).Upper(), 0.0);
  EXPECT_EQ(interval(SignEnclosure(Ball(-2.0))), std::make_pair(-1.0, -1.0));
  EXPECT_EQ(interval(SignEnclosure(Ball::FromInterval(0.1, 0.2))), std::make_pair(1.0, 1.0));
  EXPECT_EQ(interval(SignEnclosure(Ball::FromInterval(-0.2, -0.1))), std::make_pair(-1.0, -1.0));
  EXPECT_EQ(interval(SignEnclosure(Ball::FromInterval(-0.1, 0.3))), std::make_pair(-1.0, 1.0));
  // [0, 0.3]: its ball (0.15 +- 0.15 rounded up) reaches below 0, so sign may be -1 there.
  EXPECT_EQ(interval(SignEnclosure(Ball::FromInterval(0.0, 0.3))), std::make_pair(-1.0, 1.0));
  // [0, 2] is an exact ball (1 +- 1): sign is 0 or 1 on it.
  EXPECT_EQ(interval(SignEnclosure(Ball::FromInterval(0.0, 2.0))), std::make_pair(0.0, 1.0));
  EXPECT_EQ(interval(SignEnclosure(Ball::FromInterval(-2.0, 0.0))), std::make_pair(-1.0, 0.0));
  EXPECT_FALSE(SignEnclosure(Ball::FromInterval(NAN, NAN)).IsFinite());
}

TEST(Ball, UnionHoldsBoth) {
  const Ball u = Union(Ball::FromInterval(-1.0, 0.0), Ball(3.0));
  EXPECT_TRUE(u.Contains(-1.0));
  EXPECT_TRUE(u.Contains(3.0));
  EXPECT_TRUE(u.Contains(1.5));
  EXPECT_LT(u.Upper(), 3.0 + 1e-8);
  EXPECT_TRUE(Hull(Ball(2.0), Ball(2.0)).IsExact());
}

TEST(Ball, CopyAndMoveKeepTheValue) {
  Ball a = Ball(1.0) / Ball(7.0);
  const double lo = a.Lower(), hi = a.Upper();
  Ball b(a);
  EXPECT_EQ(b.Lower(), lo);
  EXPECT_EQ(b.Upper(), hi);
  Ball c(std::move(b));
  EXPECT_EQ(c.Lower(), lo);
  EXPECT_EQ(c.Upper(), hi);
  Ball d;
  d = c;
  EXPECT_EQ(d.Upper(), hi);
  const Ball& alias = d;
  d = alias;  // self-assignment
  EXPECT_EQ(d.Upper(), hi);
  Ball e;
  e = std::move(d);
  EXPECT_EQ(e.Lower(), lo);
  a += Ball(1.0);
  EXPECT_GT(a.Lower(), 1.0);
  EXPECT_EQ(c.Upper(), hi);  // copies do not share storage
  // A ball whose midpoint needs more limbs than a double (so arb allocates) survives moves.
  ScopedBallPrecision wide(512);
  Ball f = Ball(1.0) / Ball(3.0);
  Ball g(std::move(f));
  Ball h = g;
  EXPECT_TRUE(h.Contains(g));
  EXPECT_LT(h.Radius(), 1e-150);
}

TEST(Ball, PrecisionIsScopedPerThread) {
  EXPECT_EQ(BallPrecision(), 64);
  double r64 = (Ball(1.0) / Ball(3.0)).Radius();
  {
    ScopedBallPrecision p(256);
    EXPECT_EQ(BallPrecision(), 256);
    const Ball t = Ball(1.0) / Ball(3.0);
    EXPECT_LT(t.Radius(), 1e-70);
    EXPECT_GT(r64, 1e-22);
    // The 64-bit ball holds the 256-bit one.
    ScopedBallPrecision back(64);
    EXPECT_TRUE((Ball(1.0) / Ball(3.0)).Contains(t));
  }
  EXPECT_EQ(BallPrecision(), 64);
}

}  // namespace
}  // namespace fzlmi::internal
