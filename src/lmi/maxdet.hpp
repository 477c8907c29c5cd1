#pragma once
/// @file
/// internal: the barrier modes, kAnalyticCentre and kMaxDet (MAXDET), on a validated problem.

#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"

namespace fzlmi::lmi::internal {

/// Solves a validated `problem` (options.logdet_blocks in range) in `mode`, kAnalyticCentre
/// or kMaxDet, by the barrier method of Vandenberghe, Boyd, Wu ("Determinant maximization
/// with linear matrix inequality constraints", SIAM J. Matrix Anal. Appl. 19 (1998)):
///
/// 1. kMaxDet: a variable on no block with a cost is a ray (kUnbounded, UnusedVariableRay).
/// 2. Phase I (PhaseOne) for a strictly feasible x; without one the result carries phase I's
///    status (kInfeasible, kMarginal, kNumericalFailure), its point and its dual.
/// 3. Damped Newton (PdEngine::Centre) on tau c^T x - tau sum_{b in G} log det F_b(x) -
///    sum_{b in F} log det F_b(x) for tau = 1, 20, 400, ..., G = logdet_blocks and F the
///    other blocks, until the barrier gap n_F / tau (n_F = sum of F's block sizes) is within
///    gap_tolerance max(1, |objective|); the analytic centre (G = every block, c ignored)
///    is a single centring. Newton steps, summed with phase I's iterations, are limited by
///    max_iterations.
///
/// Returns x, the slacks F_b(x), the central-path duals (Z_b^-1 on G, Z_b^-1 / tau on F),
/// objective c^T x - sum_G log det (kMaxDet; -sum log det for kAnalyticCentre), gap n_F / tau
/// (0 for the analytic centre) and kOptimal, or Centre's status: kUnbounded (the iterates
/// diverge), kIterationLimit, kNumericalFailure. total_s is this call's time.
BarrierSolverResult SolveMaxDet(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& options);

}  // namespace fzlmi::lmi::internal
