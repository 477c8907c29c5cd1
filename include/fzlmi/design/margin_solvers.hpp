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

/// Which solver answers the margin problems: the LMI core's barrier solver or CSDP.
enum class MarginSolverKind { kBarrier, kCsdp };
/// "barrier" | "csdp" (certify.solver's and --solver's words).
const char* ToString(MarginSolverKind k);
/// The inverse of ToString; InputError naming `what` (the key or flag) otherwise.
MarginSolverKind ParseMarginSolverKind(const std::string& text, const std::string& what);

/// The solver of kind `kind`; InputError when it is not available (csdp not installed).
/// `barrier` configures the LMI core's solver (CSDP keeps its own defaults).
MarginSolver MakeMarginSolver(MarginSolverKind kind, const lmi::BarrierSolverOptions& barrier = {});

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
