#include "fzlmi/lmi/barrier_solver.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "block_generation.hpp"
#include "pd_engine.hpp"
#include "sdp_layout.hpp"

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

// Per-block matrices of the original problem from the layout's scaled storage.
std::vector<Eigen::MatrixXd> Unpack(const internal::SdpLayout& L, const std::vector<double>& v, double factor) {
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

// sum_i x_i F_i - offset * F_0 on the original data, per block.
std::vector<Eigen::MatrixXd> Evaluate(const SdpProblem& p, const Eigen::VectorXd& x, double f0_factor) {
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

void FillCommon(const internal::SdpLayout& L, const internal::PdEngine& e, BarrierSolverSummary* s) {
  s->num_vars = L.m;
  s->num_blocks = static_cast<int>(L.blocks.size());
  s->sparse_schur = e.sparse();
  s->sparse_coefficient_blocks = 0;
  for (const auto& b : L.blocks) s->sparse_coefficient_blocks += b.sparse;
  s->num_threads = e.threads();
}

// A variable on no block with a cost is a ray by itself: fills *res (kUnbounded) and
// returns true when there is one.
bool UnusedVariableRay(const SdpProblem& problem, const internal::SdpLayout& L, Clock::time_point t_start,
                       BarrierSolverResult* res) {
  for (int i : L.unused_vars) {
    if (problem.c[i] == 0.0) continue;
    BarrierSolverSummary& s = res->summary;
    res->x = Eigen::VectorXd::Zero(problem.num_vars);
    res->x[i] = -1.0 / problem.c[i];
    res->slack = Evaluate(problem, res->x, 0.0);
    res->dual = Unpack(L, std::vector<double>(L.total_mat, 0.0), 1.0);
    s.status = SolverStatus::kUnbounded;
    s.message = "variable " + std::to_string(i + 1) + " has a cost but appears on no block";
    s.num_vars = L.m;
    s.num_blocks = int(L.blocks.size());
    s.primal_objective = -std::numeric_limits<double>::infinity();
    s.objective = s.primal_objective;
    s.total_s = Since(t_start);
    return true;
  }
  return false;
}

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
  res.slack = Unpack(L, e.Z, L.s0);
  res.dual = Unpack(L, e.Y, L.sc);
  if (out.status == SolverStatus::kInfeasible) {
    // Y normalised to <F_0, Y> = 1.
    res.dual = Unpack(L, e.Y, 1.0 / (L.s0 * out.dobj));
  } else if (out.status == SolverStatus::kUnbounded) {
    res.x = L.d.cwiseProduct(e.ray) / L.sc;
    res.slack = Evaluate(problem, res.x, 0.0);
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
  BarrierSolverResult res;
  Summary& s = res.summary;
  s.mode = mode;
  s.margin = std::numeric_limits<double>::quiet_NaN();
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
  if (mode == SolveMode::kMinimiseObjective || mode == SolveMode::kMaximiseMargin) {
    if (!internal::SolveByBlockGeneration(problem, mode, o, margin_var, &res)) {
      res = internal::SolveWhole(problem, mode, o, margin_var);
      res.active_block_indices.resize(problem.blocks.size());
      for (std::size_t b = 0; b < problem.blocks.size(); ++b) res.active_block_indices[b] = int(b);
    }
    res.summary.total_s = Since(t_start);
    return res;
  }
  auto t0 = Clock::now();
  const internal::SdpLayout L = internal::BuildLayout(problem, true, nullptr, o.coefficient_storage);
  s.setup_s = Since(t0);

  // A variable on no block with a cost is a ray by itself.
  if (mode == SolveMode::kMinimiseObjective || mode == SolveMode::kMaximiseMargin || mode == SolveMode::kMaxDet) {
    if (UnusedVariableRay(problem, L, t_start, &res)) return res;
  }

  // ---- analytic centre and MAXDET: phase I, then a barrier method ----
  // Phase I: minimise s s.t. F(x) + s I >= 0, s >= -1.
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
  {
    SdpBlock lb;
    lb.size = 1;
    lb.diagonal = true;
    lb.label = "phase I bound s >= -1";
    lb.coefficients.push_back({0, Eigen::MatrixXd(), {{0, 0, -1.0}}});
    lb.coefficients.push_back({aug.num_vars, Eigen::MatrixXd(), {{0, 0, 1.0}}});
    aug.blocks.push_back(std::move(lb));
  }
  Options o1 = o;
  o1.gap_tolerance = 1e-6;
  o1.feasibility_tolerance = 1e-8;
  const internal::SdpLayout L1 = internal::BuildLayout(aug, true, nullptr, o.coefficient_storage);
  internal::PdEngine e1(L1, o1);
  const internal::PdOutcome out1 = e1.RunPrimalDual();
  s.iterations = out1.iterations;
  s.schur_s = out1.schur_s;
  s.factor_s = out1.factor_s;
  s.line_search_s = out1.line_s;
  const Eigen::VectorXd x1 = L1.s0 * L1.d.cwiseProduct(e1.x);
  const double s_star = x1[problem.num_vars];
  internal::PdEngine e(L, o);
  FillCommon(L, e, &s);
  e.x = x1.head(problem.num_vars).cwiseQuotient(L.d) / L.s0;
  if (!e.SetSlackFromX()) {
    s.status = (out1.status == SolverStatus::kOptimal && s_star > 0.0) ? SolverStatus::kInfeasible
                                                                          : SolverStatus::kNumericalFailure;
    s.message = s.status == SolverStatus::kInfeasible
                    ? "no strictly feasible point: phase I ended with s* = " + std::to_string(s_star)
                    : std::string("phase I found no strictly feasible point: ") + out1.message;
    if (s.status == SolverStatus::kInfeasible && std::abs(s_star) <= o.margin_tolerance) {
      s.status = SolverStatus::kMarginal;
      s.message = "the feasible set has no interior (phase I s* ~ 0)";
    }
    res.x = e.x;
    res.slack = Evaluate(problem, x1.head(problem.num_vars), 1.0);
    res.dual = Unpack(L1, e1.Y, L1.sc);
    res.dual.pop_back();
    s.total_s = Since(t_start);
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
  internal::CentreOutcome centre{SolverStatus::kOptimal, ""};
  double obj = 0.0;
  auto objective = [&]() {
    double v = lin.dot(e.x);
    for (int b = 0; b < nb; ++b) {
      if (is_g[b]) v -= e.BlockLogDet(b) + L.blocks[b].size * std::log(L.s0);
    }
    return v;
  };
  for (int outer = 0;; ++outer) {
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
  res.slack = Evaluate(problem, res.x, 1.0);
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
  obj = objective();
  s.objective = mode == SolveMode::kAnalyticCentre ? obj : obj;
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
  s.total_s = Since(t_start);
  return res;
}

}  // namespace fzlmi::lmi
