// design::MakeMarginSolver and the solvers it names: the same margin problem answered by the
// LMI core and by CSDP (when installed) agrees; a failure is a status, not a throw.
#include "fzlmi/design/margin_solvers.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

// maximise t s.t. [[2 - t, 1], [1, 2 - t]] >= 0 and 3 - t >= 0 (x = t, c = -1): t* = 1.
lmi::SdpProblem Margin() {
  lmi::SdpProblem p;
  p.num_vars = 1;
  p.c = Eigen::VectorXd::Constant(1, -1.0);
  lmi::SdpBlock a;
  a.size = 2;
  lmi::BlockCoefficient f0, f1;
  f0.var = 0;
  f0.dense = (Eigen::MatrixXd(2, 2) << -2, -1, -1, -2).finished();  // F(x) = x F_1 - F_0
  f1.var = 1;
  f1.dense = -Eigen::MatrixXd::Identity(2, 2);
  a.coefficients = {f0, f1};
  lmi::SdpBlock b;
  b.size = 1;
  lmi::BlockCoefficient g0, g1;
  g0.var = 0;
  g0.dense = Eigen::MatrixXd::Constant(1, 1, -3.0);
  g1.var = 1;
  g1.dense = Eigen::MatrixXd::Constant(1, 1, -1.0);
  b.coefficients = {g0, g1};
  p.blocks = {a, b};
  return p;
}

TEST(MarginSolvers, BarrierSolvesTheMarginProblem) {
  const MarginSolver s = MakeMarginSolver(MarginSolverKind::kBarrier);
  const MarginSolution r = s(Margin());
  ASSERT_EQ(r.status, MarginSolution::Status::kSolved) << r.message;
  EXPECT_NEAR(r.t, 1.0, 1e-6);
  ASSERT_EQ(r.x.size(), 1);
  EXPECT_NEAR(r.x(0), 1.0, 1e-6);
  EXPECT_FALSE(r.solver.empty());
}

TEST(MarginSolvers, AFailureIsAStatusWithTheSolversReport) {
  lmi::BarrierSolverOptions o;
  o.max_iterations = 1;  // cannot converge
  const MarginSolution r = MakeMarginSolver(MarginSolverKind::kBarrier, o)(Margin());
  EXPECT_EQ(r.status, MarginSolution::Status::kFailed);
  EXPECT_FALSE(r.message.empty());
}

TEST(MarginSolvers, CsdpAgreesWhenInstalled) {
  const std::vector<std::string> names = AvailableMarginSolvers();
  const bool listed = std::find(names.begin(), names.end(), "csdp") != names.end();
  EXPECT_EQ(listed, CsdpAvailable());
  if (!CsdpAvailable()) GTEST_SKIP() << "csdp is not installed";
  const MarginSolution r = MakeMarginSolver(MarginSolverKind::kCsdp)(Margin());
  ASSERT_EQ(r.status, MarginSolution::Status::kSolved) << r.message;
  EXPECT_NEAR(r.t, 1.0, 1e-6);
}

TEST(MarginSolvers, KindsRoundTripAndAnUnknownNameIsAnInputErrorListingThem) {
  for (const MarginSolverKind k : {MarginSolverKind::kBarrier, MarginSolverKind::kCsdp})
    EXPECT_EQ(ParseMarginSolverKind(ToString(k), "--solver"), k) << ToString(k);
  EXPECT_STREQ(ToString(MarginSolverKind::kBarrier), "barrier");
  EXPECT_STREQ(ToString(MarginSolverKind::kCsdp), "csdp");
  EXPECT_EQ(testing::InputErrorOf([] { ParseMarginSolverKind("mosek", "--solver"); }),
            "--solver: expected barrier or csdp, got 'mosek'");
}

}  // namespace
}  // namespace fzlmi::design
