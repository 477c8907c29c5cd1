#pragma once
// nlopt::result to design::NloptTermination (private: NLopt's header stays out of the API).
#include <nlopt.hpp>

#include "fzlmi/design/nlopt_termination.hpp"

namespace fzlmi::design::internal {

/// The termination of a result optimize() returned; FORCED_STOP is the phase's budget (the
/// objective forces the stop when the budget is spent); any failure code is kFailed.
NloptTermination ToNloptTermination(nlopt::result r);

}  // namespace fzlmi::design::internal
