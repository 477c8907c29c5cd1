#include "solver_result.hpp"

#include <limits>
#include <string>

namespace fzlmi::lmi::internal {

std::vector<Eigen::MatrixXd> UnpackBlocks(const SdpLayout& L, const std::vector<double>& v, double factor) {
  std::vector<Eigen::MatrixXd> out(L.blocks.size());
  for (std::size_t b = 0; b < L.blocks.size(); ++b) {
    const auto& blk = L.blocks[b];
    if (blk.diagonal) {
      out[b] = factor * Eigen::Map<const Eigen::MatrixXd>(&v[blk.mat], blk.size, 1);
    } else {
      out[b] = factor * Eigen::Map<const Eigen::MatrixXd>(&v[blk.mat], blk.size, blk.size);
    }
  }
  return out;
}

std::vector<Eigen::MatrixXd> EvaluateBlocks(const SdpProblem& p, const Eigen::VectorXd& x, double f0_factor) {
  std::vector<Eigen::MatrixXd> out(p.blocks.size());
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    const SdpBlock& blk = p.blocks[b];
    if (blk.diagonal) {
      // The diagonal only (an LP block of tens of thousands of rows has no room for its square).
      Eigen::VectorXd d = Eigen::VectorXd::Zero(blk.size);
      for (const BlockCoefficient& k : blk.coefficients) {
        const double w = k.var == 0 ? -f0_factor : x[k.var - 1];
        if (w == 0.0) continue;
        if (k.IsDense()) {
          d += w * k.dense.diagonal();
        } else {
          for (const SymEntry& e : k.entries) d(e.row) += w * e.value;
        }
      }
      out[b] = d;
      continue;
    }
    Eigen::MatrixXd m = Eigen::MatrixXd::Zero(blk.size, blk.size);
    for (const BlockCoefficient& k : blk.coefficients) {
      const double w = k.var == 0 ? -f0_factor : x[k.var - 1];
      if (w == 0.0) continue;
      if (k.IsDense()) {
        m += w * k.dense;
      } else {
        for (const SymEntry& e : k.entries) {
          m(e.row, e.col) += w * e.value;
          if (e.row != e.col) m(e.col, e.row) += w * e.value;
        }
      }
    }
    out[b] = m;
  }
  return out;
}

void FillCommon(const SdpLayout& L, const PdEngine& e, BarrierSolverSummary* s) {
  s->num_vars = L.m;
  s->num_blocks = static_cast<int>(L.blocks.size());
  s->sparse_schur = e.sparse();
  s->sparse_coefficient_blocks = 0;
  for (const auto& b : L.blocks) s->sparse_coefficient_blocks += b.sparse;
  s->num_threads = e.threads();
}

bool UnusedVariableRay(const SdpProblem& problem, const SdpLayout& L, SolveClock::time_point t_start,
                       BarrierSolverResult* res) {
  for (int i : L.unused_vars) {
    if (problem.c[i] == 0.0) continue;
    BarrierSolverSummary& s = res->summary;
    res->x = Eigen::VectorXd::Zero(problem.num_vars);
    res->x[i] = -1.0 / problem.c[i];
    res->slack = EvaluateBlocks(problem, res->x, 0.0);
    res->dual = UnpackBlocks(L, std::vector<double>(L.total_mat, 0.0), 1.0);
    s.status = SolverStatus::kUnbounded;
    s.message = "variable " + std::to_string(i + 1) + " has a cost but appears on no block";
    s.num_vars = L.m;
    s.num_blocks = int(L.blocks.size());
    s.primal_objective = -std::numeric_limits<double>::infinity();
    s.objective = s.primal_objective;
    s.total_s = SecondsSince(t_start);
    return true;
  }
  return false;
}

}  // namespace fzlmi::lmi::internal
