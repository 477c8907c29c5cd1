#pragma once
/// @file
/// internal: phase I of the barrier modes (kAnalyticCentre, kMaxDet): a strictly feasible
/// point of F(x) = sum_i x_i F_i - F_0 > 0, or the reason there is none.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"
#include "pd_engine.hpp"

namespace fzlmi::lmi::internal {

struct PhaseOneResult {
  /// kOptimal: a strictly feasible point was found (see PhaseOne). Otherwise there is none:
  /// kInfeasible (phase I converged with s* > 0: the set is empty), kMarginal (that, with
  /// |s*| <= margin_tolerance: the set has no interior), kNumericalFailure (phase I ended
  /// otherwise, or its point is not strictly feasible; the message says how).
  SolverStatus status = SolverStatus::kNumericalFailure;
  std::string message;  ///< empty on kOptimal
  PdOutcome outcome;    ///< the primal-dual run of phase I (iterations, timings)
  /// The phase-I point x (without s), in the problem's own scaling.
  Eigen::VectorXd x;
  double s_star = 0.0;  ///< the phase-I value s at x (original scaling)
  /// Not strictly feasible: phase I's dual Y per block of the problem (the bound block
  /// dropped), in the original scaling; empty otherwise.
  std::vector<Eigen::MatrixXd> dual;
  bool strictly_feasible() const { return status == SolverStatus::kOptimal; }
};

/// Phase I (Vandenberghe, Boyd, Wu, "Determinant maximization with linear matrix
/// inequality constraints", SIAM J. Matrix Anal. Appl. 19 (1998), sec. 8): the primal-dual
/// method (PdEngine::RunPrimalDual) on
///
///   minimise s  s.t.  F_b(x) + s I >= 0 for every block b,  s >= -1,
///
/// with `options` but gap_tolerance 1e-6 and feasibility_tolerance 1e-8 (a point, not
/// an optimum, is asked for; the bound s >= -1 keeps the problem bounded). `engine` is an
/// engine on the layout of `problem` (any scaling): on return engine->x holds the phase-I
/// point in that layout's scaling, and the result is kOptimal exactly when
/// engine->SetSlackFromX() succeeded, i.e. engine->Z = F(x) passed a Cholesky test on
/// every block; the barrier method starts from there. `problem` must be validated.
PhaseOneResult PhaseOne(const SdpProblem& problem, const BarrierSolverOptions& options, PdEngine* engine);

}  // namespace fzlmi::lmi::internal
