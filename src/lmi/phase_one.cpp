#include "phase_one.hpp"

#include <cmath>
#include <utility>

#include "sdp_layout.hpp"
#include "solver_result.hpp"

namespace fzlmi::lmi::internal {

namespace {

// min s s.t. F(x) + s I >= 0, s >= -1: s is the last variable, every block gets s I, and a
// 1x1 diagonal block s + 1 >= 0 is appended.
SdpProblem PhaseOneProblem(const SdpProblem& problem) {
  SdpProblem aug = problem;
  aug.num_vars = problem.num_vars + 1;
  aug.c = Eigen::VectorXd::Zero(aug.num_vars);
  aug.c[problem.num_vars] = 1.0;
  for (SdpBlock& b : aug.blocks) {
    BlockCoefficient k;
    k.var = aug.num_vars;
    for (int i = 0; i < b.size; ++i) k.entries.push_back({i, i, 1.0});
    b.coefficients.push_back(std::move(k));
  }
  SdpBlock lb;
  lb.size = 1;
  lb.diagonal = true;
  lb.label = "phase I bound s >= -1";
  lb.coefficients.push_back({0, Eigen::MatrixXd(), {{0, 0, -1.0}}});
  lb.coefficients.push_back({aug.num_vars, Eigen::MatrixXd(), {{0, 0, 1.0}}});
  aug.blocks.push_back(std::move(lb));
  return aug;
}

}  // namespace

PhaseOneResult PhaseOne(const SdpProblem& problem, const BarrierSolverOptions& options, PdEngine* engine) {
  PhaseOneResult r;
  const SdpProblem aug = PhaseOneProblem(problem);
  BarrierSolverOptions o1 = options;
  o1.gap_tolerance = 1e-6;
  o1.feasibility_tolerance = 1e-8;
  const SdpLayout L1 = BuildLayout(aug, true, nullptr, options.coefficient_storage);
  PdEngine e1(L1, o1);
  r.outcome = e1.RunPrimalDual();
  const Eigen::VectorXd x1 = L1.s0 * L1.d.cwiseProduct(e1.x);
  r.x = x1.head(problem.num_vars);
  r.s_star = x1[problem.num_vars];
  const SdpLayout& L = engine->L;
  engine->x = r.x.cwiseQuotient(L.d) / L.s0;
  if (engine->SetSlackFromX()) {
    r.status = SolverStatus::kOptimal;
    return r;
  }
  const bool empty = r.outcome.status == SolverStatus::kOptimal && r.s_star > 0.0;
  if (empty && std::abs(r.s_star) <= options.margin_tolerance) {
    r.status = SolverStatus::kMarginal;
    r.message = "the feasible set has no interior (phase I s* ~ 0)";
  } else if (empty) {
    r.status = SolverStatus::kInfeasible;
    r.message = "no strictly feasible point: phase I ended with s* = " + std::to_string(r.s_star);
  } else {
    r.status = SolverStatus::kNumericalFailure;
    r.message = "phase I found no strictly feasible point: " + r.outcome.message;
  }
  r.dual = UnpackBlocks(L1, e1.Y, L1.sc);
  r.dual.pop_back();
  return r;
}

}  // namespace fzlmi::lmi::internal
