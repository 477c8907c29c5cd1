// lmi::internal's solver-result helpers (src/lmi/solver_result.hpp): blocks of F(x) on the
// original data, the layout's storage unpacked per block, and the ray of a variable on no block.
#include "lmi/solver_result.hpp"

#include <gtest/gtest.h>

#include "lmi/sdp_layout.hpp"

namespace fzlmi::lmi {
namespace {

using internal::BuildLayout;

BlockCoefficient Dense(int var, const Eigen::MatrixXd& m) {
  BlockCoefficient c;
  c.var = var;
  c.dense = m;
  return c;
}

BlockCoefficient Entries(int var, std::vector<SymEntry> e) {
  BlockCoefficient c;
  c.var = var;
  c.entries = std::move(e);
  return c;
}

// Three variables (the third, x(2), on no block: coefficients name variables 1 and 2 only); a dense 2x2 block, a 3x3 block of entry lists, a
// diagonal block of size 2.
SdpProblem Problem(double c3) {
  SdpProblem p;
  p.num_vars = 3;
  p.c = Eigen::Vector3d(1.0, -2.0, c3);
  SdpBlock a;
  a.size = 2;
  a.coefficients = {Dense(0, (Eigen::Matrix2d() << 1, 2, 2, 3).finished()),
                    Dense(1, (Eigen::Matrix2d() << 4, 0, 0, 5).finished()),
                    Dense(2, (Eigen::Matrix2d() << 0, 1, 1, 0).finished())};
  SdpBlock b;
  b.size = 3;
  b.coefficients = {Entries(0, {{0, 2, 7.0}}), Entries(1, {{0, 0, 1.0}, {1, 2, -1.0}}), Entries(2, {{2, 2, 2.0}})};
  SdpBlock d;
  d.size = 2;
  d.diagonal = true;
  d.coefficients = {Entries(0, {{1, 1, -1.0}}), Entries(2, {{0, 0, 3.0}, {1, 1, 1.0}})};
  p.blocks = {a, b, d};
  return p;
}

TEST(SolverResult, EvaluateBlocksIsFOfXOnTheOriginalData) {
  const SdpProblem p = Problem(0.0);
  const Eigen::VectorXd x = Eigen::Vector3d(0.5, -2.0, 9.0);
  const auto blocks = internal::EvaluateBlocks(p, x, 1.0);
  ASSERT_EQ(blocks.size(), 3u);
  // Block 1: 0.5 [[4,0],[0,5]] - 2 [[0,1],[1,0]] - [[1,2],[2,3]].
  EXPECT_EQ(blocks[0], (Eigen::Matrix2d() << 1.0, -4.0, -4.0, -0.5).finished());
  // Block 2: 0.5 (e00 - e12 - e21) - 2 (2 e22) - 7 (e02 + e20).
  Eigen::Matrix3d b2;
  b2 << 0.5, 0, -7, 0, 0, -0.5, -7, -0.5, -4;
  EXPECT_EQ(blocks[1], b2);
  // Diagonal block as its diagonal: -2 (3, 1) - (0, -1).
  ASSERT_EQ(blocks[2].cols(), 1);
  EXPECT_EQ(blocks[2], Eigen::Vector2d(-6.0, -1.0));
  // f0_factor 0: sum x_i F_i only (a ray's slack).
  EXPECT_EQ(internal::EvaluateBlocks(p, x, 0.0)[2], Eigen::Vector2d(-6.0, -2.0));
}

TEST(SolverResult, UnpackBlocksGivesTheLayoutsStoragePerBlock) {
  const SdpProblem p = Problem(0.0);
  const internal::SdpLayout L = BuildLayout(p, false);  // unscaled: f0 is F_0 itself
  const auto f0 = internal::UnpackBlocks(L, L.f0, 1.0);
  ASSERT_EQ(f0.size(), 3u);
  EXPECT_EQ(f0[0], (Eigen::Matrix2d() << 1, 2, 2, 3).finished());
  Eigen::Matrix3d b2 = Eigen::Matrix3d::Zero();
  b2(0, 2) = b2(2, 0) = 7.0;
  EXPECT_EQ(f0[1], b2);
  EXPECT_EQ(f0[2], Eigen::Vector2d(0.0, -1.0));
  EXPECT_EQ(internal::UnpackBlocks(L, L.f0, -2.0)[0], -2.0 * f0[0]);
}

TEST(SolverResult, AVariableOnNoBlockWithACostIsARay) {
  SdpProblem p = Problem(3.0);  // variable 3 is on no block
  const internal::SdpLayout L = BuildLayout(p, false);
  ASSERT_EQ(L.unused_vars, std::vector<int>{2});
  BarrierSolverResult r;
  ASSERT_TRUE(internal::UnusedVariableRay(p, L, internal::SolveClock::now(), &r));
  EXPECT_EQ(r.summary.status, SolverStatus::kUnbounded);
  EXPECT_EQ(r.summary.message, "variable 3 has a cost but appears on no block");
  EXPECT_EQ(r.x, Eigen::Vector3d(0.0, 0.0, -1.0 / 3.0));  // c^T x = -1
  EXPECT_EQ(r.slack.size(), 3u);
  EXPECT_EQ(r.slack[0], Eigen::Matrix2d::Zero());  // sum x_i F_i = 0: the ray costs nothing
  // Without a cost, the unused variable is no ray.
  p.c(2) = 0.0;
  BarrierSolverResult none;
  EXPECT_FALSE(internal::UnusedVariableRay(p, BuildLayout(p, false), internal::SolveClock::now(), &none));
  EXPECT_EQ(none.x.size(), 0);
}

}  // namespace
}  // namespace fzlmi::lmi
