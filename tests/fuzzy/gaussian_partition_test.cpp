// fuzzy::GaussianPartition: the memberships (6) of one input's fuzzy sets, their normalised
// form, the one-exp path of regular sets and the fixed-size evaluation.
#include "fzlmi/fuzzy/gaussian_partition.hpp"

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

TEST(GaussianPartition, RejectsBadSets) {
  EXPECT_THROW(GaussianPartition(Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 0)), InputError);
  EXPECT_THROW(GaussianPartition(Eigen::Vector2d(0, 1), Eigen::Vector3d(1, 1, 1)), InputError);
  EXPECT_THROW(GaussianPartition(Eigen::VectorXd(), Eigen::VectorXd()), InputError);
  EXPECT_THROW(GaussianPartition(Eigen::Vector2d(0, NAN), Eigen::Vector2d(1, 1)), InputError);
}

}  // namespace
}  // namespace fzlmi::fuzzy
