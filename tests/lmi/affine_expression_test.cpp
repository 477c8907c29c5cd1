// lmi::AffineExpression and the variables: every expression evaluates to the same matrix the
// numbers give when the variables are substituted first (the algebra of the Lyapunov LMIs).
#include "fzlmi/lmi/affine_expression.hpp"

#include <gtest/gtest.h>

#include <random>

#include "fzlmi/core/error.hpp"

namespace fzlmi::lmi {
namespace {

Eigen::VectorXd RandomVector(int n, unsigned seed) {
  std::mt19937_64 g(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v(i) = u(g);
  return v;
}

TEST(SymmetricMatrixVariable, UpperTriangleRowByRow) {
  const SymmetricMatrixVariable P(4, 3, "P");
  EXPECT_EQ(P.num_scalars(), 6);
  // (0,0) (0,1) (0,2) (1,1) (1,2) (2,2) at offsets 4..9; (j,i) is (i,j).
  const int expected[3][3] = {{4, 5, 6}, {5, 7, 8}, {6, 8, 9}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) EXPECT_EQ(P.IndexOf(i, j), expected[i][j]) << i << "," << j;
  Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(10, 0, 9);
  const Eigen::MatrixXd v = P.Value(x);
  EXPECT_EQ(v, (Eigen::MatrixXd(3, 3) << 4, 5, 6, 5, 7, 8, 6, 8, 9).finished());
  EXPECT_THROW(P.Value(Eigen::VectorXd::Zero(9)), InputError);
  EXPECT_EQ(ScalarVariable(2, "t").Value(x), 2.0);
  EXPECT_THROW(ScalarVariable(10, "t").Value(x), InputError);
}

TEST(AffineExpression, LyapunovFormEvaluatesAsTheNumbersDo) {
  // A^T P + P A + t I - Q with P (3x3, x[0..5]) and t (x[6]).
  const SymmetricMatrixVariable P(0, 3, "P");
  const ScalarVariable t(6, "t");
  Eigen::MatrixXd A(3, 3);
  A << 0, 1, 0, -2, -3, 1, 0.5, 0, -1;
  const Eigen::MatrixXd Q = Eigen::Vector3d(1, 2, 3).asDiagonal();
  const AffineExpression e = A.transpose() * P + P * A + t * Eigen::MatrixXd::Identity(3, 3) - AffineExpression(Q);
  EXPECT_TRUE(e.IsSymmetric());
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Eigen::VectorXd x = RandomVector(7, seed);
    const Eigen::MatrixXd p = P.Value(x);
    const Eigen::MatrixXd expected = A.transpose() * p + p * A + x(6) * Eigen::MatrixXd::Identity(3, 3) - Q;
    EXPECT_LT((e.Evaluate(x) - expected).norm(), 1e-14);
  }
  // Affine: E(x) = E(0) + sum_i x_i C_i with the coefficients it reports.
  const Eigen::VectorXd x = RandomVector(7, 9);
  Eigen::MatrixXd sum = e.constant();
  for (int k = 0; k < e.num_terms(); ++k) sum += x(e.var(k)) * Eigen::MatrixXd(e.coefficient(k));
  EXPECT_LT((sum - e.Evaluate(x)).norm(), 1e-14);
  EXPECT_EQ(e.CoefficientOf(6), Eigen::MatrixXd::Identity(3, 3));
  EXPECT_EQ(e.constant(), -Q);
}

TEST(AffineExpression, OperatorsTransposeSymAndBlocks) {
  const SymmetricMatrixVariable P(0, 2, "P");
  const ScalarVariable t(3, "t");
  Eigen::MatrixXd B(2, 2);
  B << 1, 2, 3, 4;
  const AffineExpression n = P * B;  // not symmetric
  const Eigen::VectorXd x = RandomVector(4, 3);
  EXPECT_FALSE(n.IsSymmetric());
  EXPECT_LT((n.transpose().Evaluate(x) - (P.Value(x) * B).transpose()).norm(), 1e-15);
  EXPECT_LT((Sym(n).Evaluate(x) - 0.5 * (P.Value(x) * B + (P.Value(x) * B).transpose())).norm(), 1e-15);
  EXPECT_LT(((2.0 * n - n * 0.5 + (-n)).Evaluate(x) - 0.5 * P.Value(x) * B).norm(), 1e-14);
  AffineExpression acc = n;
  acc += n;
  acc -= 3.0 * n;
  acc *= -2.0;
  EXPECT_LT((acc.Evaluate(x) - 2.0 * P.Value(x) * B).norm(), 1e-14);
  // [[P, B t], [t B^T, -t I]]
  const AffineExpression bt = t * B;
  const AffineExpression blk = Block({{AffineExpression(P), bt}, {bt.transpose(), -(t * Eigen::MatrixXd::Identity(2, 2))}});
  ASSERT_EQ(blk.rows(), 4);
  Eigen::MatrixXd expected(4, 4);
  expected << P.Value(x), x(3) * B, x(3) * B.transpose(), -x(3) * Eigen::MatrixXd::Identity(2, 2);
  EXPECT_LT((blk.Evaluate(x) - expected).norm(), 1e-15);
  EXPECT_TRUE(blk.IsSymmetric());
}

TEST(AffineExpression, SizeMismatchesAreInputErrors) {
  const SymmetricMatrixVariable P(0, 2, "P");
  const SymmetricMatrixVariable R(3, 3, "R");
  EXPECT_THROW(AffineExpression(P) + AffineExpression(R), InputError);
  EXPECT_THROW(Eigen::MatrixXd::Ones(3, 3) * P, InputError);
  EXPECT_THROW(ScalarTimes(AffineExpression(P), Eigen::MatrixXd::Ones(2, 2)), InputError);
  EXPECT_THROW(Sym(AffineExpression(Eigen::MatrixXd::Ones(2, 3))), InputError);
  AffineExpression e(2, 2);
  EXPECT_THROW(e.AddTerm(0, Eigen::MatrixXd::Ones(3, 3)), InputError);
  EXPECT_THROW(AffineExpression(R).Evaluate(Eigen::VectorXd::Zero(4)), InputError);
}

}  // namespace
}  // namespace fzlmi::lmi
