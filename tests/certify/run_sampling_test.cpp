// Sampling of campaign runs: everything inside what the certificate covers, every case
// visited, and each run a function of (seed, index) only.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "fzlmi/certify/run_sampling.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/robot/two_link_arm.hpp"

namespace fzlmi::certify {
namespace {

SamplingOptions PaperLike() {
  SamplingOptions o;
  o.joints = 2;
  o.state_lower = Eigen::Vector4d(0.3, 1.5, -0.7, 0.5);
  o.state_upper = Eigen::Vector4d(0.7, 2.5, -0.3, 1.5);
  o.estimation_error_lower = Eigen::Vector4d(-0.05, 1.0, -0.05, 0.5);
  o.estimation_error_upper = Eigen::Vector4d(0.05, 2.5, 0.05, 1.5);
  o.setpoint_lower = Eigen::Vector2d(-1.0, -1.0);
  o.setpoint_upper = Eigen::Vector2d(1.0, 4.0);
  o.q0 = 5.0;
  o.sinusoids = 2;
  o.masses = Eigen::Vector2d(1.0, 1.0);
  o.lengths = Eigen::Vector2d(1.0, 1.0);
  o.mass_tolerance = 0.1;
  o.length_tolerance = 0.05;
  return o;
}

TEST(RunSampling, EverythingInsideTheCoveredSet) {
  const SamplingOptions o = PaperLike();
  std::map<robot::UncertaintySelection, int> cases;
  std::map<PerturbationKind, int> kinds;
  int setpoints = 0;
  for (int k = 0; k < 600; ++k) {
    const RunScenario s = SampleRun(o, 11, k);
    ++cases[s.uncertainty];
    ++kinds[s.perturbation];
    setpoints += s.reference.IsSetPoint();
    for (int j = 0; j < 4; ++j) {
      EXPECT_GE(s.x0(j), o.state_lower(j));
      EXPECT_LE(s.x0(j), o.state_upper(j));
      const double xbar = s.x0(j) - s.xhat0(j);
      EXPECT_GE(xbar, o.estimation_error_lower(j) - 1e-15);
      EXPECT_LE(xbar, o.estimation_error_upper(j) + 1e-15);
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_LE(std::abs(s.masses(i) / o.masses(i) - 1.0), o.mass_tolerance + 1e-15);
      EXPECT_LE(std::abs(s.lengths(i) / o.lengths(i) - 1.0), o.length_tolerance + 1e-15);
      EXPECT_GE(s.reference.offset(i), o.setpoint_lower(i));
      EXPECT_LE(s.reference.offset(i), o.setpoint_upper(i));
    }
    // |qdd_r(t)| <= q0 for every t: the signal's bound, and on a fine time grid.
    EXPECT_LE(s.reference.AccelerationBound(), o.q0 * (1 + 1e-12));
    Eigen::VectorXd q, qd, qdd;
    for (double t = 0; t < 20; t += 0.01) {
      s.reference.Evaluate(t, &q, &qd, &qdd);
      ASSERT_LE(qdd.norm(), o.q0 * (1 + 1e-12)) << "run " << k << " t " << t;
    }
    if (s.perturbation == PerturbationKind::kCouplingExtreme) {
      // The strongest coupling: q1 - q2 in {0, pi}, m1, l1, l2 at their lower ends.
      const double delta = std::remainder(s.reference.offset(0) - s.reference.offset(1), 2 * M_PI);
      EXPECT_TRUE(std::abs(delta) < 1e-12 || std::abs(std::abs(delta) - M_PI) < 1e-12) << delta;
      EXPECT_DOUBLE_EQ(s.masses(0), 0.9);
      EXPECT_DOUBLE_EQ(s.lengths(0), 0.95);
      EXPECT_DOUBLE_EQ(s.lengths(1), 0.95);
    }
    if (s.perturbation == PerturbationKind::kVertex) {
      for (int i = 0; i < 2; ++i) EXPECT_NEAR(std::abs(s.masses(i) - 1.0), 0.1, 1e-15);
    }
  }
  EXPECT_EQ(cases.size(), 4u);
  for (const auto& [c, n] : cases) EXPECT_EQ(n, 150);
  EXPECT_EQ(kinds.size(), 3u);
  EXPECT_GT(setpoints, 100);
  EXPECT_LT(setpoints, 260);
}

TEST(RunSampling, ARunIsAFunctionOfSeedAndIndexOnly) {
  const SamplingOptions o = PaperLike();
  const RunScenario a = SampleRun(o, 5, 17), b = SampleRun(o, 5, 17), c = SampleRun(o, 6, 17);
  EXPECT_EQ(a.x0, b.x0);
  EXPECT_EQ(a.xhat0, b.xhat0);
  EXPECT_EQ(a.reference.amplitude, b.reference.amplitude);
  EXPECT_EQ(a.masses, b.masses);
  EXPECT_NE(a.x0, c.x0);
}

// The envelope of SPEC's paper grid (nominal arm, delta in [0, pi]), read off its points as
// the Verifier does: g12 in [-1, 1], g* = g_ii - eps.
ModelEnvelope PaperGridEnvelope(bool input_gain) {
  const design::LambdaSet set = design::MakeSpecGrid(design::ParseGridSpec("paper:9,3,3"));
  ModelEnvelope e;
  e.available = true;
  e.source = set.description;
  e.coupling_lower = 1e300;
  e.coupling_upper = -1e300;
  e.input_gain = input_gain;
  e.g_lower.setConstant(1e300);
  e.g_upper.setConstant(-1e300);
  for (const auto& p : set.points) {
    e.coupling_lower = std::min(e.coupling_lower, p.H(0, 1));
    e.coupling_upper = std::max(e.coupling_upper, p.H(0, 1));
    e.g_lower = e.g_lower.cwiseMin(Eigen::Vector2d(p.g_star));
    e.g_upper = e.g_upper.cwiseMax(Eigen::Vector2d(p.g_star));
  }
  return e;
}

// g12 and g_ii of the drawn arm over a fine grid of poses, from the arm model itself
// (M^-1 of TwoLinkArm::Evaluate), independently of the closed forms the sampler uses.
void ArmGainsOverPoses(const RunScenario& s, double* g12_min, double* g12_max, Eigen::Vector2d* g_min,
                       Eigen::Vector2d* g_max) {
  robot::TwoLinkArmOptions ao;
  ao.m1 = s.masses(0);
  ao.m2 = s.masses(1);
  ao.l1 = s.lengths(0);
  ao.l2 = s.lengths(1);
  const robot::TwoLinkArm arm(ao);
  *g12_min = 1e300;
  *g12_max = -1e300;
  g_min->setConstant(1e300);
  g_max->setConstant(-1e300);
  robot::ModelTerms<2> t;
  for (int k = 0; k <= 720; ++k) {
    const double delta = -M_PI + 2 * M_PI * k / 720.0;  // q1 - q2 over a full turn, 0 and +-pi included
    arm.Evaluate(Eigen::Vector2d(0.3 + delta, 0.3), Eigen::Vector2d::Zero(), &t);
    *g12_min = std::min(*g12_min, t.G(0, 1));
    *g12_max = std::max(*g12_max, t.G(0, 1));
    *g_min = g_min->cwiseMin(Eigen::Vector2d(t.G.diagonal()));
    *g_max = g_max->cwiseMax(Eigen::Vector2d(t.G.diagonal()));
  }
}

TEST(RunSampling, EveryDrawnModelsCouplingLiesInsideTheCertifiedSet) {
  for (const bool input_gain : {false, true}) {
    SamplingOptions o = PaperLike();
    o.envelope = PaperGridEnvelope(input_gain);
    ASSERT_DOUBLE_EQ(o.envelope.coupling_lower, -1.0);
    ASSERT_DOUBLE_EQ(o.envelope.coupling_upper, 1.0);
    int rejected = 0, placed = 0, unrestricted_outside = 0;
    SamplingOptions free = PaperLike();
    for (int k = 0; k < 900; ++k) {
      const RunScenario s = SampleRun(o, 11, k);
      ASSERT_FALSE(s.outside_envelope);
      ASSERT_FALSE(s.nominal_fallback);
      double lo, hi;
      Eigen::Vector2d gmin, gmax;
      ArmGainsOverPoses(s, &lo, &hi, &gmin, &gmax);
      const double tol = 1e-12;
      ASSERT_GE(lo, o.envelope.coupling_lower - tol) << "run " << k;
      ASSERT_LE(hi, o.envelope.coupling_upper + tol) << "run " << k;
      if (input_gain)
        for (int i = 0; i < 2; ++i) {
          ASSERT_GE(gmin(i), o.envelope.g_lower(i) - tol) << "run " << k << " g" << i + 1;
          ASSERT_LE(gmax(i), o.envelope.g_upper(i) + tol) << "run " << k << " g" << i + 1;
        }
      for (int i = 0; i < 2; ++i) {  // still inside the tolerance box
        ASSERT_LE(std::abs(s.masses(i) / o.masses(i) - 1.0), o.mass_tolerance + 1e-12);
        ASSERT_LE(std::abs(s.lengths(i) / o.lengths(i) - 1.0), o.length_tolerance + 1e-12);
      }
      EXPECT_EQ(s.rejected_draws >= s.rejected_coupling && s.rejected_draws >= s.rejected_input_gain, true);
      rejected += s.rejected_draws;
      if (s.perturbation == PerturbationKind::kCouplingExtreme) {
        // At the set's extreme coupling, not beyond it: max |g12| = 1 (the box corner has 1.17).
        EXPECT_TRUE(s.placed_on_envelope);
        EXPECT_NEAR(std::max(-lo, hi), 1.0, 1e-9) << "run " << k;
        ++placed;
      }
      // Without the envelope, the same sampler leaves the set in a good share of the runs.
      double flo, fhi;
      Eigen::Vector2d fgmin, fgmax;
      ArmGainsOverPoses(SampleRun(free, 11, k), &flo, &fhi, &fgmin, &fgmax);
      unrestricted_outside += fhi > 1.0 + 1e-12;
    }
    EXPECT_GT(rejected, 100);
    EXPECT_EQ(placed, 300);
    EXPECT_GT(unrestricted_outside, 300);
  }
}

TEST(RunSampling, RejectedDrawsAreReproducibleAndFirstDrawsInsideAreUnchanged) {
  SamplingOptions o = PaperLike();
  o.envelope = PaperGridEnvelope(true);
  const SamplingOptions free = PaperLike();
  int same = 0;
  for (int k = 0; k < 200; ++k) {
    const RunScenario a = SampleRun(o, 5, k), b = SampleRun(o, 5, k);
    EXPECT_EQ(a.masses, b.masses);
    EXPECT_EQ(a.lengths, b.lengths);
    EXPECT_EQ(a.x0, b.x0);
    EXPECT_EQ(a.reference.amplitude, b.reference.amplitude);
    EXPECT_EQ(a.rejected_draws, b.rejected_draws);
    EXPECT_EQ(a.rejected_coupling, b.rejected_coupling);
    EXPECT_EQ(a.rejected_input_gain, b.rejected_input_gain);
    if (a.rejected_draws == 0 && !a.placed_on_envelope) {
      // The first draw was inside: the run is the one an unrestricted campaign draws.
      const RunScenario c = SampleRun(free, 5, k);
      EXPECT_EQ(a.masses, c.masses);
      EXPECT_EQ(a.x0, c.x0);
      ++same;
    }
  }
  EXPECT_GT(same, 20);
}

TEST(RunSampling, AnEnvelopeNothingFitsFallsBackAndSaysSo) {
  SamplingOptions o = PaperLike();
  o.envelope = PaperGridEnvelope(false);
  o.max_model_draws = 5;
  // Coupling at most 0.5: no arm within 10 % / 5 % of the nominal one (|g12| >= 0.86) fits,
  // nor the nominal arm: the last draw is kept and flagged.
  o.envelope.coupling_lower = -0.5;
  o.envelope.coupling_upper = 0.5;
  const RunScenario s = SampleRun(o, 1, 0);
  EXPECT_TRUE(s.outside_envelope);
  EXPECT_FALSE(s.nominal_fallback);
  EXPECT_EQ(s.rejected_draws, 5);
  EXPECT_EQ(s.rejected_coupling, 5);
  // A coupling the nominal arm fits exactly but no interior draw with m1 l1 l2 < 1 does:
  // after the draws the nominal arm is used.
  o.envelope.coupling_lower = -1.0;
  o.envelope.coupling_upper = 1.0;
  o.max_model_draws = 1;
  int fallbacks = 0;
  for (int k = 0; k < 40; ++k) {
    const RunScenario r = SampleRun(o, 1, k);
    EXPECT_FALSE(r.outside_envelope);
    if (r.nominal_fallback) {
      ++fallbacks;
      EXPECT_EQ(r.masses, o.masses);
      EXPECT_EQ(r.lengths, o.lengths);
    }
  }
  EXPECT_GT(fallbacks, 0);
  o.max_model_draws = 0;
  EXPECT_THROW(SampleRun(o, 1, 0), InputError);
}

TEST(RunSampling, OneSinusoidPerJointHasNoPhase) {
  SamplingOptions o = PaperLike();
  o.sinusoids = 1;
  o.setpoint_probability = 0.0;
  for (int k = 0; k < 20; ++k) {
    const RunScenario s = SampleRun(o, 3, k);
    ASSERT_EQ(s.reference.terms(), 1);
    EXPECT_EQ(s.reference.phase.cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(RunSampling, InvalidOptionsNameTheProblem) {
  SamplingOptions o = PaperLike();
  o.q0 = -1;
  try {
    SampleRun(o, 1, 0);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("q0"), std::string::npos);
  }
  o = PaperLike();
  o.state_upper(1) = 0.0;
  EXPECT_THROW(SampleRun(o, 1, 0), InputError);
  o = PaperLike();
  o.uncertainty_cases.clear();
  EXPECT_THROW(SampleRun(o, 1, 0), InputError);
}

}  // namespace
}  // namespace fzlmi::certify
