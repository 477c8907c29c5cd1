#include "fzlmi/lmi/verified_solve.hpp"

#include <chrono>
#include <cstdio>
#include <limits>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "core/json_eigen.hpp"

namespace fzlmi::lmi {

namespace {

using json = nlohmann::json;
using fzlmi::internal::Number;
using Clock = std::chrono::steady_clock;

std::string Fmt(double v, int digits = 10) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

/// Per-block bounds in the JSON report: the first `limit` blocks (a report stays readable and
/// bounded for problems of 10^5 blocks; the binding block is reported on its own).
json BlocksJson(const std::vector<BlockVerification>& blocks, size_t limit) {
  json arr = json::array();
  for (size_t k = 0; k < blocks.size() && k < limit; ++k) {
    const auto& b = blocks[k];
    arr.push_back({{"block", b.block + 1}, {"lambda_min_lower_bound", b.has_bound ? Number(b.bound) : json(nullptr)},
                   {"proved_pd", b.proved_pd}});
  }
  return arr;
}

constexpr size_t kReportedBlocks = 50;

}  // namespace

const char* ToString(VerifiedStatement s) {
  switch (s) {
    case VerifiedStatement::kPrimalPoint: return "primal_point";
    case VerifiedStatement::kFarkasCertificate: return "farkas_certificate";
    case VerifiedStatement::kPrimalRay: return "primal_ray";
    case VerifiedStatement::kNone: return "none";
  }
  return "?";
}

bool IsMarginObjective(const SdpProblem& problem) {
  int minus_one = 0;
  for (int i = 0; i < problem.num_vars; ++i) {
    if (problem.c(i) == -1.0) ++minus_one;
    else if (problem.c(i) != 0.0) return false;
  }
  return minus_one == 1;
}

bool VerifiedSolve::Certified() const {
  switch (statement) {
    case VerifiedStatement::kPrimalPoint: return primal && primal->feasible;
    case VerifiedStatement::kFarkasCertificate: return dual && dual->certified;
    case VerifiedStatement::kPrimalRay: return ray && ray->certified;
    case VerifiedStatement::kNone: return false;
  }
  return false;
}

std::string VerifiedSolve::VerificationReport() const {
  switch (statement) {
    case VerifiedStatement::kFarkasCertificate: return dual->BriefReport();
    case VerifiedStatement::kPrimalRay: return ray->BriefReport();
    case VerifiedStatement::kNone: return "nothing to verify";
    case VerifiedStatement::kPrimalPoint: break;
  }
  std::string line = primal->BriefReport();
  if (primal->feasible) line += " (rigorous upper bound on the optimal value)";
  if (dual) {
    line += "; dual: Y >= 0 " + std::string(dual->y_psd ? "verified" : "NOT verified") +
            ", max |F_i . Y - c_i| <= " + Fmt(dual->residual_upper, 3) + ", F_0 . Y >= " + Fmt(dual->f0_dot_y_lower, 10);
  }
  return line;
}

std::string VerifiedSolve::FullReport(const std::string& file, int num_vars, int num_blocks) const {
  const BarrierSolverSummary& s = result.summary;
  std::ostringstream o;
  o << "file: " << file << " (" << num_vars << " variables, " << num_blocks << " blocks)\n";
  o << "status: " << ToString(s.status) << (s.message.empty() ? "" : " (" + s.message + ")") << "\n";
  o << "objective: " << Fmt(s.primal_objective, 12) << "  (c^T x)\n";
  if (mode == SolveMode::kMaximiseMargin) o << "margin: " << Fmt(s.margin, 12) << "\n";
  o << "primal_objective: " << Fmt(s.primal_objective, 12) << "\n";
  o << "dual_objective: " << Fmt(s.dual_objective, 12) << "\n";
  o << "gap: " << Fmt(s.gap, 4) << "  (relative " << Fmt(s.relative_gap, 4) << ")\n";
  o << "residuals: primal " << Fmt(s.primal_residual, 4) << ", dual " << Fmt(s.dual_residual, 4) << "\n";
  o << "iterations: " << s.iterations << "\n";
  if (s.block_generation_rounds > 0) {
    o << "block_generation: " << s.block_generation_rounds << " rounds, " << s.active_blocks << " of " << num_blocks
      << " blocks in the last problem solved" << (s.block_generation_fallback ? " (fell back to the whole problem)" : "")
      << "\n";
  }
  o << "solve_s: " << Fmt(solve_seconds, 4) << "\n";
  o << "verification: " << VerificationReport() << "\n";
  return o.str();
}

std::string VerifiedSolve::ToJson(const std::string& file, int num_vars, int num_blocks, double read_seconds,
                                  int exit_status) const {
  json ver;
  switch (statement) {
    case VerifiedStatement::kFarkasCertificate: {
      const DualVerification& dv = *dual;
      ver = {{"kind", ToString(statement)},
             {"certified", dv.certified},
             {"y_psd", dv.y_psd},
             {"f0_dot_y_lower_bound", Number(dv.f0_dot_y_lower)},
             {"max_abs_fi_dot_y_upper_bound", Number(dv.residual_upper)},
             {"worst_var", dv.worst_var},
             {"infeasible_radius_l1", Number(dv.radius)},
             {"min_radius_asked", min_infeasibility_radius},
             {"message", dv.message},
             {"blocks", BlocksJson(dv.blocks, kReportedBlocks)}};
      break;
    }
    case VerifiedStatement::kPrimalRay: {
      const RayVerification& rv = *ray;
      ver = {{"kind", ToString(statement)},
             {"certified", rv.certified},
             {"ray_lambda_min_lower_bound", Number(rv.min_bound)},
             {"ray_cost_upper_bound", Number(rv.cost_upper)},
             {"message", rv.message}};
      break;
    }
    case VerifiedStatement::kPrimalPoint: {
      const PrimalVerification& pv = *primal;
      ver = {{"kind", ToString(statement)},
             {"certified", pv.feasible},
             {"strictly_feasible", pv.strictly_feasible},
             {"feasible", pv.feasible},
             {"lambda_min_lower_bound", Number(pv.min_bound)},
             {"binding_block", pv.binding_block + 1},
             {"objective_lower_bound", Number(pv.objective_lower)},
             {"objective_upper_bound", Number(pv.objective_upper)},
             {"blocks", BlocksJson(pv.blocks, kReportedBlocks)}};
      if (dual) {
        const DualVerification& dv = *dual;
        double lam = std::numeric_limits<double>::infinity();
        for (const auto& b : dv.blocks) lam = std::min(lam, b.has_bound ? b.bound : -lam);
        ver["dual"] = {{"y_psd", dv.y_psd},
                       {"y_lambda_min_lower_bound", Number(dv.blocks.empty() ? 0.0 : lam)},
                       {"f0_dot_y_lower_bound", Number(dv.f0_dot_y_lower)},
                       {"f0_dot_y_upper_bound", Number(dv.f0_dot_y_upper)},
                       {"max_abs_fi_dot_y_minus_c_upper_bound", Number(dv.residual_upper)}};
      }
      break;
    }
    case VerifiedStatement::kNone: ver = {{"kind", ToString(statement)}, {"certified", false}}; break;
  }
  const BarrierSolverSummary& s = result.summary;
  json j = {{"file", file},
            {"status", ToString(s.status)},
            {"message", s.message},
            {"mode", ToString(mode)},
            {"objective", Number(s.primal_objective)},
            {"primal_objective", Number(s.primal_objective)},
            {"dual_objective", Number(s.dual_objective)},
            {"gap", Number(s.gap)},
            {"relative_gap", Number(s.relative_gap)},
            {"residuals", {{"primal", Number(s.primal_residual)}, {"dual", Number(s.dual_residual)}}},
            {"iterations", s.iterations},
            {"solve_s", solve_seconds},
            {"read_s", read_seconds},
            {"verify_s", verify_seconds},
            {"num_vars", num_vars},
            {"num_blocks", num_blocks},
            {"sparse_schur", s.sparse_schur},
            {"sparse_coefficient_blocks", s.sparse_coefficient_blocks},
            {"block_generation_rounds", s.block_generation_rounds},
            {"active_blocks", s.active_blocks},
            {"block_generation_fallback", s.block_generation_fallback},
            {"verification", ver},
            {"exit_status", exit_status}};
  if (mode == SolveMode::kMaximiseMargin) j["margin"] = Number(s.margin);
  j["x"] = fzlmi::internal::Vector(result.x);
  return j.dump(2) + "\n";
}

VerifiedSolve SolveAndVerify(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& options,
                             const VerificationOptions& verification) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("solver options: " + why);
  if (!verification.IsValid(&why)) throw InputError("verification options: " + why);
  if (mode == SolveMode::kMaximiseMargin && !IsMarginObjective(problem))
    throw InputError("margin mode needs c = -e_t (one entry -1, the others 0)");
  VerifiedSolve v;
  v.mode = mode;
  v.min_infeasibility_radius = verification.min_infeasibility_radius;
  const auto t0 = Clock::now();
  v.result = BarrierSolver(options).Solve(problem, mode);
  const auto t1 = Clock::now();
  const BarrierSolverSummary& s = v.result.summary;
  if (s.status == SolverStatus::kInfeasible) {
    v.statement = VerifiedStatement::kFarkasCertificate;
    v.dual = VerifyInfeasibility(problem, v.result.dual, verification);
  } else if (s.status == SolverStatus::kUnbounded) {
    v.statement = VerifiedStatement::kPrimalRay;
    v.ray = VerifyDualInfeasibility(problem, v.result.x, verification);
  } else if (v.result.x.size() == problem.num_vars) {
    v.statement = VerifiedStatement::kPrimalPoint;
    v.primal = VerifyPrimal(problem, v.result.x, verification);
    if (v.result.dual.size() == problem.blocks.size()) v.dual = VerifyDual(problem, v.result.dual, verification);
  }
  v.solve_seconds = std::chrono::duration<double>(t1 - t0).count();
  v.verify_seconds = std::chrono::duration<double>(Clock::now() - t1).count();
  return v;
}

}  // namespace fzlmi::lmi
