// Campaigns on the paper's example (data/two_link_paper.yaml). Kept fast: runs of 2 s at
// dt = 1e-3 (RK4) instead of 20 s at 1e-4; the checks stay meaningful because every
// run's transient T is 0 here (V_z(0) is already inside the level set the bounds come
// from), so the ultimate bounds are checked from the first sample on, and the decrease
// inequality is checked at every step.
#include <gtest/gtest.h>

#include <cstdio>

#include "fzlmi/certify/verifier.hpp"
#include "fzlmi/certify/verify_config.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/certification.hpp"
#include "support/paper_certificate.hpp"

namespace fzlmi::certify {
namespace {

VerifySettings FastSettings(const sim::Scenario& sc, int runs) {
  VerifySettings s = DefaultVerifySettings(sc);
  s.runs = runs;
  s.seed = 2024;
  s.t_end = 2.0;
  s.dt = 1e-3;
  return s;
}

CampaignResult Campaign(const CertificateView& cert, int runs, int jobs, std::uint64_t seed = 2024) {
  const sim::Scenario sc = testing::PaperScenario();
  VerifySettings s = FastSettings(sc, runs);
  s.seed = seed;
  const Verifier v(sc, cert, s);
  RunnerOptions ro;
  ro.jobs = jobs;
  return v.Run(ro);
}

CertificateView SfCertificate() { return testing::SfCertificate(); }

TEST(Verifier, CorrectStateFeedbackCertificatePasses200Runs) {
  const CertificateView cert = SfCertificate();
  ASSERT_EQ(cert.status, design::CertificateStatus::kScaledDiagnostic);
  ASSERT_TRUE(cert.bounds.available);
  const CampaignResult r = Campaign(cert, 200, 2);
  EXPECT_EQ(r.runs, 200);
  EXPECT_EQ(r.violating_runs, 0);
  EXPECT_EQ(r.incomplete_runs, 0);
  EXPECT_FALSE(r.violated());
  // The certificate's set is the nominal arm's coupling (|g12| <= 1) scaled by s; a few runs
  // with masses and lengths at their lower ends (|g12| up to 1 / 0.95^3) leave it, and are
  // reported as such. Runs with the nominal parameters' coupling stay inside.
  int outside = 0;
  for (const auto& s : r.per_run) {
    if (!s.left_certified_set()) continue;
    ++outside;
    std::printf("run %d left the set: %s, masses %.3f %.3f, lengths %.3f %.3f, ratio %.3f\n", s.scenario.index,
                ToString(s.scenario.perturbation), s.scenario.masses(0), s.scenario.masses(1), s.scenario.lengths(0),
                s.scenario.lengths(1), s.diagnostics.condition_ratio);
  }
  EXPECT_EQ(outside, r.runs_outside_set);
  EXPECT_LT(r.runs_outside_set, 20);
  for (int k = 0; k < kCheckCount; ++k) {
    const CheckKind kind = CheckFromIndex(k);
    const CheckWorst& w = r.worst[static_cast<size_t>(k)];
    if (kind == CheckKind::kStateUltimate) {
      EXPECT_FALSE(w.checked());  // state feedback: z = e, no separate check
      continue;
    }
    EXPECT_GT(w.samples, 200 * 1000) << ToString(kind);
    EXPECT_LE(w.ratio, 1.0 + 1e-9) << ToString(kind);
    EXPECT_GT(w.ratio, 0.0) << ToString(kind);
    EXPECT_EQ(w.violations, 0) << ToString(kind);
  }
  // Every uncertainty case and every kind of perturbation ran.
  int cases[4] = {0, 0, 0, 0}, coupling = 0;
  for (const auto& s : r.per_run) {
    ++cases[static_cast<int>(s.scenario.uncertainty)];
    coupling += s.scenario.perturbation == PerturbationKind::kCouplingExtreme;
  }
  for (int c : cases) EXPECT_EQ(c, 50);
  EXPECT_GT(coupling, 30);
}

TEST(Verifier, ErrorBoundDividedBy10IsCaught) {
  CertificateView cert = SfCertificate();
  const CampaignResult honest = Campaign(cert, 60, 2);
  const double ratio = honest.worst[static_cast<size_t>(CheckKind::kErrorUltimate)].ratio;
  ASSERT_GT(ratio, 0.1) << "the |e| bound is more than 10 times too loose for a /10 to show";
  cert.bounds.e /= 10.0;
  const CampaignResult r = Campaign(cert, 60, 2);
  EXPECT_TRUE(r.violated());
  EXPECT_GT(r.violating_runs, 0);
  const CheckWorst& w = r.worst[static_cast<size_t>(CheckKind::kErrorUltimate)];
  EXPECT_NEAR(w.ratio, 10.0 * ratio, 1e-9 * w.ratio);
  EXPECT_GT(w.violations, 0);
  EXPECT_GE(r.worst_violating_run, 0);
  // Only the |e| check moved.
  EXPECT_EQ(r.worst[static_cast<size_t>(CheckKind::kInputBound)].violations, 0);
  EXPECT_EQ(r.worst[static_cast<size_t>(CheckKind::kLyapunovRate)].violations, 0);
}

TEST(Verifier, TooSmallTorqueAndDecreaseClaimsAreCaught) {
  CertificateView cert = SfCertificate();
  cert.bounds.u /= 100.0;
  EXPECT_GT(Campaign(cert, 8, 2).worst[static_cast<size_t>(CheckKind::kInputBound)].violations, 0);
  cert = SfCertificate();
  cert.bounds.lambda *= 100.0;  // claims dV/dt <= -a|e|^2 + c with a far too large
  cert.bounds.forcing /= 1000.0;  // and c far too small
  EXPECT_GT(Campaign(cert, 8, 2).worst[static_cast<size_t>(CheckKind::kLyapunovRate)].violations, 0);
}

TEST(Verifier, PrintedConditionWhereItDoesNotHoldIsRefused) {
  // (57) on the paper's grid has t* = 0 (SPEC: "degenerate"): not certified, so refused.
  const CertificateView cert = testing::Fixture("paper_ob57_certificate.json");
  ASSERT_EQ(cert.condition, design::Condition::kOb57);
  ASSERT_FALSE(design::ConditionHoldsOnItsSet(cert.status));
  const sim::Scenario sc = testing::PaperScenario();
  try {
    Verifier v(sc, cert, FastSettings(sc, 10));
    FAIL() << "expected a refusal";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("does not hold"), std::string::npos) << e.what();
  }
}

TEST(Verifier, ObserverCertificateWithTheWrongLyapunovMatricesIsCaught) {
  // An obd certificate whose P0 is replaced by a (57)-style guess keeps its claims: the
  // decrease inequality of the derivation then fails along the runs.
  CertificateView cert = testing::ObdCertificate();
  ASSERT_EQ(cert.status, design::CertificateStatus::kScaledDiagnostic);
  const CampaignResult good = Campaign(cert, 8, 2);
  EXPECT_FALSE(good.violated());
  // At scale 0.05 the certificate covers only 5 % of the input-gain error Delta, which the
  // coupling-scaled plant does not shrink: the runs leave the set (docs/verification.md).
  EXPECT_GT(good.runs_outside_set, 0);
  cert.P0 *= 1e3;
  cert.bounds.forcing /= 1e3;
  const CampaignResult bad = Campaign(cert, 8, 2);
  EXPECT_GT(bad.worst[static_cast<size_t>(CheckKind::kLyapunovRate)].violations, 0);
}

TEST(Verifier, ReproducibleFromItsSeedAndIdenticalForAnyJobs) {
  const CertificateView cert = SfCertificate();
  const CampaignResult a = Campaign(cert, 12, 1), b = Campaign(cert, 12, 2), c = Campaign(cert, 12, 2, 7);
  ASSERT_EQ(a.per_run.size(), b.per_run.size());
  for (size_t i = 0; i < a.per_run.size(); ++i) {
    for (int k = 0; k < kCheckCount; ++k) {
      EXPECT_EQ(a.per_run[i].worst[static_cast<size_t>(k)].ratio, b.per_run[i].worst[static_cast<size_t>(k)].ratio);
      EXPECT_EQ(a.per_run[i].worst[static_cast<size_t>(k)].time, b.per_run[i].worst[static_cast<size_t>(k)].time);
    }
    EXPECT_EQ(a.per_run[i].scenario.x0, b.per_run[i].scenario.x0);
  }
  for (int k = 0; k < kCheckCount; ++k) {
    EXPECT_EQ(a.worst[static_cast<size_t>(k)].ratio, b.worst[static_cast<size_t>(k)].ratio);
    EXPECT_EQ(a.worst[static_cast<size_t>(k)].run, b.worst[static_cast<size_t>(k)].run);
  }
  EXPECT_NE(a.per_run[0].scenario.x0, c.per_run[0].scenario.x0);
}

void ExpectSameRun(const RunSummary& a, const RunSummary& b, const std::string& what) {
  EXPECT_EQ(a.termination, b.termination) << what;
  EXPECT_EQ(a.t_final, b.t_final) << what;
  EXPECT_EQ(a.transient, b.transient) << what;
  EXPECT_EQ(a.completed, b.completed) << what;
  EXPECT_EQ(a.violated, b.violated) << what;
  for (int k = 0; k < kCheckCount; ++k) {
    const auto &x = a.worst[static_cast<size_t>(k)], &y = b.worst[static_cast<size_t>(k)];
    EXPECT_EQ(x.ratio, y.ratio) << what << " check " << k;
    EXPECT_EQ(x.time, y.time) << what << " check " << k;
    EXPECT_EQ(x.samples, y.samples) << what << " check " << k;
    EXPECT_EQ(x.violations, y.violations) << what << " check " << k;
  }
  EXPECT_EQ(a.diagnostics.condition_ratio, b.diagnostics.condition_ratio) << what;
  EXPECT_EQ(a.diagnostics.condition_time, b.diagnostics.condition_time) << what;
  EXPECT_EQ(a.diagnostics.gamma_ratio, b.diagnostics.gamma_ratio) << what;
  EXPECT_EQ(a.diagnostics.gamma_time, b.diagnostics.gamma_time) << what;
  EXPECT_EQ(a.diagnostics.samples, b.diagnostics.samples) << what;
  EXPECT_EQ(a.scenario.x0, b.scenario.x0) << what;
}

// The campaign integrates runs four at a time (sim::SimulateBatch): every run's summary must
// be the one RunOne (the scalar simulator, what `fzlmi simulate` replays) gives, for any
// --jobs; 10 runs leave a last group of two.
TEST(Verifier, BatchedCampaignEqualsTheRunsOneByOneForAnyJobs) {
  for (const CertificateView& cert : {SfCertificate(), testing::ObdCertificate()}) {
    const sim::Scenario sc = testing::PaperScenario();
    VerifySettings s = FastSettings(sc, 10);
    s.t_end = 1.0;
    const Verifier v(sc, cert, s);
    RunnerOptions one, two;
    one.jobs = 1;
    two.jobs = 2;
    const CampaignResult a = v.Run(one), b = v.Run(two);
    ASSERT_EQ(a.per_run.size(), 10u);
    ASSERT_EQ(b.per_run.size(), 10u);
    for (int i = 0; i < 10; ++i) {
      const RunSummary single = v.RunOne(i);
      ExpectSameRun(a.per_run[static_cast<size_t>(i)], single, design::ConditionName(cert.condition) + " run " + std::to_string(i));
      ExpectSameRun(b.per_run[static_cast<size_t>(i)], single, design::ConditionName(cert.condition) + " jobs 2 run " + std::to_string(i));
    }
    EXPECT_GT(a.per_run[0].worst[0].samples, 900);
  }
}

TEST(Verifier, CertificateAndConfigMustDescribeTheSameLoop) {
  CertificateView cert = SfCertificate();
  cert.bound_inputs.f_M = 30.0;
  const sim::Scenario sc = testing::PaperScenario();
  try {
    Verifier v(sc, cert, FastSettings(sc, 4));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.f_M"), std::string::npos) << e.what();
  }
}

// A certificate and a config with per-joint boxes [g_m,i, g_M,i] (paper-notes 8).
CertificateView PerJointSf() {
  CertificateView cert = SfCertificate();
  cert.bound_inputs.g_m_joint = Eigen::Vector2d(0.5, 1.0);
  cert.bound_inputs.g_M_joint = Eigen::Vector2d(1.0, 2.5);
  return cert;
}

sim::Scenario PerJointScenario() {
  sim::Scenario sc = testing::PaperScenario();
  sc.controller.SetGBounds(Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.0, 2.5));
  return sc;
}

TEST(Verifier, PerJointBoundsMustBeTheCertificatesJointByJoint) {
  // Same hull [0.5, 2.5], different joints: refused, naming the joint.
  sim::Scenario sc = testing::PaperScenario();
  sc.controller.SetGBounds(Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(1.0, 2.5));
  try {
    Verifier v(sc, PerJointSf(), FastSettings(sc, 4));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.g_m (joint 2)"), std::string::npos) << e.what();
  }
  // A certificate without per-joint bounds has [g_m, g_M] for every joint.
  const sim::Scenario pj = PerJointScenario();
  try {
    Verifier v(pj, SfCertificate(), FastSettings(pj, 4));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(joint "), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(Verifier(pj, PerJointSf(), FastSettings(pj, 4)));
}

TEST(Verifier, PerJointCampaignKeepsEachJointInItsBoxAndBatchesBitForBit) {
  const sim::Scenario sc = PerJointScenario();
  VerifySettings s = FastSettings(sc, 10);
  s.t_end = 1.0;
  const Verifier v(sc, PerJointSf(), s);
  EXPECT_EQ(v.claims().g_m_joint, Eigen::Vector2d(0.5, 1.0));
  RunnerOptions two;
  two.jobs = 2;
  const CampaignResult r = v.Run(two);
  const CheckWorst& w = r.worst[static_cast<size_t>(CheckKind::kThetaG)];
  EXPECT_EQ(w.violations, 0);
  EXPECT_GT(w.samples, 10 * 900);
  // theta_g(0) = 1 sits on joint 1's upper and joint 2's lower bound: ratio 1, not above.
  EXPECT_NEAR(w.ratio, 1.0, 1e-12);
  for (int i = 0; i < 10; ++i) ExpectSameRun(r.per_run[static_cast<size_t>(i)], v.RunOne(i), "run " + std::to_string(i));
}

TEST(Verifier, ModelDrawsAreKeptInsideTheCertificatesSet) {
  // The sf fixture certifies SPEC's paper:9,3,3 (nominal arm: g12 in [-1, 1]); the obd one
  // paper:5,2,2, whose Delta also needs g* = g_ii - eps in its range.
  const sim::Scenario sc = testing::PaperScenario();
  const Verifier sf(sc, SfCertificate(), FastSettings(sc, 60));
  const ModelEnvelope& e = sf.settings().sampling.envelope;
  ASSERT_TRUE(e.available) << sf.envelope_note();
  EXPECT_EQ(e.source, "paper:9,3,3");
  EXPECT_DOUBLE_EQ(e.coupling_lower, -1.0);
  EXPECT_DOUBLE_EQ(e.coupling_upper, 1.0);
  EXPECT_FALSE(e.input_gain);
  const Verifier obd(sc, testing::ObdCertificate(), FastSettings(sc, 60));
  const ModelEnvelope& eo = obd.settings().sampling.envelope;
  ASSERT_TRUE(eo.input_gain);
  EXPECT_NEAR(eo.g_lower(0), 0.4, 1e-12);
  EXPECT_NEAR(eo.g_upper(1), 2.1, 1e-12);
  for (int k = 0; k < 60; ++k) {
    const RunScenario s = sf.Draw(k);
    EXPECT_EQ(EnvelopeRejection(e, s.masses, s.lengths), 0u) << "run " << k;
    EXPECT_LE(TwoLinkGains(s.masses, s.lengths).coupling_max, 1.0 + 1e-12) << "run " << k;
    const RunScenario so = obd.Draw(k);
    EXPECT_EQ(EnvelopeRejection(eo, so.masses, so.lengths), 0u) << "run " << k;
  }
  // A set that is not a SPEC grid and not given: not restricted, and said so.
  CertificateView other = SfCertificate();
  other.set = "config set of some other file";
  const Verifier un(sc, other, FastSettings(sc, 4));
  EXPECT_FALSE(un.settings().sampling.envelope.available);
  EXPECT_NE(un.envelope_note().find("not restricted"), std::string::npos);
}

TEST(CouplingScaledArm, ScalesOnlyTheOffDiagonalOfG) {
  robot::TwoLinkArmOptions o;
  auto arm = std::make_shared<robot::TwoLinkArm>(o);
  CouplingScaledArm s(arm, 0.25);
  robot::ModelTerms<2> a, b;
  const Eigen::Vector2d q(0.3, -0.4), qd(1.0, -2.0);
  arm->Evaluate(q, qd, &a);
  s.Evaluate(q, qd, &b);
  EXPECT_DOUBLE_EQ(b.G(0, 0), a.G(0, 0));
  EXPECT_DOUBLE_EQ(b.G(1, 1), a.G(1, 1));
  EXPECT_DOUBLE_EQ(b.G(0, 1), 0.25 * a.G(0, 1));
  EXPECT_TRUE((b.M * b.G).isApprox(Eigen::Matrix2d::Identity(), 1e-12));
  EXPECT_EQ(b.F, a.F);
  EXPECT_EQ(b.d, a.d);
}

}  // namespace
}  // namespace fzlmi::certify
