// The bound inputs of the ultimate bounds with per-joint boxes [g_m,i, g_M,i] of theta_g,i
// (paper-notes 8): the parameter-error bound |Theta_g-bar|^2 <= sum_i R_i (g_M,i - g_m,i)^2,
// the torque bounds' 1/g_m = max_i 1/g_m,i, and the checks of the inputs.
#include "fzlmi/design/ultimate_bounds.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/linalg/lyapunov.hpp"

namespace fzlmi::design {
namespace {

BoundInputs Shared() {
  BoundInputs b;
  b.g_m = 0.5;
  b.g_M = 2.5;
  b.f_M = 20;
  b.q0 = 5;
  b.omega0 = 3;
  b.gamma1 = 1;
  b.gamma2 = 0.1;
  b.theta_g_elements = 18;
  return b;
}

// Section 5's arm: joint 1 in [0.5, 1], joint 2 in [1, 2.5]; 9 elements each.
BoundInputs PerJoint() {
  BoundInputs b = Shared();
  b.g_m_joint = Eigen::Vector2d(0.5, 1.0);
  b.g_M_joint = Eigen::Vector2d(1.0, 2.5);
  b.theta_g_joint_elements = {9, 9};
  return b;
}

TEST(BoundInputs, ThetaGErrorBoundIsSummedJointByJoint) {
  // Shared box: 18 (2.5 - 0.5)^2, the formula of the scalar bounds.
  EXPECT_EQ(Shared().ThetaGErrorBound2(), 18 * 2.0 * 2.0);
  // The same box given per joint gives the same number.
  BoundInputs same = Shared();
  same.g_m_joint = Eigen::Vector2d(0.5, 0.5);
  same.g_M_joint = Eigen::Vector2d(2.5, 2.5);
  same.theta_g_joint_elements = {9, 9};
  EXPECT_EQ(same.ThetaGErrorBound2(), Shared().ThetaGErrorBound2());
  // Per joint: 9 * 0.5^2 + 9 * 1.5^2.
  EXPECT_DOUBLE_EQ(PerJoint().ThetaGErrorBound2(), 9 * 0.25 + 9 * 2.25);
  // Rule counts not known: the widest box for every element (still a bound).
  BoundInputs unknown = PerJoint();
  unknown.theta_g_joint_elements.clear();
  EXPECT_DOUBLE_EQ(unknown.ThetaGErrorBound2(), 18 * 1.5 * 1.5);
  // A fixed estimate contributes nothing.
  BoundInputs fixed = PerJoint();
  fixed.g_m_joint(1) = fixed.g_M_joint(1) = 2.5;
  fixed.g_m = 0.5;
  EXPECT_DOUBLE_EQ(fixed.ThetaGErrorBound2(), 9 * 0.25);
  std::string why;
  EXPECT_TRUE(fixed.IsValid(&why)) << why;
  // Frobenius reading: 4 g_M^2, whatever else.
  BoundInputs frob = Shared();
  frob.elementwise = false;
  EXPECT_EQ(frob.ThetaGErrorBound2(), 4 * 2.5 * 2.5);
}

TEST(BoundInputs, IsValidChecksTheJointsBoxesAndTheirHull) {
  std::string why;
  EXPECT_TRUE(PerJoint().IsValid(&why)) << why;
  EXPECT_EQ(PerJoint().GLower(1), 1.0);
  EXPECT_EQ(Shared().GUpper(1), 2.5);  // no vectors: the scalars
  EXPECT_TRUE(PerJoint().PerJoint());
  EXPECT_FALSE(Shared().PerJoint());
  BoundInputs b = PerJoint();
  b.g_m = 0.4;  // not the smallest lower bound
  EXPECT_FALSE(b.IsValid(&why));
  b = PerJoint();
  b.g_M_joint(0) = 0.4;  // below its lower bound
  EXPECT_FALSE(b.IsValid(&why));
  b = PerJoint();
  b.theta_g_joint_elements = {9, 8};  // does not sum to 18
  EXPECT_FALSE(b.IsValid(&why));
  b = PerJoint();
  b.elementwise = false;  // the Frobenius set is shared
  EXPECT_FALSE(b.IsValid(&why));
  b = Shared();
  b.g_M = b.g_m;  // a fixed estimate of every joint: element-wise only
  EXPECT_TRUE(b.IsValid(&why)) << why;
  b.elementwise = false;
  EXPECT_FALSE(b.IsValid(&why));
}

TEST(UltimateBounds, PerJointBoxesShrinkTheParameterPartAndKeepTheTorqueDivisor) {
  const LoopMatrices m = LoopMatrices::From(Gains::Paper(2));
  const Eigen::MatrixXd P = linalg::SolveStableLyapunov(m.Ac, 100 * Eigen::MatrixXd::Identity(4, 4)).X;
  LambdaSet set;
  set.n = 2;
  set.mode = UncertaintyMode::kGrid;
  for (double h : {-1.0, 1.0})
    for (double d1 : {1.0, 2.0}) {
      UncertaintyPoint p;
      p.H = Eigen::Matrix2d::Zero();
      p.H(0, 1) = p.H(1, 0) = h;
      p.d = Eigen::Vector2d(d1, 0.5);
      p.g_star = Eigen::Vector2d(0.75, 1.5);
      p.coords = Eigen::Vector3d(h, d1, 0.5);
      set.points.push_back(p);
    }
  const UltimateBounds a = ComputeUltimateBounds(Condition::kSf, set, m, P, Eigen::MatrixXd(), 0.01, Shared());
  const UltimateBounds b = ComputeUltimateBounds(Condition::kSf, set, m, P, Eigen::MatrixXd(), 0.01, PerJoint());
  ASSERT_TRUE(a.available) << a.note;
  ASSERT_TRUE(b.available) << b.note;
  const double vf = 4.0 * 20 * 20 / 2.0;
  EXPECT_DOUBLE_EQ(a.v_theta_max, vf + 72.0 / 0.2);
  EXPECT_DOUBLE_EQ(b.v_theta_max, vf + 22.5 / 0.2);
  EXPECT_LT(b.error, a.error);
  // The printed torque (32) divides by g_m = min_i g_m,i = 0.5 in both.
  EXPECT_EQ(a.printed_torque, b.printed_torque);
  const double Knorm = Eigen::JacobiSVD<Eigen::MatrixXd>(m.K).singularValues()(0);
  EXPECT_NEAR(b.printed_torque, (20 + 5 + Knorm * b.printed_error) / 0.5, 1e-12 * b.printed_torque);
  EXPECT_NEAR(b.torque, (20 + 5 + Knorm * b.error) / 0.5, 1e-12 * b.torque);
  // The assumptions name the joints' boxes.
  bool named = false;
  for (const auto& s : BoundAssumptions(Condition::kSf, PerJoint()))
    named |= s.find("theta_g,2 in [1, 2.5]") != std::string::npos;
  EXPECT_TRUE(named);
  BoundInputs bad = PerJoint();
  bad.g_m = 0.3;
  EXPECT_THROW(ComputeUltimateBounds(Condition::kSf, set, m, P, Eigen::MatrixXd(), 0.01, bad), InputError);
}

}  // namespace
}  // namespace fzlmi::design
