// robot::SerialArm (robot/serial_arm.hpp): the Manipulator built from a URDF chain.
#include "fzlmi/robot/serial_arm.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fzlmi/core/error.hpp"
#include "fzlmi/robot/chain_dynamics.hpp"
#include "fzlmi/robot/urdf_chain.hpp"

namespace fzlmi::robot {
namespace {

SerialArm Arm(const char* file, const char* tip, UncertaintySelection u = UncertaintySelection::kNone) {
  SerialArmOptions o;
  o.chain = ReadUrdfChain(std::string(FZLMI_SOURCE_DIR) + "/data/robots/" + file, "base_link", tip);
  o.uncertainty = u;
  return SerialArm(o);
}

/// Max |E(t) - E(0)| of T + V along an unforced run of `arm` (RK4 at dt over t_end), and E's scale.
std::pair<double, double> EnergyDrift(const SerialArm& arm, Eigen::VectorXd q, Eigen::VectorXd qd, double dt, double t_end) {
  const int n = arm.dof();
  auto f = [&](const Eigen::VectorXd& s) {
    Eigen::VectorXd out(2 * n);
    out.head(n) = s.tail(n);
    out.tail(n) = arm.Acceleration(s.head(n), s.tail(n), Eigen::VectorXd::Zero(n));
    return out;
  };
  auto energy = [&](const Eigen::VectorXd& s) { return arm.KineticEnergy(s.head(n), s.tail(n)) + arm.PotentialEnergy(s.head(n)); };
  Eigen::VectorXd x(2 * n);
  x << q, qd;
  const double e0 = energy(x);
  double drift = 0, scale = std::abs(e0) + arm.KineticEnergy(q, qd);
  for (int k = 0; k < static_cast<int>(std::lround(t_end / dt)); ++k) {
    const Eigen::VectorXd k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    drift = std::max(drift, std::abs(energy(x) - e0));
  }
  return {drift, scale};
}

// RK4's energy error is O(dt^4): at dt = 1e-3 over 2 s it was 5e-9 (two-link), 7e-12 (three-joint)
// and 7e-9 (PUMA 560) of the energy scale when measured, so 1e-7 leaves a margin of 15; a wrong
// c (the printed two-link c2 sign: tests/robot/two_link_arm_test.cpp) drifts by O(0.1) or more.
TEST(SerialArm, UnforcedFrictionlessArmConservesEnergy) {
  struct Case {
    const char* file;
    const char* tip;
  };
  for (const Case c : {Case{"two_link_paper.urdf", "link2"}, Case{"three_joint_arm.urdf", "tool"}, Case{"puma560.urdf", "link6"}}) {
    const SerialArm arm = Arm(c.file, c.tip);
    Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(arm.dof(), 0.3, -0.6), qd = Eigen::VectorXd::LinSpaced(arm.dof(), 1.0, -0.5);
    for (int i = 0; i < arm.dof(); ++i)
      if (arm.chain().joints[i].type == ChainJointType::kPrismatic) q(i) = 0.1, qd(i) = 0.05;
    const auto [drift, scale] = EnergyDrift(arm, q, qd, 1e-3, 2.0);
    std::printf("%s: energy drift %.3g J of %.3g J\n", c.file, drift, scale);
    EXPECT_LT(drift, 1e-7 * std::max(1.0, scale)) << c.file;
  }
}

TEST(SerialArm, DampingAndFrictionEnterAsTauCAndTauD) {
  SerialArm arm = Arm("three_joint_arm.urdf", "tool");
  const Eigen::Vector3d q(0.1, 0.2, 0.1), qd(0.5, -0.25, 0.0);
  Eigen::VectorXd tc, td;
  arm.ContinuousUncertainty(q, qd, &tc);
  arm.DiscontinuousUncertainty(q, qd, &td);
  EXPECT_EQ(tc, Eigen::VectorXd::Zero(3));
  EXPECT_EQ(td, Eigen::VectorXd::Zero(3));
  arm.set_uncertainty(UncertaintySelection::kBoth);
  arm.ContinuousUncertainty(q, qd, &tc);
  arm.DiscontinuousUncertainty(q, qd, &td);
  // URDF <dynamics>: waist 0.8 / 1.5, shoulder 0.5 / 1.0, forearm 2.0 / 3.0; sign(0) = 0.
  EXPECT_EQ(tc, Eigen::Vector3d(0.8 * 0.5, 0.5 * -0.25, 0.0));
  EXPECT_EQ(td, Eigen::Vector3d(1.5, -1.0, 0.0));
  // With friction and damping acting, an unforced run loses energy.
  ModelTerms<Eigen::Dynamic> t;
  t.Resize(3);
  arm.Evaluate(q, qd, &t);
  EXPECT_LT((t.G * t.M - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.F + t.G * (t.c + t.g + t.tau_c)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.d + t.G * t.tau_d).cwiseAbs().maxCoeff(), 1e-12);
  const double power = qd.dot(-(t.tau_c + t.tau_d));
  EXPECT_LT(power, 0.0);
}

TEST(SerialArm, TermsAreTheChainDynamics) {
  const SerialArm arm = Arm("puma560.urdf", "link6");
  EXPECT_EQ(arm.dof(), 6);
  EXPECT_EQ(arm.name(), "urdf/puma560");
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, -1.0, 1.0), qd = Eigen::VectorXd::LinSpaced(6, 0.5, -0.5);
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  arm.Inertia(q, &M);
  arm.Coriolis(q, qd, &c);
  arm.Gravity(q, &g);
  EXPECT_EQ(M, ChainInertia(arm.chain(), q));
  EXPECT_EQ(c, ChainCoriolis(arm.chain(), q, qd));
  EXPECT_EQ(g, ChainGravity(arm.chain(), q));
  EXPECT_LT((arm.CoriolisMatrix(q, qd) * qd - c).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SerialArm, InvalidOptionsAreInputErrors) {
  SerialArmOptions o;
  EXPECT_THROW(SerialArm{o}, InputError);  // no joints
  o.chain = ReadUrdfChain(std::string(FZLMI_SOURCE_DIR) + "/data/robots/two_link_paper.urdf", "base_link", "link2");
  o.sign_smoothing = -1;
  EXPECT_THROW(SerialArm{o}, InputError);
}

}  // namespace
}  // namespace fzlmi::robot
