// certify/run_random: the counter-based stream of one campaign run. Mix64 is checked against
// SplitMix64's published outputs for seed 0; the streams' first words against the formula of
// src/certify/run_random.cpp worked out separately (Python, exact 64-bit arithmetic), so a change
// of stream (which would change every campaign) fails here.
#include "fzlmi/certify/run_random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace fzlmi::certify {
namespace {

TEST(RunRandom, Mix64IsSplitMix64sFinaliser) {
  // SplitMix64 seeded with 0 outputs Mix64(k * 0x9E3779B97F4A7C15) for k = 1, 2, ...:
  // 0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4 (Vigna's reference splitmix64.c).
  EXPECT_EQ(Mix64(0x9E3779B97F4A7C15ULL), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(Mix64(0x9E3779B97F4A7C15ULL * 2), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(Mix64(0), 0u);
  // A bijection: no two of many inputs share an output.
  std::set<std::uint64_t> out;
  for (std::uint64_t x = 0; x < 4096; ++x) out.insert(Mix64(x));
  EXPECT_EQ(out.size(), 4096u);
}

TEST(RunRandom, TheStreamsAreFixed) {
  RunRandom a(1, 0);
  EXPECT_EQ(a.NextBits(), 0x13999ACBF996BE82ULL);
  EXPECT_EQ(a.NextBits(), 0x793FA96A6B647A8CULL);
  EXPECT_EQ(a.NextBits(), 0x1BAFF216C5FD937CULL);
  RunRandom b(1, 7);
  EXPECT_EQ(b.NextBits(), 0x2AEDE814A44F3907ULL);
  EXPECT_EQ(b.NextBits(), 0x38C49EE737E952BBULL);
  EXPECT_EQ(b.NextBits(), 0x8BC9AFFF164589C6ULL);
}

TEST(RunRandom, ARunDrawsTheSameWhateverRanBefore) {
  RunRandom first(42, 3);
  std::vector<std::uint64_t> want;
  for (int k = 0; k < 10; ++k) want.push_back(first.NextBits());
  RunRandom other(42, 2);
  for (int k = 0; k < 1000; ++k) other.NextBits();  // another run, drawn in between
  RunRandom again(42, 3);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(again.NextBits(), want[k]) << "draw " << k;
}

TEST(RunRandom, NeighbouringSeedsAndIndicesDoNotShareStreams) {
  // (seed, index) against (seed + 1, index - 1), (seed, index + 1), (seed + 1, index): first
  // words all different, and no shifted overlap within the first 64 draws.
  const std::pair<std::uint64_t, std::uint64_t> keys[] = {{5, 5}, {6, 4}, {5, 6}, {6, 5}, {4, 6}};
  std::set<std::uint64_t> seen;
  for (const auto& [seed, index] : keys) {
    RunRandom r(seed, index);
    for (int k = 0; k < 64; ++k) seen.insert(r.NextBits());
  }
  EXPECT_EQ(seen.size(), 5u * 64u);
}

TEST(RunRandom, CountsItsDraws) {
  RunRandom r(9, 9);
  EXPECT_EQ(r.draws(), 0u);
  r.NextBits();
  r.Uniform();
  r.Uniform(-1, 1);
  r.Sign();
  EXPECT_EQ(r.draws(), 4u);
  EXPECT_EQ(r.Below(1), 0u);  // a single choice draws nothing
  EXPECT_EQ(r.Below(0), 0u);
  EXPECT_EQ(r.draws(), 4u);
}

TEST(RunRandom, UniformHasFiftyThreeBitsOfTheNextWord) {
  RunRandom r(11, 0);
  RunRandom copy = r;
  for (int k = 0; k < 100; ++k) {
    const double u = r.Uniform();
    EXPECT_EQ(u, std::ldexp(static_cast<double>(copy.NextBits() >> 11), -53));
    EXPECT_GE(u, 0.0);
    EXPECT_LT(u, 1.0);
  }
}

TEST(RunRandom, UniformOnAnIntervalStaysInsideWithTheRightMean) {
  RunRandom r(3, 1);
  const int n = 20000;
  double sum = 0, lo = 1e300, hi = -1e300;
  for (int k = 0; k < n; ++k) {
    const double x = r.Uniform(-2.0, 6.0);
    sum += x;
    lo = std::min(lo, x);
    hi = std::max(hi, x);
  }
  EXPECT_GE(lo, -2.0);
  EXPECT_LT(hi, 6.0);
  EXPECT_LT(lo, -1.9);  // the ends are reached
  EXPECT_GT(hi, 5.9);
  // Mean 2, standard error 8 / sqrt(12 n) = 0.016: 6 standard errors.
  EXPECT_NEAR(sum / n, 2.0, 0.1);
}

TEST(RunRandom, BelowIsInRangeUnbiasedAndRejectsAboveTheLimit) {
  RunRandom r(7, 7);
  std::vector<int> counts(5, 0);
  const int n = 50000;
  for (int k = 0; k < n; ++k) {
    const std::uint64_t x = r.Below(5);
    ASSERT_LT(x, 5u);
    ++counts[x];
  }
  // Each count ~ 10000, standard deviation ~ 89.
  for (int c : counts) EXPECT_NEAR(c, n / 5, 600);
  // count = 2^63 + 1: the largest multiple below 2^64 is 2^63 + 1 itself, so about half the
  // words are rejected and each result takes about two draws.
  RunRandom big(1, 2);
  const std::uint64_t count = (std::uint64_t{1} << 63) + 1;
  for (int k = 0; k < 2000; ++k) ASSERT_LT(big.Below(count), count);
  EXPECT_GT(big.draws(), 3600u);
  EXPECT_LT(big.draws(), 4400u);
}

TEST(RunRandom, SignIsPlusOrMinusOneEvenly) {
  RunRandom r(13, 0);
  int plus = 0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double s = r.Sign();
    ASSERT_TRUE(s == 1.0 || s == -1.0);
    plus += s > 0;
  }
  EXPECT_NEAR(plus, n / 2, 500);  // sd ~ 71
}

}  // namespace
}  // namespace fzlmi::certify
