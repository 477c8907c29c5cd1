// design::NloptTermination: every nlopt::result maps to its typed termination (FORCED_STOP is
// the phase's budget: the objective forces the stop when the budget is spent; failure codes
// are kFailed) and every termination has the words design.json and report.md print.
#include "fzlmi/design/nlopt_termination.hpp"

#include <gtest/gtest.h>

#include <string>

#include "design/nlopt_termination_map.hpp"

namespace fzlmi::design {
namespace {

using internal::ToNloptTermination;

TEST(NloptTermination, EveryResultMaps) {
  EXPECT_EQ(ToNloptTermination(nlopt::SUCCESS), NloptTermination::kSuccess);
  EXPECT_EQ(ToNloptTermination(nlopt::STOPVAL_REACHED), NloptTermination::kStopValueReached);
  EXPECT_EQ(ToNloptTermination(nlopt::FTOL_REACHED), NloptTermination::kFtolReached);
  EXPECT_EQ(ToNloptTermination(nlopt::XTOL_REACHED), NloptTermination::kXtolReached);
  EXPECT_EQ(ToNloptTermination(nlopt::MAXEVAL_REACHED), NloptTermination::kBudgetReached);
  EXPECT_EQ(ToNloptTermination(nlopt::FORCED_STOP), NloptTermination::kBudgetReached);
  EXPECT_EQ(ToNloptTermination(nlopt::MAXTIME_REACHED), NloptTermination::kTimeLimitReached);
  EXPECT_EQ(ToNloptTermination(nlopt::ROUNDOFF_LIMITED), NloptTermination::kRoundoffLimited);
  for (const nlopt::result r : {nlopt::FAILURE, nlopt::INVALID_ARGS, nlopt::OUT_OF_MEMORY})
    EXPECT_EQ(ToNloptTermination(r), NloptTermination::kFailed) << static_cast<int>(r);
}

TEST(NloptTermination, EveryTerminationHasItsWords) {
  EXPECT_STREQ(ToString(NloptTermination::kSuccess), "success");
  EXPECT_STREQ(ToString(NloptTermination::kStopValueReached), "stop value reached");
  EXPECT_STREQ(ToString(NloptTermination::kFtolReached), "f tolerance reached");
  EXPECT_STREQ(ToString(NloptTermination::kXtolReached), "x tolerance reached");
  EXPECT_STREQ(ToString(NloptTermination::kBudgetReached), "evaluation budget reached");
  EXPECT_STREQ(ToString(NloptTermination::kTimeLimitReached), "time limit reached");
  EXPECT_STREQ(ToString(NloptTermination::kRoundoffLimited), "round-off limited");
  EXPECT_STREQ(ToString(NloptTermination::kFailed), "failed");
}

}  // namespace
}  // namespace fzlmi::design
