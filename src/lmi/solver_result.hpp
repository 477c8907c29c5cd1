#pragma once
/// @file
/// internal: the pieces every solve mode uses to fill a BarrierSolverResult from a layout
/// and an engine (SolveWhole, PhaseOne, SolveMaxDet).

#include <Eigen/Core>
#include <chrono>
#include <vector>

#include "fzlmi/lmi/barrier_solver.hpp"
#include "pd_engine.hpp"
#include "sdp_layout.hpp"

namespace fzlmi::lmi::internal {

using SolveClock = std::chrono::steady_clock;
/// Seconds since t0.
inline double SecondsSince(SolveClock::time_point t0) {
  return std::chrono::duration<double>(SolveClock::now() - t0).count();
}

/// Per-block matrices of the original problem from the layout's scaled storage v (Z, Y),
/// times `factor`; a diagonal block as a size x 1 column.
std::vector<Eigen::MatrixXd> UnpackBlocks(const SdpLayout& L, const std::vector<double>& v, double factor);

/// sum_i x_i F_i - f0_factor F_0 on the original data, per block (a diagonal block as its
/// diagonal, a size x 1 column).
std::vector<Eigen::MatrixXd> EvaluateBlocks(const SdpProblem& p, const Eigen::VectorXd& x, double f0_factor);

/// The summary's sizes, Schur kind, sparse-coefficient blocks and threads.
void FillCommon(const SdpLayout& L, const PdEngine& e, BarrierSolverSummary* s);

/// A variable on no block with a cost is a ray by itself: fills *res (kUnbounded; total_s
/// from t_start) and returns true when there is one.
bool UnusedVariableRay(const SdpProblem& problem, const SdpLayout& L, SolveClock::time_point t_start,
                       BarrierSolverResult* res);

}  // namespace fzlmi::lmi::internal
