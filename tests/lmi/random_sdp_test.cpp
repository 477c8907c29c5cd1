// lmi::GenerateRandomSdp: each construction has the answer type it promises, checked from the
// data alone (not by a solver), and the same seed gives the same problem.
#include "fzlmi/lmi/random_sdp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "fzlmi/core/error.hpp"
#include "fzlmi/lmi/verification.hpp"

namespace fzlmi::lmi {
namespace {

// Block b of sum_i x_i F_i - (with_f0 ? F_0 : 0), full symmetric (AssembleBlock gives a
// diagonal block as a column).
Eigen::MatrixXd Block(const SdpProblem& p, int b, const Eigen::VectorXd& x, bool with_f0) {
  Eigen::MatrixXd value, radius;
  internal::AssembleBlock(p, b, x, with_f0, &value, &radius);
  if (p.blocks[b].diagonal) return Eigen::MatrixXd(value.col(0).asDiagonal());
  return value;
}

double MinEig(const Eigen::MatrixXd& m) { return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0); }

// F_i . Y over every block (Y_b full symmetric, or a column for a diagonal block).
double Dot(const SdpProblem& p, int var, const std::vector<Eigen::MatrixXd>& y) {
  double s = 0.0;
  for (int b = 0; b < static_cast<int>(p.blocks.size()); ++b) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(p.num_vars);
    Eigen::MatrixXd f;
    if (var == 0) {
      f = -Block(p, b, e, true);  // F_0
    } else {
      e(var - 1) = 1.0;
      f = Block(p, b, e, false);
    }
    const Eigen::MatrixXd yb = p.blocks[b].diagonal && y[b].cols() == 1 ? Eigen::MatrixXd(y[b].col(0).asDiagonal()) : y[b];
    s += (f.array() * yb.array()).sum();
  }
  return s;
}

Eigen::MatrixXd Full(const SdpProblem& p, int b, const Eigen::MatrixXd& y) {
  return p.blocks[b].diagonal && y.cols() == 1 ? Eigen::MatrixXd(y.col(0).asDiagonal()) : y;
}

RandomSdpOptions Options(RandomSdpOptions::Kind kind, std::uint64_t seed) {
  RandomSdpOptions o;
  o.kind = kind;
  o.num_vars = 6;
  o.num_blocks = 12;
  o.seed = seed;
  return o;
}

TEST(RandomSdp, FeasibleKindHasAStrictlyFeasiblePairWithZeroGap) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const RandomSdp r = GenerateRandomSdp(Options(RandomSdpOptions::Kind::kFeasible, seed));
    const SdpProblem& p = r.problem;
    ASSERT_EQ(p.num_vars, 6);
    ASSERT_EQ(p.blocks.size(), 12u);
    for (int b = 0; b < 12; ++b) {
      EXPECT_GE(p.blocks[b].size, 1);
      EXPECT_LE(p.blocks[b].size, 6);
      EXPECT_GT(MinEig(Block(p, b, r.x0, true)), 0.0) << "F(x0) on block " << b;
      EXPECT_GT(MinEig(Full(p, b, r.y0[b])), 0.0) << "Y0 on block " << b;
    }
    for (int i = 1; i <= p.num_vars; ++i) EXPECT_NEAR(Dot(p, i, r.y0), p.c(i - 1), 1e-9 * (1 + std::abs(p.c(i - 1))));
  }
}

TEST(RandomSdp, InfeasibleKindCarriesItsFarkasCertificate) {
  const RandomSdp r = GenerateRandomSdp(Options(RandomSdpOptions::Kind::kInfeasible, 4));
  const SdpProblem& p = r.problem;
  for (int b = 0; b < static_cast<int>(p.blocks.size()); ++b) EXPECT_GT(MinEig(Full(p, b, r.y0[b])), 0.0);
  const double f0y = Dot(p, 0, r.y0);
  EXPECT_GT(f0y, 0.0);
  for (int i = 1; i <= p.num_vars; ++i) EXPECT_LT(std::abs(Dot(p, i, r.y0)), 1e-9 * f0y) << "F_" << i << " . Y0";
  // The rigorous check agrees.
  VerificationOptions vo;
  vo.min_infeasibility_radius = 1.0;
  EXPECT_TRUE(VerifyInfeasibility(p, r.y0, vo).certified);
}

TEST(RandomSdp, UnboundedKindCarriesItsRay) {
  const RandomSdp r = GenerateRandomSdp(Options(RandomSdpOptions::Kind::kUnbounded, 5));
  const SdpProblem& p = r.problem;
  EXPECT_NEAR(p.c.dot(r.ray), -1.0, 1e-12);
  for (int b = 0; b < static_cast<int>(p.blocks.size()); ++b) {
    EXPECT_GT(MinEig(Block(p, b, r.x0, true)), 0.0);
    EXPECT_GE(MinEig(Block(p, b, r.ray, false)), -1e-9) << "sum d_i F_i on block " << b;
  }
}

TEST(RandomSdp, TheSeedDeterminesTheProblem) {
  const RandomSdp a = GenerateRandomSdp(Options(RandomSdpOptions::Kind::kFeasible, 7));
  const RandomSdp b = GenerateRandomSdp(Options(RandomSdpOptions::Kind::kFeasible, 7));
  const RandomSdp c = GenerateRandomSdp(Options(RandomSdpOptions::Kind::kFeasible, 8));
  EXPECT_EQ(a.problem.c, b.problem.c);
  EXPECT_EQ(a.x0, b.x0);
  ASSERT_EQ(a.problem.blocks.size(), b.problem.blocks.size());
  for (size_t k = 0; k < a.problem.blocks.size(); ++k)
    EXPECT_EQ(Block(a.problem, int(k), a.x0, true), Block(b.problem, int(k), b.x0, true));
  EXPECT_NE(a.problem.c, c.problem.c);
}

TEST(RandomSdp, InvalidOptionsAreRefused) {
  RandomSdpOptions o;
  o.num_vars = 0;
  EXPECT_THROW(GenerateRandomSdp(o), InputError);
  o = RandomSdpOptions();
  o.min_block_size = 5;
  o.max_block_size = 2;
  EXPECT_THROW(GenerateRandomSdp(o), InputError);
  o = RandomSdpOptions();
  o.entry_density = 1.5;
  EXPECT_THROW(GenerateRandomSdp(o), InputError);
}

}  // namespace
}  // namespace fzlmi::lmi
