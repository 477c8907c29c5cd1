// internal::PdEngine: each step of the primal-dual iteration on small hand-built problems
// (the infeasible start, the termination test, the predictor and corrector directions against
// the equations they linearise, the centring and step-fraction rules, the step lengths, the
// stall test, the end of an unconverged run).
#include "lmi/pd_engine.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <vector>

#include "lmi/sdp_layout.hpp"

namespace fzlmi::lmi::internal {

// The engine's private steps, for these tests (PdEngine befriends this struct).
struct PdEngineTestAccess {
  static void SetInitialPoint(PdEngine& e, const InitialPoint& p) { e.SetInitialPoint(p); }
  static void Measure(PdEngine& e) { e.Measure(); }
  static const PdMeasures& Measures(const PdEngine& e) { return e.meas_; }
  static double Mu(const PdEngine& e) { return e.Mu(); }
  static void KeepBest(PdEngine& e, int it, double merit) { e.KeepBest(it, merit); }
  static PredictorStep ComputePredictor(PdEngine& e, PdOutcome* out) { return e.ComputePredictor(out); }
  static double PredictedMu(PdEngine& e, const PredictorStep& p) { return e.PredictedMu(p); }
  static void SecondOrderTerm(PdEngine& e) { e.SecondOrderTerm(); }
  static CorrectorStep ComputeCorrector(PdEngine& e, double sigma_mu, PdOutcome* out) {
    return e.ComputeCorrector(sigma_mu, out);
  }
  static StepPair StepLengths(PdEngine& e, double gamma) { return e.StepLengths(gamma); }
  static void TakeStep(PdEngine& e, const StepPair& s) { e.TakeStep(s); }
  static PdOutcome EndUnconverged(PdEngine& e, PdStop stop, int it, PdOutcome* out) {
    return e.EndUnconverged(stop, it, out);
  }
  static const Eigen::VectorXd& dx(const PdEngine& e) { return e.dx_; }
  static const Eigen::VectorXd& r(const PdEngine& e) { return e.r_; }
  static const std::vector<double>& dZ(const PdEngine& e) { return e.dZ_; }
  static const std::vector<double>& dY(const PdEngine& e) { return e.dY_; }
  static const std::vector<double>& R(const PdEngine& e) { return e.R_; }
  static const std::vector<double>& C(const PdEngine& e) { return e.C_; }
};

namespace {

using A = PdEngineTestAccess;
using Eigen::MatrixXd;
using Eigen::VectorXd;

BlockCoefficient Diag(int var, std::vector<double> d) {
  BlockCoefficient k;
  k.var = var;
  for (int i = 0; i < int(d.size()); ++i) {
    if (d[i] != 0.0) k.entries.push_back({i, i, d[i]});
  }
  return k;
}

// minimise x1 + x2 s.t. [x1 1; 1 x2] >= 0 (F_1 = scale E11, F_2 = E22, F_0 = -(E12 + E21))
// and x1 >= 1/2, x2 >= 1/2 (a diagonal block): optimum x = (1, 1) for scale 1.
SdpProblem SmallProblem(double scale = 1.0) {
  SdpProblem p;
  p.num_vars = 2;
  p.c = VectorXd::Ones(2);
  SdpBlock b1;
  b1.size = 2;
  b1.coefficients.push_back({0, MatrixXd(), {{0, 1, -1.0}}});
  b1.coefficients.push_back({1, MatrixXd(), {{0, 0, scale}}});
  b1.coefficients.push_back({2, MatrixXd(), {{1, 1, 1.0}}});
  SdpBlock b2;
  b2.size = 2;
  b2.diagonal = true;
  b2.coefficients.push_back(Diag(0, {0.5, 0.5}));
  b2.coefficients.push_back(Diag(1, {1.0, 0.0}));
  b2.coefficients.push_back(Diag(2, {0.0, 1.0}));
  p.blocks = {b1, b2};
  return p;
}

// Block b of a layout-ordered array as a full matrix (a diagonal block as its diagonal matrix).
MatrixXd Block(const SdpLayout& L, const std::vector<double>& v, int b) {
  const LayoutBlock& blk = L.blocks[b];
  if (blk.diagonal) return MatrixXd(Eigen::Map<const VectorXd>(&v[blk.mat], blk.size).asDiagonal());
  return Eigen::Map<const MatrixXd>(&v[blk.mat], blk.size, blk.size);
}

// sum_i w_i F_i^b of the layout's (scaled) data, as a full matrix.
MatrixXd Combination(const SdpLayout& L, int b, const VectorXd& w) {
  const LayoutBlock& blk = L.blocks[b];
  std::vector<double> out(blk.Stride(), 0.0);
  for (int j = 0; j < blk.num_vars; ++j) CoefAxpy(L, blk, j, w[L.vars[blk.var_begin + j]], out.data());
  if (blk.diagonal) return MatrixXd(Eigen::Map<const VectorXd>(out.data(), blk.size).asDiagonal());
  return Eigen::Map<const MatrixXd>(out.data(), blk.size, blk.size);
}

// A(V)_i = sum_b <F_i^b, V^b>.
VectorXd Adjoint(const SdpLayout& L, const std::vector<double>& v) {
  VectorXd a = VectorXd::Zero(L.m);
  for (const LayoutBlock& blk : L.blocks) {
    for (int j = 0; j < blk.num_vars; ++j) a[L.vars[blk.var_begin + j]] += CoefDot(L, blk, j, &v[blk.mat]);
  }
  return a;
}

MatrixXd Sym(const MatrixXd& m) { return 0.5 * (m + m.transpose()); }

bool PositiveDefinite(const MatrixXd& m) { return Eigen::LLT<MatrixXd>(m).info() == Eigen::Success; }

// The largest a with M + a D positive semidefinite (infinite when D >= 0).
double MaxStep(const MatrixXd& M, const MatrixXd& D) {
  const Eigen::LLT<MatrixXd> llt(M);
  const MatrixXd Li = llt.matrixL().solve(MatrixXd::Identity(M.rows(), M.cols()));
  const double lmin = Eigen::SelfAdjointEigenSolver<MatrixXd>(Li * D * Li.transpose()).eigenvalues()[0];
  return lmin < 0.0 ? -1.0 / lmin : std::numeric_limits<double>::infinity();
}

// The errors of a direction in the HKM equations, block by block: dZ = sum dx_i F_i + R
// (primal), A(dY) = r (dual) and dY = sigma_mu Z^-1 - Y - sym(Z^-1 (C + dZ Y)) (C = 0 for
// the predictor), each relative to its largest term. The last is checked against an
// explicit Z^-1, good to about eps cond(Z) only, so it is divided by cond(Z).
struct HkmErrors {
  double primal = 0, dual = 0, complementarity = 0;
};
HkmErrors HkmResidual(const PdEngine& e, double sigma_mu, bool corrector) {
  const SdpLayout& L = e.L;
  HkmErrors err;
  for (int b = 0; b < int(L.blocks.size()); ++b) {
    const MatrixXd Z = Block(L, e.Z, b), Y = Block(L, e.Y, b), dZ = Block(L, A::dZ(e), b), dY = Block(L, A::dY(e), b);
    const MatrixXd primal = Combination(L, b, A::dx(e)) + Block(L, A::R(e), b);
    err.primal = std::max(err.primal, (dZ - primal).cwiseAbs().maxCoeff() / (1.0 + primal.cwiseAbs().maxCoeff()));
    const MatrixXd Zi = Z.inverse();
    const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<MatrixXd>(Z).eigenvalues();
    const double cond = ev[ev.size() - 1] / ev[0];
    const MatrixXd C = corrector ? Block(L, A::C(e), b) : MatrixXd::Zero(Z.rows(), Z.cols());
    const MatrixXd want = sigma_mu * Zi - Y - Sym(Zi * (C + dZ * Y));
    err.complementarity =
        std::max(err.complementarity, (dY - want).cwiseAbs().maxCoeff() / (1.0 + want.cwiseAbs().maxCoeff()) / cond);
  }
  err.dual = (Adjoint(L, A::dY(e)) - A::r(e)).norm() / (1.0 + A::r(e).norm());
  return err;
}

void ExpectSolved(const HkmErrors& err, int it) {
  EXPECT_LE(err.primal, 1e-13) << it;
  EXPECT_LE(err.dual, 1e-12) << it;
  EXPECT_LE(err.complementarity, 1e-14) << it;
}

BarrierSolverOptions Options() {
  BarrierSolverOptions o;
  o.num_threads = 1;
  return o;
}

// ---- the infeasible start ----

TEST(PdEngine, InitialPointIsEtaAndXiTimesTheIdentity) {
  // Unscaled layout: ||F_0^1|| = sqrt 2 is the largest norm, so eta = 10 sqrt 2; every F_i
  // has norm 1 on both blocks of size 2, so sum_b ||F_i^b|| sqrt(n_b) = 2 sqrt 2 and
  // xi = 10 (1 + 1) / (2 sqrt 2) = 5 sqrt 2.
  const SdpLayout L = BuildLayout(SmallProblem(), false);
  const InitialPoint p = InfeasibleStart(L);
  EXPECT_NEAR(p.eta, 10.0 * std::sqrt(2.0), 1e-13);
  EXPECT_NEAR(p.xi, 5.0 * std::sqrt(2.0), 1e-13);
  // With F_1^1 = 3 E11 the largest norm is a coefficient's: eta = 30; variable 1's sum is
  // (3 + 1) sqrt 2, the smaller ratio, so xi is still variable 2's 5 sqrt 2.
  const SdpLayout L3 = BuildLayout(SmallProblem(3.0), false);
  EXPECT_NEAR(InfeasibleStart(L3).eta, 30.0, 1e-13);
  EXPECT_NEAR(InfeasibleStart(L3).xi, 5.0 * std::sqrt(2.0), 1e-13);

  const BarrierSolverOptions o = Options();
  PdEngine e(L, o);
  e.x = VectorXd::Constant(2, 7.0);
  A::SetInitialPoint(e, p);
  EXPECT_EQ(e.x, VectorXd::Zero(2));
  for (int b = 0; b < 2; ++b) {
    EXPECT_EQ(Block(L, e.Z, b), p.eta * MatrixXd::Identity(2, 2)) << b;
    EXPECT_EQ(Block(L, e.Y, b), p.xi * MatrixXd::Identity(2, 2)) << b;
  }
  // Interior (Z, Y > 0) but infeasible: R = F(0) - Z and r = c - A(Y) are not zero.
  A::Measure(e);
  EXPECT_GT(A::Measures(e).pres, 0.1);
  EXPECT_GT(A::Measures(e).dres, 0.1);
  EXPECT_DOUBLE_EQ(A::Measures(e).zy, 4 * p.eta * p.xi);
}

// ---- the termination test ----

TEST(PdEngine, TerminationTestNamesEachEnd) {
  BarrierSolverOptions o = Options();
  o.max_iterations = 30;
  PdMeasures m;
  m.pobj = 1.0;
  m.dobj = 1.0 - 1e-9;
  m.zy = 1e-9;
  m.pres = m.dres = 1e-10;
  m.ay_norm = m.ray_res = 1.0;
  ASSERT_TRUE(TestTermination(m, 3, o).has_value());
  EXPECT_EQ(*TestTermination(m, 3, o), PdStop::kConverged);
  EXPECT_EQ(StatusOf(PdStop::kConverged), SolverStatus::kOptimal);
  // Converged is tested first: also at the iteration limit.
  EXPECT_EQ(*TestTermination(m, 30, o), PdStop::kConverged);
  // Each condition of convergence is needed: complementarity, gap, residuals.
  PdMeasures n = m;
  n.zy = 1e-3;
  EXPECT_FALSE(TestTermination(n, 3, o).has_value());
  n = m;
  n.dobj = 0.9;
  EXPECT_FALSE(TestTermination(n, 3, o).has_value());
  n = m;
  n.dres = 1e-6;
  EXPECT_FALSE(TestTermination(n, 3, o).has_value());
  EXPECT_EQ(*TestTermination(n, 30, o), PdStop::kIterationLimit);
  EXPECT_EQ(StatusOf(PdStop::kIterationLimit), SolverStatus::kIterationLimit);

  // A Farkas certificate: <F_0, Y> = 2 > 0 with ||A(Y)|| / 2 below infeasibility_tolerance.
  PdMeasures f;
  f.dobj = 2.0;
  f.ay_norm = 1e-9;
  f.pres = f.dres = 1.0;
  f.ray_res = 1.0;
  EXPECT_EQ(*TestTermination(f, 3, o), PdStop::kFarkasCertificate);
  EXPECT_EQ(StatusOf(PdStop::kFarkasCertificate), SolverStatus::kInfeasible);
  f.ay_norm = 1e-6;
  EXPECT_FALSE(TestTermination(f, 3, o).has_value());

  // A primal ray: c^T x = -4 with ||sum x_i F_i - Z|| / 4 below the tolerance.
  PdMeasures r;
  r.pobj = -4.0;
  r.ray_res = 1e-8;
  r.pres = r.dres = 1.0;
  r.ay_norm = 1.0;
  EXPECT_EQ(*TestTermination(r, 3, o), PdStop::kPrimalRay);
  EXPECT_EQ(StatusOf(PdStop::kPrimalRay), SolverStatus::kUnbounded);
  r.pobj = 4.0;  // a ray must decrease the objective
  EXPECT_FALSE(TestTermination(r, 3, o).has_value());

  for (PdStop s : {PdStop::kLostDefiniteness, PdStop::kSchurFailure, PdStop::kStalled}) {
    EXPECT_EQ(StatusOf(s), SolverStatus::kNumericalFailure);
  }
  EXPECT_STREQ(MessageOf(PdStop::kIterationLimit), "iteration limit reached");
  EXPECT_STREQ(MessageOf(PdStop::kSchurFailure), "the Schur complement could not be factorised");
}

TEST(PdEngine, MeasuresAndReducedTolerances) {
  PdMeasures m;
  m.pobj = 2.0;
  m.dobj = 1.0;
  m.zy = 0.4;
  EXPECT_DOUBLE_EQ(m.RelativeGap(), 0.25);
  EXPECT_DOUBLE_EQ(m.RelativeComplementarity(), 0.1);
  m.pres = 0.5;
  EXPECT_DOUBLE_EQ(m.Merit(), 0.5);
  const BarrierSolverOptions o = Options();  // reduced tolerances 1e-6
  PdMeasures a;
  a.pobj = 1.0;
  a.dobj = 1.0 - 1e-7;
  a.zy = 1e-7;
  a.pres = a.dres = 1e-7;
  a.ay_norm = a.ray_res = 1.0;
  EXPECT_TRUE(WithinReducedTolerances(a, o));
  EXPECT_FALSE(TestTermination(a, 0, o).has_value());  // but not converged at 1e-8
  a.pres = 1e-5;
  EXPECT_FALSE(WithinReducedTolerances(a, o));
}

// ---- centring and step rules ----

TEST(PdEngine, CentringParameterIsMehrotrasWithSdpt3sExponent) {
  // Full predictor steps: exponent 3.
  EXPECT_DOUBLE_EQ(CentringParameter(1.0, 0.5, 1.0, 1.0), 0.125);
  // min step 0.5: exponent max(1, 0.75) = 1.
  EXPECT_DOUBLE_EQ(CentringParameter(1.0, 0.5, 0.5, 1.0), 0.5);
  // min step 0.8: exponent 3 * 0.64 = 1.92.
  EXPECT_NEAR(CentringParameter(2.0, 0.5, 1.0, 0.8), std::pow(0.25, 1.92), 1e-15);
  // Clamped: a predicted mu above mu gives 1, a negative one 0, mu = 0 gives 0.
  EXPECT_EQ(CentringParameter(1.0, 3.0, 1.0, 1.0), 1.0);
  EXPECT_EQ(CentringParameter(1.0, -1.0, 1.0, 1.0), 0.0);
  EXPECT_EQ(CentringParameter(0.0, 1.0, 1.0, 1.0), 0.0);
  for (double r : {0.0, 1e-8, 0.3, 0.99, 1.0, 2.0}) {
    for (double a : {0.0, 0.1, 0.6, 1.0}) {
      const double s = CentringParameter(1.0, r, a, 1.0);
      EXPECT_GE(s, 0.0);
      EXPECT_LE(s, 1.0);
    }
  }
}

TEST(PdEngine, StepFractionIsSdpt3sCappedByStepFraction) {
  EXPECT_DOUBLE_EQ(StepFraction(0.95, 1.0, 1.0), 0.975);             // the cap (1 + 0.95) / 2
  EXPECT_DOUBLE_EQ(StepFraction(0.95, 0.1, 1.0), 0.9 + 0.09 * 0.1);  // SDPT3's rule
  EXPECT_DOUBLE_EQ(StepFraction(0.5, 1.0, 1.0), 0.75);
}

// ---- the stall test ----

TEST(PdEngine, StallAfterTwentyIterationsWithoutANewBest) {
  StallMonitor s;
  EXPECT_FALSE(s.Stalled(1.0, 0.5, 0.5));  // the first best
  for (int i = 1; i < StallMonitor::kPlateau; ++i) EXPECT_FALSE(s.Stalled(1.0 - 1e-5 * i, 0.5, 0.5)) << i;
  EXPECT_TRUE(s.Stalled(0.9995, 0.5, 0.5));  // the 20th with less than 0.1 % gain
  StallMonitor t;
  for (int i = 0; i < 40; ++i) EXPECT_FALSE(t.Stalled(std::pow(0.99, i), 0.5, 0.5)) << i;  // 1 % each time
}

TEST(PdEngine, StallAfterThreeTinyStepsInARow) {
  StallMonitor s;
  EXPECT_FALSE(s.Stalled(1.0, 1e-8, 1e-8));
  EXPECT_FALSE(s.Stalled(0.5, 1e-8, 1e-8));
  EXPECT_FALSE(s.Stalled(0.25, 0.1, 1e-8));  // one side moved: the count restarts
  EXPECT_FALSE(s.Stalled(0.125, 1e-8, 1e-8));
  EXPECT_FALSE(s.Stalled(0.0625, 1e-8, 1e-8));
  EXPECT_TRUE(s.Stalled(0.03125, 1e-8, 1e-8));
}

// ---- the directions and the steps, on the iterates of a run ----

// Eight iterations of RunPrimalDual's steps by hand on SmallProblem, each one checked.
TEST(PdEngine, PredictorAndCorrectorSolveTheirNewtonEquations) {
  const SdpLayout L = BuildLayout(SmallProblem());
  const BarrierSolverOptions o = Options();
  PdEngine e(L, o);
  A::SetInitialPoint(e, InfeasibleStart(L));
  PdOutcome out;
  bool short_step = false;
  for (int it = 0; it < 8; ++it) {
    A::Measure(e);
    const double mu = A::Mu(e);
    EXPECT_DOUBLE_EQ(mu, A::Measures(e).zy / 4.0);
    const PredictorStep pred = A::ComputePredictor(e, &out);
    ASSERT_FALSE(pred.failure) << it;
    ExpectSolved(HkmResidual(e, 0.0, false), it);
    EXPECT_LE(pred.err_after, 1e-10) << it;
    // The predictor's step maxima: Z + ap dZ, Y + ad dY stay definite and, when below 1,
    // reach the boundary.
    for (int b = 0; b < 2; ++b) {
      const MatrixXd Z = Block(L, e.Z, b), Y = Block(L, e.Y, b), dZ = Block(L, A::dZ(e), b), dY = Block(L, A::dY(e), b);
      EXPECT_GE(MaxStep(Z, dZ), pred.ap * (1 - 1e-9)) << it;
      EXPECT_GE(MaxStep(Y, dY), pred.ad * (1 - 1e-9)) << it;
    }
    // mu after the affine steps, <Z + ap dZ, Y + ad dY> / n.
    double zy = 0.0;
    for (int b = 0; b < 2; ++b) {
      const MatrixXd Zn = Block(L, e.Z, b) + pred.ap * Block(L, A::dZ(e), b);
      const MatrixXd Yn = Block(L, e.Y, b) + pred.ad * Block(L, A::dY(e), b);
      zy += (Zn.array() * Yn.array()).sum();
    }
    const double mu_aff = A::PredictedMu(e, pred);
    EXPECT_NEAR(mu_aff, zy / 4.0, 1e-12 * (1 + mu));
    const double sigma = CentringParameter(mu, mu_aff, pred.ap, pred.ad);
    // Mehrotra's second-order term: C = dZ dY of the predictor, not symmetrised.
    std::vector<MatrixXd> dz_aff, dy_aff;
    for (int b = 0; b < 2; ++b) {
      dz_aff.push_back(Block(L, A::dZ(e), b));
      dy_aff.push_back(Block(L, A::dY(e), b));
    }
    A::SecondOrderTerm(e);
    for (int b = 0; b < 2; ++b) {
      const MatrixXd want = L.blocks[b].diagonal ? MatrixXd(dz_aff[b].diagonal().cwiseProduct(dy_aff[b].diagonal()).asDiagonal())
                                                 : MatrixXd(dz_aff[b] * dy_aff[b]);
      EXPECT_LE((Block(L, A::C(e), b) - want).cwiseAbs().maxCoeff(), 1e-14 * (1 + want.cwiseAbs().maxCoeff())) << it;
    }
    const CorrectorStep corr = A::ComputeCorrector(e, sigma * mu, &out);
    ExpectSolved(HkmResidual(e, sigma * mu, true), it);
    EXPECT_LE(corr.err_after, 1e-10) << it;
    // Step lengths: the fraction gamma of the step to the boundary (at most 1), definite.
    const double gamma = StepFraction(o.step_fraction, pred.ap, pred.ad);
    const StepPair s = A::StepLengths(e, gamma);
    double amax_p = std::numeric_limits<double>::infinity(), amax_d = amax_p;
    for (int b = 0; b < 2; ++b) {
      const MatrixXd Z = Block(L, e.Z, b), Y = Block(L, e.Y, b), dZ = Block(L, A::dZ(e), b), dY = Block(L, A::dY(e), b);
      amax_p = std::min(amax_p, MaxStep(Z, dZ));
      amax_d = std::min(amax_d, MaxStep(Y, dY));
      EXPECT_TRUE(PositiveDefinite(Z + s.ap * dZ)) << it;
      EXPECT_TRUE(PositiveDefinite(Y + s.ad * dY)) << it;
    }
    EXPECT_NEAR(s.ap, std::min(1.0, gamma * amax_p), 1e-9) << it;
    EXPECT_NEAR(s.ad, std::min(1.0, gamma * amax_d), 1e-9) << it;
    short_step = short_step || s.ap < 1.0 || s.ad < 1.0;
    // The update.
    const VectorXd x0 = e.x, dx = A::dx(e);
    const std::vector<double> Z0 = e.Z, Y0 = e.Y;
    A::TakeStep(e, s);
    EXPECT_EQ(e.x, VectorXd(x0 + s.ap * dx));
    for (std::size_t k = 0; k < Z0.size(); ++k) {
      EXPECT_EQ(e.Z[k], Z0[k] + s.ap * A::dZ(e)[k]);
      EXPECT_EQ(e.Y[k], Y0[k] + s.ad * A::dY(e)[k]);
    }
  }
  EXPECT_TRUE(short_step);  // the fraction rule was exercised, not only full steps
  EXPECT_GT(out.schur_s + out.factor_s + out.line_s, 0.0);
  // Eight iterations from the infeasible start: near the optimum x = (1, 1).
  const VectorXd x = L.s0 * L.d.cwiseProduct(e.x);
  EXPECT_NEAR(x[0], 1.0, 1e-2);
  EXPECT_NEAR(x[1], 1.0, 1e-2);
}

// ---- whole runs and their ends ----

TEST(PdEngine, RunPrimalDualReachesTheOptimum) {
  const SdpLayout L = BuildLayout(SmallProblem());
  const BarrierSolverOptions o = Options();
  PdEngine e(L, o);
  const PdOutcome out = e.RunPrimalDual();
  ASSERT_EQ(out.status, SolverStatus::kOptimal) << out.message;
  EXPECT_EQ(out.message, MessageOf(PdStop::kConverged));
  const VectorXd x = L.s0 * L.d.cwiseProduct(e.x);
  EXPECT_NEAR(x[0], 1.0, 1e-6);
  EXPECT_NEAR(x[1], 1.0, 1e-6);
  EXPECT_LE(out.relgap, o.gap_tolerance);
}

TEST(PdEngine, IterationLimitEndsUnconverged) {
  const SdpLayout L = BuildLayout(SmallProblem());
  BarrierSolverOptions o = Options();
  o.max_iterations = 2;
  PdEngine e(L, o);
  const PdOutcome out = e.RunPrimalDual();
  EXPECT_EQ(out.status, SolverStatus::kIterationLimit);
  EXPECT_EQ(out.iterations, 2);
  EXPECT_EQ(out.message, "iteration limit reached");
}

TEST(PdEngine, EndUnconvergedReturnsToTheBestIterate) {
  const SdpLayout L = BuildLayout(SmallProblem());
  const BarrierSolverOptions o = Options();
  PdEngine e(L, o);
  const InitialPoint p = InfeasibleStart(L);
  A::SetInitialPoint(e, p);
  A::Measure(e);
  const double merit0 = A::Measures(e).Merit();
  A::KeepBest(e, 0, merit0);
  e.x = VectorXd::Constant(2, 1e3);  // a far worse iterate
  PdOutcome out;
  const PdOutcome end = A::EndUnconverged(e, PdStop::kStalled, 5, &out);
  EXPECT_EQ(end.status, SolverStatus::kNumericalFailure);
  EXPECT_EQ(end.message, MessageOf(PdStop::kStalled));
  EXPECT_EQ(end.iterations, 5);
  EXPECT_EQ(e.x, VectorXd::Zero(2));
  EXPECT_EQ(Block(L, e.Z, 0), p.eta * MatrixXd::Identity(2, 2));
  EXPECT_DOUBLE_EQ(A::Measures(e).Merit(), merit0);
  EXPECT_DOUBLE_EQ(end.pres, A::Measures(e).pres);
}

TEST(PdEngine, BreakdownNearTheOptimumIsOptimalInaccurate) {
  const SdpLayout L = BuildLayout(SmallProblem());
  const BarrierSolverOptions o = Options();
  PdEngine e(L, o);
  PdOutcome out = e.RunPrimalDual();
  ASSERT_EQ(out.status, SolverStatus::kOptimal);
  // The converged iterate as a breakdown's: within the reduced tolerances.
  PdOutcome end = A::EndUnconverged(e, PdStop::kSchurFailure, out.iterations, &out);
  EXPECT_EQ(end.status, SolverStatus::kOptimalInaccurate);
  EXPECT_NE(end.message.find("the Schur complement could not be factorised; the best iterate meets"), std::string::npos)
      << end.message;
  // Only a numerical failure is promoted; an iteration limit stays what it is.
  end = A::EndUnconverged(e, PdStop::kIterationLimit, out.iterations, &out);
  EXPECT_EQ(end.status, SolverStatus::kIterationLimit);
}

}  // namespace
}  // namespace fzlmi::lmi::internal
