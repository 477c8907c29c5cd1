// The `controller` section: the two forms of g_m and g_M (a number for every joint, or one
// per joint: paper-notes 8), the errors at the key and joint, and the per-joint accessors.
#include "fzlmi/io/controller_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "support/errors.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::control {
namespace {

// The section 5 controller with the g_m, g_M lines (and any extra lines) given.
std::string Section(const std::string& g_lines, const std::string& extra = "") {
  return "controller:\n"
         "  K: [[16, 8], [16, 8]]\n"
         "  L: [[50, 2500], [50, 2500]]\n"
         "  Q: 100\n"
         "  Q0: 100\n"
         "  gamma1: 1.0\n"
         "  gamma2: 0.1\n"
         "  f_M: 20.0\n" +
         g_lines + extra;
}

ControllerConfig Read(const std::string& text) {
  const io::Config cfg = io::Config::Parse(text, "ctl.yaml");
  ControllerConfig c = io::ReadControllerConfig(cfg.Root()["controller"], 2);
  cfg.RejectUnknownKeys();
  return c;
}

// The message of the InputError that reading `text` throws ("" if none).
std::string ErrorOf(const std::string& text) { return testing::InputErrorOf([&] { Read(text); }); }

TEST(ControllerConfig, ANumberIsEveryJointsBound) {
  const ControllerConfig c = Read(Section("  g_m: 0.5\n  g_M: 2.5\n"));
  EXPECT_EQ(c.g_m, 0.5);
  EXPECT_EQ(c.g_M, 2.5);
  ASSERT_EQ(c.g_m_joint.size(), 2);
  ASSERT_EQ(c.g_M_joint.size(), 2);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(c.GLower(i), 0.5);
    EXPECT_EQ(c.GUpper(i), 2.5);
  }
  EXPECT_FALSE(c.PerJointGBounds());
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
}

TEST(ControllerConfig, AListIsOneBoundPerJoint) {
  // Section 5's arm: g_11 in [0.5, 1], g_22 = 2 g_11 in [1, 2].
  const ControllerConfig c = Read(Section("  g_m: [0.5, 1.0]\n  g_M: [1.0, 2.0]\n"));
  EXPECT_EQ(c.GLower(0), 0.5);
  EXPECT_EQ(c.GUpper(0), 1.0);
  EXPECT_EQ(c.GLower(1), 1.0);
  EXPECT_EQ(c.GUpper(1), 2.0);
  // The scalars are the smallest lower and the largest upper bound.
  EXPECT_EQ(c.g_m, 0.5);
  EXPECT_EQ(c.g_M, 2.0);
  EXPECT_TRUE(c.PerJointGBounds());
  EXPECT_EQ(c.GLowerJoints(), Eigen::Vector2d(0.5, 1.0));
  EXPECT_EQ(c.GUpperJoints(), Eigen::Vector2d(1.0, 2.0));
  // The forms mix: a number for one key, a list for the other.
  const ControllerConfig m = Read(Section("  g_m: 0.5\n  g_M: [1.2, 2.2]\n"));
  EXPECT_EQ(m.GLower(1), 0.5);
  EXPECT_EQ(m.GUpper(0), 1.2);
  EXPECT_EQ(m.g_M, 2.2);
  // A list of equal entries is the number's config exactly.
  const ControllerConfig l = Read(Section("  g_m: [0.5, 0.5]\n  g_M: [2.5, 2.5]\n"));
  const ControllerConfig s = Read(Section("  g_m: 0.5\n  g_M: 2.5\n"));
  EXPECT_EQ(l.g_m_joint, s.g_m_joint);
  EXPECT_EQ(l.g_M_joint, s.g_M_joint);
  EXPECT_EQ(l.g_m, s.g_m);
  EXPECT_FALSE(l.PerJointGBounds());
}

TEST(ControllerConfig, EqualBoundsAreAFixedEstimateUnderTheElementwiseReading) {
  const ControllerConfig c = Read(Section("  g_m: [0.5, 1.5]\n  g_M: [1.0, 1.5]\n"));
  EXPECT_EQ(c.GLower(1), 1.5);
  EXPECT_EQ(c.GUpper(1), 1.5);
  const ControllerConfig every = Read(Section("  g_m: 1.0\n  g_M: 1.0\n"));
  EXPECT_EQ(every.g_m, every.g_M);
  // The Frobenius set {elements >= g_m, |Theta_g| <= g_M} needs g_m < g_M.
  const std::string e = ErrorOf(Section("  g_m: 1.0\n  g_M: 1.0\n", "  theta_g_bound: frobenius\n"));
  EXPECT_NE(e.find("key 'controller.g_M'"), std::string::npos) << e;
  EXPECT_NE(e.find("frobenius"), std::string::npos) << e;
}

TEST(ControllerConfig, ErrorsNameTheFileTheKeyAndTheJoint) {
  struct Case {
    const char* name;
    std::string lines;
    std::string key, also;
  };
  const std::vector<Case> cases = {
      {"lower above upper, joint 2", "  g_m: [0.5, 1.5]\n  g_M: [1.0, 1.2]\n", "key 'controller.g_M[1]'", "joint 2"},
      {"a joint's lower above a scalar upper", "  g_m: [0.5, 3.0]\n  g_M: 2.5\n", "key 'controller.g_M'", "joint 2"},
      {"scalars in the wrong order", "  g_m: 3.0\n  g_M: 2.5\n", "key 'controller.g_M'", ">= g_m"},
      {"zero in a list", "  g_m: [0.5, 0.0]\n  g_M: 2.5\n", "key 'controller.g_m[1]'", "joint 2: must be > 0"},
      {"negative number", "  g_m: -0.5\n  g_M: 2.5\n", "key 'controller.g_m'", "must be > 0"},
      {"list too long", "  g_m: [0.5, 0.6, 0.7]\n  g_M: 2.5\n", "key 'controller.g_m'", "a list of 2 numbers"},
      {"list too short", "  g_m: 0.5\n  g_M: [2.5]\n", "key 'controller.g_M'", "got a list of 1"},
      {"not a number", "  g_m: [0.5, abc]\n  g_M: 2.5\n", "key 'controller.g_m[1]'", "expected a number"},
      {"a map", "  g_m: {a: 1}\n  g_M: 2.5\n", "key 'controller.g_m'", "a list of 2 numbers"},
      {"missing", "  g_M: 2.5\n", "controller.g_m", "missing"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf(Section(c.lines));
    ASSERT_FALSE(e.empty()) << c.name;
    EXPECT_EQ(e.rfind("ctl.yaml:", 0), 0u) << c.name << ": " << e;  // file:line:col first
    EXPECT_NE(e.find(c.key), std::string::npos) << c.name << ": " << e;
    EXPECT_NE(e.find(c.also), std::string::npos) << c.name << ": " << e;
  }
  // The joint's line: g_M's list is on line 10 of the section.
  const std::string e = ErrorOf(Section("  g_m: [0.5, 1.5]\n  g_M: [1.0, 1.2]\n"));
  EXPECT_EQ(e.rfind("ctl.yaml:10:", 0), 0u) << e;
}

TEST(ControllerConfig, APerJointListIsRefusedUnderTheFrobeniusReading) {
  for (const std::string lines : {"  g_m: [0.5, 0.5]\n  g_M: 2.5\n", "  g_m: 0.1\n  g_M: [2.5, 2.0]\n"}) {
    const std::string e = ErrorOf(Section(lines, "  theta_g_bound: frobenius\n"));
    EXPECT_NE(e.find(lines.find('[') < lines.find("g_M") ? "key 'controller.g_m'" : "key 'controller.g_M'"),
              std::string::npos)
        << e;
    EXPECT_NE(e.find("theta_g_bound: elementwise"), std::string::npos) << e;
  }
  EXPECT_EQ(ErrorOf(Section("  g_m: 0.1\n  g_M: 2.5\n", "  theta_g_bound: frobenius\n")), "");
}

}  // namespace
}  // namespace fzlmi::control
