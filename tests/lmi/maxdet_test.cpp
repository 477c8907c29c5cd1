// internal::SolveMaxDet: kMaxDet and kAnalyticCentre against closed-form answers, and the
// statuses it passes on (phase I's, Centre's, an unused variable's ray).
#include "lmi/maxdet.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace fzlmi::lmi::internal {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// One diagonal block diag(x_1, ..., x_n) >= 0.
SdpBlock DiagonalVariables(int n) {
  SdpBlock b;
  b.size = n;
  b.diagonal = true;
  for (int i = 0; i < n; ++i) b.coefficients.push_back({i + 1, MatrixXd(), {{i, i, 1.0}}});
  return b;
}

TEST(MaxDet, DiagonalWithLinearCostIsTheReciprocal) {
  // min c^T x - sum log x_i: x_i = 1 / c_i, objective sum (1 + log c_i); the only block is
  // a log-det block, so one centring (n_F = 0) and no gap.
  SdpProblem p;
  p.num_vars = 3;
  p.c = VectorXd(3);
  p.c << 1.0, 2.0, 4.0;
  p.blocks = {DiagonalVariables(3)};
  BarrierSolverOptions o;
  o.logdet_blocks = {0};
  const BarrierSolverResult r = SolveMaxDet(p, SolveMode::kMaxDet, o);
  ASSERT_EQ(r.summary.status, SolverStatus::kOptimal) << r.summary.message;
  EXPECT_EQ(r.summary.mode, SolveMode::kMaxDet);
  // Newton stops at a decrement of 1e-14 |phi|: x to ~1e-7, the objective to its square.
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.x[i], 1.0 / p.c[i], 1e-7) << i;
  EXPECT_NEAR(r.summary.objective, 3.0 + std::log(8.0), 1e-12);
  EXPECT_NEAR(r.summary.primal_objective, 3.0, 1e-7);
  EXPECT_EQ(r.summary.gap, 0.0);
  // The central-path dual of a log-det block is Z^-1 = diag(c).
  ASSERT_EQ(r.dual.size(), 1u);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r.dual[0](i, 0), p.c[i], 1e-6) << i;
  EXPECT_GT(r.summary.iterations, 0);
}

TEST(MaxDet, TraceConstraintGivesTheScaledIdentity) {
  // max sum log x_i s.t. sum x_i <= 1 (an ordinary block, so tau grows): x_i = 1/n,
  // objective n log n; the barrier gap n_F / tau is within gap_tolerance.
  const int n = 4;
  SdpProblem p;
  p.num_vars = n;
  p.c = VectorXd::Zero(n);
  p.blocks = {DiagonalVariables(n)};
  SdpBlock t;
  t.size = 1;
  t.diagonal = true;
  t.coefficients.push_back({0, MatrixXd(), {{0, 0, -1.0}}});
  for (int i = 0; i < n; ++i) t.coefficients.push_back({i + 1, MatrixXd(), {{0, 0, -1.0}}});
  p.blocks.push_back(t);
  BarrierSolverOptions o;
  o.logdet_blocks = {0};
  const BarrierSolverResult r = SolveMaxDet(p, SolveMode::kMaxDet, o);
  ASSERT_EQ(r.summary.status, SolverStatus::kOptimal) << r.summary.message;
  for (int i = 0; i < n; ++i) EXPECT_NEAR(r.x[i], 1.0 / n, 1e-7) << i;
  EXPECT_NEAR(r.summary.objective, n * std::log(double(n)), 1e-6);
  EXPECT_GT(r.summary.gap, 0.0);
  EXPECT_LE(r.summary.gap, o.gap_tolerance * std::abs(r.summary.objective));
  EXPECT_NEAR(r.summary.dual_objective, r.summary.objective - r.summary.gap, 1e-15);
}

TEST(MaxDet, AnalyticCentreOfABoxIsItsMiddle) {
  // 0 <= x_i <= a_i: argmax sum log x_i + log (a_i - x_i) is x_i = a_i / 2; objective
  // -2 sum log(a_i / 2). The cost is ignored.
  const VectorXd a = (VectorXd(2) << 1.0, 6.0).finished();
  SdpProblem p;
  p.num_vars = 2;
  p.c = VectorXd::Ones(2);
  p.blocks = {DiagonalVariables(2)};
  SdpBlock upper;
  upper.size = 2;
  upper.diagonal = true;
  upper.coefficients.push_back({0, MatrixXd(), {{0, 0, -a[0]}, {1, 1, -a[1]}}});
  upper.coefficients.push_back({1, MatrixXd(), {{0, 0, -1.0}}});
  upper.coefficients.push_back({2, MatrixXd(), {{1, 1, -1.0}}});
  p.blocks.push_back(upper);
  const BarrierSolverResult r = SolveMaxDet(p, SolveMode::kAnalyticCentre, BarrierSolverOptions());
  ASSERT_EQ(r.summary.status, SolverStatus::kOptimal) << r.summary.message;
  EXPECT_EQ(r.summary.message, "analytic centre found (Newton decrement below tolerance)");
  EXPECT_NEAR(r.x[0], 0.5, 1e-8);
  EXPECT_NEAR(r.x[1], 3.0, 1e-8);
  EXPECT_NEAR(r.summary.objective, -2.0 * (std::log(0.5) + std::log(3.0)), 1e-8);
  EXPECT_EQ(r.summary.gap, 0.0);
}

TEST(MaxDet, PassesOnPhaseOnesInfeasibility) {
  // x >= 1 and -x >= 0.
  SdpProblem p;
  p.num_vars = 1;
  p.c = VectorXd::Zero(1);
  SdpBlock b1 = DiagonalVariables(1);
  b1.coefficients.insert(b1.coefficients.begin(), {0, MatrixXd(), {{0, 0, 1.0}}});
  SdpBlock b2;
  b2.size = 1;
  b2.diagonal = true;
  b2.coefficients.push_back({1, MatrixXd(), {{0, 0, -1.0}}});
  p.blocks = {b1, b2};
  for (SolveMode mode : {SolveMode::kAnalyticCentre, SolveMode::kMaxDet}) {
    const BarrierSolverResult r = SolveMaxDet(p, mode, BarrierSolverOptions());
    EXPECT_EQ(r.summary.status, SolverStatus::kInfeasible) << r.summary.message;
    EXPECT_EQ(r.dual.size(), 2u);
    EXPECT_EQ(r.slack.size(), 2u);
  }
}

TEST(MaxDet, UnboundedSetAndUnusedVariable) {
  // x >= 1 alone: the barrier -log(x - 1) has no minimiser.
  SdpProblem p;
  p.num_vars = 1;
  p.c = VectorXd::Zero(1);
  SdpBlock b = DiagonalVariables(1);
  b.coefficients.insert(b.coefficients.begin(), {0, MatrixXd(), {{0, 0, 1.0}}});
  p.blocks = {b};
  const BarrierSolverResult r = SolveMaxDet(p, SolveMode::kAnalyticCentre, BarrierSolverOptions());
  EXPECT_EQ(r.summary.status, SolverStatus::kUnbounded) << r.summary.message;
  // A second variable with a cost on no block: a ray at once (kMaxDet only).
  p.num_vars = 2;
  p.c = (VectorXd(2) << 0.0, 2.0).finished();
  const BarrierSolverResult q = SolveMaxDet(p, SolveMode::kMaxDet, BarrierSolverOptions());
  EXPECT_EQ(q.summary.status, SolverStatus::kUnbounded);
  EXPECT_EQ(q.summary.message, "variable 2 has a cost but appears on no block");
  EXPECT_DOUBLE_EQ(q.x[1], -0.5);
  EXPECT_EQ(q.summary.iterations, 0);
}

}  // namespace
}  // namespace fzlmi::lmi::internal
