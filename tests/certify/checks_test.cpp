// The per-sample checks: ratios, violations, the transient derived from the Lyapunov data.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <stdexcept>

#include "fzlmi/certify/checks.hpp"

namespace fzlmi::certify {
namespace {

CertifiedClaims Claims() {
  CertifiedClaims c;
  c.observer = true;
  c.e_bound = 2.0;
  c.z_bound = 3.0;
  c.u_bound = 50.0;
  c.f_M = 20.0;
  c.g_m = 0.5;
  c.g_M = 2.5;
  c.rate_a = 0.5;  // mu = 1
  c.rate_b = 1.0;  // Gamma_0 = 1 -> r = 2
  c.rate_c = 0.0;
  c.P_z = Eigen::Matrix2d::Identity();
  c.v_theta_max = 0.0;
  c.kappa = 0.5;
  return c;
}

CheckSample Good(double t) {
  CheckSample s;
  s.t = t;
  s.e_norm = 1.0;
  s.z_norm = 1.5;
  s.u_norm = 10.0;
  s.theta_f_norm = 5.0;
  s.theta_g_norm = 3.0;
  s.theta_g_min = 0.7;
  s.theta_g_max = 2.0;
  s.dvdt = -0.1;
  return s;
}

TEST(Checks, DecreaseRadiusAndTransient) {
  CertifiedClaims c = Claims();
  EXPECT_DOUBLE_EQ(c.DecreaseRadius(), 2.0);
  // rho = 3, delta = a rho^2 - b rho = 4.5 - 3 = 1.5; level 1/2 * 1 * 9 = 4.5.
  Eigen::Vector2d z0(4.0, 0.0);  // V_z(0) = 8
  EXPECT_NEAR(c.TransientTime(z0), (8.0 - 4.5) / 1.5, 1e-12);
  EXPECT_EQ(c.TransientTime(Eigen::Vector2d(1.0, 1.0)), 0.0);
  // State-feedback form: dV/dt <= -a e^2 + c: r = sqrt(c / a).
  c.rate_b = 0.0;
  c.rate_c = 2.0;
  EXPECT_DOUBLE_EQ(c.DecreaseRadius(), 2.0);
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  c.rate_a = 0.0;
  EXPECT_FALSE(c.IsValid(&why));
}

TEST(Checks, NothingViolatedOnAGoodRun) {
  RunChecker rc(Claims(), Eigen::Vector2d(1.0, 0.0));
  EXPECT_EQ(rc.transient(), 0.0);
  for (int k = 0; k < 10; ++k) rc.Observe(Good(0.1 * k));
  EXPECT_FALSE(rc.violated());
  const auto& w = rc.worst();
  EXPECT_DOUBLE_EQ(w[static_cast<int>(CheckKind::kErrorUltimate)].ratio, 0.5);
  EXPECT_DOUBLE_EQ(w[static_cast<int>(CheckKind::kStateUltimate)].ratio, 0.5);
  EXPECT_DOUBLE_EQ(w[static_cast<int>(CheckKind::kInputBound)].ratio, 0.2);
  EXPECT_DOUBLE_EQ(w[static_cast<int>(CheckKind::kThetaF)].ratio, 0.25);
  EXPECT_DOUBLE_EQ(w[static_cast<int>(CheckKind::kThetaG)].ratio, 0.8);  // 2.0 / 2.5 > 0.5 / 0.7
  // dV/dt ratio: (dvdt + a z^2) / (b z) = (-0.1 + 1.125) / 1.5.
  EXPECT_NEAR(w[static_cast<int>(CheckKind::kLyapunovRate)].ratio, 1.025 / 1.5, 1e-12);
  EXPECT_NEAR(rc.last_rate_margin(), 1.5 - 1.025, 1e-12);
  EXPECT_EQ(w[0].samples, 10);
}

TEST(Checks, ANaNSampleIsAViolation) {
  RunChecker rc(Claims(), Eigen::Vector2d(1.0, 0.0));
  rc.Observe(Good(0.0));
  EXPECT_FALSE(rc.violated());
  CheckSample s = Good(0.1);
  s.e_norm = std::numeric_limits<double>::quiet_NaN();
  rc.Observe(s);
  EXPECT_TRUE(rc.violated());
  EXPECT_EQ(rc.worst()[static_cast<int>(CheckKind::kErrorUltimate)].violations, 1);
  EXPECT_EQ(rc.worst()[static_cast<int>(CheckKind::kInputBound)].violations, 0);
}

TEST(Checks, EachViolationIsCaughtWithItsTime) {
  for (int k = 0; k < kCheckCount; ++k) {
    RunChecker rc(Claims(), Eigen::Vector2d(1.0, 0.0));
    rc.Observe(Good(0.0));
    CheckSample bad = Good(1.25);
    switch (CheckFromIndex(k)) {
      case CheckKind::kErrorUltimate: bad.e_norm = 2.2; break;
      case CheckKind::kStateUltimate: bad.z_norm = 3.3; bad.dvdt = -10; break;
      case CheckKind::kInputBound: bad.u_norm = 51; break;
      case CheckKind::kThetaF: bad.theta_f_norm = 20.5; break;
      case CheckKind::kThetaG: bad.theta_g_min = 0.45; break;
      case CheckKind::kLyapunovRate: bad.dvdt = 1.0; break;
    }
    rc.Observe(bad);
    rc.Observe(Good(2.0));
    EXPECT_TRUE(rc.violated()) << ToString(CheckFromIndex(k));
    const auto& w = rc.worst()[static_cast<size_t>(k)];
    EXPECT_GT(w.ratio, 1.0) << ToString(CheckFromIndex(k));
    EXPECT_EQ(w.violations, 1);
    EXPECT_DOUBLE_EQ(w.time, 1.25);
  }
}

TEST(Checks, UltimateBoundsAreCheckedOnlyAfterTheTransient) {
  RunChecker rc(Claims(), Eigen::Vector2d(4.0, 0.0));  // T = 7/3
  CheckSample s = Good(1.0);
  s.e_norm = 100;  // during the transient: not checked
  rc.Observe(s);
  EXPECT_FALSE(rc.violated());
  EXPECT_EQ(rc.worst()[0].samples, 0);
  EXPECT_TRUE(std::isnan(rc.last_ratio(CheckKind::kErrorUltimate)));
  s.t = 3.0;
  rc.Observe(s);
  EXPECT_TRUE(rc.violated());
}

TEST(Checks, FrobeniusReadingUsesTheNorm) {
  CertifiedClaims c = Claims();
  c.theta_g_elementwise = false;
  RunChecker rc(c, Eigen::Vector2d(1.0, 0.0));
  CheckSample s = Good(0.0);
  s.theta_g_norm = 2.6;  // elements fine, norm above g_M
  rc.Observe(s);
  EXPECT_TRUE(rc.violated());
}

// Per-joint boxes (paper-notes 8): joint 1 in [0.5, 1], joint 2 in [1, 2.5].
CertifiedClaims PerJointClaims() {
  CertifiedClaims c = Claims();
  c.g_m_joint = Eigen::Vector2d(0.5, 1.0);
  c.g_M_joint = Eigen::Vector2d(1.0, 2.5);
  return c;
}

CheckSample PerJointSample(double t, double min1, double max1, double min2, double max2) {
  CheckSample s = Good(t);
  s.theta_g_min_joint = Eigen::Vector2d(min1, min2);
  s.theta_g_max_joint = Eigen::Vector2d(max1, max2);
  s.theta_g_min = std::min(min1, min2);
  s.theta_g_max = std::max(max1, max2);
  return s;
}

TEST(Checks, ThetaGIsCheckedAgainstEachJointsOwnBox) {
  std::string why;
  ASSERT_TRUE(PerJointClaims().IsValid(&why)) << why;
  // Inside each box: the largest ratio is joint 2's 2.0 / 2.5 against 0.5 / 0.7, 0.9 / 1, 1 / 1.2.
  RunChecker ok(PerJointClaims(), Eigen::Vector2d(1.0, 0.0));
  ok.Observe(PerJointSample(0.0, 0.7, 0.9, 1.2, 2.0));
  EXPECT_FALSE(ok.violated());
  EXPECT_DOUBLE_EQ(ok.last_ratio(CheckKind::kThetaG), 0.9);
  // Joint 1 at 1.2 is inside the hull [0.5, 2.5] but above its own 1: violated.
  RunChecker up(PerJointClaims(), Eigen::Vector2d(1.0, 0.0));
  up.Observe(PerJointSample(0.5, 0.7, 1.2, 1.2, 2.0));
  EXPECT_TRUE(up.violated());
  EXPECT_DOUBLE_EQ(up.worst()[static_cast<size_t>(CheckKind::kThetaG)].ratio, 1.2);
  // Joint 2 at 0.8, above the hull's 0.5, below its own 1: violated (ratio 1 / 0.8).
  RunChecker down(PerJointClaims(), Eigen::Vector2d(1.0, 0.0));
  down.Observe(PerJointSample(0.5, 0.7, 0.9, 0.8, 2.0));
  EXPECT_TRUE(down.violated());
  EXPECT_DOUBLE_EQ(down.worst()[static_cast<size_t>(CheckKind::kThetaG)].ratio, 1.0 / 0.8);
  // Without the per-joint ranges the sample can only be compared with the hull.
  RunChecker hull(PerJointClaims(), Eigen::Vector2d(1.0, 0.0));
  CheckSample overall = PerJointSample(0.5, 0.7, 1.2, 1.2, 2.0);
  overall.theta_g_min_joint.resize(0);
  overall.theta_g_max_joint.resize(0);
  hull.Observe(overall);
  EXPECT_FALSE(hull.violated());
  // A sample for another joint count is an error, not a silent pass.
  RunChecker three(PerJointClaims(), Eigen::Vector2d(1.0, 0.0));
  CheckSample s3 = Good(0.0);
  s3.theta_g_min_joint = Eigen::Vector3d(1, 1, 1);
  s3.theta_g_max_joint = Eigen::Vector3d(1, 1, 1);
  EXPECT_THROW(three.Observe(s3), std::invalid_argument);
}

TEST(Checks, SharedClaimsGiveTheOverallRatioWhateverTheSamplesJoints) {
  // [0.5, 2.5] for every joint: per-joint ranges give exactly the overall ratio.
  for (const auto& r : {std::array<double, 4>{0.7, 0.9, 1.2, 2.0}, {0.45, 0.9, 1.2, 2.6}, {0.6, 2.4, 0.55, 1.0}}) {
    RunChecker a(Claims(), Eigen::Vector2d(1.0, 0.0)), b(Claims(), Eigen::Vector2d(1.0, 0.0));
    CheckSample with = PerJointSample(0.0, r[0], r[1], r[2], r[3]);
    CheckSample without = with;
    without.theta_g_min_joint.resize(0);
    without.theta_g_max_joint.resize(0);
    a.Observe(with);
    b.Observe(without);
    EXPECT_EQ(a.last_ratio(CheckKind::kThetaG), b.last_ratio(CheckKind::kThetaG));
  }
}

TEST(Checks, AFixedEstimateIsOnItsBoundNotBeyondIt) {
  CertifiedClaims c = Claims();
  c.g_m_joint = Eigen::Vector2d(0.5, 1.5);
  c.g_M_joint = Eigen::Vector2d(2.5, 1.5);
  std::string why;
  ASSERT_TRUE(c.IsValid(&why)) << why;
  RunChecker rc(c, Eigen::Vector2d(1.0, 0.0));
  rc.Observe(PerJointSample(0.0, 0.7, 2.0, 1.5, 1.5));
  EXPECT_FALSE(rc.violated());
  EXPECT_DOUBLE_EQ(rc.last_ratio(CheckKind::kThetaG), 1.0);
  rc.Observe(PerJointSample(0.1, 0.7, 2.0, 1.5, 1.5 + 1e-6));
  EXPECT_TRUE(rc.violated());
}

TEST(Checks, PerJointClaimsMustLieInTheirHull) {
  std::string why;
  CertifiedClaims c = PerJointClaims();
  c.g_M_joint(1) = 3.0;  // above g_M = 2.5
  EXPECT_FALSE(c.IsValid(&why));
  c = PerJointClaims();
  c.g_m_joint(0) = 1.5;  // above its upper 1
  EXPECT_FALSE(c.IsValid(&why));
  c = PerJointClaims();
  c.g_M_joint.resize(1);
  EXPECT_FALSE(c.IsValid(&why));
  c = PerJointClaims();
  c.theta_g_elementwise = false;  // the Frobenius set is shared
  EXPECT_FALSE(c.IsValid(&why));
}

TEST(Checks, RatioConventions) {
  EXPECT_EQ(Ratio(0.0, 0.0), 0.0);
  EXPECT_TRUE(std::isinf(Ratio(1.0, 0.0)));
  EXPECT_DOUBLE_EQ(Ratio(1.0, 4.0), 0.25);
}

}  // namespace
}  // namespace fzlmi::certify
