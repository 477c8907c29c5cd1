#include "fzlmi/fuzzy/fuzzy_basis.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "fzlmi/core/error.hpp"

namespace fzlmi::fuzzy {
namespace {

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
