// BarrierSolver on problems with known answers, on every status, and on its structural
// promises (scale invariance, thread-count invariance, dense and CHOLMOD paths agree).
#include "fzlmi/lmi/barrier_solver.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <sys/resource.h>

#include <cmath>
#include <cstring>

#include "fzlmi/core/error.hpp"
#include "fzlmi/lmi/lmi_problem.hpp"
#include "lmi/spec_families.hpp"

namespace fzlmi::lmi {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

double MinEig(const MatrixXd& m) {
  if (m.cols() == 1) return m.minCoeff();  // a diagonal block's column
  return Eigen::SelfAdjointEigenSolver<MatrixXd>(m).eigenvalues()[0];
}

// <F_i, Y> over all blocks for the coefficient `var` (0 = F_0).
double Inner(const SdpProblem& p, const std::vector<MatrixXd>& y, int var) {
  double s = 0.0;
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    for (const BlockCoefficient& k : p.blocks[b].coefficients) {
      if (k.var != var) continue;
      MatrixXd f = MatrixXd::Zero(p.blocks[b].size, p.blocks[b].size);
      if (k.IsDense()) {
        f = k.dense;
      } else {
        for (const SymEntry& e : k.entries) f(e.row, e.col) = f(e.col, e.row) = e.value;
      }
      const MatrixXd yb = p.blocks[b].diagonal ? MatrixXd(y[b].col(0).asDiagonal()) : y[b];
      s += (f.array() * yb.array()).sum();
    }
  }
  return s;
}

// Solution of A^T P + P A + Q = 0 by the Kronecker form (small n).
MatrixXd Lyapunov(const MatrixXd& A, const MatrixXd& Q) {
  const int n = int(A.rows());
  const MatrixXd I = MatrixXd::Identity(n, n);
  MatrixXd K = MatrixXd::Zero(n * n, n * n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      K.block(i * n, j * n, n, n) += A(j, i) * I;  // (A^T (x) I) acting on vec(P), column-major
      if (i == j) K.block(i * n, j * n, n, n) += A.transpose();
    }
  }
  VectorXd q = Eigen::Map<const VectorXd>(Q.data(), n * n);
  VectorXd p = K.fullPivLu().solve(-q);
  return Eigen::Map<MatrixXd>(p.data(), n, n);
}

TEST(BarrierSolver, LyapunovLmiMinimumTraceIsTheLyapunovSolution) {
  // min tr(P) s.t. A^T P + P A + Q <= 0: every feasible P dominates the Lyapunov
  // solution, which is therefore the optimum.
  MatrixXd A(3, 3);
  A << -1.0, 2.0, 0.0, -0.5, -2.0, 1.0, 0.0, -1.0, -3.0;
  MatrixXd Q(3, 3);
  Q << 2.0, 0.5, 0.0, 0.5, 1.0, 0.2, 0.0, 0.2, 1.5;
  const MatrixXd Pref = Lyapunov(A, Q);
  ASSERT_LE((A.transpose() * Pref + Pref * A + Q).norm(), 1e-12);
  LmiProblem prob;
  auto P = prob.NewSymmetricMatrix(3, "P");
  prob.AddLmi(-A.transpose() * P - P * A - Q >= 0, "Lyapunov");
  AffineExpression tr(1, 1);
  for (int i = 0; i < 3; ++i) tr += AffineExpression(MatrixXd::Identity(1, 1)) * 0.0 + [&] {
      AffineExpression e(1, 1);
      e.AddTerm(P.IndexOf(i, i), MatrixXd::Ones(1, 1));
      return e;
    }();
  prob.Minimise(tr);
  const auto res = BarrierSolver().Solve(prob.Compile(), SolveMode::kMinimiseObjective);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_LE((P.Value(res.x) - Pref).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(res.summary.primal_objective, Pref.trace(), 1e-7);
  EXPECT_NEAR(res.summary.dual_objective, Pref.trace(), 1e-7);
  // The returned slack is F(x) and the dual is positive semidefinite.
  EXPECT_LE((res.slack[0] - (-A.transpose() * P.Value(res.x) - P.Value(res.x) * A - Q)).norm(), 1e-7);
  EXPECT_GE(MinEig(res.dual[0]), -1e-9);
}

TEST(BarrierSolver, LinearProgramInDiagonalBlocks) {
  // min -x1 - x2 s.t. x1 + 2 x2 <= 4, 3 x1 + x2 <= 6, x >= 0: optimum (1.6, 1.2).
  LmiProblem prob;
  auto x1 = prob.NewScalar("x1");
  auto x2 = prob.NewScalar("x2");
  const AffineExpression a(x1), b(x2);
  const MatrixXd four = MatrixXd::Constant(1, 1, 4.0), six = MatrixXd::Constant(1, 1, 6.0);
  prob.AddScalarInequality(AffineExpression(four) - a - 2.0 * b >= 0);
  prob.AddScalarInequality(AffineExpression(six) - 3.0 * a - b >= 0);
  prob.AddScalarInequality(a >= 0);
  prob.AddScalarInequality(b >= 0);
  prob.Minimise(-a - b);
  const SdpProblem sdp = prob.Compile();
  ASSERT_TRUE(sdp.blocks.back().diagonal);
  const auto res = BarrierSolver().Solve(sdp, SolveMode::kMinimiseObjective);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_NEAR(res.x[0], 1.6, 1e-7);
  EXPECT_NEAR(res.x[1], 1.2, 1e-7);
  EXPECT_NEAR(res.summary.primal_objective, -2.8, 1e-7);
  EXPECT_EQ(res.slack.back().cols(), 1);  // diagonal blocks come back as columns
}

// An LP block of 60,000 rows (the minimax line fit of 30,000 points, the shape of the
// envelope fits): its scratch is the block's diagonal, not its square (which would be 29 GB
// per matrix). The peak resident size grows by far less than one square would take.
TEST(BarrierSolver, ALargeLpBlockNeedsNoSquareScratch) {
  const int points = 30000;
  SdpProblem p;
  p.num_vars = 3;  // (a, b, t): minimise t s.t. |y_k - a s_k - b| <= t
  p.c = Eigen::Vector3d(0, 0, 1);
  SdpBlock lp;
  lp.diagonal = true;
  lp.size = 2 * points;
  BlockCoefficient f0, ca, cb, ct;
  f0.var = 0, ca.var = 1, cb.var = 2, ct.var = 3;
  for (int k = 0; k < points; ++k) {
    const double s = -1.0 + 2.0 * k / (points - 1);
    const double y = 0.5 + 2.0 * s + 0.1 * std::sin(40.0 * s);  // best line: 0.5 + 2 s, error ~0.1
    for (int sign : {+1, -1}) {
      const int r = 2 * k + (sign > 0 ? 0 : 1);
      ca.entries.push_back({r, r, sign * s});  // sign (a s + b - y) + t >= 0
      cb.entries.push_back({r, r, sign * 1.0});
      ct.entries.push_back({r, r, 1.0});
      f0.entries.push_back({r, r, sign * y});
    }
  }
  lp.coefficients = {f0, ca, cb, ct};
  p.blocks.push_back(std::move(lp));
  struct rusage before {};
  getrusage(RUSAGE_SELF, &before);
  const auto res = BarrierSolver().Solve(p, SolveMode::kMinimiseObjective);
  struct rusage after {};
  getrusage(RUSAGE_SELF, &after);
  ASSERT_TRUE(res.summary.status == SolverStatus::kOptimal || res.summary.status == SolverStatus::kOptimalInaccurate)
      << res.summary.FullReport();
  EXPECT_NEAR(res.x[0], 2.0, 1e-2);
  EXPECT_NEAR(res.x[1], 0.5, 1e-2);
  EXPECT_NEAR(res.x[2], 0.1, 1e-2);
  EXPECT_EQ(res.slack.back().rows(), 2 * points);
  EXPECT_LT(after.ru_maxrss - before.ru_maxrss, 1L << 20);  // KiB: under 1 GiB (a square: 29 GiB)
}

TEST(BarrierSolver, MaxDetWithLinearCostIsTheInverse) {
  // min tr(C X) - log det X over X > 0: X* = C^-1 (gradient C - X^-1 = 0).
  MatrixXd C(3, 3);
  C << 2.0, 0.3, 0.1, 0.3, 1.0, -0.2, 0.1, -0.2, 1.5;
  LmiProblem prob;
  auto X = prob.NewSymmetricMatrix(3, "X");
  prob.AddLmi(AffineExpression(X) >= 0, "X");
  AffineExpression cost(1, 1);
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) cost.AddTerm(X.IndexOf(i, j), MatrixXd::Constant(1, 1, (i == j ? 1.0 : 2.0) * C(i, j)));
  }
  prob.Minimise(cost);
  BarrierSolverOptions o;
  o.logdet_blocks = {0};
  const auto res = BarrierSolver(o).Solve(prob.Compile(), SolveMode::kMaxDet);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  const MatrixXd Xref = C.inverse();
  EXPECT_LE((X.Value(res.x) - Xref).cwiseAbs().maxCoeff(), 1e-7);
  EXPECT_NEAR(res.summary.objective, 3.0 + std::log(C.determinant()), 1e-8);
}

TEST(BarrierSolver, MaxDetUnderATraceConstraint) {
  // max log det X s.t. tr X <= 1: X* = I/n, optimum log det = -n log n. The trace
  // constraint is an ordinary (non-log-det) block, so the barrier path is exercised.
  const int n = 4;
  LmiProblem prob;
  auto X = prob.NewSymmetricMatrix(n, "X");
  prob.AddLmi(AffineExpression(X) >= 0, "X");
  AffineExpression slack(MatrixXd::Ones(1, 1));
  for (int i = 0; i < n; ++i) slack.AddTerm(X.IndexOf(i, i), -MatrixXd::Ones(1, 1));
  prob.AddLmi(slack >= 0, "1 - tr X");
  BarrierSolverOptions o;
  o.logdet_blocks = {0};
  const auto res = BarrierSolver(o).Solve(prob.Compile(), SolveMode::kMaxDet);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_LE((X.Value(res.x) - MatrixXd::Identity(n, n) / n).cwiseAbs().maxCoeff(), 1e-6);
  EXPECT_NEAR(res.summary.objective, n * std::log(double(n)), 1e-6);  // objective is -log det
}

TEST(BarrierSolver, AnalyticCentreOfTheMatrixIntervalIsHalfTheIdentity) {
  // argmax log det X + log det (I - X) = I/2.
  LmiProblem prob;
  auto X = prob.NewSymmetricMatrix(3, "X");
  const MatrixXd I = MatrixXd::Identity(3, 3);
  prob.AddLmi(AffineExpression(X) >= 0);
  prob.AddLmi(I - X >= 0);
  const auto res = BarrierSolver().Solve(prob.Compile(), SolveMode::kAnalyticCentre);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_LE((X.Value(res.x) - 0.5 * I).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(BarrierSolver, InfeasibleLmiComesWithAFarkasCertificate) {
  // x I >= I (2x2) and -x I >= 0 (3x3): no x satisfies both.
  LmiProblem prob;
  auto x = prob.NewScalar("x");
  prob.AddLmi(x * MatrixXd::Identity(2, 2) - MatrixXd::Identity(2, 2) >= 0);
  prob.AddLmi(-x * MatrixXd::Identity(3, 3) >= 0);
  prob.Minimise(AffineExpression(x));
  const SdpProblem sdp = prob.Compile();
  const auto res = BarrierSolver().Solve(sdp, SolveMode::kMinimiseObjective);
  ASSERT_EQ(res.summary.status, SolverStatus::kInfeasible) << res.summary.FullReport();
  // Farkas: Y >= 0, <F_1, Y> = 0, <F_0, Y> = 1.
  for (const MatrixXd& y : res.dual) EXPECT_GE(MinEig(y), -1e-10);
  EXPECT_NEAR(Inner(sdp, res.dual, 0), 1.0, 1e-9);
  EXPECT_LE(std::abs(Inner(sdp, res.dual, 1)), 1e-7);
}

TEST(BarrierSolver, UnboundedProblemComesWithAPrimalRay) {
  // min -a + b/2 s.t. [[a, b], [b, 1]] >= 0: a can grow without bound.
  LmiProblem prob;
  auto a = prob.NewScalar("a");
  auto b = prob.NewScalar("b");
  MatrixXd E11 = MatrixXd::Zero(2, 2), E12 = MatrixXd::Zero(2, 2), E22 = MatrixXd::Zero(2, 2);
  E11(0, 0) = 1;
  E12(0, 1) = E12(1, 0) = 1;
  E22(1, 1) = 1;
  prob.AddLmi(a * E11 + b * E12 + AffineExpression(E22) >= 0);
  prob.Minimise(-AffineExpression(a) + 0.5 * AffineExpression(b));
  const SdpProblem sdp = prob.Compile();
  const auto res = BarrierSolver().Solve(sdp, SolveMode::kMinimiseObjective);
  ASSERT_EQ(res.summary.status, SolverStatus::kUnbounded) << res.summary.FullReport();
  EXPECT_NEAR(sdp.c.dot(res.x), -1.0, 1e-9);
  EXPECT_GE(MinEig(res.slack[0]), -1e-7 * res.x.norm());
}

TEST(BarrierSolver, UnusedVariableWithACostIsUnbounded) {
  SdpProblem p;
  p.num_vars = 2;
  p.c = Eigen::Vector2d(1.0, 2.0);
  SdpBlock b;
  b.size = 1;
  b.coefficients.push_back({1, MatrixXd::Ones(1, 1), {}});
  p.blocks.push_back(b);
  const auto res = BarrierSolver().Solve(p, SolveMode::kMinimiseObjective);
  EXPECT_EQ(res.summary.status, SolverStatus::kUnbounded);
  EXPECT_NEAR(p.c.dot(res.x), -1.0, 1e-15);
}

TEST(BarrierSolver, SfSmallMatchesCsdp) {
  // sf-S (paper:5,2,2, scale 0.3); CSDP 6.2 reports -1.5592204e-01 on the same problem.
  auto sp = testing::BuildSf(2, testing::PaperGrid(5, 2, 2, 0.3));
  const auto res = BarrierSolver().Solve(sp.problem.Compile(), SolveMode::kMaximiseMargin);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_NEAR(res.summary.margin, 0.15592204, 1e-7);
  EXPECT_NEAR(res.summary.margin, -res.summary.dual_objective, 1e-7);
  // P is feasible: every block's slack is PSD to rounding.
  for (const MatrixXd& z : res.slack) EXPECT_GE(MinEig(z), -1e-9);
}

TEST(BarrierSolver, DegenerateOb57MediumEndsMarginal) {
  // ob57-M: t* = 0 exactly (SPEC.md); must be "marginal", neither a crash nor a
  // certificate of strict feasibility or of infeasibility.
  auto sp = testing::BuildOb57(2, testing::PaperGrid(9, 3, 3, 1.0));
  const auto res = BarrierSolver().Solve(sp.problem.Compile(), SolveMode::kMaximiseMargin);
  EXPECT_EQ(res.summary.status, SolverStatus::kMarginal) << res.summary.FullReport();
  EXPECT_LE(std::abs(res.summary.margin), 1e-7);
}

SdpProblem Scaled(SdpProblem p, double s) {
  for (SdpBlock& b : p.blocks) {
    for (BlockCoefficient& k : b.coefficients) {
      k.dense *= s;
      for (SymEntry& e : k.entries) e.value *= s;
    }
  }
  return p;
}

TEST(BarrierSolver, ScaledDataGiveTheSameMargin) {
  auto sp = testing::BuildSf(2, testing::PaperGrid(5, 2, 2, 0.3));
  const SdpProblem base = sp.problem.Compile();
  const auto ref = BarrierSolver().Solve(base, SolveMode::kMaximiseMargin);
  ASSERT_EQ(ref.summary.status, SolverStatus::kOptimal);
  for (double s : {1e-6, 1e6}) {
    const auto res = BarrierSolver().Solve(Scaled(base, s), SolveMode::kMaximiseMargin);
    ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << "scale " << s << "\n" << res.summary.FullReport();
    EXPECT_NEAR(res.summary.margin, ref.summary.margin, 1e-7) << "scale " << s;
  }
  // A scaled cost (minimise mode) scales the objective only.
  SdpProblem cs = base;
  cs.c *= 1e6;
  const auto res = BarrierSolver().Solve(cs, SolveMode::kMinimiseObjective);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_NEAR(res.summary.primal_objective / 1e6, -ref.summary.margin, 1e-7);
}

TEST(BarrierSolver, IterationLimitIsAStatus) {
  auto sp = testing::BuildSf(2, testing::PaperGrid(5, 2, 2, 0.3));
  BarrierSolverOptions o;
  o.max_iterations = 3;
  const auto res = BarrierSolver(o).Solve(sp.problem.Compile(), SolveMode::kMaximiseMargin);
  EXPECT_EQ(res.summary.status, SolverStatus::kIterationLimit);
  EXPECT_EQ(res.summary.iterations, 3);
  EXPECT_NE(res.summary.FullReport().find("iteration_limit"), std::string::npos);
}

// Tolerances no floating-point iterate can meet: the solve stalls; its best iterate is an
// answer to the reduced tolerances (optimal_inaccurate) or, without room between the two
// sets of tolerances, an honest numerical failure. Either way the margin is the optimum's.
TEST(BarrierSolver, StallWithinTheReducedTolerancesIsOptimalInaccurate) {
  auto sp = testing::BuildSf(2, testing::PaperGrid(5, 2, 2, 0.3));
  const SdpProblem p = sp.problem.Compile();
  const double t_opt = BarrierSolver().Solve(p, SolveMode::kMaximiseMargin).summary.margin;
  BarrierSolverOptions o;
  o.gap_tolerance = 1e-17;
  o.feasibility_tolerance = 1e-17;
  const auto res = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
  EXPECT_EQ(res.summary.status, SolverStatus::kOptimalInaccurate) << res.summary.FullReport();
  EXPECT_NE(res.summary.BriefReport().find("optimal_inaccurate"), std::string::npos);
  EXPECT_LE(res.summary.relative_gap, o.inaccurate_gap_tolerance);
  EXPECT_NEAR(res.summary.margin, t_opt, 1e-7);
  o.inaccurate_gap_tolerance = o.gap_tolerance;
  o.inaccurate_feasibility_tolerance = o.feasibility_tolerance;
  EXPECT_EQ(BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin).summary.status, SolverStatus::kNumericalFailure);
  std::string why;
  o.inaccurate_gap_tolerance = -1e-6;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("inaccurate_gap_tolerance"), std::string::npos);
}

TEST(BarrierSolver, ResultsAreBitwiseTheSameForAnyThreadCount) {
  auto sp = testing::BuildSf(2, testing::PaperGrid(9, 3, 3, 0.3));
  const SdpProblem p = sp.problem.Compile();
  BarrierSolverOptions o;
  o.num_threads = 1;
  const auto r1 = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
  for (int threads : {2, 3}) {
    o.num_threads = threads;
    const auto rt = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
    EXPECT_EQ(rt.summary.num_threads, threads);
    ASSERT_EQ(rt.x.size(), r1.x.size());
    EXPECT_EQ(std::memcmp(rt.x.data(), r1.x.data(), sizeof(double) * r1.x.size()), 0) << threads << " threads";
    EXPECT_EQ(rt.summary.iterations, r1.summary.iterations);
    EXPECT_EQ(std::memcmp(rt.dual[5].data(), r1.dual[5].data(), sizeof(double) * r1.dual[5].size()), 0);
  }
}

// min sum_k s_k s.t. [[s_k, u_k^T P u_k - 1], [., 1]] >= 0: least squares in P with one
// local variable per block, so the Schur matrix is an arrow (sparse).
struct FitProblem {
  SdpProblem sdp;
  double reference = 0.0;  // the least-squares optimum
};

FitProblem MakeFit(int count) {
  LmiProblem prob;
  auto P = prob.NewSymmetricMatrix(2, "P");
  std::vector<ScalarVariable> s;
  for (int k = 0; k < count; ++k) {
    std::string name = "s";
    name += std::to_string(k);
    s.push_back(prob.NewScalar(name));
  }
  MatrixXd A(count, 3);
  VectorXd rhs = VectorXd::Ones(count);
  AffineExpression cost(1, 1);
  for (int k = 0; k < count; ++k) {
    const double th = 0.1 + 3.0 * k / count;
    const Eigen::Vector2d u(std::cos(th), (1.0 + 0.3 * std::sin(3 * th)) * std::sin(th));
    const AffineExpression q = u.transpose() * P * u - MatrixXd::Ones(1, 1);
    A.row(k) << u[0] * u[0], 2 * u[0] * u[1], u[1] * u[1];
    prob.AddLmi(Block({{AffineExpression(s[k]), q}, {q, MatrixXd::Ones(1, 1)}}) >= 0);
    cost += AffineExpression(s[k]);
  }
  prob.Minimise(cost);
  FitProblem f;
  f.sdp = prob.Compile();
  const VectorXd sol = A.colPivHouseholderQr().solve(rhs);
  f.reference = (A * sol - rhs).squaredNorm();
  return f;
}

TEST(BarrierSolver, CholmodAndDensePathsAgreeOnASparseSchurProblem) {
  const FitProblem f = MakeFit(400);
  BarrierSolverOptions o;
  const auto automatic = BarrierSolver(o).Solve(f.sdp, SolveMode::kMinimiseObjective);
  EXPECT_TRUE(automatic.summary.sparse_schur) << "auto should pick CHOLMOD for an arrow Schur matrix";
  o.schur = SchurMethod::kDense;
  const auto dense = BarrierSolver(o).Solve(f.sdp, SolveMode::kMinimiseObjective);
  EXPECT_FALSE(dense.summary.sparse_schur);
  ASSERT_EQ(automatic.summary.status, SolverStatus::kOptimal) << automatic.summary.FullReport();
  ASSERT_EQ(dense.summary.status, SolverStatus::kOptimal) << dense.summary.FullReport();
  EXPECT_NEAR(automatic.summary.primal_objective, f.reference, 1e-7 * (1 + f.reference));
  EXPECT_NEAR(dense.summary.primal_objective, f.reference, 1e-7 * (1 + f.reference));
  EXPECT_LE((automatic.x.head(3) - dense.x.head(3)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(BarrierSolver, SparsePathOnADenseProblem) {
  // Forcing CHOLMOD on a dense Schur matrix still solves it.
  auto sp = testing::BuildSf(2, testing::PaperGrid(5, 2, 2, 0.3));
  BarrierSolverOptions o;
  o.schur = SchurMethod::kSparse;
  const auto res = BarrierSolver(o).Solve(sp.problem.Compile(), SolveMode::kMaximiseMargin);
  ASSERT_EQ(res.summary.status, SolverStatus::kOptimal) << res.summary.FullReport();
  EXPECT_TRUE(res.summary.sparse_schur);
  EXPECT_NEAR(res.summary.margin, 0.15592204, 1e-7);
}

TEST(BarrierSolverOptions, ValidationNamesTheBadOption) {
  BarrierSolverOptions o;
  std::string err;
  EXPECT_TRUE(o.IsValid(&err));
  o.step_fraction = 1.0;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_NE(err.find("step_fraction"), std::string::npos);
  o = BarrierSolverOptions();
  o.gap_tolerance = -1;
  EXPECT_FALSE(o.IsValid(&err));
  EXPECT_THROW(BarrierSolver{o}, InputError);
}

TEST(BarrierSolver, MalformedProblemsAreInputErrors) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = VectorXd::Ones(2);
  EXPECT_THROW(BarrierSolver().Solve(p, SolveMode::kMinimiseObjective), InputError);
  p.c = VectorXd::Ones(1);
  SdpBlock b;
  b.size = 2;
  b.coefficients.push_back({2, MatrixXd::Identity(2, 2), {}});  // var 2 > num_vars
  p.blocks.push_back(b);
  EXPECT_THROW(BarrierSolver().Solve(p, SolveMode::kMinimiseObjective), InputError);
  p.blocks[0].coefficients[0] = {1, MatrixXd(), {{1, 0, 1.0}}};  // lower triangle
  EXPECT_THROW(BarrierSolver().Solve(p, SolveMode::kMinimiseObjective), InputError);
  p.blocks[0].coefficients[0] = {1, MatrixXd::Identity(2, 2), {}};
  EXPECT_THROW(BarrierSolver().Solve(p, SolveMode::kMaximiseMargin), InputError);  // c = +e_1
}

}  // namespace
}  // namespace fzlmi::lmi
