#pragma once
/// @file
/// The SDP solvers a margin problem can be sent to (design::MarginSolver):
/// - `barrier`: the LMI core's BarrierSolver in margin mode (the default);
/// - `csdp`: Debian's CSDP (coinor-csdp, Borchers 1999), a peer solver run as a child
///   process on the problem's SDPA file (lmi/sdpa_io.hpp). Its answer is never trusted
///   alone: every certificate is re-verified (lmi/verification.hpp).

#include <string>
#include <vector>

#include "fzlmi/design/margins.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// True when the CSDP executable is there.
bool CsdpAvailable();

/// A MarginSolver running CSDP. The solver's status becomes kFailed (with CSDP's exit code
/// and its last lines) unless CSDP reports success (0) or partial success (3).
MarginSolver CsdpMarginSolver();

/// A MarginSolver running the LMI core's BarrierSolver (SolveMode::kMaximiseMargin); kOptimal
/// and kMarginal are answers, every other status is kFailed with the solver's brief report.
MarginSolver BarrierMarginSolver(const lmi::BarrierSolverOptions& options);

/// Names of the solvers this build offers ("csdp", ...), for messages.
std::vector<std::string> AvailableMarginSolvers();

/// The solver named `name` ("barrier", "csdp"); InputError for an unknown or unavailable one.
/// `barrier` configures the LMI core's solver (CSDP keeps its own defaults).
MarginSolver MakeMarginSolver(const std::string& name, const lmi::BarrierSolverOptions& barrier = {});

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
