// internal::PhaseOne: a strictly feasible point of a feasible LMI, the phase-I value s* and
// the status of an LMI without one (empty set, set without interior).
#include "lmi/phase_one.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <vector>

#include "lmi/sdp_layout.hpp"
#include "lmi/solver_result.hpp"

namespace fzlmi::lmi::internal {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// One variable x, blocks a_k x I - b_k I >= 0 (size n_k, dense), one 1x1 diagonal block
// when `diagonal_too`.
SdpProblem Scalar(const std::vector<double>& a, const std::vector<double>& b, bool diagonal_too = false) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = VectorXd::Zero(1);
  for (std::size_t k = 0; k < a.size(); ++k) {
    SdpBlock blk;
    blk.size = 2 + int(k);
    blk.diagonal = diagonal_too && k + 1 == a.size();
    if (blk.diagonal) blk.size = 1;
    BlockCoefficient f0, f1;
    f0.var = 0;
    f1.var = 1;
    for (int i = 0; i < blk.size; ++i) {
      if (b[k] != 0.0) f0.entries.push_back({i, i, b[k]});
      f1.entries.push_back({i, i, a[k]});
    }
    if (!f0.entries.empty()) blk.coefficients.push_back(f0);
    blk.coefficients.push_back(f1);
    p.blocks.push_back(blk);
  }
  return p;
}

bool StrictlyFeasible(const SdpProblem& p, const VectorXd& x) {
  for (const MatrixXd& z : EvaluateBlocks(p, x, 1.0)) {
    const MatrixXd full = z.cols() == 1 ? MatrixXd(z.col(0).asDiagonal()) : z;
    if (Eigen::LLT<MatrixXd>(full).info() != Eigen::Success) return false;
  }
  return true;
}

TEST(PhaseOne, FindsAStrictlyFeasiblePoint) {
  // 1 <= x <= 3 (x I - I >= 0, 3 I - x I >= 0) and x >= 2 on a diagonal block: s* = -1/2 at
  // x = 5/2 (the phase-I optimum is the point deepest inside).
  const SdpProblem p = Scalar({1.0, -1.0, 1.0}, {1.0, -3.0, 2.0}, true);
  const SdpLayout L = BuildLayout(p);
  const BarrierSolverOptions o;
  PdEngine e(L, o);
  const PhaseOneResult r = PhaseOne(p, o, &e);
  ASSERT_TRUE(r.strictly_feasible()) << r.message;
  EXPECT_EQ(r.status, SolverStatus::kOptimal);
  EXPECT_TRUE(r.message.empty());
  EXPECT_TRUE(r.dual.empty());
  EXPECT_EQ(r.outcome.status, SolverStatus::kOptimal);
  EXPECT_GT(r.outcome.iterations, 0);
  EXPECT_NEAR(r.s_star, -0.5, 1e-5);
  ASSERT_EQ(r.x.size(), 1);
  EXPECT_NEAR(r.x[0], 2.5, 1e-4);
  EXPECT_TRUE(StrictlyFeasible(p, r.x));
  // The engine holds the point in its layout's scaling, and Z = F(x).
  EXPECT_DOUBLE_EQ(e.x[0], r.x[0] / L.d[0] / L.s0);
  EXPECT_NEAR(e.Z[L.blocks[0].mat] * L.s0, r.x[0] - 1.0, 1e-12);
}

TEST(PhaseOne, ReportsAnEmptySetAsInfeasible) {
  // x >= 1 and -x >= 0: s* = 1/2 at x = 1/2.
  const SdpProblem p = Scalar({1.0, -1.0}, {1.0, 0.0});
  const SdpLayout L = BuildLayout(p);
  const BarrierSolverOptions o;
  PdEngine e(L, o);
  const PhaseOneResult r = PhaseOne(p, o, &e);
  EXPECT_FALSE(r.strictly_feasible());
  EXPECT_EQ(r.status, SolverStatus::kInfeasible) << r.message;
  EXPECT_NEAR(r.s_star, 0.5, 1e-5);
  EXPECT_NE(r.message.find("phase I ended with s* = 0.5"), std::string::npos) << r.message;
  EXPECT_FALSE(StrictlyFeasible(p, r.x));
  // Phase I's dual, one block per block of the problem (the bound block dropped), PSD.
  ASSERT_EQ(r.dual.size(), p.blocks.size());
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    EXPECT_EQ(r.dual[b].rows(), p.blocks[b].size);
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(r.dual[b]).eigenvalues()[0], -1e-9);
  }
}

TEST(PhaseOne, ASetWithoutInteriorIsMarginal) {
  // x >= 1 and 1 - x >= 0: the set {1}, s* = 0 (to phase I's tolerance, 1e-6).
  const SdpProblem p = Scalar({1.0, -1.0}, {1.0, -1.0});
  const SdpLayout L = BuildLayout(p);
  BarrierSolverOptions o;
  o.margin_tolerance = 1e-4;
  PdEngine e(L, o);
  const PhaseOneResult r = PhaseOne(p, o, &e);
  EXPECT_EQ(r.status, SolverStatus::kMarginal) << r.message;
  EXPECT_LE(std::abs(r.s_star), 1e-4);
  EXPECT_EQ(r.message, "the feasible set has no interior (phase I s* ~ 0)");
}

}  // namespace
}  // namespace fzlmi::lmi::internal
