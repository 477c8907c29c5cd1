#include "maxdet.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "pd_engine.hpp"
#include "phase_one.hpp"
#include "sdp_layout.hpp"
#include "solver_result.hpp"

namespace fzlmi::lmi::internal {

BarrierSolverResult SolveMaxDet(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& o) {
  const auto t_start = SolveClock::now();
  BarrierSolverResult res;
  BarrierSolverSummary& s = res.summary;
  s.mode = mode;
  s.margin = std::numeric_limits<double>::quiet_NaN();
  auto t0 = SolveClock::now();
  const SdpLayout L = BuildLayout(problem, true, nullptr, o.coefficient_storage);
  s.setup_s = SecondsSince(t0);

  // A variable on no block with a cost is a ray by itself (the analytic centre ignores c).
  if (mode == SolveMode::kMaxDet && UnusedVariableRay(problem, L, t_start, &res)) return res;

  PdEngine e(L, o);
  const PhaseOneResult p1 = PhaseOne(problem, o, &e);
  s.iterations = p1.outcome.iterations;
  s.schur_s = p1.outcome.schur_s;
  s.factor_s = p1.outcome.factor_s;
  s.line_search_s = p1.outcome.line_s;
  FillCommon(L, e, &s);
  if (!p1.strictly_feasible()) {
    s.status = p1.status;
    s.message = p1.message;
    res.x = e.x;
    res.slack = EvaluateBlocks(problem, p1.x, 1.0);
    res.dual = p1.dual;
    s.total_s = SecondsSince(t_start);
    return res;
  }

  const int nb = static_cast<int>(L.blocks.size());
  std::vector<char> is_g(nb, mode == SolveMode::kAnalyticCentre ? 1 : 0);
  for (int b : o.logdet_blocks) is_g[b] = 1;
  int n_f = 0;
  for (int b = 0; b < nb; ++b) {
    if (!is_g[b]) n_f += L.blocks[b].size;
  }
  // Linear term of the scaled objective: c^T x = s0 (d.*c)^T xbar = s0 sc cbar^T xbar.
  const Eigen::VectorXd lin = mode == SolveMode::kAnalyticCentre ? Eigen::VectorXd::Zero(L.m)
                                                                  : Eigen::VectorXd(L.s0 * L.sc * L.c);
  double tau = 1.0;
  std::vector<double> w(nb, 1.0);
  CentreOutcome centre{SolverStatus::kOptimal, ""};
  double obj = 0.0;
  // The objective in the original scaling: log det Z_b = log det Zbar_b + n_b log s0.
  auto objective = [&]() {
    double v = lin.dot(e.x);
    for (int b = 0; b < nb; ++b) {
      if (is_g[b]) v -= e.BlockLogDet(b) + L.blocks[b].size * std::log(L.s0);
    }
    return v;
  };
  for (;;) {
    for (int b = 0; b < nb; ++b) w[b] = is_g[b] ? tau : 1.0;
    const int remaining = std::max(1, o.max_iterations - s.iterations);
    centre = e.Centre(tau * lin, w, remaining, &s.iterations);
    if (!centre.centred()) break;
    obj = objective();
    if (n_f == 0 || double(n_f) / tau <= o.gap_tolerance * std::max(1.0, std::abs(obj))) break;
    if (s.iterations >= o.max_iterations) {
      centre = {SolverStatus::kIterationLimit, "iteration limit reached"};
      break;
    }
    tau *= 20.0;
  }
  e.SetSlackFromX();
  res.x = L.s0 * L.d.cwiseProduct(e.x);
  res.slack = EvaluateBlocks(problem, res.x, 1.0);
  // Central-path duals: W_b = Z_b^-1 on log-det blocks, Z_b^-1 / tau on the others.
  res.dual.resize(nb);
  for (int b = 0; b < nb; ++b) {
    const Eigen::MatrixXd& z = res.slack[b];
    const double wb = is_g[b] ? 1.0 : 1.0 / tau;
    if (L.blocks[b].diagonal) {
      res.dual[b] = wb * z.cwiseInverse();
    } else {
      res.dual[b] = wb * z.llt().solve(Eigen::MatrixXd::Identity(z.rows(), z.cols()));
    }
  }
  s.primal_objective = problem.c.dot(res.x);
  s.objective = objective();
  s.gap = mode == SolveMode::kAnalyticCentre ? 0.0 : double(n_f) / tau;
  s.dual_objective = s.objective - s.gap;
  s.relative_gap = s.gap / std::max(1.0, std::abs(s.objective));
  s.primal_residual = 0.0;
  s.dual_residual = 0.0;
  if (centre.centred()) {
    s.status = SolverStatus::kOptimal;
    s.message = mode == SolveMode::kAnalyticCentre ? "analytic centre found (Newton decrement below tolerance)"
                                                   : "MAXDET optimum: barrier gap n_F / tau within tolerance";
  } else {
    s.status = centre.status;
    s.message = centre.message;
  }
  s.total_s = SecondsSince(t_start);
  return res;
}

}  // namespace fzlmi::lmi::internal
