// The solver's storage of an SdpProblem (src/lmi/sdp_layout.hpp): block offsets and sizes,
// the coefficient matrices as stored (dense, diagonal, lower-triangle entry lists), the
// scaling x_i = s0 d_i xbar_i, Fbar_i = d_i F_i, Fbar_0 = F_0 / s0, cbar = d .* c / sc, with
// every expected number computed by hand from the small problem below.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "lmi/sdp_layout.hpp"

namespace fzlmi::lmi {
namespace {

using internal::BuildLayout;
using internal::CoefAxpy;
using internal::CoefDot;
using internal::CoefNorm2;
using internal::LayoutScaling;
using internal::PreferSparseCoefficients;
using internal::ScalingFromNorms;
using internal::SdpLayout;

BlockCoefficient Dense(int var, const Eigen::MatrixXd& m) {
  BlockCoefficient k;
  k.var = var;
  k.dense = m;
  return k;
}

BlockCoefficient Entries(int var, std::vector<SymEntry> e) {
  BlockCoefficient k;
  k.var = var;
  k.entries = std::move(e);
  return k;
}

// m = 4 (x_4 on no block), two blocks:
//   block 0, 2 x 2:   F_0 = [2 0; 0 0] (dense), F_1 = [1 2; 2 3] (dense), F_3 = [0 4; 4 0] (entry)
//   block 1, diag 3:  F_0 = diag(0, 0, -1) (entry), F_1 = diag(0, 2, 0) (entry), F_2 = diag(1, 2, 2) (dense)
// Norms: ||F_1||^2 = 18 + 4 = 22, ||F_2||^2 = 9, ||F_3||^2 = 32, ||F_0||^2 = 4 + 1 = 5.
SdpProblem Small() {
  SdpProblem p;
  p.num_vars = 4;
  p.c = Eigen::Vector4d(1.0, 3.0, 4.0, 7.0);
  SdpBlock b0;
  b0.size = 2;
  b0.coefficients.push_back(Dense(0, (Eigen::Matrix2d() << 2, 0, 0, 0).finished()));
  b0.coefficients.push_back(Dense(1, (Eigen::Matrix2d() << 1, 2, 2, 3).finished()));
  b0.coefficients.push_back(Entries(3, {{0, 1, 4.0}}));
  SdpBlock b1;
  b1.size = 3;
  b1.diagonal = true;
  b1.coefficients.push_back(Entries(0, {{2, 2, -1.0}}));
  b1.coefficients.push_back(Entries(1, {{1, 1, 2.0}}));
  b1.coefficients.push_back(Dense(2, Eigen::Vector3d(1, 2, 2).asDiagonal().toDenseMatrix()));
  p.blocks = {b0, b1};
  return p;
}

void ExpectNear(const std::vector<double>& got, const std::vector<double>& want, std::size_t begin) {
  ASSERT_GE(got.size(), begin + want.size());
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(got[begin + i], want[i], 1e-14) << "entry " << begin + i;
}

TEST(SdpLayout, OffsetsSizesAndVariablesPerBlock) {
  const SdpLayout L = BuildLayout(Small(), false);
  EXPECT_EQ(L.m, 4);
  ASSERT_EQ(L.blocks.size(), 2u);
  EXPECT_EQ(L.blocks[0].size, 2);
  EXPECT_FALSE(L.blocks[0].diagonal);
  EXPECT_EQ(L.blocks[0].num_vars, 2);  // F_0 not counted
  EXPECT_EQ(L.blocks[0].Stride(), 4u);
  EXPECT_EQ(L.blocks[0].mat, 0u);
  EXPECT_EQ(L.blocks[0].coef, 0u);
  EXPECT_EQ(L.blocks[0].var_begin, 0);
  EXPECT_EQ(L.blocks[1].size, 3);
  EXPECT_TRUE(L.blocks[1].diagonal);
  EXPECT_EQ(L.blocks[1].num_vars, 2);
  EXPECT_EQ(L.blocks[1].Stride(), 3u);  // b numbers for a diagonal block
  EXPECT_EQ(L.blocks[1].mat, 4u);
  EXPECT_EQ(L.blocks[1].coef, 8u);  // after block 0's two 2 x 2 matrices
  EXPECT_EQ(L.blocks[1].var_begin, 2);
  EXPECT_EQ(L.vars, (std::vector<int>{0, 2, 0, 1}));  // 0-based
  EXPECT_EQ(L.total_mat, 7u);
  EXPECT_EQ(L.total_dim, 5);
  EXPECT_EQ(L.max_size, 3);
  EXPECT_EQ(L.max_vars, 2);
  EXPECT_EQ(L.coef.size(), 14u);
  EXPECT_EQ(L.f0.size(), 7u);
  EXPECT_EQ(L.unused_vars, (std::vector<int>{3}));
  EXPECT_FALSE(L.blocks[0].sparse);  // kAuto: a block of 2 stays dense
  EXPECT_FALSE(L.blocks[1].sparse);
}

TEST(SdpLayout, UnscaledStorageIsTheDataColumnMajorAndEntriesMirrored) {
  const SdpLayout L = BuildLayout(Small(), false);
  EXPECT_EQ(L.s0, 1.0);
  EXPECT_EQ(L.sc, 1.0);
  EXPECT_EQ(L.d, Eigen::VectorXd::Ones(4));
  ExpectNear(L.coef, {1, 2, 2, 3}, 0);   // F_1 block 0
  ExpectNear(L.coef, {0, 4, 4, 0}, 4);   // F_3 from one upper entry, both triangles filled
  ExpectNear(L.coef, {0, 2, 0}, 8);      // F_1 block 1 (diagonal)
  ExpectNear(L.coef, {1, 2, 2}, 11);     // F_2 block 1: only the diagonal of the dense matrix
  ExpectNear(L.f0, {2, 0, 0, 0, 0, 0, -1}, 0);
  EXPECT_NEAR(L.f0_norm, std::sqrt(5.0), 1e-14);
  EXPECT_EQ(L.c, Eigen::Vector4d(1, 3, 4, 7));
  EXPECT_NEAR(L.c_norm, std::sqrt(1.0 + 9 + 16 + 49), 1e-14);
}

TEST(SdpLayout, ScalingNormalisesEveryCoefficientF0AndTheCost) {
  const SdpLayout L = BuildLayout(Small());
  const double r22 = std::sqrt(22.0), r5 = std::sqrt(5.0);
  EXPECT_NEAR(L.d[0], 1.0 / r22, 1e-15);
  EXPECT_NEAR(L.d[1], 1.0 / 3.0, 1e-15);
  EXPECT_NEAR(L.d[2], 1.0 / std::sqrt(32.0), 1e-15);
  EXPECT_EQ(L.d[3], 1.0);  // unused variable: not scaled
  EXPECT_NEAR(L.s0, r5, 1e-14);
  ExpectNear(L.coef, {1 / r22, 2 / r22, 2 / r22, 3 / r22}, 0);
  ExpectNear(L.coef, {0, 2 / r22, 0}, 8);
  ExpectNear(L.f0, {2 / r5, 0, 0, 0, 0, 0, -1 / r5}, 0);
  EXPECT_NEAR(L.f0_norm, 1.0, 1e-14);
  // Each used variable's coefficients now have unit norm summed over the blocks.
  std::vector<double> norm2(4, 0.0);
  for (const auto& blk : L.blocks)
    for (int j = 0; j < blk.num_vars; ++j) norm2[L.vars[blk.var_begin + j]] += CoefNorm2(L, blk, j);
  EXPECT_NEAR(norm2[0], 1.0, 1e-14);
  EXPECT_NEAR(norm2[1], 1.0, 1e-14);
  EXPECT_NEAR(norm2[2], 1.0, 1e-14);
  // cbar = (d .* c) / ||d .* c||.
  const Eigen::Vector4d dc(1 / r22, 1.0, 4 / std::sqrt(32.0), 7.0);
  EXPECT_NEAR(L.sc, dc.norm(), 1e-14);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(L.c[i], dc[i] / dc.norm(), 1e-14);
  EXPECT_NEAR(L.c_norm, 1.0, 1e-14);
}

TEST(SdpLayout, ScalingFromNormsIsTheScalingBuildLayoutChooses) {
  const SdpProblem p = Small();
  const LayoutScaling s = ScalingFromNorms(p.c, Eigen::Vector4d(22, 9, 32, 0), 5.0);
  const SdpLayout L = BuildLayout(p);
  ASSERT_EQ(s.d.size(), 4);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(s.d[i], L.d[i], 1e-15);
  EXPECT_NEAR(s.s0, L.s0, 1e-14);
  EXPECT_NEAR(s.sc, L.sc, 1e-14);
  // Zero norms and a zero cost leave the scale factors at 1.
  const LayoutScaling z = ScalingFromNorms(Eigen::Vector2d::Zero(), Eigen::Vector2d(0, 4), 0.0);
  EXPECT_EQ(z.d[0], 1.0);
  EXPECT_EQ(z.d[1], 0.5);
  EXPECT_EQ(z.s0, 1.0);
  EXPECT_EQ(z.sc, 1.0);
}

TEST(SdpLayout, FixedScalingIsUsedInsteadOfTheProblemsOwn) {
  LayoutScaling fixed;
  fixed.d = Eigen::Vector4d(2.0, 0.5, 1.0, 3.0);
  fixed.s0 = 4.0;
  fixed.sc = 10.0;
  const SdpLayout L = BuildLayout(Small(), true, &fixed);
  EXPECT_EQ(L.d, fixed.d);
  EXPECT_EQ(L.s0, 4.0);
  EXPECT_EQ(L.sc, 10.0);
  ExpectNear(L.coef, {2, 4, 4, 6}, 0);        // 2 F_1
  ExpectNear(L.coef, {0, 4, 4, 0}, 4);        // 1 F_3
  ExpectNear(L.coef, {0.5, 1, 1}, 11);        // 0.5 F_2
  ExpectNear(L.f0, {0.5, 0, 0, 0, 0, 0, -0.25}, 0);
  EXPECT_NEAR(L.f0_norm, std::sqrt(5.0) / 4.0, 1e-14);
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(L.c[i], Eigen::Vector4d(2, 1.5, 4, 21)[i] / 10.0, 1e-14);
}

TEST(SdpLayout, SparseStorageKeepsSortedLowerEntriesWithoutZeros) {
  const SdpLayout L = BuildLayout(Small(), false, nullptr, CoefficientStorage::kSparse);
  ASSERT_TRUE(L.blocks[0].sparse);
  EXPECT_FALSE(L.blocks[1].sparse);  // a diagonal block is never an entry list
  EXPECT_EQ(L.blocks[0].coef, 0u);
  EXPECT_EQ(L.blocks[1].coef, 0u);   // the dense store holds only block 1 now
  EXPECT_EQ(L.coef.size(), 6u);
  ExpectNear(L.coef, {0, 2, 0, 1, 2, 2}, 0);
  // F_1 = [1 2; 2 3]: (0,0), (1,0), (1,1) by column then row; F_3: its upper (0,1) as (1,0).
  EXPECT_EQ(L.sp_ptr, (std::vector<std::size_t>{0, 3, 4}));
  EXPECT_EQ(L.sp_row, (std::vector<int>{0, 1, 1, 1}));
  EXPECT_EQ(L.sp_col, (std::vector<int>{0, 0, 1, 0}));
  EXPECT_EQ(L.sp_val, (std::vector<double>{1, 2, 3, 4}));
  ExpectNear(L.f0, {2, 0, 0, 0, 0, 0, -1}, 0);  // F_0 stays a dense matrix
}

TEST(SdpLayout, AccessFunctionsAgreeWithHandValuesInBothStorages) {
  for (const CoefficientStorage s : {CoefficientStorage::kDense, CoefficientStorage::kSparse}) {
    SCOPED_TRACE(ToString(s));
    const SdpLayout L = BuildLayout(Small(), false, nullptr, s);
    const auto& b0 = L.blocks[0];
    const double X[4] = {1, 5, 5, 7};  // [1 5; 5 7]
    EXPECT_DOUBLE_EQ(CoefDot(L, b0, 0, X), 1 * 1 + 2 * 5 + 2 * 5 + 3 * 7);  // 42
    EXPECT_DOUBLE_EQ(CoefDot(L, b0, 1, X), 40.0);
    EXPECT_DOUBLE_EQ(CoefNorm2(L, b0, 0), 18.0);
    EXPECT_DOUBLE_EQ(CoefNorm2(L, b0, 1), 32.0);
    double Y[4] = {1, 1, 1, 1};
    CoefAxpy(L, b0, 0, -2.0, Y);
    EXPECT_EQ(std::vector<double>(Y, Y + 4), (std::vector<double>{-1, -3, -3, -5}));
    CoefAxpy(L, b0, 1, 0.5, Y);
    EXPECT_EQ(std::vector<double>(Y, Y + 4), (std::vector<double>{-1, -1, -1, -5}));
    const auto& b1 = L.blocks[1];
    const double x[3] = {10, 20, 30};
    EXPECT_DOUBLE_EQ(CoefDot(L, b1, 1, x), 10 + 40 + 60);
    EXPECT_DOUBLE_EQ(CoefNorm2(L, b1, 0), 4.0);
  }
}

TEST(SdpLayout, ARepeatedEntryKeepsItsLastValueInBothStorages) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = Eigen::VectorXd::Ones(1);
  SdpBlock b;
  b.size = 2;
  b.coefficients.push_back(Entries(1, {{0, 1, 4.0}, {1, 0, 5.0}, {1, 1, 0.0}}));
  p.blocks = {b};
  const SdpLayout dense = BuildLayout(p, false, nullptr, CoefficientStorage::kDense);
  ExpectNear(dense.coef, {0, 5, 5, 0}, 0);
  const SdpLayout sparse = BuildLayout(p, false, nullptr, CoefficientStorage::kSparse);
  EXPECT_EQ(sparse.sp_val, (std::vector<double>{5.0}));  // explicit zero dropped
  EXPECT_EQ(sparse.sp_row, (std::vector<int>{1}));
  EXPECT_EQ(sparse.sp_col, (std::vector<int>{0}));
}

// On a diagonal (LP) block repeated entries add up instead: what the fits' LP rows rely on
// (design/minimax_fit's AddDiagonalEntry "adds v" by appending an entry).
TEST(SdpLayout, RepeatedDiagonalEntriesOfAnLpBlockAddUp) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = Eigen::VectorXd::Ones(1);
  SdpBlock b;
  b.size = 2;
  b.diagonal = true;
  b.coefficients.push_back(Entries(0, {{0, 0, 1.0}, {0, 0, 0.5}}));
  b.coefficients.push_back(Entries(1, {{1, 1, 2.0}, {1, 1, 3.0}}));
  p.blocks = {b};
  const SdpLayout L = BuildLayout(p, false);
  ExpectNear(L.coef, {0, 5}, 0);
  ExpectNear(L.f0, {1.5, 0}, 0);
  EXPECT_DOUBLE_EQ(CoefNorm2(L, L.blocks[0], 0), 25.0);
}

TEST(SdpLayout, AnAllZeroCoefficientCountsAsUnused) {
  SdpProblem p;
  p.num_vars = 2;
  p.c = Eigen::Vector2d(1, 1);
  SdpBlock b;
  b.size = 2;
  b.coefficients.push_back(Dense(1, Eigen::Matrix2d::Zero()));
  b.coefficients.push_back(Dense(2, Eigen::Matrix2d::Identity()));
  p.blocks = {b};
  const SdpLayout L = BuildLayout(p);
  EXPECT_EQ(L.blocks[0].num_vars, 2);  // stored, but
  EXPECT_EQ(L.unused_vars, (std::vector<int>{0}));
  EXPECT_EQ(L.d[0], 1.0);
  EXPECT_NEAR(L.d[1], 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_EQ(L.s0, 1.0);  // F_0 absent = 0
  EXPECT_EQ(L.f0_norm, 0.0);
}

TEST(SdpLayout, PreferSparseAtTwoPercentFromSize24) {
  // size 24: lower triangle 300 entries, 2 % = 6 per coefficient.
  EXPECT_TRUE(PreferSparseCoefficients(24, 1, 6));
  EXPECT_FALSE(PreferSparseCoefficients(24, 1, 7));
  EXPECT_TRUE(PreferSparseCoefficients(24, 3, 18));
  EXPECT_FALSE(PreferSparseCoefficients(24, 3, 19));
  EXPECT_FALSE(PreferSparseCoefficients(23, 1, 0));  // small blocks stay dense
  EXPECT_FALSE(PreferSparseCoefficients(100, 0, 0));  // nothing stored
  // size 100: 5050 lower entries, 10 coefficients: up to 1010 nonzeros.
  EXPECT_TRUE(PreferSparseCoefficients(100, 10, 1010));
  EXPECT_FALSE(PreferSparseCoefficients(100, 10, 1011));
}

TEST(SdpLayout, AutoStorageChoosesByTheNonzerosOfTheBlock) {
  const int n = 30;
  SdpProblem p;
  p.num_vars = n + 1;
  p.c = Eigen::VectorXd::Ones(n + 1);
  SdpBlock sparse_block;  // max-cut style: E_ii per variable
  sparse_block.size = n;
  for (int i = 0; i < n; ++i) sparse_block.coefficients.push_back(Entries(i + 1, {{i, i, 1.0}}));
  SdpBlock dense_block;  // one full coefficient
  dense_block.size = n;
  dense_block.coefficients.push_back(Dense(n + 1, Eigen::MatrixXd::Ones(n, n)));
  p.blocks = {sparse_block, dense_block};
  const SdpLayout L = BuildLayout(p, false);
  EXPECT_TRUE(L.blocks[0].sparse);
  EXPECT_FALSE(L.blocks[1].sparse);
  EXPECT_EQ(L.sp_val.size(), std::size_t(n));
  EXPECT_EQ(L.coef.size(), std::size_t(n) * n);
  EXPECT_EQ(L.blocks[1].coef, 0u);
  const SdpLayout D = BuildLayout(p, false, nullptr, CoefficientStorage::kDense);
  EXPECT_FALSE(D.blocks[0].sparse);
  EXPECT_EQ(D.coef.size(), std::size_t(n + 1) * n * n);
  // The same numbers either way: <F_i, X> with X = [k + l] (k, l 0-based) is 2 i (0-based i).
  std::vector<double> X(std::size_t(n) * n);
  for (int c = 0; c < n; ++c)
    for (int r = 0; r < n; ++r) X[std::size_t(c) * n + r] = r + c;
  for (int j = 0; j < n; ++j) {
    EXPECT_DOUBLE_EQ(CoefDot(L, L.blocks[0], j, X.data()), 2.0 * j);
    EXPECT_DOUBLE_EQ(CoefDot(D, D.blocks[0], j, X.data()), 2.0 * j);
  }
}

}  // namespace
}  // namespace fzlmi::lmi
