// design::Gains and design::LoopMatrices: the closed-loop matrices of (9)-(10) and (39)
// built block by block from the per-joint gains.
#include "fzlmi/design/loop_matrices.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <complex>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

Gains ThreeJoints() {
  Gains g;
  g.pd.resize(3, 2);
  g.pd << 16, 8, 4, 5, 100, 2;
  g.observer.resize(3, 2);
  g.observer << 50, 2500, 10, 30, 7, 1;
  return g;
}

TEST(LoopMatrices, BlocksOfEachJoint) {
  const Gains g = ThreeJoints();
  const LoopMatrices m = LoopMatrices::From(g);
  ASSERT_EQ(m.n, 3);
  ASSERT_EQ(m.A.rows(), 6);
  ASSERT_EQ(m.K.rows(), 3);
  ASSERT_EQ(m.K.cols(), 6);
  ASSERT_EQ(m.L.rows(), 6);
  ASSERT_EQ(m.L.cols(), 3);
  for (int i = 0; i < 3; ++i) {
    // A_i = [[0,1],[0,0]], b_i = [0;1], c_i = [1 0], K_i = [kp kd], L_i = [l1; l2].
    EXPECT_EQ(m.A.block(2 * i, 2 * i, 2, 2), (Eigen::Matrix2d() << 0, 1, 0, 0).finished());
    EXPECT_EQ(m.B.block(2 * i, i, 2, 1), Eigen::Vector2d(0, 1));
    EXPECT_EQ(m.C.block(i, 2 * i, 1, 2), Eigen::RowVector2d(1, 0));
    EXPECT_EQ(m.K.block(i, 2 * i, 1, 2), g.pd.row(i));
    EXPECT_EQ(m.L.block(2 * i, i, 2, 1), g.observer.row(i).transpose());
    // Ac_i = [[0, 1], [-kp, -kd]] (eq. (10)); A0_i = [[-l1, 1], [kp - l2, kd]] (eq. (39)).
    EXPECT_EQ(m.Ac.block(2 * i, 2 * i, 2, 2), (Eigen::Matrix2d() << 0, 1, -g.pd(i, 0), -g.pd(i, 1)).finished());
    EXPECT_EQ(m.A0.block(2 * i, 2 * i, 2, 2),
              (Eigen::Matrix2d() << -g.observer(i, 0), 1, g.pd(i, 0) - g.observer(i, 1), g.pd(i, 1)).finished());
  }
  // Nothing couples two joints.
  Eigen::MatrixXd off = m.Ac;
  for (int i = 0; i < 3; ++i) off.block(2 * i, 2 * i, 2, 2).setZero();
  EXPECT_EQ(off.norm(), 0.0);
  EXPECT_EQ(m.Ac, m.A - m.B * m.K);
  EXPECT_EQ(m.A0, m.A + m.B * m.K - m.L * m.C);
}

TEST(LoopMatrices, EigenvaluesOfAcAreTheRootsOfEachJointsPolynomial) {
  const LoopMatrices m = LoopMatrices::From(ThreeJoints());
  Eigen::VectorXcd eig = Eigen::EigenSolver<Eigen::MatrixXd>(m.Ac).eigenvalues();
  // s^2 + kd s + kp: (16, 8) a double root -4; (4, 5) roots -1, -4; (100, 2) -1 +- i sqrt(99).
  const std::vector<std::complex<double>> roots = {{-4, 0}, {-4, 0}, {-1, 0}, {-4, 0}, {-1, std::sqrt(99.0)},
                                                   {-1, -std::sqrt(99.0)}};
  for (const auto& r : roots) {
    double best = 1e9;
    for (int k = 0; k < eig.size(); ++k) best = std::min(best, std::abs(eig(k) - r));
    EXPECT_LT(best, 1e-6) << r;
  }
}

TEST(Gains, PaperGainsAndValidity) {
  const Gains p = Gains::Paper(2);
  EXPECT_EQ(p.joints(), 2);
  EXPECT_EQ(p.pd, (Eigen::MatrixXd(2, 2) << 16, 8, 16, 8).finished());
  EXPECT_EQ(p.observer, (Eigen::MatrixXd(2, 2) << 50, 2500, 50, 2500).finished());
  std::string why;
  EXPECT_TRUE(p.IsValid(&why)) << why;
  Gains bad = p;
  bad.pd(1, 1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_FALSE(why.empty());
  EXPECT_THROW(LoopMatrices::From(bad), InputError);
  Gains wrong = p;
  wrong.observer.resize(3, 2);
  wrong.observer.setOnes();
  EXPECT_FALSE(wrong.IsValid(&why));
  EXPECT_NE(testing::InputErrorOf([&] { LoopMatrices::From(wrong); }), "");
  Gains none;
  EXPECT_FALSE(none.IsValid(&why));
}

}  // namespace
}  // namespace fzlmi::design
