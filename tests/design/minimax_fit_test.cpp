// design/minimax_fit (src/design/minimax_fit.hpp): the LP / SOCP fits on problems solved by
// hand (constant fits whose minimax is the mid-range, a ball and boxes that bind, weights),
// the smallest sets, the SDPA building blocks (the second-order cone block evaluated as a
// matrix, diagonal entries, sorting) and the checks of the set with their messages. (Row
// generation and exact fits are in envelope_fits_test.cpp.)
#include "design/minimax_fit.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

using namespace internal;
using testing::InputErrorOf;

// A constant fit: basis 1, targets `y`; the minimax constant is the mid-range.
FitSamples ConstantFit(std::vector<double> y) {
  FitSamples s;
  s.y = Eigen::Map<Eigen::VectorXd>(y.data(), Eigen::Index(y.size()));
  s.basis = Eigen::MatrixXd::Ones(Eigen::Index(y.size()), 1);
  return s;
}

FitSetSpec Free() {
  FitSetSpec s;
  s.set = FitSet::kFree;
  s.free_bound = 100.0;
  return s;
}

TEST(MaxSampleError, LargestResidualAndWhere) {
  FitSamples s;
  s.basis = (Eigen::MatrixXd(3, 2) << 1, 0, 0, 1, 1, 1).finished();
  s.y = Eigen::Vector3d(1, 2, 4);
  int where = -1;
  EXPECT_EQ(MaxSampleError(s, Eigen::Vector2d(1, 2), &where), 1.0);  // residuals 0, 0, 1
  EXPECT_EQ(where, 2);
  EXPECT_EQ(MaxSampleError(s, Eigen::Vector2d(0, 0), &where), 4.0);
  EXPECT_EQ(where, 2);
  EXPECT_EQ(MaxSampleError(s, Eigen::Vector2d(-2, 2), &where), 4.0);  // residuals 3, 0, 4
  EXPECT_EQ(where, 2);
  EXPECT_EQ(MaxSampleError(s, Eigen::Vector2d(-3, 3), &where), 4.0);  // residuals 4, 1, 4: the first
  EXPECT_EQ(where, 0);
}

TEST(SolveMinimaxFit, FreeConstantFitsAreTheMidRanges) {
  // Joint 1: y in {0, 2} -> theta 1, error 1. Joint 2: y in {0, 1, 4} -> theta 2, error 2.
  const std::vector<FitSamples> s = {ConstantFit({0, 2}), ConstantFit({0, 1, 4})};
  for (int i = 0; i < 2; ++i) {
    const FitSolution one = SolveMinimaxFit({s[i]}, Free(), {});
    ASSERT_EQ(one.theta.size(), 1u);
    EXPECT_NEAR(one.theta[0](0), i == 0 ? 1.0 : 2.0, 1e-6);
  }
  // Both at once, unweighted: one t for both, t* = 2 (joint 2); joint 1 anywhere within 2.
  const FitSolution f = SolveMinimaxFit(s, Free(), {});
  ASSERT_EQ(f.theta.size(), 2u);
  EXPECT_NEAR(f.theta[1](0), 2.0, 1e-6);
  EXPECT_LE(MaxSampleError(s[0], f.theta[0]), 2.0 + 1e-6);
  // Weights = the joints' own minimax errors: t* = 1 and the one theta reaching both at once.
  const FitSolution w = SolveMinimaxFit(s, Free(), {}, Eigen::Vector2d(1.0, 2.0));
  EXPECT_NEAR(w.theta[0](0), 1.0, 1e-6);
  EXPECT_NEAR(w.theta[1](0), 2.0, 1e-6);
}

TEST(SolveMinimaxFit, TheFreeBoundHoldsEveryElement) {
  FitSetSpec tight = Free();
  tight.free_bound = 0.5;
  const FitSolution f = SolveMinimaxFit({ConstantFit({0, 2})}, tight, {});
  EXPECT_LE(std::abs(f.theta[0](0)), 0.5);
  EXPECT_NEAR(f.theta[0](0), 0.5, 1e-6);  // as close to the mid-range 1 as allowed
}

TEST(SolveMinimaxFit, ABallThatBindsByHand) {
  // min max(|t1|, |2 - t1|, |t2|, |4 - t2|) over t1^2 + t2^2 <= 1: t = (0, 1), value 3
  // (4 - t2 >= 3 on the disc, with equality only at (0, 1)).
  const std::vector<FitSamples> s = {ConstantFit({0, 2}), ConstantFit({0, 4})};
  FitSetSpec ball;
  ball.set = FitSet::kBall;
  ball.radius = 1.0;
  const FitSolution b = SolveMinimaxFit(s, ball, {});
  const double norm = std::hypot(b.theta[0](0), b.theta[1](0));
  EXPECT_LE(norm, 1.0);  // exactly inside (scaled)
  EXPECT_NEAR(b.theta[1](0), 1.0, 1e-4);
  EXPECT_NEAR(b.theta[0](0), 0.0, 1e-2);
  EXPECT_NEAR(MaxSampleError(s[1], b.theta[1]), 3.0, 1e-4);
  EXPECT_EQ(b.radius, 1.0);
}

TEST(SolveMinimaxFit, BoxesBindPerJoint) {
  const std::vector<FitSamples> s = {ConstantFit({0, 2}), ConstantFit({0, 4})};
  FitSetSpec box;
  box.set = FitSet::kBox;
  box.lo = Eigen::Vector2d(1.5, -1.0);
  box.hi = Eigen::Vector2d(3.0, 3.0);  // joint 1: the mid-range 1 is outside; joint 2: 2 inside
  const FitSolution b = SolveMinimaxFit(s, box, {});
  EXPECT_GE(b.theta[0](0), 1.5);
  EXPECT_LE(b.theta[0](0), 3.0);
  // minimise t: both joints' errors <= t, so joint 2 may be anywhere with max(|t2|, |4 - t2|) <= 1.5
  // -- impossible (>= 2): t* = 2, joint 2 at 2; joint 1's error 1.5 <= 2.
  EXPECT_NEAR(b.theta[1](0), 2.0, 1e-4);
  EXPECT_LE(MaxSampleError(s[0], b.theta[0]), 2.0 + 1e-6);
  // Joint 1 alone: its error 2 - t1 is least on the box's lower end.
  FitSetSpec one;
  one.set = FitSet::kBox;
  one.lo = Eigen::VectorXd::Constant(1, 1.5);
  one.hi = Eigen::VectorXd::Constant(1, 3.0);
  EXPECT_NEAR(SolveMinimaxFit({s[0]}, one, {}).theta[0](0), 1.5, 1e-5);
}

TEST(SmallestSet, TheSmallestBallAdmittingTheCaps) {
  const std::vector<FitSamples> s = {ConstantFit({0, 2}), ConstantFit({0, 4})};
  FitSetSpec ball;
  ball.set = FitSet::kBall;
  ball.radius = 1.0;
  // Caps = the minimax errors: theta = (1, 2) only, radius sqrt 5.
  EXPECT_NEAR(SolveSmallestSet(s, Eigen::Vector2d(1.0, 2.0), ball, {}).radius, std::sqrt(5.0), 1e-4);
  // Caps (1.5, 2.5): t1 in [0.5, 1.5], t2 in [1.5, 2.5]; the nearest point (0.5, 1.5).
  EXPECT_NEAR(SolveSmallestSet(s, Eigen::Vector2d(1.5, 2.5), ball, {}).radius, std::sqrt(2.5), 1e-4);
}

TEST(SmallestSet, BoxesAlreadyAdmittingTheCapsAreKept) {
  const std::vector<FitSamples> s = {ConstantFit({0, 2})};
  FitSetSpec box;
  box.set = FitSet::kBox;
  box.lo = Eigen::VectorXd::Constant(1, 0.0);
  box.hi = Eigen::VectorXd::Constant(1, 5.0);  // holds theta = 1
  const FitSolution r = SolveSmallestSet(s, Eigen::VectorXd::Constant(1, 1.0), box, {});
  EXPECT_NEAR(r.lo(0), 0.0, 1e-5);
  EXPECT_NEAR(r.hi(0), 5.0, 1e-5);
  EXPECT_LE(r.lo(0), 0.0);  // never shrunk
  EXPECT_GE(r.hi(0), 5.0);
  // A box above the fit is enlarged downwards to reach theta <= 1 + 0.5 = 1.5 (cap 1.5).
  box.lo(0) = 3.0;
  const FitSolution d = SolveSmallestSet(s, Eigen::VectorXd::Constant(1, 1.5), box, {});
  EXPECT_NEAR(d.lo(0), 1.5, 1e-4);
  EXPECT_NEAR(d.hi(0), 5.0, 1e-5);
}

TEST(BallBlock, IsTheSecondOrderConeAsAMatrix) {
  // [[s I, theta], [theta^T, s]] >= 0 exactly when |theta| <= s: evaluate sum x_j F_j - F_0.
  const lmi::SdpBlock b = BallBlock(2, 3, 0.0, "cone");
  EXPECT_EQ(b.size, 3);
  EXPECT_EQ(b.label, "cone");
  ASSERT_EQ(b.coefficients.size(), 3u);
  for (size_t k = 1; k < b.coefficients.size(); ++k) EXPECT_LT(b.coefficients[k - 1].var, b.coefficients[k].var);
  const auto eval = [&b](const Eigen::Vector3d& x) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (const auto& k : b.coefficients) {
      const double w = k.var == 0 ? -1.0 : x(k.var - 1);
      for (const auto& e : k.entries) {
        m(e.row, e.col) += w * e.value;
        if (e.row != e.col) m(e.col, e.row) += w * e.value;
      }
    }
    return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues()(0);
  };
  EXPECT_NEAR(eval(Eigen::Vector3d(0.6, 0.8, 1.0)), 0.0, 1e-12);  // on the cone
  EXPECT_GT(eval(Eigen::Vector3d(0.6, 0.8, 1.1)), 0.0);
  EXPECT_LT(eval(Eigen::Vector3d(0.6, 0.8, 0.9)), 0.0);
  // s the constant radius 2 (var 0 is -F_0 = 2 I).
  const lmi::SdpBlock c = BallBlock(2, 0, 2.0, "ball");
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
  for (const auto& k : c.coefficients) {
    const double w = k.var == 0 ? -1.0 : (k.var == 1 ? 1.2 : 1.6);  // |theta| = 2
    for (const auto& e : k.entries) {
      m(e.row, e.col) += w * e.value;
      if (e.row != e.col) m(e.col, e.row) += w * e.value;
    }
  }
  EXPECT_NEAR(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues()(0), 0.0, 1e-12);
  EXPECT_NEAR(m(0, 0), 2.0, 0.0);
}

TEST(LpBlocks, DiagonalEntriesGoToTheirVariableAndSort) {
  lmi::SdpBlock b;
  b.diagonal = true;
  b.size = 3;
  AddDiagonalEntry(&b, 4, 0, 1.5);
  AddDiagonalEntry(&b, 2, 1, -1.0);
  AddDiagonalEntry(&b, 4, 2, 2.5);
  AddDiagonalEntry(&b, 1, 0, 0.0);  // zeros are not stored
  ASSERT_EQ(b.coefficients.size(), 2u);
  SortCoefficients(&b);
  EXPECT_EQ(b.coefficients[0].var, 2);
  EXPECT_EQ(b.coefficients[1].var, 4);
  ASSERT_EQ(b.coefficients[1].entries.size(), 2u);
  EXPECT_EQ(b.coefficients[1].entries[0].row, 0);
  EXPECT_EQ(b.coefficients[1].entries[0].col, 0);
  EXPECT_EQ(b.coefficients[1].entries[0].value, 1.5);
  EXPECT_EQ(b.coefficients[1].entries[1].row, 2);
  EXPECT_EQ(b.coefficients[1].entries[1].value, 2.5);
  EXPECT_FALSE(b.coefficients[0].IsDense());
}

TEST(SolveMinimaxFit, RefusesBadSetsAndWeightsWithAReason) {
  const std::vector<FitSamples> s = {ConstantFit({0, 2}), ConstantFit({0, 4})};
  FitSetSpec ball;
  ball.set = FitSet::kBall;
  EXPECT_EQ(InputErrorOf([&] { SolveMinimaxFit(s, ball, {}); }), "minimax fit: the ball's radius must be > 0");
  FitSetSpec box;
  box.set = FitSet::kBox;
  box.lo = Eigen::VectorXd::Constant(1, 0.0);
  box.hi = Eigen::VectorXd::Constant(1, 1.0);
  EXPECT_EQ(InputErrorOf([&] { SolveMinimaxFit(s, box, {}); }), "minimax fit: the boxes need one [lo, hi] per joint");
  box.lo = Eigen::Vector2d(0.0, 2.0);
  box.hi = Eigen::Vector2d(1.0, 1.0);
  EXPECT_EQ(InputErrorOf([&] { SolveMinimaxFit(s, box, {}); }), "minimax fit: box 2 is empty or not finite");
  FitSetSpec free;
  free.set = FitSet::kFree;
  EXPECT_EQ(InputErrorOf([&] { SolveMinimaxFit(s, free, {}); }), "minimax fit: the free fit needs a bound > 0");
  EXPECT_EQ(InputErrorOf([&] { SolveMinimaxFit(s, Free(), {}, Eigen::Vector2d(1.0, 0.0)); }),
            "minimax fit: one weight > 0 per joint");
  EXPECT_EQ(InputErrorOf([&] { SolveMinimaxFit(s, Free(), {}, Eigen::VectorXd::Ones(3)); }),
            "minimax fit: one weight > 0 per joint");
}

}  // namespace
}  // namespace fzlmi::design
