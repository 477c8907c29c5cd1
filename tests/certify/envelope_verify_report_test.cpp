// certify/envelope_verify_report: the pieces that need no certificate: the reported run and the
// worst-ratio lines `fzlmi verify` prints under its summary, from campaign results built by hand.
// (verify.json, report.md and the replay config of an envelope campaign need the shipped
// certificate, about 10 s to compute: tests/certify/envelope_verifier_test.cpp and
// tests/app/envelope_verify_command_test.cpp.)
#include "fzlmi/certify/envelope_verify_report.hpp"

#include <gtest/gtest.h>

#include <string>

namespace fzlmi::certify {
namespace {

CheckWorst& W(EnvelopeCampaignResult& r, EnvelopeCheck c) { return r.worst[static_cast<std::size_t>(c)]; }

void Set(CheckWorst* w, double ratio, int run, double time, long long samples, long long violations = 0) {
  w->ratio = ratio;
  w->run = run;
  w->time = time;
  w->samples = samples;
  w->violations = violations;
}

TEST(EnvelopeVerifyReport, CheckNames) {
  EXPECT_STREQ(ToString(EnvelopeCheck::kInvariantSet), "invariant_set");
  EXPECT_STREQ(ToString(EnvelopeCheck::kInvariantError), "invariant_e");
  EXPECT_STREQ(ToString(EnvelopeCheck::kPremiseG12), "premise_G12");
  EXPECT_STREQ(ToString(EnvelopeCheckFromIndex(kEnvelopeCheckCount - 1)), "ultimate_decrease");
}

TEST(EnvelopeVerifyReport, ReportedRun) {
  EnvelopeCampaignResult r;
  EXPECT_EQ(ReportedEnvelopeRun(r), -1);
  r.runs = 5;
  EXPECT_EQ(ReportedEnvelopeRun(r), 0);  // nothing checked: the first run
  // Another check's worst run does not count: only |e| against the invariant bound.
  Set(&W(r, EnvelopeCheck::kInvariantInput), 0.9, 4, 0.1, 10);
  EXPECT_EQ(ReportedEnvelopeRun(r), 0);
  Set(&W(r, EnvelopeCheck::kInvariantError), 0.3, 2, 0.1, 10);
  EXPECT_EQ(ReportedEnvelopeRun(r), 2);
  r.worst_violating_run = 4;
  EXPECT_EQ(ReportedEnvelopeRun(r), 4);
}

TEST(EnvelopeVerifyReport, WorstLinesOnePerCheckedClaimInOrder) {
  EnvelopeCampaignResult r;
  EXPECT_EQ(EnvelopeVerifyWorstLines(r), "");  // nothing checked
  // Given out of order; printed in the order of EnvelopeCheck; unchecked ones left out.
  Set(&W(r, EnvelopeCheck::kPremiseG12), 1.25, 3, 0.0625, 40, 2);
  Set(&W(r, EnvelopeCheck::kInvariantError), 0.5, 1, 0.002, 40);
  Set(&W(r, EnvelopeCheck::kUltimateDecrease), 0.75, 0, 1.5, 40);
  Set(&W(r, EnvelopeCheck::kVelocity), 7.0, 2, 0.5, 0);  // no sample: not a line
  EXPECT_EQ(EnvelopeVerifyWorstLines(r),
            "  invariant_e: worst ratio 0.5 (run 1, t = 0.002 s)\n"
            "  premise_G12: worst ratio 1.25 (run 3, t = 0.0625 s), VIOLATED\n"
            "  ultimate_decrease: worst ratio 0.75 (run 0, t = 1.5 s)\n");
}

}  // namespace
}  // namespace fzlmi::certify
