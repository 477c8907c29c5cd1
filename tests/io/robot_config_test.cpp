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


// model: urdf. The file is relative to the config's directory (the name given to Parse here).
TEST(RobotConfig, ReadsAUrdfArmRelativeToTheConfigsDirectory) {
  const std::string dir = std::string(FZLMI_SOURCE_DIR) + "/data/";
  auto cfg = io::Config::Parse(
      "robot: {model: urdf, file: robots/puma560.urdf, base_link: base_link, tip_link: link6, gravity: 9.8,"
      " tau_d: {sign_smoothing: 0.01}}\n",
      dir + "arm.yaml");
  const SerialArmOptions o = io::ReadSerialArmOptions(cfg.Root()["robot"]);
  EXPECT_EQ(o.chain.dof(), 6);
  EXPECT_EQ(o.chain.name, "puma560");
  EXPECT_EQ(o.chain.gravity, Eigen::Vector3d(0, 0, -9.8));
  EXPECT_EQ(o.sign_smoothing, 0.01);
  EXPECT_NO_THROW(cfg.RejectUnknownKeys());
  const std::unique_ptr<Manipulator> m = io::ReadManipulator(cfg.Root()["robot"]);
  EXPECT_EQ(m->dof(), 6);
  EXPECT_EQ(m->name(), "urdf/puma560");

  auto vec = io::Config::Parse(
      "robot: {model: urdf, file: robots/three_joint_arm.urdf, base_link: base_link, tip_link: tool, gravity: [0, 1, -9]}\n",
      dir + "arm.yaml");
  EXPECT_EQ(io::ReadSerialArmOptions(vec.Root()["robot"]).chain.gravity, Eigen::Vector3d(0, 1, -9));
}

TEST(RobotConfig, UrdfArmErrorsNameTheKeyOrTheUrdfElement) {
  const std::string dir = std::string(FZLMI_SOURCE_DIR) + "/data/";
  auto message = [&](const std::string& yaml) -> std::string {
    auto cfg = io::Config::Parse(yaml, dir + "arm.yaml");
    try {
      io::ReadManipulator(cfg.Root()["robot"]);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(message("robot: {model: urdf, base_link: a, tip_link: b}").find("'robot.file'"), std::string::npos);
  EXPECT_NE(message("robot: {model: urdf, file: robots/puma560.urdf, tip_link: link6}").find("'robot.base_link'"),
            std::string::npos);
  EXPECT_NE(message("robot: {model: urdf, file: robots/puma560.urdf, base_link: base_link, tip_link: link6, gravity: -1}")
                .find("'robot.gravity'"),
            std::string::npos);
  EXPECT_NE(message("robot: {model: urdf, file: robots/none.urdf, base_link: a, tip_link: b}")
                .find(dir + "robots/none.urdf: cannot read"),
            std::string::npos);
  const std::string no_link = message("robot: {model: urdf, file: robots/puma560.urdf, base_link: base_link, tip_link: link9}");
  EXPECT_NE(no_link.find("puma560.urdf:"), std::string::npos) << no_link;
  EXPECT_NE(no_link.find("no link 'link9' (tip_link)"), std::string::npos) << no_link;
  // The two-link readers (simulate, verify, envelopes) read the URDF, then refuse it naming the key.
  auto cfg = io::Config::Parse("robot: {model: urdf, file: robots/puma560.urdf, base_link: base_link, tip_link: link6}\n",
                               dir + "arm.yaml");
  try {
    io::ReadTwoLinkArmOptions(cfg.Root()["robot"]);
    FAIL();
  } catch (const InputError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("key 'robot.model': 'urdf' (puma560, 6 joints)"), std::string::npos) << w;
    EXPECT_NE(w.find("two-link arm"), std::string::npos) << w;
  }
}

}  // namespace
}  // namespace fzlmi::robot
