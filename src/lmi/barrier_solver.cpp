#include "fzlmi/lmi/barrier_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "block_generation.hpp"
#include "maxdet.hpp"
#include "pd_engine.hpp"
#include "sdp_layout.hpp"
#include "solver_result.hpp"

namespace fzlmi::lmi {

const char* ToString(SolverStatus s) {
  switch (s) {
    case SolverStatus::kOptimal: return "optimal";
    case SolverStatus::kMarginal: return "marginal";
    case SolverStatus::kInfeasible: return "infeasible";
    case SolverStatus::kUnbounded: return "unbounded";
    case SolverStatus::kIterationLimit: return "iteration_limit";
    case SolverStatus::kNumericalFailure: return "numerical_failure";
    case SolverStatus::kOptimalInaccurate: return "optimal_inaccurate";
  }
  return "?";
}

const char* ToString(CoefficientStorage s) {
  switch (s) {
    case CoefficientStorage::kAuto: return "auto";
    case CoefficientStorage::kDense: return "dense";
    case CoefficientStorage::kSparse: return "sparse";
  }
  return "?";
}

const char* ToString(SolveMode m) {
  switch (m) {
    case SolveMode::kMinimiseObjective: return "minimise";
    case SolveMode::kMaximiseMargin: return "maximise_margin";
    case SolveMode::kAnalyticCentre: return "analytic_centre";
    case SolveMode::kMaxDet: return "maxdet";
  }
  return "?";
}

bool BarrierSolverOptions::IsValid(std::string* error) const {
  auto fail = [&](const std::string& m) {
    if (error) *error = m;
    return false;
  };
  if (max_iterations < 0) return fail("max_iterations must be >= 0");
  auto pos = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!pos(gap_tolerance) || gap_tolerance >= 1.0) return fail("gap_tolerance must be in (0, 1)");
  if (!pos(feasibility_tolerance) || feasibility_tolerance >= 1.0) return fail("feasibility_tolerance must be in (0, 1)");
  if (!pos(inaccurate_gap_tolerance) || inaccurate_gap_tolerance >= 1.0)
    return fail("inaccurate_gap_tolerance must be in (0, 1)");
  if (!pos(inaccurate_feasibility_tolerance) || inaccurate_feasibility_tolerance >= 1.0)
    return fail("inaccurate_feasibility_tolerance must be in (0, 1)");
  if (!std::isfinite(margin_tolerance) || margin_tolerance < 0.0) return fail("margin_tolerance must be >= 0");
  if (!pos(infeasibility_tolerance) || infeasibility_tolerance >= 1.0) {
    return fail("infeasibility_tolerance must be in (0, 1)");
  }
  if (!(step_fraction > 0.0 && step_fraction < 1.0)) return fail("step_fraction must be in (0, 1)");
  if (num_threads < 0 || num_threads > 256) return fail("num_threads must be in [0, 256]");
  if (sparse_min_vars < 0) return fail("sparse_min_vars must be >= 0");
  if (direction_refinement_steps < 0 || direction_refinement_steps > 10) return fail("direction_refinement_steps must be in [0, 10]");
  if (!(sparse_max_density >= 0.0 && sparse_max_density <= 1.0)) return fail("sparse_max_density must be in [0, 1]");
  if (block_generation_min_blocks < 1) return fail("block_generation_min_blocks must be >= 1");
  if (block_generation_keep_group < 0) return fail("block_generation_keep_group must be >= 0");
  if (block_generation_initial < 1) return fail("block_generation_initial must be >= 1");
  if (block_generation_add < 1) return fail("block_generation_add must be >= 1");
  if (block_generation_max_rounds < 1) return fail("block_generation_max_rounds must be >= 1");
  if (!(block_generation_max_fraction > 0.0 && block_generation_max_fraction <= 1.0)) {
    return fail("block_generation_max_fraction must be in (0, 1]");
  }
  if (!std::isfinite(block_generation_tolerance) || block_generation_tolerance < 0.0 ||
      block_generation_tolerance >= 1.0) {
    return fail("block_generation_tolerance must be in [0, 1)");
  }
  return true;
}

void ValidateSdpProblem(const SdpProblem& p) {
  if (p.num_vars < 0) throw InputError("SdpProblem: num_vars < 0");
  if (p.c.size() != p.num_vars) {
    throw InputError("SdpProblem: c has " + std::to_string(p.c.size()) + " entries, num_vars is " +
                     std::to_string(p.num_vars));
  }
  if (!p.c.allFinite()) throw InputError("SdpProblem: c has a NaN or infinite entry");
  if (p.blocks.empty()) throw InputError("SdpProblem: no blocks");
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    const SdpBlock& blk = p.blocks[b];
    const std::string where = "SdpProblem block " + std::to_string(b + 1) + (blk.label.empty() ? "" : " ('" + blk.label + "')");
    if (blk.size <= 0) throw InputError(where + ": size " + std::to_string(blk.size));
    int prev = -1;
    for (const BlockCoefficient& k : blk.coefficients) {
      if (k.var < 0 || k.var > p.num_vars) throw InputError(where + ": variable " + std::to_string(k.var) + " out of range");
      if (k.var <= prev) throw InputError(where + ": coefficients not sorted by var or var repeated");
      prev = k.var;
      if (k.IsDense()) {
        if (k.dense.rows() != blk.size || k.dense.cols() != blk.size) {
          throw InputError(where + ": dense coefficient of var " + std::to_string(k.var) + " is not " +
                           std::to_string(blk.size) + "x" + std::to_string(blk.size));
        }
        if (!k.dense.allFinite()) throw InputError(where + ": NaN or infinite coefficient");
        const double sc = k.dense.cwiseAbs().maxCoeff();
        if ((k.dense - k.dense.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(sc, 1e-300)) {
          throw InputError(where + ": coefficient of var " + std::to_string(k.var) + " is not symmetric");
        }
        if (blk.diagonal && !k.dense.isDiagonal(0.0)) {
          throw InputError(where + ": diagonal block has an off-diagonal entry");
        }
      } else {
        for (const SymEntry& e : k.entries) {
          if (e.row < 0 || e.col < e.row || e.col >= blk.size) {
            throw InputError(where + ": entry (" + std::to_string(e.row + 1) + "," + std::to_string(e.col + 1) +
                             ") outside the upper triangle");
          }
          if (!std::isfinite(e.value)) throw InputError(where + ": NaN or infinite entry");
          if (blk.diagonal && e.row != e.col) throw InputError(where + ": diagonal block has an off-diagonal entry");
        }
      }
    }
  }
}

std::string BarrierSolverSummary::BriefReport() const {
  std::ostringstream os;
  os.precision(10);
  os << "BarrierSolver " << ToString(mode) << ": " << ToString(status);
  if (mode == SolveMode::kMaximiseMargin) os << ", t* = " << margin;
  os << ", objective = " << objective << ", gap = " << gap << ", " << iterations << " iterations, " << total_s
     << " s";
  if (block_generation_rounds > 0) {
    os << ", block generation: " << active_blocks << " of " << num_blocks << " blocks, " << block_generation_rounds
       << " rounds" << (block_generation_fallback ? ", then the whole problem" : "");
  }
  return os.str();
}

std::string BarrierSolverSummary::FullReport() const {
  std::ostringstream os;
  os.precision(12);
  os << "BarrierSolver report\n"
     << "  mode               " << ToString(mode) << "\n"
     << "  status             " << ToString(status) << "\n"
     << "  message            " << message << "\n"
     << "  variables          " << num_vars << "\n"
     << "  blocks             " << num_blocks << "\n"
     << "  Schur system       " << (sparse_schur ? "sparse (CHOLMOD)" : "dense (Eigen LLT)") << "\n"
     << "  coefficients       " << (sparse_coefficient_blocks == 0 ? std::string("dense in every block")
                                                                  : std::to_string(sparse_coefficient_blocks) +
                                                                        " block(s) sparse, the rest dense")
     << "\n"
     << "  threads            " << num_threads << "\n"
     << "  block generation   "
     << (block_generation_rounds == 0 ? std::string("not used")
                                       : std::to_string(block_generation_rounds) + " rounds, " +
                                             std::to_string(active_blocks) + " of " + std::to_string(num_blocks) +
                                             " blocks in the last problem solved" +
                                             (block_generation_fallback ? " (fell back to the whole problem)" : ""))
     << "\n";
  if (mode == SolveMode::kMaximiseMargin) os << "  margin t*          " << margin << "\n";
  os << "  objective          " << objective << "\n"
     << "  primal objective   " << primal_objective << "\n"
     << "  dual objective     " << dual_objective << "\n"
     << "  gap                " << gap << "\n"
     << "  relative gap       " << relative_gap << "\n"
     << "  primal residual    " << primal_residual << "\n"
     << "  dual residual      " << dual_residual << "\n"
     << "  iterations         " << iterations << "\n"
     << "  Schur QR factors   " << schur_qr_iterations << "\n"
     << "  time setup     [s] " << setup_s << "\n"
     << "  time Schur     [s] " << schur_s << "\n"
     << "  time factorise [s] " << factor_s << "\n"
     << "  time steps     [s] " << line_search_s << "\n"
     << "  time checks    [s] " << check_s << "\n"
     << "  time total     [s] " << total_s << "\n";
  return os.str();
}

BarrierSolver::BarrierSolver(Options options) : options_(std::move(options)) {
  std::string err;
  if (!options_.IsValid(&err)) throw InputError("BarrierSolver options: " + err);
}

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

}  // namespace

namespace internal {

BarrierSolverResult SolveWhole(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& o, int margin_var,
                               const LayoutScaling* scaling) {
  const auto t_start = Clock::now();
  BarrierSolverResult res;
  BarrierSolverSummary& s = res.summary;
  s.mode = mode;
  s.margin = std::numeric_limits<double>::quiet_NaN();
  s.active_blocks = static_cast<int>(problem.blocks.size());
  auto t0 = Clock::now();
  const internal::SdpLayout L = internal::BuildLayout(problem, true, scaling, o.coefficient_storage);
  s.setup_s = Since(t0);

  // A variable on no block with a cost is a ray by itself.
  if (mode == SolveMode::kMinimiseObjective || mode == SolveMode::kMaximiseMargin || mode == SolveMode::kMaxDet) {
    if (UnusedVariableRay(problem, L, t_start, &res)) return res;
  }

  t0 = Clock::now();
  internal::PdEngine e(L, o);
  s.setup_s += Since(t0);
  const internal::PdOutcome out = e.RunPrimalDual();
  FillCommon(L, e, &s);
  s.status = out.status;
  s.message = out.message;
  s.iterations = out.iterations;
  s.schur_qr_iterations = out.qr_factorisations;
  s.schur_s = out.schur_s;
  s.factor_s = out.factor_s;
  s.line_search_s = out.line_s;
  const double f = L.s0 * L.sc;
  s.primal_objective = f * out.pobj;
  s.dual_objective = f * out.dobj;
  s.gap = s.primal_objective - s.dual_objective;
  s.relative_gap = out.relgap;
  s.primal_residual = out.pres;
  s.dual_residual = out.dres;
  res.x = L.s0 * L.d.cwiseProduct(e.x);
  res.slack = UnpackBlocks(L, e.Z, L.s0);
  res.dual = UnpackBlocks(L, e.Y, L.sc);
  if (out.status == SolverStatus::kInfeasible) {
    // Y normalised to <F_0, Y> = 1.
    res.dual = UnpackBlocks(L, e.Y, 1.0 / (L.s0 * out.dobj));
  } else if (out.status == SolverStatus::kUnbounded) {
    res.x = L.d.cwiseProduct(e.ray) / L.sc;
    res.slack = EvaluateBlocks(problem, res.x, 0.0);
  }
  s.objective = s.primal_objective;
  if (mode == SolveMode::kMaximiseMargin && out.status != SolverStatus::kInfeasible &&
      out.status != SolverStatus::kUnbounded) {
    s.margin = res.x[margin_var];
    const bool near_zero = std::abs(s.primal_objective) <= o.margin_tolerance &&
                           std::abs(s.dual_objective) <= o.margin_tolerance;
    if (out.status == SolverStatus::kOptimal && std::abs(s.margin) <= o.margin_tolerance) {
      s.status = SolverStatus::kMarginal;
      s.message = "margin t* is within margin_tolerance of zero: feasible, not strictly";
    } else if (out.status != SolverStatus::kOptimal && near_zero && out.pres <= 1e-6) {
      s.status = SolverStatus::kMarginal;
      s.message = "margin t* is within margin_tolerance of zero (" + s.message + " at that accuracy)";
    }
  }
  s.total_s = Since(t_start);
  return res;
}

}  // namespace internal

BarrierSolverResult BarrierSolver::Solve(const SdpProblem& problem, SolveMode mode) const {
  const auto t_start = Clock::now();
  ValidateSdpProblem(problem);
  const Options& o = options_;
  int margin_var = -1;
  if (mode == SolveMode::kMaximiseMargin) {
    for (int i = 0; i < problem.num_vars; ++i) {
      if (problem.c[i] == 0.0) continue;
      if (problem.c[i] != -1.0 || margin_var >= 0) {
        throw InputError("BarrierSolver: margin mode needs c = -e_t (one entry -1, the others 0)");
      }
      margin_var = i;
    }
    if (margin_var < 0) throw InputError("BarrierSolver: margin mode needs c = -e_t, c is zero");
  }
  if (mode == SolveMode::kMaxDet) {
    for (int b : o.logdet_blocks) {
      if (b < 0 || b >= int(problem.blocks.size())) {
        throw InputError("BarrierSolver: logdet_blocks has block " + std::to_string(b) + ", the problem has " +
                         std::to_string(problem.blocks.size()));
      }
    }
  }
  for (int b : o.block_generation_seed_blocks) {
    if (b < 0 || b >= int(problem.blocks.size())) {
      throw InputError("BarrierSolver: block_generation_seed_blocks has block " + std::to_string(b) +
                       ", the problem has " + std::to_string(problem.blocks.size()));
    }
  }
  // Dispatch: the primal-dual modes by block generation or on the whole problem, the
  // barrier modes by phase I and the barrier method (maxdet.hpp).
  BarrierSolverResult res;
  if (mode == SolveMode::kMinimiseObjective || mode == SolveMode::kMaximiseMargin) {
    if (!internal::SolveByBlockGeneration(problem, mode, o, margin_var, &res)) {
      res = internal::SolveWhole(problem, mode, o, margin_var);
      res.active_block_indices.resize(problem.blocks.size());
      for (std::size_t b = 0; b < problem.blocks.size(); ++b) res.active_block_indices[b] = int(b);
    }
    res.summary.total_s = Since(t_start);
    return res;
  }
  res = internal::SolveMaxDet(problem, mode, o);
  res.summary.total_s = Since(t_start);
  return res;
}

}  // namespace fzlmi::lmi
