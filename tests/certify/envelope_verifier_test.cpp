// The envelope campaign on the shipped certified example (data/two_link_certified.yaml,
// sf_envelope): the real loop holds every claim and premise over 200 runs (2 s each, to keep
// the test short: the config's 5 s is what bench/verify_envelope.sh runs), the same numbers
// for any number of threads and in the batched and the single-run paths, and a certificate
// whose claims are tightened by hand fails (so the checks are wired to something).
#include "fzlmi/certify/envelope_verifier.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cstdint>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "support/shipped_envelope.hpp"

namespace fzlmi::certify {
namespace {

// The certificate `fzlmi certify` computes for the shipped config (without the margins), as
// `fzlmi verify` sees it: recomputed from the config by CheckEnvelopeCertificate.
const design::EnvelopeCertificate& Shipped() { return testing::Shipped().recomputed; }

sim::Scenario Scenario() { return io::ReadScenario(io::Config::Load(testing::ShippedConfigPath())); }

EnvelopeVerifySettings Settings(int runs, double t_end, int jobs) {
  EnvelopeVerifySettings s;
  s.runs = runs;
  s.t_end = t_end;
  s.jobs = jobs;
  return s;
}

bool SameBits(double a, double b) { return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b); }

void ExpectSameRun(const EnvelopeRunSummary& a, const EnvelopeRunSummary& b, int run) {
  EXPECT_EQ(a.termination, b.termination) << run;
  EXPECT_TRUE(SameBits(a.e_max, b.e_max)) << run;
  EXPECT_TRUE(SameBits(a.u_max, b.u_max)) << run;
  for (int k = 0; k < kEnvelopeCheckCount; ++k) {
    const CheckWorst &x = a.worst[static_cast<size_t>(k)], &y = b.worst[static_cast<size_t>(k)];
    EXPECT_EQ(x.samples, y.samples) << run << " " << ToString(EnvelopeCheckFromIndex(k));
    EXPECT_EQ(x.violations, y.violations) << run << " " << ToString(EnvelopeCheckFromIndex(k));
    EXPECT_TRUE(SameBits(x.ratio, y.ratio) || (std::isnan(x.ratio) && std::isnan(y.ratio)))
        << run << " " << ToString(EnvelopeCheckFromIndex(k)) << ": " << x.ratio << " vs " << y.ratio;
    EXPECT_TRUE(SameBits(x.time, y.time)) << run;
  }
}

TEST(EnvelopeVerifier, ShippedCertifiedExampleHoldsOverTwoHundredRuns) {
  ASSERT_EQ(Shipped().verdict, design::Verdict::kCertified) << (Shipped().reasons.empty() ? "" : Shipped().reasons[0]);
  const EnvelopeVerifier v(Scenario(), Shipped(), Settings(200, 2.0, 2));
  EXPECT_EQ(v.scenario().simulation.mode, sim::ControlMode::kState);  // sf_envelope: controller (9)
  const EnvelopeCampaignResult r = v.Run({});
  EXPECT_EQ(r.runs, 200);
  EXPECT_EQ(r.incomplete_runs, 0);
  EXPECT_EQ(r.violating_runs, 0) << "run " << r.worst_violating_run;
  for (int k = 0; k < kEnvelopeCheckCount; ++k) {
    const EnvelopeCheck c = EnvelopeCheckFromIndex(k);
    const CheckWorst& w = r.worst[static_cast<size_t>(k)];
    if (c == EnvelopeCheck::kInvariantState) {
      EXPECT_FALSE(w.checked());  // z = e for state feedback
      continue;
    }
    EXPECT_TRUE(w.checked()) << ToString(c);
    EXPECT_EQ(w.violations, 0) << ToString(c) << ": worst " << w.ratio << " in run " << w.run << " at t = " << w.time;
    EXPECT_LE(w.ratio, 1.0 + 1e-9) << ToString(c);
  }
  // Every run of 2 s at dt = 1e-4 is checked at every sample (the start and 20,000 steps).
  EXPECT_GE(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantSet)].samples, 200LL * 20000);
  // The certificate's error model is the simulated loop, to rounding.
  EXPECT_LT(r.residual.worst, 1e-12);
  // The runs do move: |e| and |u| reach a visible part of their certified bounds.
  EXPECT_GT(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantError)].ratio, 0.01);
  EXPECT_GT(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantInput)].ratio, 0.01);
  RecordProperty("e_ratio_invariant", std::to_string(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantError)].ratio));
  RecordProperty("u_ratio_invariant", std::to_string(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantInput)].ratio));
}

TEST(EnvelopeVerifier, TheSameNumbersForAnyJobsAndInEveryPath) {
  const sim::Scenario sc = Scenario();
  const EnvelopeVerifier one(sc, Shipped(), Settings(10, 0.3, 1));
  const EnvelopeVerifier two(sc, Shipped(), Settings(10, 0.3, 2));
  RunnerOptions o1, o2;
  o1.jobs = 1;
  o2.jobs = 2;
  const EnvelopeCampaignResult a = one.Run(o1), b = two.Run(o2);
  ASSERT_EQ(a.per_run.size(), b.per_run.size());
  EXPECT_EQ(a.jobs, 1);
  EXPECT_EQ(b.jobs, 2);
  for (size_t i = 0; i < a.per_run.size(); ++i) ExpectSameRun(a.per_run[i], b.per_run[i], static_cast<int>(i));
  // The batched campaign (groups of 4) and a run alone, bit for bit.
  for (int i : {0, 5, 9}) ExpectSameRun(one.RunOne(i), a.per_run[static_cast<size_t>(i)], i);
}

TEST(EnvelopeVerifier, TheReplayScenarioIsTheRunSimulated) {
  const EnvelopeVerifier v(Scenario(), Shipped(), Settings(4, 0.2, 1));
  for (int i : {1, 2}) {
    std::string csv;
    v.RunOne(i, nullptr, &csv);
    const sim::Scenario replay = v.ReplayScenario(i);
    const EnvelopeRun run = v.Draw(i);
    EXPECT_EQ(replay.robot.m2, run.link_mass2 + run.payload);
    EXPECT_EQ(replay.simulation.initial.x, run.x0);
    const sim::BuiltScenario b = sim::BuildScenario(replay);
    sim::TrajectoryRecorder<2> rec(2, replay.simulation.options.output_dt);
    sim::Simulate<2>(*b.loop, b.y0, replay.simulation.options, {&rec});
    rec.Finish();
    EXPECT_EQ(rec.Csv(), csv) << i;
  }
}

TEST(EnvelopeVerifier, TightenedClaimsFail) {
  const sim::Scenario sc = Scenario();
  {
    design::EnvelopeCertificate c = Shipped();
    c.invariant.e_bound /= 20.0;  // a smaller |e| bound than the ellipsoid proves
    const EnvelopeCampaignResult r = EnvelopeVerifier(sc, c, Settings(6, 0.2, 2)).Run({});
    EXPECT_GT(r.violating_runs, 0);
    EXPECT_GT(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantError)].violations, 0);
    EXPECT_GE(r.worst_violating_run, 0);
  }
  {
    design::EnvelopeCertificate c = Shipped();
    c.invariant.P *= 4.0;  // a smaller ellipsoid: the initial set's vertices leave it
    const EnvelopeCampaignResult r = EnvelopeVerifier(sc, c, Settings(6, 0.2, 2)).Run({});
    EXPECT_GT(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantSet)].violations, 0);
  }
  {
    design::EnvelopeCertificate c = Shipped();
    c.a0 /= 10.0;  // a disturbance premise the loop does not meet
    const EnvelopeCampaignResult r = EnvelopeVerifier(sc, c, Settings(3, 0.1, 1)).Run({});
    EXPECT_GT(r.worst[static_cast<size_t>(EnvelopeCheck::kPremiseDisturbance)].violations, 0);
  }
}

TEST(EnvelopeVerifier, RefusesAnotherLoopOrNoCertificate) {
  sim::Scenario sc = Scenario();
  sc.controller.K(0, 0) += 1.0;
  try {
    EnvelopeVerifier(sc, Shipped(), Settings(2, 0.1, 1));
    FAIL() << "another K was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.K"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("another config"), std::string::npos) << e.what();
  }
  design::EnvelopeCertificate c = Shipped();
  c.verdict = design::Verdict::kNotCertified;
  EXPECT_THROW(EnvelopeVerifier(Scenario(), c, Settings(2, 0.1, 1)), InputError);
  c = Shipped();
  c.scale = 0.5;
  EXPECT_THROW(EnvelopeVerifier(Scenario(), c, Settings(2, 0.1, 1)), InputError);
  EXPECT_THROW(EnvelopeVerifier(Scenario(), Shipped(), Settings(0, 0.1, 1)), InputError);
}

// The observer loop (ob_envelope) through the same campaign: the shipped example does not
// certify with it, so its claims here are made up (huge ellipsoids); what is tested is the
// plumbing: the observer mode, z = (x-bar, e) of size 8, and the certificate's error model of
// the observer loop against the simulated loop's own derivatives.
TEST(EnvelopeVerifier, TheObserverLoopMatchesItsErrorModel) {
  design::EnvelopeCertificate c = Shipped();
  c.loop = design::EnvelopeLoop::kObserver;
  for (auto* e : {&c.invariant, &c.ultimate}) {
    e->P = 1e-8 * Eigen::MatrixXd::Identity(8, 8);
    e->z_bound = e->e_bound = 1e4;
  }
  const EnvelopeVerifier v(Scenario(), c, Settings(4, 0.3, 1));
  EXPECT_EQ(v.scenario().simulation.mode, sim::ControlMode::kObserver);
  EXPECT_EQ(v.claims().z_size(), 8);
  const EnvelopeCampaignResult r = v.Run({});
  EXPECT_EQ(r.incomplete_runs, 0);
  EXPECT_TRUE(r.worst[static_cast<size_t>(EnvelopeCheck::kInvariantState)].checked());
  EXPECT_LT(r.residual.worst, 1e-12);
}

}  // namespace
}  // namespace fzlmi::certify
