#pragma once
/// @file
/// The randomness of one campaign run, a pure function of (seed, run index, draw number):
/// a counter-based generator (SplitMix64's finaliser applied to a per-run key plus a
/// counter, Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
/// OOPSLA 2014). Run k draws the same numbers whichever thread runs it and whatever ran
/// before, so a campaign is identical for any --jobs and any run can be replayed alone.
/// Uniforms are built from the bits here, not with <random>'s distributions, whose
/// output differs between standard libraries.

#include <cstdint>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

class RunRandom {
 public:
  /// The stream of run `index` of the campaign seeded with `seed`.
  RunRandom(std::uint64_t seed, std::uint64_t index);

  /// The next 64 random bits.
  std::uint64_t NextBits();
  /// Uniform on [0, 1) with 53 random bits.
  double Uniform();
  /// Uniform on [lo, hi).
  double Uniform(double lo, double hi);
  /// Uniform integer in [0, count) (count >= 1), by rejection (no modulo bias).
  std::uint64_t Below(std::uint64_t count);
  /// -1 or +1 with probability 1/2 each.
  double Sign();

  /// Number of draws made so far (each call above counts its 64-bit draws).
  std::uint64_t draws() const { return counter_; }

 private:
  std::uint64_t key_;
  std::uint64_t counter_ = 0;
};

/// SplitMix64's finaliser (a bijection of 64-bit words with good avalanche).
std::uint64_t Mix64(std::uint64_t x);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
