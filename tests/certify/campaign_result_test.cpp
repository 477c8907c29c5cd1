// certify/campaign_result: Reduce over runs summarised by hand: the worst run of each check
// (lowest index on ties, unchecked runs ignored), the worst violating run, the diagnostics'
// worst runs, and the counters; Reduce starts afresh every call.
#include "fzlmi/certify/campaign_result.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fzlmi::certify {
namespace {

constexpr std::size_t kErr = static_cast<std::size_t>(CheckKind::kErrorUltimate);
constexpr std::size_t kU = static_cast<std::size_t>(CheckKind::kInputBound);
constexpr std::size_t kRate = static_cast<std::size_t>(CheckKind::kLyapunovRate);

CheckWorst Worst(double ratio, double time, long long samples, long long violations = 0) {
  CheckWorst w;
  w.ratio = ratio;
  w.time = time;
  w.samples = samples;
  w.violations = violations;
  return w;
}

RunSummary Run() {
  RunSummary s;
  s.worst[kErr] = Worst(0.5, 1.0, 10);
  return s;
}

CampaignResult FiveRuns() {
  CampaignResult r;
  r.per_run.assign(5, Run());
  // Error check: 0.5, 0.8 (t = 2), 0.8 (t = 3: a tie, run 1 keeps it), unchecked 9.0, 0.7.
  r.per_run[1].worst[kErr] = Worst(0.8, 2.0, 10);
  r.per_run[2].worst[kErr] = Worst(0.8, 3.0, 10);
  r.per_run[3].worst[kErr] = Worst(9.0, 4.0, 0);
  r.per_run[4].worst[kErr] = Worst(0.7, 5.0, 12);
  // Input bound: violated in run 2 (1.5, 3 samples) and run 4 (1.2, 1 sample).
  r.per_run[2].worst[kU] = Worst(1.5, 0.25, 20, 3);
  r.per_run[2].violated = true;
  r.per_run[4].worst[kU] = Worst(1.2, 0.5, 20, 1);
  r.per_run[4].violated = true;
  // Run 3 did not complete.
  r.per_run[3].completed = false;
  r.per_run[3].termination = sim::Termination::kDiverged;
  // Diagnostics: run 0 none; runs 1..4 ratios 0.9, 1.3, 1.3, NaN (outside: not <= 1).
  const double cond[] = {0.0, 0.9, 1.3, 1.3, std::numeric_limits<double>::quiet_NaN()};
  const double gamma[] = {0.0, 0.2, 0.1, 0.4, 0.3};
  for (int i = 1; i < 5; ++i) {
    auto& d = r.per_run[static_cast<std::size_t>(i)].diagnostics;
    d.samples = 4;
    d.condition_ratio = cond[i];
    d.condition_time = i;
    d.gamma_ratio = gamma[i];
    d.gamma_time = 10 + i;
  }
  // Model draws.
  r.per_run[1].scenario.rejected_draws = 3;
  r.per_run[1].scenario.rejected_coupling = 2;
  r.per_run[1].scenario.rejected_input_gain = 1;
  r.per_run[4].scenario.rejected_draws = 1;
  r.per_run[4].scenario.rejected_input_gain = 1;
  r.per_run[2].scenario.nominal_fallback = true;
  r.per_run[2].scenario.outside_envelope = true;
  r.per_run[0].scenario.placed_on_envelope = true;
  return r;
}

TEST(CampaignResult, WorstRunOfEachCheck) {
  CampaignResult r = FiveRuns();
  Reduce(&r);
  EXPECT_EQ(r.runs, 5);
  const CheckWorst& e = r.worst[kErr];
  EXPECT_EQ(e.ratio, 0.8);
  EXPECT_EQ(e.time, 2.0);
  EXPECT_EQ(e.run, 1);  // the lowest index of the tie; run 3's 9.0 was not checked
  EXPECT_EQ(e.samples, 10 + 10 + 10 + 0 + 12);
  const CheckWorst& u = r.worst[kU];
  EXPECT_EQ(u.ratio, 1.5);
  EXPECT_EQ(u.run, 2);
  EXPECT_EQ(u.time, 0.25);
  EXPECT_EQ(u.violations, 4);
  EXPECT_EQ(u.samples, 40);
  // A check no run made stays unchecked.
  EXPECT_FALSE(r.worst[kRate].checked());
  EXPECT_EQ(r.worst[kRate].run, -1);
}

TEST(CampaignResult, ViolationsAndIncompleteRuns) {
  CampaignResult r = FiveRuns();
  Reduce(&r);
  EXPECT_EQ(r.violating_runs, 2);
  EXPECT_EQ(r.incomplete_runs, 1);
  EXPECT_EQ(r.worst_violating_run, 2);  // 1.5 > 1.2
  EXPECT_TRUE(r.violated());
  // Only an incomplete run: it is the one to look at.
  CampaignResult only = FiveRuns();
  for (auto& s : only.per_run) {
    s.violated = false;
    s.worst[kU] = CheckWorst{};
  }
  Reduce(&only);
  EXPECT_EQ(only.violating_runs, 0);
  EXPECT_EQ(only.worst_violating_run, 3);
  EXPECT_TRUE(only.violated());
  // Nothing wrong: not violated, no worst violating run.
  only.per_run[3].completed = true;
  Reduce(&only);
  EXPECT_EQ(only.worst_violating_run, -1);
  EXPECT_FALSE(only.violated());
}

TEST(CampaignResult, DiagnosticsAndTheCertifiedSet) {
  CampaignResult r = FiveRuns();
  EXPECT_FALSE(r.per_run[0].left_certified_set());  // no diagnostic sample
  EXPECT_FALSE(r.per_run[1].left_certified_set());  // 0.9
  EXPECT_TRUE(r.per_run[2].left_certified_set());   // 1.3
  EXPECT_TRUE(r.per_run[4].left_certified_set());   // NaN is not inside
  Reduce(&r);
  EXPECT_EQ(r.condition_run, 2);  // 1.3 first reached in run 2 (run 3's tie and run 4's NaN do not replace it)
  EXPECT_EQ(r.worst_diagnostics.condition_ratio, 1.3);
  EXPECT_EQ(r.worst_diagnostics.condition_time, 2.0);
  EXPECT_EQ(r.gamma_run, 3);
  EXPECT_EQ(r.worst_diagnostics.gamma_ratio, 0.4);
  EXPECT_EQ(r.worst_diagnostics.gamma_time, 13.0);
  EXPECT_EQ(r.worst_diagnostics.samples, 16);
  EXPECT_EQ(r.runs_outside_set, 3);            // runs 2, 3, 4
  EXPECT_EQ(r.violating_runs_outside_set, 2);  // runs 2 and 4 also violated
}

TEST(CampaignResult, ModelDrawCounters) {
  CampaignResult r = FiveRuns();
  Reduce(&r);
  EXPECT_EQ(r.rejected_draws, 4);
  EXPECT_EQ(r.rejected_coupling, 2);
  EXPECT_EQ(r.rejected_input_gain, 2);
  EXPECT_EQ(r.runs_redrawn, 2);
  EXPECT_EQ(r.nominal_fallbacks, 1);
  EXPECT_EQ(r.runs_outside_envelope, 1);
  EXPECT_EQ(r.runs_placed_on_envelope, 1);
}

TEST(CampaignResult, ReduceStartsAfresh) {
  CampaignResult r = FiveRuns();
  Reduce(&r);
  Reduce(&r);  // the same figures, not doubled
  EXPECT_EQ(r.worst[kErr].samples, 42);
  EXPECT_EQ(r.violating_runs, 2);
  EXPECT_EQ(r.rejected_draws, 4);
  EXPECT_EQ(r.worst_diagnostics.samples, 16);
  // Fewer runs: the reductions follow.
  r.per_run.resize(2);
  Reduce(&r);
  EXPECT_EQ(r.runs, 2);
  EXPECT_EQ(r.worst[kErr].run, 1);
  EXPECT_EQ(r.worst[kU].run, -1);
  EXPECT_EQ(r.violating_runs, 0);
  EXPECT_EQ(r.incomplete_runs, 0);
  EXPECT_EQ(r.condition_run, 1);
  EXPECT_EQ(r.runs_outside_set, 0);
  EXPECT_EQ(r.rejected_draws, 3);
  EXPECT_EQ(r.runs_placed_on_envelope, 1);
  r.per_run.clear();
  Reduce(&r);
  EXPECT_EQ(r.runs, 0);
  EXPECT_EQ(r.condition_run, -1);
  EXPECT_EQ(r.gamma_run, -1);
  EXPECT_FALSE(r.worst[kErr].checked());
  EXPECT_FALSE(r.violated());
}

}  // namespace
}  // namespace fzlmi::certify
