#include "fzlmi/design/nlopt_termination.hpp"

#include "design/nlopt_termination_map.hpp"

namespace fzlmi::design {

const char* ToString(NloptTermination t) {
  switch (t) {
    case NloptTermination::kSuccess: return "success";
    case NloptTermination::kStopValueReached: return "stop value reached";
    case NloptTermination::kFtolReached: return "f tolerance reached";
    case NloptTermination::kXtolReached: return "x tolerance reached";
    case NloptTermination::kBudgetReached: return "evaluation budget reached";
    case NloptTermination::kTimeLimitReached: return "time limit reached";
    case NloptTermination::kRoundoffLimited: return "round-off limited";
    case NloptTermination::kFailed: return "failed";
  }
  return "?";
}

namespace internal {

NloptTermination ToNloptTermination(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return NloptTermination::kSuccess;
    case nlopt::STOPVAL_REACHED: return NloptTermination::kStopValueReached;
    case nlopt::FTOL_REACHED: return NloptTermination::kFtolReached;
    case nlopt::XTOL_REACHED: return NloptTermination::kXtolReached;
    case nlopt::MAXEVAL_REACHED: return NloptTermination::kBudgetReached;
    case nlopt::MAXTIME_REACHED: return NloptTermination::kTimeLimitReached;
    case nlopt::FORCED_STOP: return NloptTermination::kBudgetReached;
    case nlopt::ROUNDOFF_LIMITED: return NloptTermination::kRoundoffLimited;
    default: return NloptTermination::kFailed;
  }
}

}  // namespace internal
}  // namespace fzlmi::design
