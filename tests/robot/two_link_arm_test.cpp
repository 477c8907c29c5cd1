#include "fzlmi/robot/two_link_arm.hpp"

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <cmath>

#include "fzlmi/core/error.hpp"

namespace fzlmi::robot {
namespace {

using Vec2 = Eigen::Vector2d;

/// Energy T + V along an unforced, frictionless run (RK4, dt = 1e-4), max deviation.
double EnergyDrift(TwoLinkVariant variant, double t_end) {
  TwoLinkArmOptions o;
  o.variant = variant;
  TwoLinkArm arm(o);
  Eigen::Vector4d x(0.5, 2.0, -0.5, 1.0);  // [q1 qd1 q2 qd2], the paper's x(0)
  auto f = [&](const Eigen::Vector4d& s) {
    const Vec2 q(s(0), s(2)), qd(s(1), s(3));
    const Vec2 a = arm.Acceleration(q, qd, Vec2::Zero());
    return Eigen::Vector4d(s(1), a(0), s(3), a(1));
  };
  auto energy = [&](const Eigen::Vector4d& s) {
    const Vec2 q(s(0), s(2)), qd(s(1), s(3));
    return arm.KineticEnergy(q, qd) + arm.PotentialEnergy(q);
  };
  const double e0 = energy(x), dt = 1e-4;
  double drift = 0.0;
  for (int k = 0; k < static_cast<int>(t_end / dt); ++k) {
    const Eigen::Vector4d k1 = f(x), k2 = f(x + 0.5 * dt * k1), k3 = f(x + 0.5 * dt * k2), k4 = f(x + dt * k3);
    x += dt / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
    drift = std::max(drift, std::abs(energy(x) - e0));
  }
  return drift;
}

TEST(TwoLinkArm, LagrangianVariantConservesEnergy) {
  // Total energy scale is (m1 + m2) g l1 + m2 g l2 ~ 29 J; RK4 at dt = 1e-4 is accurate to ~1e-9.
  const double drift = EnergyDrift(TwoLinkVariant::kLagrangian, 3.0);
  EXPECT_LT(drift, 1e-7);
}

TEST(TwoLinkArm, PrintedVariantDoesNotConserveEnergy) {
  // The printed c2 has the wrong sign: dE/dt = -2 m2 l1 l2 sin(q2 - q1) qd1^2 qd2 != 0.
  const double drift = EnergyDrift(TwoLinkVariant::kPaper, 3.0);
  EXPECT_GT(drift, 0.1);
}

TEST(TwoLinkArm, InertiaIsSymmetricPositiveDefiniteOverAGrid) {
  for (double m2 : {0.1, 1.0, 5.0}) {
    TwoLinkArmOptions o;
    o.m2 = m2;
    o.l2 = 0.7;
    TwoLinkArm arm(o);
    for (int i = 0; i <= 24; ++i)
      for (int j = 0; j <= 24; ++j) {
        const Vec2 q(-M_PI + 2 * M_PI * i / 24, -M_PI + 2 * M_PI * j / 24);
        Eigen::Matrix2d M;
        arm.Inertia(q, &M);
        EXPECT_EQ(M(0, 1), M(1, 0));
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(M);
        // det M = l1^2 l2^2 m2 (m1 + m2 sin^2(q1 - q2)) >= m1 m2 l1^2 l2^2 > 0.
        EXPECT_GT(es.eigenvalues()(0), 0.0);
        EXPECT_GE(M.determinant(), o.m1 * o.m2 * o.l1 * o.l1 * o.l2 * o.l2 * (1 - 1e-12));
      }
  }
}

TEST(TwoLinkArm, EvaluateMatchesTheSeparateTermsAndEquation2) {
  TwoLinkArmOptions o;
  o.uncertainty = UncertaintySelection::kBoth;
  for (auto variant : {TwoLinkVariant::kLagrangian, TwoLinkVariant::kPaper}) {
    o.variant = variant;
    TwoLinkArm arm(o);
    const Vec2 q(0.3, -1.1), qd(-0.7, 2.5), u(1.5, -3.0);
    ModelTerms<2> t;
    arm.Evaluate(q, qd, &t);
    Eigen::Matrix2d M;
    Vec2 c, g, tc, td;
    arm.Inertia(q, &M);
    arm.Coriolis(q, qd, &c);
    arm.Gravity(q, &g);
    arm.ContinuousUncertainty(q, qd, &tc);
    arm.DiscontinuousUncertainty(q, qd, &td);
    EXPECT_LT((t.M - M).norm(), 1e-14);
    EXPECT_LT((t.c - c).norm(), 1e-14);
    EXPECT_LT((t.g - g).norm(), 1e-14);
    EXPECT_LT((t.tau_c - tc).norm(), 1e-13);  // sin(3 q1), sin(2 q2) by angle addition
    EXPECT_LT((t.tau_d - td).norm(), 1e-15);
    EXPECT_LT((t.G * M - Eigen::Matrix2d::Identity()).norm(), 1e-14);
    // (1) and (2) agree: M (F + G u + d) + c + g + tau_c + tau_d = u.
    const Vec2 qdd = t.F + t.G * u + t.d;
    EXPECT_LT((M * qdd + c + g + tc + td - u).norm(), 1e-12);
    // Section 5's terms, written out.
    EXPECT_NEAR(tc(0), qd(0) + 10 * std::sin(3 * q(0)), 1e-14);
    EXPECT_NEAR(tc(1), 1.2 * qd(1) + 5 * std::sin(2 * q(1)), 1e-14);
    EXPECT_EQ(td(0), -2.0);
    EXPECT_EQ(td(1), 1.0);
    const double h = std::cos(q(0)) * std::sin(q(1)) - std::sin(q(0)) * std::cos(q(1));
    EXPECT_NEAR(c(0), -h * qd(1) * qd(1), 1e-14);
    EXPECT_NEAR(c(1), (variant == TwoLinkVariant::kPaper ? -h : h) * qd(0) * qd(0), 1e-14);
    EXPECT_NEAR(g(0), -9.81 * 2 * std::sin(q(0)), 1e-14);
  }
}

TEST(TwoLinkArm, NonIntegerTauCFrequenciesTakeTheDirectSine) {
  TwoLinkArmOptions o;
  o.uncertainty = UncertaintySelection::kTauC;
  o.frequency = Vec2(2.5, 9.0);
  TwoLinkArm arm(o);
  ModelTerms<2> t;
  for (double x = -3; x <= 3; x += 0.37) {
    const Vec2 q(x, -0.6 * x), qd(0.1, -0.2);
    arm.Evaluate(q, qd, &t);
    Vec2 tc;
    arm.ContinuousUncertainty(q, qd, &tc);
    EXPECT_LT((t.tau_c - tc).norm(), 1e-13);
  }
  o.frequency = Vec2(3, 2);
  TwoLinkArm paper(o);
  for (double x = -7; x <= 7; x += 0.29) {
    const Vec2 q(x, 0.8 * x), qd(0, 0);
    paper.Evaluate(q, qd, &t);
    EXPECT_NEAR(t.tau_c(0), 10 * std::sin(3 * x), 1e-12);
    EXPECT_NEAR(t.tau_c(1), 5 * std::sin(1.6 * x), 1e-12);
  }
}

TEST(TwoLinkArm, GravityIsTheGradientOfThePotential) {
  TwoLinkArm arm(TwoLinkArmOptions{});
  const Vec2 q(0.4, 1.3);
  Vec2 g;
  arm.Gravity(q, &g);
  const double h = 1e-6;
  for (int i = 0; i < 2; ++i) {
    Vec2 dq = Vec2::Zero();
    dq(i) = h;
    EXPECT_NEAR((arm.PotentialEnergy(q + dq) - arm.PotentialEnergy(q - dq)) / (2 * h), g(i), 1e-8);
  }
}

TEST(TwoLinkArm, UncertaintySelectionAndSignAtZero) {
  TwoLinkArmOptions o;
  o.uncertainty = UncertaintySelection::kTauD;
  TwoLinkArm arm(o);
  Vec2 tc, td;
  arm.ContinuousUncertainty(Vec2(1, 1), Vec2(1, 1), &tc);
  arm.DiscontinuousUncertainty(Vec2(1, 1), Vec2(0, -3), &td);
  EXPECT_EQ(tc.norm(), 0.0);
  EXPECT_EQ(td(0), 0.0);  // sign(0) = 0
  EXPECT_EQ(td(1), -1.0);
  arm.set_uncertainty(UncertaintySelection::kNone);
  arm.DiscontinuousUncertainty(Vec2(1, 1), Vec2(1, 1), &td);
  EXPECT_EQ(td.norm(), 0.0);
}

TEST(TwoLinkArm, DriftIsEvaluatesF) {
  for (auto variant : {TwoLinkVariant::kLagrangian, TwoLinkVariant::kPaper})
    for (auto unc : {UncertaintySelection::kNone, UncertaintySelection::kBoth}) {
      TwoLinkArmOptions o;
      o.variant = variant;
      o.uncertainty = unc;
      o.frequency = Eigen::Vector2d(3.0, 2.5);  // one angle-addition sine, one direct
      auto arm = std::make_shared<TwoLinkArm>(o);
      DynamicManipulator<2> dyn(arm);
      for (double a = -3.0; a <= 3.0; a += 0.37) {
        const Eigen::Vector2d q(a, 0.7 - a), qd(2 * a, -a);
        ModelTerms<2> t;
        arm->Evaluate(q, qd, &t);
        Eigen::Vector2d F;
        arm->Drift(q, qd, &F);
        EXPECT_EQ(F, t.F);
        // At the pose of t with another velocity: the same value as Drift there.
        const Eigen::Vector2d qd2(-0.5 * a, 3.0 + a);
        Eigen::Vector2d Fp, Fq;
        arm->DriftAtPose(t, q, qd2, &Fp);
        arm->Drift(q, qd2, &Fq);
        EXPECT_EQ(Fp, Fq);
        EXPECT_NEAR(t.sin_q(0), std::sin(q(0)), 1e-15);
        EXPECT_NEAR(t.cos_q(1), std::cos(q(1)), 1e-15);
        Eigen::VectorXd Fd;
        dyn.Drift(q, qd, &Fd);
        EXPECT_EQ(Eigen::Vector2d(Fd), t.F);
      }
    }
}

TEST(TwoLinkArm, DynamicAdapterGivesTheSameTerms) {
  TwoLinkArmOptions o;
  o.uncertainty = UncertaintySelection::kBoth;
  auto arm = std::make_shared<TwoLinkArm>(o);
  DynamicManipulator<2> dyn(arm);
  EXPECT_EQ(dyn.dof(), 2);
  const Eigen::VectorXd q = Vec2(0.2, 0.9), qd = Vec2(1.0, -2.0);
  ModelTerms<Eigen::Dynamic> t;
  t.Resize(2);
  dyn.Evaluate(q, qd, &t);
  ModelTerms<2> f;
  arm->Evaluate(Vec2(0.2, 0.9), Vec2(1.0, -2.0), &f);
  EXPECT_LT((t.F - f.F).norm(), 1e-15);
  EXPECT_LT((t.G - f.G).norm(), 1e-15);
  EXPECT_LT((t.d - f.d).norm(), 1e-15);
  // The generic Evaluate of the base class (Cholesky-free inverse) agrees with the closed form.
  ModelTerms<Eigen::Dynamic> g;
  g.Resize(2);
  dyn.Manipulator::Evaluate(q, qd, &g);
  EXPECT_LT((g.F - f.F).norm(), 1e-13);
}

}  // namespace
}  // namespace fzlmi::robot
