// `fzlmi sdp solve FILE` and `fzlmi sdp export ...`: any SDPA sparse problem solved (and its
// answer verified independently of the solver), and the SPEC benchmark families written as
// SDPA files for peer solvers.
//
// Exit status of `sdp solve`: 0 optimal; 1 infeasible, unbounded or marginal (an answer, but
// "no"); 2 bad input (file, flags); 3 numerical failure or iteration limit (no answer).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "fzlmi/lmi/verification.hpp"

namespace fzlmi::app {
namespace {

using nlohmann::json;

struct SolveArgs {
  std::string file;
  bool json = false;
  bool margin = false;
  int max_iterations = lmi::BarrierSolverOptions().max_iterations;
  double gap_tol = lmi::BarrierSolverOptions().gap_tolerance;
  double feas_tol = lmi::BarrierSolverOptions().feasibility_tolerance;
  double infeas_tol = lmi::BarrierSolverOptions().infeasibility_tolerance;
  double margin_tol = lmi::BarrierSolverOptions().margin_tolerance;
  int threads = 1;
  std::string schur = "auto";
  std::string coefficients = "auto";
  double min_radius = lmi::VerificationOptions().min_infeasibility_radius;
  bool verbose = false;
  bool no_block_generation = false;
};

struct ExportArgs {
  std::string family;
  std::string grid;
  double scale = 1.0;
  double kp = 16.0, kd = 8.0, l1 = 50.0, l2 = 2500.0;
  std::string out;
};

/// JSON cannot hold inf/NaN: those become null.
json Num(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

/// The shortest of %.15g / %.17g that reads back as v (for titles).
std::string Exact(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string Fmt(double v, int digits = 10) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

void CheckFinite(double v, const std::string& flag, double lo, bool lo_open) {
  if (!std::isfinite(v) || (lo_open ? !(v > lo) : !(v >= lo))) {
    throw InputError("flag " + flag + ": " + Fmt(v) + " must be finite and " + (lo_open ? "> " : ">= ") + Fmt(lo));
  }
}

json BlocksJson(const std::vector<lmi::BlockVerification>& blocks, size_t limit) {
  json arr = json::array();
  for (size_t k = 0; k < blocks.size() && k < limit; ++k) {
    const auto& b = blocks[k];
    arr.push_back({{"block", b.block + 1}, {"lambda_min_lower_bound", b.has_bound ? Num(b.bound) : json(nullptr)},
                   {"proved_pd", b.proved_pd}});
  }
  return arr;
}

int RunSolve(const SolveArgs& a) {
  CheckFinite(a.gap_tol, "--gap-tol", 0.0, true);
  CheckFinite(a.feas_tol, "--feas-tol", 0.0, true);
  CheckFinite(a.infeas_tol, "--infeas-tol", 0.0, true);
  CheckFinite(a.margin_tol, "--margin-tol", 0.0, false);
  CheckFinite(a.min_radius, "--min-radius", 0.0, true);
  if (a.max_iterations < 1) throw InputError("flag --max-iterations: " + std::to_string(a.max_iterations) + " must be >= 1");
  if (a.threads < 0) throw InputError("flag --threads: " + std::to_string(a.threads) + " must be >= 0");
  lmi::BarrierSolverOptions opt;
  opt.max_iterations = a.max_iterations;
  opt.gap_tolerance = a.gap_tol;
  opt.feasibility_tolerance = a.feas_tol;
  opt.infeasibility_tolerance = a.infeas_tol;
  opt.margin_tolerance = a.margin_tol;
  opt.num_threads = a.threads;
  opt.verbose = a.verbose;
  opt.block_generation = !a.no_block_generation;
  if (a.schur == "auto") {
    opt.schur = lmi::SchurMethod::kAuto;
  } else if (a.schur == "dense") {
    opt.schur = lmi::SchurMethod::kDense;
  } else if (a.schur == "sparse") {
    opt.schur = lmi::SchurMethod::kSparse;
  } else {
    throw InputError("flag --schur: '" + a.schur + "': expected auto, dense or sparse");
  }
  if (a.coefficients == "auto") {
    opt.coefficient_storage = lmi::CoefficientStorage::kAuto;
  } else if (a.coefficients == "dense") {
    opt.coefficient_storage = lmi::CoefficientStorage::kDense;
  } else if (a.coefficients == "sparse") {
    opt.coefficient_storage = lmi::CoefficientStorage::kSparse;
  } else {
    throw InputError("flag --coefficients: '" + a.coefficients + "': expected auto, dense or sparse");
  }
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("solver options: " + why);
  lmi::VerificationOptions vopt;
  vopt.min_infeasibility_radius = a.min_radius;

  const auto t0 = std::chrono::steady_clock::now();
  const lmi::SdpProblem problem = lmi::ReadSdpaFile(a.file);
  const auto t1 = std::chrono::steady_clock::now();
  lmi::SolveMode mode = lmi::SolveMode::kMinimiseObjective;
  if (a.margin) {
    int nz = 0;
    for (int i = 0; i < problem.num_vars; ++i) nz += problem.c(i) != 0.0 ? 1 : 0;
    bool ok = nz == 1;
    for (int i = 0; i < problem.num_vars && ok; ++i) ok = problem.c(i) == 0.0 || problem.c(i) == -1.0;
    if (!ok) throw InputError(a.file + ": --margin needs c = -e_t (one entry -1, the others 0)");
    mode = lmi::SolveMode::kMaximiseMargin;
  }
  lmi::BarrierSolver solver(opt);
  const lmi::BarrierSolverResult res = solver.Solve(problem, mode);
  const auto t2 = std::chrono::steady_clock::now();
  const lmi::BarrierSolverSummary& s = res.summary;

  // Verification that does not trust the solver.
  json ver;
  std::string ver_line;
  bool certified = false;
  const auto t3 = std::chrono::steady_clock::now();
  if (s.status == lmi::SolverStatus::kInfeasible) {
    lmi::DualVerification dv = lmi::VerifyInfeasibility(problem, res.dual, vopt);
    certified = dv.certified;
    ver = {{"kind", "farkas_certificate"},
           {"certified", dv.certified},
           {"y_psd", dv.y_psd},
           {"f0_dot_y_lower_bound", Num(dv.f0_dot_y_lower)},
           {"max_abs_fi_dot_y_upper_bound", Num(dv.residual_upper)},
           {"worst_var", dv.worst_var},
           {"infeasible_radius_l1", Num(dv.radius)},
           {"min_radius_asked", a.min_radius},
           {"message", dv.message},
           {"blocks", BlocksJson(dv.blocks, 50)}};
    ver_line = dv.BriefReport();
  } else if (s.status == lmi::SolverStatus::kUnbounded) {
    lmi::RayVerification rv = lmi::VerifyDualInfeasibility(problem, res.x, vopt);
    certified = rv.certified;
    ver = {{"kind", "primal_ray"},
           {"certified", rv.certified},
           {"ray_lambda_min_lower_bound", Num(rv.min_bound)},
           {"ray_cost_upper_bound", Num(rv.cost_upper)},
           {"message", rv.message}};
    ver_line = rv.BriefReport();
  } else if (res.x.size() == problem.num_vars) {
    lmi::PrimalVerification pv = lmi::VerifyPrimal(problem, res.x, vopt);
    certified = pv.feasible;
    ver = {{"kind", "primal_point"},
           {"certified", pv.feasible},
           {"strictly_feasible", pv.strictly_feasible},
           {"feasible", pv.feasible},
           {"lambda_min_lower_bound", Num(pv.min_bound)},
           {"binding_block", pv.binding_block + 1},
           {"objective_lower_bound", Num(pv.objective_lower)},
           {"objective_upper_bound", Num(pv.objective_upper)},
           {"blocks", BlocksJson(pv.blocks, 50)}};
    ver_line = pv.BriefReport();
    if (pv.feasible) ver_line += " (rigorous upper bound on the optimal value)";
    if (res.dual.size() == problem.blocks.size()) {
      lmi::DualVerification dv = lmi::VerifyDual(problem, res.dual, vopt);
      double lam = std::numeric_limits<double>::infinity();
      for (const auto& b : dv.blocks) lam = std::min(lam, b.has_bound ? b.bound : -lam);
      ver["dual"] = {{"y_psd", dv.y_psd},
                     {"y_lambda_min_lower_bound", Num(dv.blocks.empty() ? 0.0 : lam)},
                     {"f0_dot_y_lower_bound", Num(dv.f0_dot_y_lower)},
                     {"f0_dot_y_upper_bound", Num(dv.f0_dot_y_upper)},
                     {"max_abs_fi_dot_y_minus_c_upper_bound", Num(dv.residual_upper)}};
      ver_line += "; dual: Y >= 0 " + std::string(dv.y_psd ? "verified" : "NOT verified") +
                  ", max |F_i . Y - c_i| <= " + Fmt(dv.residual_upper, 3) + ", F_0 . Y >= " + Fmt(dv.f0_dot_y_lower, 10);
    }
  } else {
    ver = {{"kind", "none"}, {"certified", false}};
    ver_line = "nothing to verify";
  }
  const double verify_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t3).count();

  int code = kExitNumerical;
  switch (s.status) {
    case lmi::SolverStatus::kOptimal:
      code = kExitOk;
      break;
    case lmi::SolverStatus::kMarginal:
    case lmi::SolverStatus::kInfeasible:
    case lmi::SolverStatus::kUnbounded:
      code = kExitNegative;
      break;
    case lmi::SolverStatus::kIterationLimit:
    case lmi::SolverStatus::kNumericalFailure:
    case lmi::SolverStatus::kOptimalInaccurate:  // not solved to the asked accuracy
      code = kExitNumerical;
      break;
  }
  const double read_s = std::chrono::duration<double>(t1 - t0).count();
  const double solve_s = std::chrono::duration<double>(t2 - t1).count();
  if (a.json) {
    json j = {{"file", a.file},
              {"status", lmi::ToString(s.status)},
              {"message", s.message},
              {"mode", lmi::ToString(mode)},
              {"objective", Num(s.primal_objective)},
              {"primal_objective", Num(s.primal_objective)},
              {"dual_objective", Num(s.dual_objective)},
              {"gap", Num(s.gap)},
              {"relative_gap", Num(s.relative_gap)},
              {"residuals", {{"primal", Num(s.primal_residual)}, {"dual", Num(s.dual_residual)}}},
              {"iterations", s.iterations},
              {"solve_s", solve_s},
              {"read_s", read_s},
              {"verify_s", verify_s},
              {"num_vars", problem.num_vars},
              {"num_blocks", static_cast<int>(problem.blocks.size())},
              {"sparse_schur", s.sparse_schur},
              {"sparse_coefficient_blocks", s.sparse_coefficient_blocks},
              {"block_generation_rounds", s.block_generation_rounds},
              {"active_blocks", s.active_blocks},
              {"block_generation_fallback", s.block_generation_fallback},
              {"verification", ver},
              {"exit_status", code}};
    if (mode == lmi::SolveMode::kMaximiseMargin) j["margin"] = Num(s.margin);
    j["x"] = json::array();
    for (int i = 0; i < res.x.size(); ++i) j["x"].push_back(Num(res.x(i)));
    std::cout << j.dump(2) << "\n";
  } else {
    std::cout << "file: " << a.file << " (" << problem.num_vars << " variables, " << problem.blocks.size()
              << " blocks)\n";
    std::cout << "status: " << lmi::ToString(s.status) << (s.message.empty() ? "" : " (" + s.message + ")") << "\n";
    std::cout << "objective: " << Fmt(s.primal_objective, 12) << "  (c^T x)\n";
    if (mode == lmi::SolveMode::kMaximiseMargin) std::cout << "margin: " << Fmt(s.margin, 12) << "\n";
    std::cout << "primal_objective: " << Fmt(s.primal_objective, 12) << "\n";
    std::cout << "dual_objective: " << Fmt(s.dual_objective, 12) << "\n";
    std::cout << "gap: " << Fmt(s.gap, 4) << "  (relative " << Fmt(s.relative_gap, 4) << ")\n";
    std::cout << "residuals: primal " << Fmt(s.primal_residual, 4) << ", dual " << Fmt(s.dual_residual, 4) << "\n";
    std::cout << "iterations: " << s.iterations << "\n";
    if (s.block_generation_rounds > 0) {
      std::cout << "block_generation: " << s.block_generation_rounds << " rounds, " << s.active_blocks << " of "
                << problem.blocks.size() << " blocks in the last problem solved"
                << (s.block_generation_fallback ? " (fell back to the whole problem)" : "") << "\n";
    }
    std::cout << "solve_s: " << Fmt(solve_s, 4) << "\n";
    std::cout << "verification: " << ver_line << "\n";
  }
  (void)certified;
  return code;
}

int RunExport(const ExportArgs& a) {
  design::Condition cond;
  design::GridSpec grid;
  try {
    cond = design::ParseCondition(a.family);
  } catch (const InputError& e) {
    throw InputError(std::string("flag --family: ") + e.what());
  }
  try {
    grid = design::ParseGridSpec(a.grid);
  } catch (const InputError& e) {
    throw InputError(std::string("flag --grid: ") + e.what());
  }
  CheckFinite(a.scale, "--scale", 0.0, false);
  for (auto [v, name] : {std::pair{a.kp, "--kp"}, {a.kd, "--kd"}, {a.l1, "--l1"}, {a.l2, "--l2"}}) {
    if (!std::isfinite(v)) throw InputError(std::string("flag ") + name + ": must be finite");
  }
  const design::LambdaSet set = design::MakeSpecGrid(grid);
  design::Gains gains = design::Gains::Paper(set.n);
  for (int i = 0; i < set.n; ++i) {
    gains.pd.row(i) << a.kp, a.kd;
    gains.observer.row(i) << a.l1, a.l2;
  }
  std::string why;
  if (!gains.IsValid(&why)) throw InputError("gains: " + why);
  const lmi::SdpProblem p = design::BuildSpecFamily(cond, set, gains, a.scale);
  std::ostringstream title;
  title << "fzlmi sdp export --family " << a.family << " --grid " << grid.text << " --scale " << Exact(a.scale)
        << " --kp " << Exact(a.kp) << " --kd " << Exact(a.kd) << " --l1 " << Exact(a.l1) << " --l2 " << Exact(a.l2)
        << " (SPEC order: upper-triangle entries of P, then P0, then t; c = -e_t)";
  lmi::WriteSdpaFile(p, a.out, title.str());
  std::cerr << "wrote " << a.out << ": " << p.num_vars << " variables, " << p.blocks.size() << " blocks\n";
  return kExitOk;
}

std::function<int()> SetupSdp(CLI::App& parent) {
  CLI::App* sdp = parent.add_subcommand("sdp", "Solve SDPA sparse problems; export the SPEC benchmark families");
  sdp->require_subcommand(1);
  auto sa = std::make_shared<SolveArgs>();
  CLI::App* solve = sdp->add_subcommand("solve", "Solve an SDPA sparse (.dat-s) problem and verify the answer");
  solve->add_option("FILE", sa->file, "SDPA sparse file: minimise c^T x s.t. sum x_i F_i - F_0 >= 0")->required();
  solve->add_flag("--json", sa->json, "Print a JSON object (status, objective, iterations, solve_s, ...)");
  solve->add_flag("--margin", sa->margin, "Margin mode: c must be -e_t; reports t* and 'marginal' when |t*| is tiny");
  solve->add_option("--max-iterations", sa->max_iterations, "Interior-point iteration limit")->check(Integer(1, 1000000))->capture_default_str();
  solve->add_option("--gap-tol", sa->gap_tol, "Relative duality gap asked for")->check(Number(0.0, 1.0, true))->capture_default_str();
  solve->add_option("--feas-tol", sa->feas_tol, "Relative primal/dual residuals asked for")->check(Number(0.0, 1.0, true))->capture_default_str();
  solve->add_option("--infeas-tol", sa->infeas_tol, "Residual of a normalised infeasibility certificate")
      ->check(Number(0.0, 1.0, true))->capture_default_str();
  solve->add_option("--margin-tol", sa->margin_tol, "Margin mode: |t*| within this is marginal")->check(Number(0.0))->capture_default_str();
  solve->add_option("--threads", sa->threads, "Threads for the block loops (0: all cores)")->check(Integer(0, 1024))->capture_default_str();
  solve->add_option("--schur", sa->schur, "Newton system factorisation: auto, dense or sparse")->capture_default_str();
  solve->add_option("--coefficients", sa->coefficients,
                    "Storage of the F_i per block: auto, dense or sparse (entry lists, sparse Schur formulas)")
      ->capture_default_str();
  solve->add_option("--min-radius", sa->min_radius,
                    "A Farkas certificate is reported certified only if it excludes every x with ||x||_1 below this")
      ->check(Number(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  solve->add_flag("--verbose", sa->verbose, "One line per iteration on standard error");
  solve->add_flag("--no-block-generation", sa->no_block_generation,
                  "Solve the whole problem at once, never over a subset of its blocks (block generation)");

  auto ea = std::make_shared<ExportArgs>();
  CLI::App* exp = sdp->add_subcommand("export", "Write a SPEC benchmark family (sf, ob57, obd) as an SDPA sparse file");
  exp->add_option("--family", ea->family, "sf, ob57 or obd")->required();
  exp->add_option("--grid", ea->grid, "paper:ND,NE,NDD or halton:n,N (or S, M, L, XL)")->required();
  exp->add_option("--scale", ea->scale, "Factor s on Lambda_k = s H_k D_k")->check(Number(0.0))->capture_default_str();
  exp->add_option("--kp", ea->kp, "Proportional gain of every joint")->check(Number(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  exp->add_option("--kd", ea->kd, "Derivative gain of every joint")->check(Number(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  exp->add_option("--l1", ea->l1, "Observer gain l1 of every joint")->check(Number(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  exp->add_option("--l2", ea->l2, "Observer gain l2 of every joint")->check(Number(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  exp->add_option("-o,--out", ea->out, "Output .dat-s file (written atomically)")->required();

  return [sdp, solve, exp, sa, ea] {
    if (solve->parsed()) return RunSolve(*sa);
    if (exp->parsed()) return RunExport(*ea);
    (void)sdp;
    return static_cast<int>(kExitBadInput);
  };
}

RegisterCommand reg("sdp", SetupSdp);

}  // namespace
}  // namespace fzlmi::app
