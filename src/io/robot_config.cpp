#include "fzlmi/io/robot_config.hpp"

#include <filesystem>

#include "fzlmi/robot/urdf_chain.hpp"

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
  if (robot.Choice("model", {"two_link", "urdf"}, "two_link") == "urdf") {
    const robot::SerialArmOptions arm = ReadSerialArmOptions(robot);
    robot["model"].Fail("'urdf' (" + arm.chain.name + ", " + std::to_string(arm.chain.dof()) +
                        " joints): this command runs the two-link arm of section 5 only (model: two_link, n = 2)");
  }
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

robot::SerialArmOptions ReadSerialArmOptions(const ConfigNode& robot) {
  if (!robot.IsMap()) robot.Fail("expected a map");
  if (robot.Choice("model", {"two_link", "urdf"}, "two_link") != "urdf") robot["model"].Fail("expected urdf");
  const ConfigNode file = robot["file"];
  const std::string name = file.AsString();
  if (name.empty()) file.Fail("expected the path of a URDF file");
  namespace fs = std::filesystem;
  fs::path path(name);
  if (path.is_relative()) path = fs::path(robot.Source()).parent_path() / path;
  const std::string base = robot.String("base_link");
  const std::string tip = robot.String("tip_link");
  robot::SerialArmOptions o;
  o.chain = robot::ReadUrdfChain(path.lexically_normal().string(), base, tip);
  if (auto g = robot.Find("gravity")) {
    if (g->IsList()) {
      o.chain.gravity = g->AsVector(3);
    } else {
      const double magnitude = g->AsNumber();
      if (magnitude < 0) g->Fail("must be >= 0 (the magnitude along -z of the base link), or [gx, gy, gz]");
      o.chain.gravity = Eigen::Vector3d(0.0, 0.0, -magnitude);
    }
  } else {
    o.chain.gravity = Eigen::Vector3d(0.0, 0.0, -9.81);
  }
  if (auto td = robot.Find("tau_d")) {
    if (!td->IsMap()) td->Fail("expected a map with sign_smoothing (the friction coefficients are the URDF's)");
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
  if (robot.IsMap() && robot.Choice("model", {"two_link", "urdf"}, "two_link") == "urdf")
    return std::make_unique<robot::SerialArm>(ReadSerialArmOptions(robot));
  return std::make_unique<robot::DynamicManipulator<2>>(ReadTwoLinkArm(robot));
}

}  // namespace fzlmi::io
