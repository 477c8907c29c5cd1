// The conditions' names, sizes, margin matrices and their affine forms M(P, P0)
// (design/condition.hpp): the form is affine in (P, P0) with the coefficients it reports, it
// is symmetric, and the sf form is the Schur-complement form of (27)/(54) (paper-notes 5).
#include "fzlmi/design/condition.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>
#include <string>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/loop_matrices.hpp"

namespace fzlmi::design {
namespace {

constexpr Condition kAll[] = {Condition::kSf, Condition::kOb57, Condition::kObd};

Eigen::MatrixXd RandomSymmetric(std::mt19937_64& rng, int size) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd A(size, size);
  for (int i = 0; i < size; ++i)
    for (int j = 0; j < size; ++j) A(i, j) = g(rng);
  return (A + A.transpose()) / 2.0;
}

TEST(Condition, NamesParseBackAndOthersAreRefused) {
  for (Condition c : kAll) EXPECT_EQ(ParseCondition(ConditionName(c)), c);
  EXPECT_EQ(ConditionName(Condition::kOb57), "ob57");
  try {
    ParseCondition("ob_envelope");
    ADD_FAILURE() << "an envelope condition is not a scaled-set one";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "condition: expected sf, ob57 or obd, got 'ob_envelope'");
  }
  EXPECT_FALSE(UsesObserver(Condition::kSf));
  EXPECT_TRUE(UsesObserver(Condition::kOb57));
  EXPECT_TRUE(UsesObserver(Condition::kObd));
}

TEST(Condition, BlockSizesAndMarginMatrices) {
  for (int n : {1, 2, 6}) {
    EXPECT_EQ(ConditionBlockSize(Condition::kSf, n), 3 * n);
    EXPECT_EQ(ConditionBlockSize(Condition::kObd, n), 4 * n);
    // sf: t enters the 2n state block only (the I_n of the Schur complement is fixed).
    Eigen::MatrixXd J = Eigen::MatrixXd::Zero(3 * n, 3 * n);
    J.topLeftCorner(2 * n, 2 * n).setIdentity();
    EXPECT_EQ(MarginMatrix(Condition::kSf, n), J) << n;
    EXPECT_EQ(MarginMatrix(Condition::kObd, n), Eigen::MatrixXd::Identity(4 * n, 4 * n)) << n;
    EXPECT_EQ(MarginMatrix(Condition::kOb57, n), Eigen::MatrixXd::Identity(4 * n, 4 * n)) << n;
  }
}

// M(P, P0) = constant + sum over the upper triangle of P_ij C(0, i, j) + P0_ij C(1, i, j):
// the SDP's coefficient matrices are exactly the form's linear part.
TEST(Condition, FormIsAffineWithTheReportedCoefficients) {
  std::mt19937_64 rng(7);
  for (int n : {1, 2, 3}) {
    const LoopMatrices m = LoopMatrices::From(Gains::Paper(n));
    const Eigen::MatrixXd Lambda = 0.3 * RandomSymmetric(rng, n) + 0.1 * Eigen::MatrixXd::Identity(n, n);
    const Eigen::MatrixXd Delta = 0.2 * RandomSymmetric(rng, n);
    for (Condition c : kAll) {
      const ConditionForm f = MakeConditionForm(c, m, Lambda, Delta);
      ASSERT_EQ(f.size, ConditionBlockSize(c, n));
      const Eigen::MatrixXd P = RandomSymmetric(rng, 2 * n), P0 = RandomSymmetric(rng, 2 * n);
      const Eigen::MatrixXd M = f.Evaluate(P, P0);
      EXPECT_LT((M - M.transpose()).norm(), 1e-13 * (1.0 + M.norm())) << ConditionName(c);
      Eigen::MatrixXd sum = f.constant;
      for (int i = 0; i < 2 * n; ++i)
        for (int j = i; j < 2 * n; ++j) {
          sum += P(i, j) * f.Coefficient(0, i, j);
          if (UsesObserver(c)) sum += P0(i, j) * f.Coefficient(1, i, j);
        }
      EXPECT_LT((M - sum).norm(), 1e-12 * (1.0 + M.norm())) << ConditionName(c) << " n = " << n;
      if (!UsesObserver(c)) {
        // sf has no P0: its value does not depend on it.
        EXPECT_EQ(f.Evaluate(P, Eigen::MatrixXd::Zero(2 * n, 2 * n)), M);
      }
    }
  }
}

// (54) is Q1 > 0 with Q1 = -Ac^T P - P Ac + P B Z + Z^T B^T P - P B B^T P: the sf block
// [sym(P(-Ac + B Z)), P B; B^T P, I] has exactly Q1 as its Schur complement of the I block.
TEST(Condition, StateFeedbackFormIsTheSchurFormOfQ1) {
  std::mt19937_64 rng(11);
  for (int n : {1, 2, 4}) {
    const LoopMatrices m = LoopMatrices::From(Gains::Paper(n));
    const Eigen::MatrixXd Lambda = 0.4 * RandomSymmetric(rng, n);
    const ConditionForm f = MakeConditionForm(Condition::kSf, m, Lambda, Eigen::MatrixXd::Zero(n, n));
    const Eigen::MatrixXd P = RandomSymmetric(rng, 2 * n);
    const Eigen::MatrixXd M = f.Evaluate(P, P);
    const Eigen::MatrixXd M11 = M.topLeftCorner(2 * n, 2 * n), M12 = M.topRightCorner(2 * n, n);
    const Eigen::MatrixXd M22 = M.bottomRightCorner(n, n);
    EXPECT_LT((M22 - Eigen::MatrixXd::Identity(n, n)).norm(), 1e-15);
    EXPECT_LT((M12 - P * m.B).norm(), 1e-13 * (1.0 + P.norm()));
    const Eigen::MatrixXd schur = M11 - M12 * M12.transpose();
    const Eigen::MatrixXd Q1 = StateFeedbackQ1(m, P, Lambda);
    EXPECT_LT((schur - Q1).norm(), 1e-12 * (1.0 + Q1.norm())) << n;
  }
}

}  // namespace
}  // namespace fzlmi::design
