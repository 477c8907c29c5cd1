#pragma once
/// @file
/// internal: block generation (constraint generation) for LMIs with many blocks, around the
/// primal-dual method. See BarrierSolverOptions::block_generation and docs/lmi-solver.md.

#include "fzlmi/lmi/barrier_solver.hpp"
#include "sdp_layout.hpp"

namespace fzlmi::lmi::internal {

/// The primal-dual method (kMinimiseObjective, kMaximiseMargin) on the whole of a validated
/// `problem`; margin_var is t's index in margin mode (-1 otherwise); `scaling` (optional)
/// replaces the problem's own (see LayoutScaling). total_s is this call's time.
BarrierSolverResult SolveWhole(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& options,
                               int margin_var, const LayoutScaling* scaling = nullptr);

/// Solves a validated `problem` by block generation when the options and the problem's
/// structure call for it, and returns true with the whole problem's answer in *result;
/// returns false (result untouched) when block generation does not apply, so that the caller
/// solves the whole problem.
bool SolveByBlockGeneration(const SdpProblem& problem, SolveMode mode, const BarrierSolverOptions& options,
                            int margin_var, BarrierSolverResult* result);

}  // namespace fzlmi::lmi::internal
