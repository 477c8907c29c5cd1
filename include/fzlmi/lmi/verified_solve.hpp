#pragma once
/// @file
/// `fzlmi sdp solve` as a library call: an SDPA problem solved by the barrier solver and its
/// answer verified independently of the solver (fzlmi/lmi/verification.hpp), with the JSON and
/// text reports the command prints. The report belongs to the library (as Ceres's
/// Solver::Summary::FullReport does), so a caller gets the same words without the command line.

#include <Eigen/Core>
#include <optional>
#include <string>

#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/lmi/verification.hpp"

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

/// What the verification checked: the statement proved or refuted depends on the status.
enum class VerifiedStatement {
  kPrimalPoint,        ///< x (and, when returned, the dual point Y) of an answer with a point
  kFarkasCertificate,  ///< Y of an `infeasible` answer
  kPrimalRay,          ///< the ray x of an `unbounded` answer
  kNone,               ///< nothing returned to verify
};
const char* ToString(VerifiedStatement s);  ///< primal_point, farkas_certificate, primal_ray, none

/// True when c = -e_t (one entry -1, every other 0): the form SolveMode::kMaximiseMargin needs.
bool IsMarginObjective(const SdpProblem& problem);

struct VerifiedSolve {
  SolveMode mode = SolveMode::kMinimiseObjective;
  BarrierSolverResult result;
  VerifiedStatement statement = VerifiedStatement::kNone;
  /// Set by statement: kPrimalPoint fills primal (and dual when the solver returned Y),
  /// kFarkasCertificate fills dual (VerifyInfeasibility), kPrimalRay fills ray.
  std::optional<PrimalVerification> primal;
  std::optional<DualVerification> dual;
  std::optional<RayVerification> ray;
  double min_infeasibility_radius = 0.0;  ///< the radius a Farkas certificate was asked for
  double solve_seconds = 0.0;
  double verify_seconds = 0.0;

  /// The statement proved: x feasible (primal point), Y certified (Farkas), ray certified.
  bool Certified() const;
  /// One line: what the verification proved (e.g. "x strictly feasible: ...; dual: Y >= 0 verified, ...").
  std::string VerificationReport() const;
  /// The command's text report, one `key: value` per line ("file: ...", "status: ...", ...).
  std::string FullReport(const std::string& file, int num_vars, int num_blocks) const;
  /// The command's JSON object (status, objectives, residuals, iterations, timings, the
  /// verification with per-block bounds for at most 50 blocks, x). `read_seconds` and
  /// `exit_status` are the caller's (the file read and the command's exit code).
  std::string ToJson(const std::string& file, int num_vars, int num_blocks, double read_seconds,
                     int exit_status) const;
};

/// Solves `problem` in `mode` and verifies the answer. Throws InputError for an ill-formed
/// problem, invalid options, or kMaximiseMargin on a problem whose c is not -e_t; the outcome
/// of the solve itself is the status in `result.summary`.
VerifiedSolve SolveAndVerify(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& options,
                             const VerificationOptions& verification = VerificationOptions());

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
