// Properties of the chain dynamics (robot/chain_dynamics.hpp) on the shipped URDFs that hold
// for any correct implementation: the RNEA equals M qdd + C qd + g; Mdot - 2C is
// skew-symmetric; g is the gradient of the potential energy; the AutoDiff dM/dq is M's finite
// difference; the Ball instantiation encloses the double values and is tight at a point box;
// the URDF two-link arm is the paper's arm (robot::TwoLinkArm) in relative joint angles.
#include "fzlmi/robot/chain_dynamics.hpp"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <random>
#include <string>

#include "core/ball.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/robot/urdf_chain.hpp"
#include "robot/chain_dynamics_ball.hpp"

namespace fzlmi::robot {
namespace {

using fzlmi::internal::Ball;

struct Shipped {
  const char* file;
  const char* tip;
};
const Shipped kShipped[] = {{"two_link_paper.urdf", "link2"}, {"three_joint_arm.urdf", "tool"}, {"puma560.urdf", "link6"}};

ChainModel Load(const Shipped& s) {
  return ReadUrdfChain(std::string(FZLMI_SOURCE_DIR) + "/data/robots/" + s.file, "base_link", s.tip);
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

/// Random states, prismatic joints within [0, 0.3] m.
struct States {
  explicit States(const ChainModel& m) : model(m), rng(7) {}
  void Draw(Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const int n = model.dof();
    q->resize(n);
    qd->resize(n);
    qdd->resize(n);
    for (int i = 0; i < n; ++i) {
      (*q)(i) = model.joints[i].type == ChainJointType::kPrismatic ? 0.15 * (1 + u(rng)) : M_PI * u(rng);
      (*qd)(i) = 2 * u(rng);
      (*qdd)(i) = 5 * u(rng);
    }
  }
  const ChainModel& model;
  std::mt19937 rng;
};

class ChainProperties : public ::testing::TestWithParam<Shipped> {};

TEST_P(ChainProperties, InverseDynamicsIsInertiaTimesAccelerationPlusCoriolisPlusGravity) {
  const ChainModel model = Load(GetParam());
  States st(model);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q, qd, qdd;
    st.Draw(&q, &qd, &qdd);
    const Eigen::VectorXd tau = ChainInverseDynamics(model, q, qd, qdd);
    const Eigen::VectorXd sum = ChainInertia(model, q) * qdd + ChainCoriolis(model, q, qd) + ChainGravity(model, q);
    EXPECT_LT(MaxAbs(tau - sum), 1e-12 * std::max(1.0, MaxAbs(tau)));
    const Eigen::VectorXd with_matrix = ChainInertia(model, q) * qdd + ChainCoriolisMatrix(model, q, qd) * qd +
                                        ChainGravity(model, q);
    EXPECT_LT(MaxAbs(tau - with_matrix), 1e-12 * std::max(1.0, MaxAbs(tau)));
  }
}

TEST_P(ChainProperties, InertiaIsSymmetricPositiveDefinite) {
  const ChainModel model = Load(GetParam());
  States st(model);
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q, qd, qdd;
    st.Draw(&q, &qd, &qdd);
    const Eigen::MatrixXd M = ChainInertia(model, q);
    EXPECT_EQ(M, M.transpose());
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(M).info(), Eigen::Success);
  }
}

// Mdot by a central difference of M along qd: M(q + h qd) - M(q - h qd) over 2h has truncation
// error h^2/6 |M'''| |qd|^3 (~1e-10 |M| at h = 1e-5, |qd| <= 2) and rounding error about
// eps |M| / h (~2e-11 |M|), so 1e-8 |M| leaves a margin of 100 and still catches any wrong
// term (a missing Christoffel term is of the order of |dM/dq| |qd|).
TEST_P(ChainProperties, MdotMinusTwoCIsSkewSymmetric) {
  const ChainModel model = Load(GetParam());
  States st(model);
  const double h = 1e-5;
  for (int trial = 0; trial < 30; ++trial) {
    Eigen::VectorXd q, qd, qdd;
    st.Draw(&q, &qd, &qdd);
    const Eigen::MatrixXd M = ChainInertia(model, q);
    const Eigen::MatrixXd Mdot = (ChainInertia(model, q + h * qd) - ChainInertia(model, q - h * qd)) / (2 * h);
    const Eigen::MatrixXd C = ChainCoriolisMatrix(model, q, qd);
    const Eigen::MatrixXd N = Mdot - 2 * C;
    EXPECT_LT(MaxAbs(N + N.transpose()), 1e-8 * MaxAbs(M)) << "trial " << trial;
    // And the AutoDiff dM/dq (what C is built from) is M's derivative.
    const std::vector<Eigen::MatrixXd> dM = ChainInertiaDerivatives(model, q);
    Eigen::MatrixXd Mdot_ad = Eigen::MatrixXd::Zero(model.dof(), model.dof());
    for (int k = 0; k < model.dof(); ++k) Mdot_ad += dM[k] * qd(k);
    EXPECT_LT(MaxAbs(Mdot_ad - Mdot), 1e-8 * MaxAbs(M));
  }
}

TEST_P(ChainProperties, GravityIsTheGradientOfThePotentialEnergy) {
  const ChainModel model = Load(GetParam());
  States st(model);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    Eigen::VectorXd q, qd, qdd;
    st.Draw(&q, &qd, &qdd);
    const Eigen::VectorXd g = ChainGravity(model, q);
    for (int i = 0; i < model.dof(); ++i) {
      Eigen::VectorXd dq = Eigen::VectorXd::Zero(model.dof());
      dq(i) = h;
      const double fd = (ChainPotentialEnergy(model, q + dq) - ChainPotentialEnergy(model, q - dq)) / (2 * h);
      EXPECT_NEAR(fd, g(i), 1e-7 * std::max(1.0, MaxAbs(g)));
    }
  }
}

TEST_P(ChainProperties, BallsEncloseTheDoubleValuesAndArePointTightAtAPointBox) {
  const ChainModel model = Load(GetParam());
  const int n = model.dof();
  States st(model);
  for (int trial = 0; trial < 5; ++trial) {
    Eigen::VectorXd q, qd, qdd;
    st.Draw(&q, &qd, &qdd);
    std::vector<Ball> bq, bqd, bqdd;
    for (int i = 0; i < n; ++i) {
      bq.emplace_back(q(i));
      bqd.emplace_back(qd(i));
      bqdd.emplace_back(qdd(i));
    }
    const Eigen::MatrixXd M = ChainInertia(model, q);
    const Eigen::VectorXd g = ChainGravity(model, q), tau = ChainInverseDynamics(model, q, qd, qdd);
    const std::vector<Ball> BM = internal::BallChainInertia(model, bq);
    const std::vector<Ball> Bg = internal::BallChainGravity(model, bq);
    const std::vector<Ball> Btau = internal::BallChainInverseDynamics(model, bq, bqd, bqdd);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) {
        // The double value is within its own rounding of the exact one the ball holds.
        const Ball& b = BM[i * n + j];
        EXPECT_NEAR(b.Mid(), M(i, j), 1e-13 * std::max(1.0, MaxAbs(M)));
        EXPECT_LT(b.Radius(), 1e-13 * std::max(1.0, MaxAbs(M))) << "not tight at a point";
      }
      EXPECT_NEAR(Bg[i].Mid(), g(i), 1e-13 * std::max(1.0, MaxAbs(g)));
      EXPECT_LT(Bg[i].Radius(), 1e-13 * std::max(1.0, MaxAbs(g)));
      EXPECT_NEAR(Btau[i].Mid(), tau(i), 1e-12 * std::max(1.0, MaxAbs(tau)));
      EXPECT_LT(Btau[i].Radius(), 1e-12 * std::max(1.0, MaxAbs(tau)));
    }
    // A box of half width 0.01 rad around q: M and g at points of the box are inside.
    std::vector<Ball> box;
    for (int i = 0; i < n; ++i) box.push_back(Ball::FromInterval(q(i) - 0.01, q(i) + 0.01));
    const std::vector<Ball> BMbox = internal::BallChainInertia(model, box);
    const std::vector<Ball> Bgbox = internal::BallChainGravity(model, box);
    std::mt19937 rng(trial);
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    for (int k = 0; k < 20; ++k) {
      Eigen::VectorXd p = q;
      for (int i = 0; i < n; ++i) p(i) += (k == 0 ? -0.01 : (k == 1 ? 0.01 : u(rng)));
      const Eigen::MatrixXd Mp = ChainInertia(model, p);
      const Eigen::VectorXd gp = ChainGravity(model, p);
      for (int i = 0; i < n; ++i) {
        EXPECT_TRUE(Bgbox[i].Contains(gp(i))) << i;
        for (int j = 0; j < n; ++j) EXPECT_TRUE(BMbox[i * n + j].Contains(Mp(i, j))) << i << "," << j;
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Shipped, ChainProperties, ::testing::ValuesIn(kShipped),
                         [](const ::testing::TestParamInfo<Shipped>& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

// The URDF arm's joint angles are relative (theta1 = q1, theta2 = q2 - q1), TwoLinkArm's
// absolute: q = T theta with T = [1 0; 1 1], so the Lagrangian gives M_theta = T^T M_q T,
// c_theta = T^T c_q (T is constant) and g_theta = T^T g_q.
TEST(UrdfTwoLink, IsThePapersArmInRelativeAngles) {
  ChainModel model = Load(kShipped[0]);
  model.gravity = Eigen::Vector3d(0, 0, -9.81);
  const TwoLinkArm arm{TwoLinkArmOptions{}};
  Eigen::Matrix2d T;
  T << 1, 0, 1, 1;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector2d theta(M_PI * u(rng), M_PI * u(rng)), theta_d(3 * u(rng), 3 * u(rng));
    const Eigen::Vector2d q = T * theta, qd = T * theta_d;
    Eigen::Matrix2d Mq;
    Eigen::Vector2d cq, gq;
    arm.Inertia(q, &Mq);
    arm.Coriolis(q, qd, &cq);
    arm.Gravity(q, &gq);
    const Eigen::MatrixXd M = ChainInertia(model, theta);
    const Eigen::VectorXd c = ChainCoriolis(model, theta, theta_d), g = ChainGravity(model, theta);
    worst = std::max({worst, MaxAbs(M - T.transpose() * Mq * T), MaxAbs(c - T.transpose() * cq),
                      MaxAbs(g - T.transpose() * gq)});
    EXPECT_NEAR(ChainPotentialEnergy(model, theta) - arm.PotentialEnergy(q),
                ChainPotentialEnergy(model, Eigen::Vector2d::Zero()) - arm.PotentialEnergy(Eigen::Vector2d::Zero()), 1e-12);
  }
  EXPECT_LT(worst, 1e-12);
  std::printf("URDF two-link vs TwoLinkArm: worst |difference| %.3g\n", worst);
}

TEST(ChainDynamics, WrongSizesAreInputErrors) {
  const ChainModel model = Load(kShipped[2]);
  EXPECT_THROW(ChainInertia(model, Eigen::VectorXd::Zero(5)), InputError);
  EXPECT_THROW(ChainCoriolis(model, Eigen::VectorXd::Zero(6), Eigen::VectorXd::Zero(7)), InputError);
}

}  // namespace
}  // namespace fzlmi::robot
