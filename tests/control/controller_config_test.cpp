// A controller config built by hand: the scalar bounds for every joint, the per-joint
// boxes and their hull (IsValid, SetGBounds), and the matrices built from it.
#include "fzlmi/control/controller_config.hpp"

#include <gtest/gtest.h>

#include <string>

#include "fzlmi/core/error.hpp"

namespace fzlmi::control {
namespace {

ControllerConfig HandBuilt() {
  ControllerConfig c;
  c.n = 2;
  c.K = Eigen::MatrixXd(2, 2);
  c.K << 16, 8, 16, 8;
  c.L = Eigen::MatrixXd(2, 2);
  c.L << 50, 2500, 50, 2500;
  c.Q = 100 * Eigen::MatrixXd::Identity(4, 4);
  c.Q0 = c.Q;
  return c;
}

TEST(ControllerConfig, AHandBuiltConfigWithoutVectorsUsesTheScalars) {
  ControllerConfig c = HandBuilt();
  c.g_m = 0.4;
  c.g_M = 3.0;
  EXPECT_EQ(c.g_m_joint.size(), 0);
  EXPECT_EQ(c.GLower(1), 0.4);
  EXPECT_EQ(c.GUpper(0), 3.0);
  EXPECT_EQ(c.GLowerJoints(), Eigen::Vector2d(0.4, 0.4));
  EXPECT_FALSE(c.PerJointGBounds());
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  EXPECT_NO_THROW(BuildControllerMatrices(c, true));
  c.g_M = 0.3;
  EXPECT_FALSE(c.IsValid(&why));
}

TEST(ControllerConfig, IsValidChecksThePerJointBoxesAndTheirHull) {
  ControllerConfig c = HandBuilt();
  c.SetGBounds(Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(c.g_m, 0.5);
  EXPECT_EQ(c.g_M, 2.0);
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  // A scalar changed alone no longer describes the joints' boxes: refused, not guessed.
  ControllerConfig stale = c;
  stale.g_m = 0.7;
  EXPECT_FALSE(stale.IsValid(&why));
  EXPECT_NE(why.find("SetGBounds"), std::string::npos) << why;
  EXPECT_THROW(BuildControllerMatrices(stale, true), InputError);
  stale.SetGBounds(0.7, 2.5);
  EXPECT_TRUE(stale.IsValid(&why)) << why;
  EXPECT_EQ(stale.GLower(1), 0.7);
  // A joint's lower bound above its upper bound names the joint.
  ControllerConfig bad = c;
  bad.g_m_joint(1) = 2.5;
  bad.g_M = 2.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("joint 2"), std::string::npos) << why;
  // Sizes.
  ControllerConfig sized = c;
  sized.g_M_joint.resize(3);
  EXPECT_FALSE(sized.IsValid(&why));
  EXPECT_THROW(sized.SetGBounds(Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(2, 2, 2)), InputError);
  // The Frobenius reading has one set for all joints.
  ControllerConfig frob = c;
  frob.theta_g_bound = ThetaGBound::kFrobenius;
  EXPECT_FALSE(frob.IsValid(&why));
  frob.SetGBounds(0.1, 2.5);
  EXPECT_TRUE(frob.IsValid(&why)) << why;
}

}  // namespace
}  // namespace fzlmi::control
