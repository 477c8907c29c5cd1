#include "fzlmi/fuzzy/fuzzy_basis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fzlmi/core/error.hpp"

namespace fzlmi::fuzzy {
namespace {

TEST(GaussianPartition, MembershipIsEquation6) {
  GaussianPartition p(Eigen::Vector3d(-1, 0.5, 2), Eigen::Vector3d(0.5, 1, 2));
  double mu[3];
  p.Evaluate(0.3, mu);
  EXPECT_NEAR(mu[0], std::exp(-(1.3 * 1.3) / (2 * 0.25)), 1e-15);
  EXPECT_NEAR(mu[1], std::exp(-(0.2 * 0.2) / 2), 1e-15);
  EXPECT_NEAR(mu[2], std::exp(-(1.7 * 1.7) / 8), 1e-15);
  double nu[3];
  p.EvaluateNormalized(0.3, nu);
  const double s = mu[0] + mu[1] + mu[2];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(nu[k], mu[k] / s, 1e-15);
}

TEST(GaussianPartition, NormalizedIsFiniteFarFromEveryCentre) {
  GaussianPartition p(Eigen::Vector3d(-2, 0, 2), Eigen::Vector3d(0.1, 0.1, 0.1));
  double nu[3];
  p.EvaluateNormalized(1e4, nu);  // every raw membership underflows to 0
  EXPECT_DOUBLE_EQ(nu[2], 1.0);
  EXPECT_EQ(nu[0] + nu[1], 0.0);
}

TEST(GaussianPartition, RegularSetsTakeTheOneExpPathWithTheSameValues) {
  GaussianPartition p(Eigen::Vector4d(-3, -1, 1, 3), Eigen::Vector4d::Constant(1.3));
  ASSERT_TRUE(p.regular());
  EXPECT_FALSE(GaussianPartition(Eigen::Vector3d(-1, 0, 2), Eigen::Vector3d::Ones()).regular());
  EXPECT_FALSE(GaussianPartition(Eigen::Vector3d(-1, 0, 1), Eigen::Vector3d(1, 1, 2)).regular());
  for (double z = -12.0; z <= 12.0; z += 0.0137) {
    double mu[4], nu[4];
    p.Evaluate(z, mu);
    p.EvaluateNormalized(z, nu);
    const double s = mu[0] + mu[1] + mu[2] + mu[3];
    double sum = 0;
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(nu[k], mu[k] / s, 1e-14) << "z=" << z;
      sum += nu[k];
    }
    EXPECT_NEAR(sum, 1.0, 1e-15);
  }
  double nu[4];
  for (double z : {-1e300, -1e5, 1e5, 1e300}) {  // far outside: the nearest end set takes it all
    p.EvaluateNormalized(z, nu);
    EXPECT_DOUBLE_EQ(nu[z < 0 ? 0 : 3], 1.0) << z;
  }
  p.EvaluateNormalized(std::nan(""), nu);
  EXPECT_TRUE(std::isnan(nu[0]));
}

TEST(GaussianPartition, FixedSizeEvaluationIsBitIdentical) {
  const GaussianPartition parts[] = {GaussianPartition(Eigen::Vector3d(-2, 0, 2), Eigen::Vector3d::Ones()),
                                     GaussianPartition(Eigen::Vector3d(-6, 0, 6), Eigen::Vector3d::Constant(3)),
                                     GaussianPartition(Eigen::Vector3d(-1, 0.5, 2), Eigen::Vector3d(0.5, 1, 2))};
  for (const auto& p : parts)
    for (double z = -15.0; z <= 15.0; z += 0.00731) {
      double a[3], b[3];
      p.EvaluateNormalized(z, a);
      p.EvaluateNormalizedFixed<3>(z, b);
      for (int k = 0; k < 3; ++k) ASSERT_EQ(a[k], b[k]) << "z=" << z;
    }
}

TEST(FuzzyRuleBases, TwoJointPathEqualsTheGeneralPlansBitForBit) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-9.0, 9.0);
  for (int variant = 0; variant < 3; ++variant) {
    auto o = DefaultRuleBases(2);
    if (variant == 1) o.f_inputs = {{0, 1, 2}, {0, 1, 3}};
    if (variant == 2) o.normalized = false;
    const FuzzyRuleBases rb(o);
    ASSERT_TRUE(rb.two_joint_layout());
    auto a = rb.MakeValues(), b = rb.MakeValues();
    for (int trial = 0; trial < 2000; ++trial) {
      const double z[4] = {u(rng), u(rng), 3 * u(rng), 3 * u(rng)};
      rb.Evaluate(z, &a);
      rb.EvaluateGeneral(z, &b);
      ASSERT_EQ(a.mu, b.mu);
      ASSERT_EQ(a.phi, b.phi);
      ASSERT_EQ(a.psi, b.psi);
    }
  }
  auto o = DefaultRuleBases(2);
  o.g_inputs = {{1, 0}, {0, 1}};
  EXPECT_FALSE(FuzzyRuleBases(o).two_joint_layout());
  EXPECT_FALSE(FuzzyRuleBases(DefaultRuleBases(3)).two_joint_layout());
}

TEST(GaussianPartition, RejectsBadSets) {
  EXPECT_THROW(GaussianPartition(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0)), InputError);
  EXPECT_THROW(GaussianPartition(Eigen::Vector2d(0, 1), Eigen::Vector3d(1, 1, 1)), InputError);
  EXPECT_THROW(GaussianPartition(Eigen::VectorXd(), Eigen::VectorXd()), InputError);
  EXPECT_THROW(GaussianPartition(Eigen::Vector2d(0, NAN), Eigen::Vector2d(1, 1)), InputError);
}

TEST(FuzzyRuleBases, PaperRuleCountsAndBasisSumsToOne) {
  FuzzyRuleBases rb(DefaultRuleBases(2));
  EXPECT_EQ(rb.f_rules(0), 27);  // (60)
  EXPECT_EQ(rb.f_rules(1), 27);  // (61)
  EXPECT_EQ(rb.g_rules(0), 9);   // (58)
  EXPECT_EQ(rb.g_rules(1), 9);   // (59)
  auto v = rb.MakeValues();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-4, 4), vel(-20, 20);
  for (int rep = 0; rep < 200; ++rep) {
    double z[4] = {pos(rng), pos(rng), vel(rng), vel(rng)};
    if (rep == 0) z[0] = 1e6;  // far outside every set
    rb.Evaluate(z, &v);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(v.phi.segment(rb.f_offsets()[i], 27).sum(), 1.0, 1e-13);
      EXPECT_NEAR(v.psi.segment(rb.g_offsets()[i], 9).sum(), 1.0, 1e-13);
      EXPECT_TRUE((v.phi.array() >= 0).all());
    }
  }
}

TEST(FuzzyRuleBases, RuleOrderIsTheTensorProductWithTheLastInputFastest) {
  FuzzyRuleBases::Options o = DefaultRuleBases(2);
  o.normalized = false;
  FuzzyRuleBases rb(o);
  auto v = rb.MakeValues();
  const double z[4] = {0.3, -1.2, 2.5, -4.0};  // q1, q2, qd1, qd2
  rb.Evaluate(z, &v);
  double m[4][3];
  for (int k = 0; k < 4; ++k) o.partitions[k].Evaluate(z[k], m[k]);
  // f_1 on (q1, q2, qd2): rule j = (a * 3 + b) * 3 + c.
  for (int a = 0; a < 3; ++a)
    for (int b = 0; b < 3; ++b) {
      EXPECT_NEAR(v.psi(a * 3 + b), m[0][a] * m[1][b], 1e-15);
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(v.phi((a * 3 + b) * 3 + c), m[0][a] * m[1][b] * m[3][c], 1e-15);
        EXPECT_NEAR(v.phi(27 + (a * 3 + b) * 3 + c), m[0][a] * m[1][b] * m[2][c], 1e-15);
      }
    }
  // Normalised = printed / sum over rules (the weighted-centre defuzzifier of (4)).
  FuzzyRuleBases rn(DefaultRuleBases(2));
  auto w = rn.MakeValues();
  rn.Evaluate(z, &w);
  const double s = v.phi.head(27).sum();
  for (int j = 0; j < 27; ++j) EXPECT_NEAR(w.phi(j), v.phi(j) / s, 1e-14);
  const Eigen::MatrixXd Phi = rn.PhiMatrix(w);
  EXPECT_EQ(Phi.rows(), 54);
  EXPECT_EQ(Phi.cols(), 2);
  EXPECT_EQ(Phi.col(0).tail(27).norm(), 0.0);
  EXPECT_NEAR(Phi.col(1).sum(), 1.0, 1e-14);
}

TEST(FuzzyRuleBases, GeneralJointCount) {
  FuzzyRuleBases rb(DefaultRuleBases(3));
  EXPECT_EQ(rb.f_rules(2), 81);
  EXPECT_EQ(rb.g_rules(0), 27);
  auto v = rb.MakeValues();
  const double z[6] = {0.1, 0.2, 0.3, 1, 2, 3};
  rb.Evaluate(z, &v);
  EXPECT_NEAR(v.phi.sum(), 3.0, 1e-13);
}

}  // namespace
}  // namespace fzlmi::fuzzy
