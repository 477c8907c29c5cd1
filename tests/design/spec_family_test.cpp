#include "fzlmi/design/spec_family.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>
#include <vector>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design {
namespace {

// F(x) = sum_i x_i F_i - F_0 on one block.
Eigen::MatrixXd BlockValue(const lmi::SdpBlock& b, const Eigen::VectorXd& x) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(b.size, b.size);
  for (const auto& c : b.coefficients) {
    EXPECT_TRUE(c.IsDense());
    if (c.var == 0)
      F -= c.dense;
    else
      F += x(c.var - 1) * c.dense;
  }
  return F;
}

Eigen::MatrixXd RandomSym(std::mt19937& g, int m) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd A(m, m);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) A(i, j) = u(g);
  return A + A.transpose();
}

class Family : public ::testing::TestWithParam<Condition> {};

TEST_P(Family, BlocksEvaluateToTheConditionAtAnyPoint) {
  const Condition c = GetParam();
  for (const char* grid : {"paper:3,2,2", "halton:3,7"}) {
    const LambdaSet set = MakeSpecGrid(ParseGridSpec(grid));
    const int n = set.n, m = 2 * n;
    const Gains gains = Gains::Paper(n);
    const double scale = 0.3;
    const lmi::SdpProblem p = BuildSpecFamily(c, set, gains, scale);
    const bool obs = UsesObserver(c);
    ASSERT_EQ(p.num_vars, SpecNumVars(c, n));
    EXPECT_EQ(p.num_vars, (obs ? 2 : 1) * n * (2 * n + 1) + 1);
    ASSERT_EQ(p.c.size(), p.num_vars);
    EXPECT_EQ(p.c(p.num_vars - 1), -1.0);
    EXPECT_EQ(p.c.head(p.num_vars - 1).cwiseAbs().sum(), 0.0);
    const size_t nnorm = obs ? 4 : 2;
    ASSERT_EQ(p.blocks.size(), nnorm + set.points.size());
    std::mt19937 g(3);
    SpecVariables v;
    v.P = RandomSym(g, m);
    if (obs) v.P0 = RandomSym(g, m);
    v.t = 0.37;
    const Eigen::VectorXd x = PackSpecVariables(c, v);
    const SpecVariables back = UnpackSpecVariables(c, n, x);
    EXPECT_TRUE(back.P.isApprox(v.P));
    const Eigen::MatrixXd I = Eigen::MatrixXd::Identity(m, m);
    EXPECT_TRUE(BlockValue(p.blocks[0], x).isApprox(v.P - v.t * I));
    if (obs) {
      EXPECT_TRUE(BlockValue(p.blocks[1], x).isApprox(v.P0 - v.t * I));
      EXPECT_TRUE(BlockValue(p.blocks[2], x).isApprox(I - v.P));
      EXPECT_TRUE(BlockValue(p.blocks[3], x).isApprox(I - v.P0));
    } else {
      EXPECT_TRUE(BlockValue(p.blocks[1], x).isApprox(I - v.P));
    }
    const LoopMatrices lm = LoopMatrices::From(gains);
    for (size_t k = 0; k < set.points.size(); ++k) {
      const auto& pt = set.points[k];
      const lmi::SdpBlock& b = p.blocks[nnorm + k];
      ASSERT_EQ(b.size, ConditionBlockSize(c, n));
      const Eigen::MatrixXd expected =
          MakeConditionForm(c, lm, ScaledLambda(pt, scale), ScaledDelta(pt, scale)).Evaluate(v.P, obs ? v.P0 : v.P) -
          v.t * MarginMatrix(c, n);
      EXPECT_TRUE(BlockValue(b, x).isApprox(expected, 1e-12)) << grid << " point " << k;
      for (const auto& coef : b.coefficients) EXPECT_TRUE(coef.dense.isApprox(coef.dense.transpose()));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Spec, Family, ::testing::Values(Condition::kSf, Condition::kOb57, Condition::kObd),
                         [](const auto& info) { return ConditionName(info.param); });

TEST(SpecFamily, SizesOfSpecTable) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("M"));
  const lmi::SdpProblem sf = BuildSpecFamily(Condition::kSf, set, Gains::Paper(2), 0.3);
  EXPECT_EQ(sf.blocks.size(), 2u + 729u);
  EXPECT_EQ(sf.blocks[2].size, 6);
  EXPECT_EQ(sf.num_vars, 11);
  const lmi::SdpProblem ob = BuildSpecFamily(Condition::kObd, set, Gains::Paper(2), 0.3);
  EXPECT_EQ(ob.blocks.size(), 4u + 729u);
  EXPECT_EQ(ob.blocks[4].size, 8);
  EXPECT_EQ(ob.num_vars, 21);
}

// Verification skips the blocks that only fix the scale of (P, P0), found by label: exactly
// I - P (and I - P0), of size 2n, before every point block.
TEST(SpecFamily, UpperNormalisationBlocksAreFoundByLabel) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("S"));
  for (Condition c : {Condition::kSf, Condition::kOb57, Condition::kObd}) {
    const lmi::SdpProblem p = BuildSpecFamily(c, set, Gains::Paper(2), 0.3);
    std::vector<std::string> upper;
    for (const auto& b : p.blocks) {
      if (!IsUpperNormalisationBlock(b)) continue;
      upper.push_back(b.label);
      EXPECT_EQ(b.size, 4) << b.label;
    }
    const std::vector<std::string> expected =
        UsesObserver(c) ? std::vector<std::string>{kUpperNormalisationP, kUpperNormalisationP0}
                        : std::vector<std::string>{kUpperNormalisationP};
    EXPECT_EQ(upper, expected) << ConditionName(c);
  }
}

TEST(SpecFamily, NominalBlockAndBadInput) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("S"));
  MarginProblemOptions o;
  o.nominal_block = true;
  const lmi::SdpProblem p = BuildMarginProblem(Condition::kSf, set, Gains::Paper(2), o);
  EXPECT_EQ(p.blocks.back().label, "nominal");
  EXPECT_THROW(BuildSpecFamily(Condition::kSf, set, Gains::Paper(3)), InputError);
  EXPECT_THROW(BuildSpecFamily(Condition::kSf, set, Gains::Paper(2), -1.0), InputError);
  LambdaSet empty = set;
  empty.points.clear();
  EXPECT_THROW(BuildSpecFamily(Condition::kSf, empty, Gains::Paper(2)), InputError);
  EXPECT_THROW(ParseCondition("ob55"), InputError);
}

}  // namespace
}  // namespace fzlmi::design
