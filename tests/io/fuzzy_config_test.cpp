// The `fuzzy` section: set overrides and input lists read into the rule bases' options, bad
// values refused.
#include "fzlmi/io/fuzzy_config.hpp"

#include <gtest/gtest.h>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::fuzzy {
namespace {

TEST(FuzzyConfig, ReadsOverridesAndRejects) {
  auto cfg = io::Config::Parse(
      "fuzzy:\n"
      "  sets:\n"
      "    position: {centers: [-1, 1], widths: [0.5]}\n"
      "    qd1: {centers: [-3, 0, 3, 6], widths: [1, 1, 1, 1]}\n"
      "  f_inputs: [[q1, qd1], [q2, qd2]]\n"
      "  g_inputs: [[q1], [q2]]\n",
      "f.yaml");
  const auto o = io::ReadFuzzyRuleBases(cfg.Root().Find("fuzzy"), 2);
  FuzzyRuleBases rb(o);
  EXPECT_EQ(rb.f_rules(0), 8);
  EXPECT_EQ(rb.f_rules(1), 6);
  EXPECT_EQ(rb.g_rules(1), 2);
  EXPECT_NO_THROW(cfg.RejectUnknownKeys());
  const char* bad[] = {
      "fuzzy: {sets: {position: {centers: [0, 1], widths: [1, -1]}}}",
      "fuzzy: {sets: {position: {centers: [1, 0], widths: [1]}}}",
      "fuzzy: {sets: {velocity: {centers: [0, 1], widths: [1, 1, 1]}}}",
      "fuzzy: {g_inputs: [[q1, qd1], [q2]]}",
      "fuzzy: {f_inputs: [[q1, q9], [q2]]}",
      "fuzzy: {f_inputs: [[q1, q1], [q2]]}",
      "fuzzy: {f_inputs: [[q1]]}",
      "fuzzy: {normalized: maybe}",
  };
  for (const char* text : bad) {
    auto c = io::Config::Parse(text, "bad.yaml");
    EXPECT_THROW(io::ReadFuzzyRuleBases(c.Root().Find("fuzzy"), 2), InputError) << text;
  }
}

}  // namespace
}  // namespace fzlmi::fuzzy
