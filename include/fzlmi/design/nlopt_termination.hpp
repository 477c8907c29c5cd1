#pragma once
/// @file
/// How an NLopt phase of the gain search ended (gain_search.hpp, PhaseSummary::nlopt): NLopt's
/// nlopt::result and the exceptions its optimize() throws, typed, so that no caller reads
/// NLopt's outcome from text. The mapping from nlopt::result is private
/// (src/design/nlopt_termination_map.hpp): NLopt is a private dependency of the library.

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

enum class NloptTermination {
  kSuccess,           ///< NLOPT_SUCCESS
  kStopValueReached,  ///< NLOPT_STOPVAL_REACHED
  kFtolReached,       ///< NLOPT_FTOL_REACHED
  kXtolReached,       ///< NLOPT_XTOL_REACHED
  kBudgetReached,     ///< NLOPT_MAXEVAL_REACHED, or the phase's evaluation budget (forced stop)
  kTimeLimitReached,  ///< NLOPT_MAXTIME_REACHED
  kRoundoffLimited,   ///< NLOPT_ROUNDOFF_LIMITED (returned or thrown)
  kFailed,            ///< a failure code of NLopt, or an exception out of optimize()
};

/// "success" | "stop value reached" | "f tolerance reached" | "x tolerance reached" |
/// "evaluation budget reached" | "time limit reached" | "round-off limited" | "failed"
/// (the words of design.json's phases and of report.md).
const char* ToString(NloptTermination t);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
