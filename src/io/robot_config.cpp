#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::io {
namespace {

Eigen::Vector2d PositivePair(const ConfigNode& node, const std::string& key) {
  const ConfigNode c = node[key];
  const Eigen::VectorXd v = c.AsVector(2);
  if (!(v.array() > 0.0).all()) c.Fail("every entry must be > 0");
  return v;
}

Eigen::Vector2d Pair(const ConfigNode& node, const std::string& key, const Eigen::Vector2d& fallback,
                     bool nonnegative) {
  const auto c = node.Find(key);
  if (!c) return fallback;
  const Eigen::VectorXd v = c->AsVector(2);
  if (nonnegative && !(v.array() >= 0.0).all()) c->Fail("every entry must be >= 0");
  return v;
}

}  // namespace

robot::TwoLinkArmOptions ReadTwoLinkArmOptions(const ConfigNode& robot) {
  if (!robot.IsMap()) robot.Fail("expected a map");
  robot::TwoLinkArmOptions o;
  robot.Choice("model", {"two_link"}, "two_link");
  o.variant = robot.Choice("variant", {"lagrangian", "paper"}, "lagrangian") == "paper"
                  ? robot::TwoLinkVariant::kPaper
                  : robot::TwoLinkVariant::kLagrangian;
  const Eigen::Vector2d m = PositivePair(robot, "masses");
  const Eigen::Vector2d l = PositivePair(robot, "lengths");
  o.m1 = m(0);
  o.m2 = m(1);
  o.l1 = l(0);
  o.l2 = l(1);
  o.gravity = robot.Positive("gravity", 9.81, /*strict=*/false);
  if (auto tc = robot.Find("tau_c")) {
    if (!tc->IsMap()) tc->Fail("expected a map with viscous, amplitude, frequency");
    o.viscous = Pair(*tc, "viscous", o.viscous, false);
    o.amplitude = Pair(*tc, "amplitude", o.amplitude, false);
    o.frequency = Pair(*tc, "frequency", o.frequency, false);
  }
  if (auto td = robot.Find("tau_d")) {
    if (!td->IsMap()) td->Fail("expected a map with coulomb, sign_smoothing");
    o.coulomb = Pair(*td, "coulomb", o.coulomb, false);
    o.sign_smoothing = td->Positive("sign_smoothing", 0.0, /*strict=*/false);
  }
  std::string why;
  if (!o.IsValid(&why)) robot.Fail(why);
  return o;
}

std::shared_ptr<robot::TwoLinkArm> ReadTwoLinkArm(const ConfigNode& robot) {
  return std::make_shared<robot::TwoLinkArm>(ReadTwoLinkArmOptions(robot));
}

std::unique_ptr<robot::Manipulator> ReadManipulator(const ConfigNode& robot) {
  return std::make_unique<robot::DynamicManipulator<2>>(ReadTwoLinkArm(robot));
}

}  // namespace fzlmi::io
