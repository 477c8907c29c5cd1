// The `robot` section: read into the two-link arm's options, bad values and unknown keys refused.
#include "fzlmi/io/robot_config.hpp"

#include <gtest/gtest.h>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::robot {
namespace {

TEST(RobotConfig, ReadsAndRejects) {
  auto cfg = io::Config::Parse(
      "robot: {variant: paper, masses: [1, 2], lengths: [0.5, 1], tau_c: {viscous: [0, 0]}}\n", "t.yaml");
  const TwoLinkArmOptions o = io::ReadTwoLinkArmOptions(cfg.Root()["robot"]);
  EXPECT_EQ(o.variant, TwoLinkVariant::kPaper);
  EXPECT_EQ(o.m2, 2.0);
  EXPECT_EQ(o.l1, 0.5);
  EXPECT_EQ(o.viscous(1), 0.0);
  EXPECT_EQ(o.amplitude(0), 10.0);
  EXPECT_NO_THROW(cfg.RejectUnknownKeys());

  const char* bad[] = {
      "robot: {masses: [1, 0], lengths: [1, 1]}",       "robot: {masses: [1, -1], lengths: [1, 1]}",
      "robot: {masses: [1, 1], lengths: [1, .nan]}",    "robot: {masses: [1, 1]}",
      "robot: {masses: [1, 1], lengths: [1, 1, 1]}",    "robot: {masses: [1, 1], lengths: [1, 1], variant: x}",
      "robot: {masses: [1, 1], lengths: [1, 1], gravity: -1}",
      "robot: {masses: [1, 1], lengths: [1, 1], tau_d: {sign_smoothing: -0.1}}",
      "robot: {masses: [1, 1], lengths: [1, 1], model: puma}",
  };
  for (const char* text : bad) {
    auto c = io::Config::Parse(text, "bad.yaml");
    EXPECT_THROW(io::ReadTwoLinkArmOptions(c.Root()["robot"]), InputError) << text;
  }
  auto c = io::Config::Parse("robot: {masses: [1, 1], lengths: [1, 1], colour: red}", "u.yaml");
  io::ReadTwoLinkArmOptions(c.Root()["robot"]);
  EXPECT_THROW(c.RejectUnknownKeys(), InputError);
}

}  // namespace
}  // namespace fzlmi::robot
