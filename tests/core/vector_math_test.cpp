#include "core/vector_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>

namespace fzlmi::internal {
namespace {

// Distance in units in the last place between a double and the long double reference.
double Ulps(double v, long double ref) {
  const double r = static_cast<double>(ref);
  if (v == r) return 0.0;
  const double ulp = std::nextafter(std::abs(r), INFINITY) - std::abs(r);
  return static_cast<double>(std::abs(static_cast<long double>(v) - ref) / ulp);
}

TEST(VectorMath, AccurateToAFewUlpOverTheSimulationsRanges) {
  // Angles of the arm and reference phases (|w t| up to 3 * 20 s * 2 and beyond), and the
  // exponents of the one-exp memberships (|b| <= a <= 300, regular_ in gaussian_partition.cpp).
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-200.0, 200.0), expo(-300.0, 300.0);
  double worst_sin = 0, worst_cos = 0, worst_exp = 0;
  for (int k = 0; k < 20000; ++k) {
    const double x[2] = {angle(rng), k % 2 ? angle(rng) * 1e-3 : angle(rng)};
    double s[2], c[2];
    SinCos2(x, s, c);
    const double b[2] = {expo(rng), expo(rng) * 1e-2};
    double e[2];
    Exp2(b, e);
    for (int l = 0; l < 2; ++l) {
      worst_sin = std::max(worst_sin, Ulps(s[l], std::sin(static_cast<long double>(x[l]))));
      worst_cos = std::max(worst_cos, Ulps(c[l], std::cos(static_cast<long double>(x[l]))));
      worst_exp = std::max(worst_exp, Ulps(e[l], std::exp(static_cast<long double>(b[l]))));
    }
  }
  // glibc documents at most 4 ulp for these libmvec functions (SSE2 and AVX2 variants alike;
  // this measures the variant the process uses); the scalar fallback is < 1.
  EXPECT_LE(worst_sin, 4.0);
  EXPECT_LE(worst_cos, 4.0);
  EXPECT_LE(worst_exp, 4.0);
}

TEST(VectorMath, EachLaneDependsOnItsOwnArgumentOnly) {
  // What the fixed-size kernels rely on: one argument alone (Exp1, SinCos1) and the same
  // argument next to any other give the same bits, in either lane.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int k = 0; k < 5000; ++k) {
    const double a = u(rng), b = k % 3 == 0 ? 1e300 : u(rng);  // the other lane may be extreme
    const double ab[2] = {a, b}, ba[2] = {b, a};
    double e1[2], e2[2], s1[2], c1[2], s2[2], c2[2];
    Exp2(ab, e1);
    Exp2(ba, e2);
    ASSERT_EQ(e1[0], e2[1]);
    ASSERT_EQ(e1[0], Exp1(a));
    SinCos2(ab, s1, c1);
    SinCos2(ba, s2, c2);
    ASSERT_EQ(s1[0], s2[1]);
    ASSERT_EQ(c1[0], c2[1]);
    double s, c;
    SinCos1(a, &s, &c);
    ASSERT_EQ(s, s1[0]);
    ASSERT_EQ(c, c1[0]);
  }
}

TEST(VectorMath, FourArgumentFormsAreTheTwoArgumentValues) {
  // Exp4 and SinCos4 (the fuzzy bases, the batched lanes) give each argument the bits of the
  // two-argument forms (the arm, the reference), in every lane and with any neighbours.
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-60.0, 60.0);
  for (int k = 0; k < 5000; ++k) {
    double x[4];
    for (double& v : x) v = u(rng) * (k % 5 == 0 ? 1e4 : 1.0);
    double e4[4], s4[4], c4[4];
    Exp4(x, e4);
    SinCos4(x, s4, c4);
    for (int l = 0; l < 4; ++l) {
      double s, c;
      SinCos1(x[l], &s, &c);
      ASSERT_EQ(e4[l], Exp1(x[l])) << x[l];
      ASSERT_EQ(s4[l], s) << x[l];
      ASSERT_EQ(c4[l], c) << x[l];
    }
  }
}

TEST(VectorMath, TheVariantFollowsTheCpu) {
  const VectorMathKind k = ActiveVectorMath();
  EXPECT_EQ(k, DetectVectorMath());  // once per process: every call the same variant
  if (!kVectorMath) {
    EXPECT_EQ(k, VectorMathKind::kScalarLibm);
    return;
  }
  EXPECT_EQ(k == VectorMathKind::kAvx2Lanes, __builtin_cpu_supports("avx2") != 0) << ToString(k);
  if (k == VectorMathKind::kAvx2Lanes) {
    // The dispatching forms are the four-lane calls themselves.
    const double x[4] = {0.3, -2.5, 17.0, 1e-3};
    double e[4], ew[4], s[4], sw[4], c[4], cw[4];
    Exp4(x, e);
    Exp4Avx2(x, ew);
    SinCos4(x, s, c);
    SinCos4Avx2(x, sw, cw);
    for (int l = 0; l < 4; ++l) {
      EXPECT_EQ(e[l], ew[l]);
      EXPECT_EQ(s[l], sw[l]);
      EXPECT_EQ(c[l], cw[l]);
    }
  }
}

TEST(VectorMath, SpecialValues) {
  const double in[2] = {NAN, INFINITY};
  double s[2], c[2], e[2];
  SinCos2(in, s, c);
  EXPECT_TRUE(std::isnan(s[0]) && std::isnan(s[1]) && std::isnan(c[0]) && std::isnan(c[1]));
  Exp2(in, e);
  EXPECT_TRUE(std::isnan(e[0]));
  EXPECT_EQ(e[1], INFINITY);
  const double big[2] = {800.0, -800.0};
  Exp2(big, e);
  EXPECT_EQ(e[0], INFINITY);
  EXPECT_EQ(e[1], 0.0);
  EXPECT_EQ(Exp1(0.0), 1.0);
  SinCos1(0.0, &s[0], &c[0]);
  EXPECT_EQ(s[0], 0.0);
  EXPECT_EQ(c[0], 1.0);
}

}  // namespace
}  // namespace fzlmi::internal
