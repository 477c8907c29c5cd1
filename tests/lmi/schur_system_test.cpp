// internal::SchurSystem: the dense Newton system's factorisations, and the fallback factor
// from a QR of H (M = H^T H) when the Cholesky of an assembled, numerically indefinite M fails.
#include "lmi/schur_system.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/QR>
#include <cmath>

namespace fzlmi::lmi::internal {
namespace {

// A tall H (rows x m) with singular values from 1 down to smin, fixed seed.
Eigen::MatrixXd GradedFactor(int rows, int m, double smin) {
  std::srand(7);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qu(Eigen::MatrixXd::Random(rows, m));
  const Eigen::HouseholderQR<Eigen::MatrixXd> qv(Eigen::MatrixXd::Random(m, m));
  const Eigen::MatrixXd U = qu.householderQ() * Eigen::MatrixXd::Identity(rows, m);
  const Eigen::MatrixXd V = qv.householderQ() * Eigen::MatrixXd::Identity(m, m);
  Eigen::VectorXd s(m);
  for (int i = 0; i < m; ++i) s[i] = std::pow(smin, double(i) / (m - 1));
  return U * s.asDiagonal() * V.transpose();
}

SdpLayout DenseLayout(int m) {
  SdpLayout L;
  L.m = m;
  return L;
}

// A dense SchurSystem for L holding M = H^T H.
void LoadGram(const SdpLayout& L, const Eigen::MatrixXd& H, SchurSystem* s) {
  s->Init(L, false);
  Eigen::Map<Eigen::MatrixXd>(s->values(), L.m, L.m) = H.transpose() * H;
}

TEST(SchurSystem, WellConditionedUsesPlainCholesky) {
  const int m = 12;
  const Eigen::MatrixXd H = GradedFactor(40, m, 1e-2);
  const SdpLayout L = DenseLayout(m);
  SchurSystem s;
  LoadGram(L, H, &s);
  bool reg = true;
  ASSERT_TRUE(s.Factor(&reg));
  EXPECT_FALSE(reg);
  EXPECT_EQ(s.FactorKind(), 0);
  EXPECT_NEAR(s.PivotRatio(), 1e4, 1e4);  // a lower bound on cond(M) = 1e4
}

// cond(M) = 1e20: the Cholesky of the assembled M fails (the Newton system near the optimum
// of SDPLIB's control problems is like this), Factor() reports the shifted fallback.
TEST(SchurSystem, NumericallyIndefiniteMTakesTheShiftedFallback) {
  const int m = 30;
  const Eigen::MatrixXd H = GradedFactor(120, m, 1e-10);
  const SdpLayout L = DenseLayout(m);
  SchurSystem s;
  LoadGram(L, H, &s);
  bool reg = false;
  ASSERT_TRUE(s.Factor(&reg));
  EXPECT_TRUE(reg) << "M is numerically indefinite: its plain Cholesky must fail";
  EXPECT_TRUE(s.FactorKind() == 1 || s.FactorKind() == 2);
}

// The factor R of a QR of H (M = H^T H, never formed) solves M x = b as well as the
// Cholesky of M where both exist (cond(M) = 1e8), and RestorePreviousFactor() returns to
// the Cholesky, bit for bit.
TEST(SchurSystem, UpperFactorFromQrOfHSolvesAndRestores) {
  const int m = 30;
  const Eigen::MatrixXd H = GradedFactor(120, m, 1e-4);
  const SdpLayout L = DenseLayout(m);
  SchurSystem s;
  LoadGram(L, H, &s);
  bool reg = true;
  ASSERT_TRUE(s.Factor(&reg));
  EXPECT_FALSE(reg);
  const Eigen::VectorXd xt = Eigen::VectorXd::LinSpaced(m, 1.0, 2.0);
  const Eigen::VectorXd b = H.transpose() * (H * xt);
  Eigen::VectorXd x_llt(m), x_qr(m), x_again(m);
  s.Solve(b, &x_llt);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(H);
  const Eigen::MatrixXd R = qr.matrixQR().topRows(m).triangularView<Eigen::Upper>();
  ASSERT_TRUE(s.SetUpperFactor(R));
  EXPECT_EQ(s.FactorKind(), 3);
  EXPECT_NEAR(s.PivotRatio(), 1e8, 9e8);
  s.Solve(b, &x_qr);
  EXPECT_LT((x_qr - xt).norm() / xt.norm(), 1e-6);
  EXPECT_LT((x_llt - xt).norm() / xt.norm(), 1e-6);
  s.RestorePreviousFactor();
  EXPECT_EQ(s.FactorKind(), 0);
  s.Solve(b, &x_again);
  EXPECT_EQ(x_again, x_llt);
}

TEST(SchurSystem, UpperFactorWithAZeroPivotIsRefused) {
  const int m = 4;
  const SdpLayout L = DenseLayout(m);
  SchurSystem s;
  s.Init(L, false);
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(m, m);
  R(2, 2) = 0.0;
  EXPECT_FALSE(s.SetUpperFactor(R));
  R(2, 2) = std::nan("");
  EXPECT_FALSE(s.SetUpperFactor(R));
  EXPECT_FALSE(s.SetUpperFactor(Eigen::MatrixXd::Identity(m + 1, m + 1)));
}

}  // namespace
}  // namespace fzlmi::lmi::internal
