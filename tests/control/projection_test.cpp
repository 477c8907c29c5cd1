#include "fzlmi/control/projection.hpp"

#include <gtest/gtest.h>

#include <random>

namespace fzlmi::control {
namespace {

Eigen::VectorXd RandomVector(int n, std::mt19937& rng, double scale) {
  std::normal_distribution<double> nd(0.0, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = nd(rng);
  return v;
}

TEST(Projection, InwardOrInteriorUpdatesAreUnchanged) {
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(4, 1.0);  // |theta| = 2
  Eigen::VectorXd W = Eigen::VectorXd::Constant(4, -3.0);     // outward: tr[W Theta^T] < 0
  Eigen::VectorXd d(4);
  EXPECT_FALSE(ProjectNormBall(theta, W, 0.5, 3.0, ProjectionForm::kStandard, d));  // interior
  EXPECT_LT((d + 0.5 * W).norm(), 1e-15);
  W = -W;  // inward on the boundary
  EXPECT_FALSE(ProjectNormBall(theta, W, 0.5, 2.0, ProjectionForm::kStandard, d));
  EXPECT_LT((d + 0.5 * W).norm(), 1e-15);
}

TEST(Projection, StandardIsTangentAndPrintedPushesInwardOnTheBoundary) {
  std::mt19937 rng(1);
  for (int rep = 0; rep < 100; ++rep) {
    Eigen::VectorXd theta = RandomVector(10, rng, 1.0);
    const double M = theta.norm();  // on the boundary
    Eigen::VectorXd W = RandomVector(10, rng, 5.0);
    if (W.dot(theta) > 0) W = -W;  // make it point outwards
    const double gamma = 0.7;
    Eigen::VectorXd d(10);
    ASSERT_TRUE(ProjectNormBall(theta, W, gamma, M, ProjectionForm::kStandard, d));
    EXPECT_NEAR(theta.dot(d), 0.0, 1e-12 * W.norm() * M);  // d|Theta|^2/dt = 0
    ASSERT_TRUE(ProjectNormBall(theta, W, gamma, M, ProjectionForm::kPrinted, d));
    // Printed second line: d|Theta|^2/dt = 2 gamma tr[W Theta^T] ((1 + M)^2 - 1) < 0 (paper-notes 3).
    const double expected = gamma * W.dot(theta) * ((1 + M) * (1 + M) - 1);
    EXPECT_NEAR(theta.dot(d), expected, 1e-10 * std::abs(expected));
    EXPECT_LT(theta.dot(d), 0.0);
  }
}

TEST(Projection, BoxAndLowerBound14) {
  Eigen::VectorXd theta(4), W(4), d(4);
  theta << 0.5, 2.5, 1.0, 0.5;
  W << 1.0, -1.0, 1.0, -1.0;  // -gamma W: down, up, down, up
  EXPECT_EQ(ProjectBox(theta, W, 2.0, 0.5, 2.5, d), 2);
  EXPECT_EQ(d(0), 0.0);   // at g_m going down: held
  EXPECT_EQ(d(1), 0.0);   // at g_M going up: held
  EXPECT_EQ(d(2), -2.0);  // interior
  EXPECT_EQ(d(3), 2.0);   // at g_m going up: free
  d.setConstant(7.0);
  EXPECT_EQ(ApplyLowerBound14(theta, W, 2.0, 0.5, d), 1);
  EXPECT_EQ(d(0), 0.0);   // (14): W >= 0 -> 0
  EXPECT_EQ(d(3), 2.0);   // (14): W < 0 -> -gamma W
  EXPECT_EQ(d(1), 7.0);   // not at the lower bound: untouched
}

TEST(Projection, JointBoundIsThePerJointEntryOrTheSharedValue) {
  EXPECT_EQ(JointBound(Eigen::VectorXd(), 0.5, 1), 0.5);  // empty: every joint has the scalar
  EXPECT_EQ(JointBound(Eigen::Vector2d(0.5, 1.0), 0.5, 1), 1.0);
  EXPECT_EQ(JointBound(Eigen::Vector2d(0.5, 1.0), 0.5, 0), 0.5);
}

/// A zero-width box (g_m,i = g_M,i: a fixed estimate) holds every element whatever W, and
/// the restoration puts an element that left it back on the point.
TEST(Projection, AZeroWidthBoxHoldsEveryElement) {
  Eigen::VectorXd theta = Eigen::VectorXd::Constant(4, 1.5), W(4), d(4);
  W << 1.0, -1.0, 0.0, 1e6;
  EXPECT_EQ(ProjectBox(theta, W, 2.0, 1.5, 1.5, d), 3);  // W = 0 gives d = 0 without a hold
  for (int k = 0; k < 4; ++k) EXPECT_EQ(d(k), 0.0) << k;
  Eigen::VectorXd off(3);
  off << 1.4, 1.5, 1.7;
  EXPECT_NEAR(RestoreBox(1.5, 1.5, off), 0.2, 1e-15);
  EXPECT_EQ(off, Eigen::VectorXd::Constant(3, 1.5));
}

/// Adversarial run: random huge W at every step, explicit steps far too long for the
/// continuous-time law, restoration after every step; the sets must hold at every sample.
TEST(Projection, InvariantsHoldAtEveryStepUnderAdversarialW) {
  std::mt19937 rng(2024);
  for (auto form : {ProjectionForm::kStandard, ProjectionForm::kPrinted}) {
    // Theta_f: |theta| <= f_M.
    Eigen::VectorXd tf = Eigen::VectorXd::Zero(54), d(54);
    const double f_M = 20.0;
    for (int k = 0; k < 5000; ++k) {
      const Eigen::VectorXd W = RandomVector(54, rng, k % 7 == 0 ? 1e4 : 10.0) - 3.0 * tf;
      ProjectNormBall(tf, W, 1.0, f_M, form, d);
      tf += 0.05 * d;
      RestoreNormBall(f_M, tf);
      ASSERT_LE(tf.norm(), f_M * (1 + 1e-14)) << "step " << k;
    }
    // Theta_g element-wise: every element in [g_m, g_M].
    Eigen::VectorXd tg = Eigen::VectorXd::Ones(18), dg(18);
    for (int k = 0; k < 5000; ++k) {
      const Eigen::VectorXd W = RandomVector(18, rng, 100.0);
      ProjectBox(tg, W, 0.1, 0.5, 2.5, dg);
      tg += 0.1 * dg;
      RestoreBox(0.5, 2.5, tg);
      ASSERT_GE(tg.minCoeff(), 0.5);
      ASSERT_LE(tg.maxCoeff(), 2.5);
    }
    // Theta_g Frobenius reading: |theta| <= g_M and every element >= g_m.
    Eigen::VectorXd th = Eigen::VectorXd::Constant(18, 0.55);
    for (int k = 0; k < 5000; ++k) {
      const Eigen::VectorXd W = RandomVector(18, rng, 100.0);
      ProjectNormBall(th, W, 0.1, 2.5, form, dg);
      ApplyLowerBound14(th, W, 0.1, 0.5, dg);
      th += 0.1 * dg;
      RestoreFrobeniusWithLowerBound(0.5, 2.5, th);
      ASSERT_GE(th.minCoeff(), 0.5) << "step " << k;
      ASSERT_LE(th.norm(), 2.5 * (1 + 1e-14)) << "step " << k;
    }
  }
}

TEST(Projection, FrobeniusRestorationStaysInsideAndMovesTowardsTheLowerCorner) {
  Eigen::VectorXd th(3);
  th << 0.2, 5.0, 1.0;
  const double worst = RestoreFrobeniusWithLowerBound(0.5, 2.0, th);
  EXPECT_GT(worst, 0.0);
  EXPECT_NEAR(th.norm(), 2.0, 1e-12);
  EXPECT_GE(th.minCoeff(), 0.5);
  EXPECT_DOUBLE_EQ(th(0), 0.5);  // the clamped element stays on its bound
  Eigen::VectorXd inside = Eigen::VectorXd::Constant(3, 0.6);
  EXPECT_EQ(RestoreFrobeniusWithLowerBound(0.5, 2.0, inside), 0.0);
  EXPECT_EQ(inside(1), 0.6);
}

}  // namespace
}  // namespace fzlmi::control
