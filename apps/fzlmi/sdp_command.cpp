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
#include <sstream>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "fzlmi/lmi/verification.hpp"
#include "fzlmi/lmi/verified_solve.hpp"

namespace fzlmi::app {
namespace {

struct SolveArgs {
  std::string file;
  bool json = false;
  bool margin = false;
  bool no_block_generation = false;
  lmi::BarrierSolverOptions options;  ///< the flags write into it (defaults: the library's)
  lmi::VerificationOptions verification;
};

struct ExportArgs {
  std::string family;
  std::string grid;
  double scale = 1.0;
  double kp = 16.0, kd = 8.0, l1 = 50.0, l2 = 2500.0;
  std::string out;
};

/// The shortest of %.15g / %.17g that reads back as v (for titles).
std::string Exact(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

int RunSolve(const SolveArgs& a) {
  lmi::BarrierSolverOptions opt = a.options;
  opt.block_generation = !a.no_block_generation;
  const auto t0 = std::chrono::steady_clock::now();
  const lmi::SdpProblem problem = lmi::ReadSdpaFile(a.file);
  const double read_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (a.margin && !lmi::IsMarginObjective(problem))
    throw InputError(a.file + ": --margin needs c = -e_t (one entry -1, the others 0)");
  const lmi::SolveMode mode = a.margin ? lmi::SolveMode::kMaximiseMargin : lmi::SolveMode::kMinimiseObjective;
  const lmi::VerifiedSolve v = lmi::SolveAndVerify(problem, mode, opt, a.verification);
  const int num_vars = problem.num_vars, num_blocks = static_cast<int>(problem.blocks.size());
  int code = kExitNumerical;
  switch (v.result.summary.status) {
    case lmi::SolverStatus::kOptimal: code = kExitOk; break;
    case lmi::SolverStatus::kMarginal:
    case lmi::SolverStatus::kInfeasible:
    case lmi::SolverStatus::kUnbounded: code = kExitNegative; break;
    case lmi::SolverStatus::kIterationLimit:
    case lmi::SolverStatus::kNumericalFailure:
    case lmi::SolverStatus::kOptimalInaccurate:  // not solved to the asked accuracy
      code = kExitNumerical;
      break;
  }
  std::cout << (a.json ? v.ToJson(a.file, num_vars, num_blocks, read_s, code) : v.FullReport(a.file, num_vars, num_blocks));
  return code;
}

int RunExport(const ExportArgs& a) {
  // (every number is checked by its flag's validator)
  const design::Condition cond = design::ParseCondition(a.family, "--family");
  design::GridSpec grid;
  try {
    grid = design::ParseGridSpec(a.grid);
  } catch (const InputError& e) {
    throw InputError(std::string("--grid: ") + e.what());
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
  lmi::BarrierSolverOptions& o = sa->options;
  solve->add_option("--max-iterations", o.max_iterations, "Interior-point iteration limit")->check(Integer(1, 1000000))->capture_default_str();
  solve->add_option("--gap-tol", o.gap_tolerance, "Relative duality gap asked for")->check(Number(0.0, 1.0, true))->capture_default_str();
  solve->add_option("--feas-tol", o.feasibility_tolerance, "Relative primal/dual residuals asked for")->check(Number(0.0, 1.0, true))->capture_default_str();
  solve->add_option("--infeas-tol", o.infeasibility_tolerance, "Residual of a normalised infeasibility certificate")
      ->check(Number(0.0, 1.0, true))->capture_default_str();
  solve->add_option("--margin-tol", o.margin_tolerance, "Margin mode: |t*| within this is marginal")->check(Number(0.0))->capture_default_str();
  solve->add_option("--threads", o.num_threads, "Threads for the block loops (0: all cores)")->check(Integer(0, 256))->capture_default_str();
  solve->add_option("--schur", o.schur, "Newton system factorisation: auto, dense or sparse")
      ->transform(Choice<lmi::SchurMethod>({{"auto", lmi::SchurMethod::kAuto}, {"dense", lmi::SchurMethod::kDense},
                                            {"sparse", lmi::SchurMethod::kSparse}}))
      ->default_str("auto");
  solve->add_option("--coefficients", o.coefficient_storage,
                    "Storage of the F_i per block: auto, dense or sparse (entry lists, sparse Schur formulas)")
      ->transform(Choice<lmi::CoefficientStorage>({{"auto", lmi::CoefficientStorage::kAuto},
                                                   {"dense", lmi::CoefficientStorage::kDense},
                                                   {"sparse", lmi::CoefficientStorage::kSparse}}))
      ->default_str("auto");
  solve->add_option("--min-radius", sa->verification.min_infeasibility_radius,
                    "A Farkas certificate is reported certified only if it excludes every x with ||x||_1 below this")
      ->check(Number(0.0, std::numeric_limits<double>::infinity(), true))->capture_default_str();
  solve->add_flag("--verbose", o.verbose, "One line per iteration on standard error");
  solve->add_flag("--no-block-generation", sa->no_block_generation,
                  "Solve the whole problem at once, never over a subset of its blocks (block generation)");

  auto ea = std::make_shared<ExportArgs>();
  CLI::App* exp = sdp->add_subcommand("export", "Write a SPEC benchmark family (sf, ob57, obd) as an SDPA sparse file");
  exp->add_option("--family", ea->family, "sf, ob57 or obd")->required()->check(OneOf({"sf", "ob57", "obd"}));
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
