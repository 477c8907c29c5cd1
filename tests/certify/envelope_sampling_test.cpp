// Runs of an envelope campaign are drawn from the envelope and from nothing else: every drawn
// quantity in its interval, references of the bounded class inside their position box and
// below their velocity and acceleration bounds at every t (as the simulator evaluates them),
// the run kinds cycling, and everything a function of (seed, index).
#include "fzlmi/certify/envelope_sampling.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::certify {
namespace {

design::OperatingEnvelope ShippedEnvelope() {
  const io::Config c = io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_certified.yaml");
  return design::ReadEnvelopeSetup(c.Root(), {}).envelope;
}

// A bounded-reference envelope with every parameter a proper interval (tau_c's frequency too,
// so that the arm's sin(w q) is not an integer multiple).
design::OperatingEnvelope BoundedEnvelope() {
  design::OperatingEnvelope e = ShippedEnvelope();
  e.reference = design::ReferenceClass::kBounded;
  e.q_min = Eigen::Vector2d(-0.8, -0.6);
  e.q_max = Eigen::Vector2d(0.7, 0.9);
  e.r_min = Eigen::Vector2d(-0.5, -0.1);
  e.r_max = Eigen::Vector2d(0.3, 0.6);
  e.qd_max = Eigen::Vector2d(5.0, 6.0);
  e.rd_max = Eigen::Vector2d(1.5, 0.4);
  e.rdd_max = Eigen::Vector2d(3.0, 8.0);
  e.e0_min = Eigen::Vector4d(-0.02, -0.1, -0.03, 0.0);
  e.e0_max = Eigen::Vector4d(0.01, 0.1, 0.03, 0.2);
  e.xbar0_min = Eigen::Vector4d(-0.001, -0.05, 0.0, -0.02);
  e.xbar0_max = Eigen::Vector4d(0.002, 0.05, 0.0, 0.01);
  e.parameters.frequency[0] = {2.7, 3.3};
  e.parameters.frequency[1] = {1.9, 2.2};
  e.parameters.uncertainty = robot::UncertaintySelection::kTauC;
  std::string why;
  EXPECT_TRUE(e.IsValid(&why)) << why;
  return e;
}

void ExpectIn(double x, const robot::Interval& iv, const std::string& what) {
  EXPECT_GE(x, iv.lo) << what;
  EXPECT_LE(x, iv.hi) << what;
}

bool AtAnEnd(double x, const robot::Interval& iv) { return x == iv.lo || x == iv.hi; }

void ExpectRunInsideEnvelope(const design::OperatingEnvelope& env, const EnvelopeRun& r) {
  const std::string at = "run " + std::to_string(r.index);
  const auto& p = env.parameters;
  const auto& a = r.arm;
  ExpectIn(a.m1, p.m1, at + " m1");
  ExpectIn(r.link_mass2, p.m2, at + " m2");
  ExpectIn(r.payload, p.payload, at + " payload");
  EXPECT_EQ(a.m2, r.link_mass2 + r.payload) << at << ": the payload adds to m2";
  ExpectIn(a.l1, p.l1, at + " l1");
  ExpectIn(a.l2, p.l2, at + " l2");
  for (int i = 0; i < 2; ++i) {
    ExpectIn(a.viscous(i), p.viscous[i], at + " viscous");
    ExpectIn(a.amplitude(i), p.amplitude[i], at + " amplitude");
    ExpectIn(a.frequency(i), p.frequency[i], at + " frequency");
    ExpectIn(a.coulomb(i), p.coulomb[i], at + " coulomb");
  }
  EXPECT_EQ(a.uncertainty, p.uncertainty) << at << ": the envelope's disturbance terms act in every run";
  EXPECT_EQ(a.variant, p.variant);
  EXPECT_EQ(a.gravity, p.gravity);
  EXPECT_EQ(a.sign_smoothing, p.sign_smoothing);
  for (int k = 0; k < 4; ++k) {
    ExpectIn(r.e0(k), {env.e0_min(k), env.e0_max(k)}, at + " e0");
    ExpectIn(r.xbar0(k), {env.xbar0_min(k), env.xbar0_max(k)}, at + " xbar0");
  }
  // x(0) = x_r(0) - e(0), x-hat(0) = x(0) - x-bar(0), with x_r(0) as the simulator has it.
  EXPECT_EQ(r.x0, ReferenceState0(r.reference) - r.e0) << at;
  EXPECT_EQ(r.xhat0, r.x0 - r.xbar0) << at;

  // The reference at every t, as the simulator evaluates it.
  const sim::Reference ref = r.reference.ToSimulatorReference();
  if (env.reference == design::ReferenceClass::kSetPoint) {
    EXPECT_TRUE(r.reference.IsSetPoint()) << at;
    EXPECT_EQ(ref.kind, sim::Reference::Kind::kRegulation);
  }
  const double slack = 1e-12;
  for (int k = 0; k <= 4000; ++k) {
    const double t = 0.0125 * k;  // 0 .. 50 s
    double q[2], qd[2], qdd[2];
    ref.Evaluate(t, q, qd, qdd);
    for (int i = 0; i < 2; ++i) {
      EXPECT_GE(q[i], env.r_min(i) - slack) << at << " t " << t;
      EXPECT_LE(q[i], env.r_max(i) + slack) << at << " t " << t;
      EXPECT_LE(std::abs(qd[i]), env.rd_max(i) + slack) << at << " t " << t;
      EXPECT_LE(std::abs(qdd[i]), env.rdd_max(i) + slack) << at << " t " << t;
    }
  }
  // And in closed form, for every t (not only the grid's).
  if (!r.reference.IsSetPoint()) {
    for (int i = 0; i < 2; ++i) {
      const double c = r.reference.offset(i), amp = r.reference.amplitude(i, 0), w = r.reference.frequency(i, 0);
      EXPECT_GE(amp, 0.0);
      EXPECT_GE(c - amp, env.r_min(i) - slack) << at;
      EXPECT_LE(c + amp, env.r_max(i) + slack) << at;
      EXPECT_LE(amp * w, env.rd_max(i) + slack) << at;
      EXPECT_LE(amp * w * w, env.rdd_max(i) + slack) << at;
    }
  }
}

TEST(EnvelopeSampling, ShippedSetPointEnvelopeEveryDrawInItsInterval) {
  const design::OperatingEnvelope env = ShippedEnvelope();
  ASSERT_EQ(env.reference, design::ReferenceClass::kSetPoint);
  const EnvelopeSamplingOptions o;
  int vertex_runs = 0, extreme_e0 = 0;
  for (int k = 0; k < 90; ++k) {
    const EnvelopeRun r = SampleEnvelopeRun(env, o, 1, k);
    EXPECT_EQ(r.kind, static_cast<EnvelopeDrawKind>(k % 3));
    ExpectRunInsideEnvelope(env, r);
    const auto& p = env.parameters;
    if (r.kind != EnvelopeDrawKind::kInterior) {
      // Vertex draws: every parameter at an end of its interval.
      EXPECT_TRUE(AtAnEnd(r.arm.m1, p.m1) && AtAnEnd(r.link_mass2, p.m2) && AtAnEnd(r.payload, p.payload) &&
                  AtAnEnd(r.arm.l1, p.l1) && AtAnEnd(r.arm.l2, p.l2) && AtAnEnd(r.arm.coulomb(1), p.coulomb[1]))
          << k;
      ++vertex_runs;
    } else {
      EXPECT_FALSE(AtAnEnd(r.arm.m1, p.m1)) << k;  // interior (the box is not a point)
    }
    if (r.kind == EnvelopeDrawKind::kExtreme) {
      bool all = true;
      for (int i = 0; i < 4; ++i) all &= r.e0(i) == env.e0_min(i) || r.e0(i) == env.e0_max(i);
      for (int i = 0; i < 2; ++i) all &= r.reference.offset(i) == env.r_min(i) || r.reference.offset(i) == env.r_max(i);
      extreme_e0 += all;
    }
  }
  EXPECT_EQ(vertex_runs, 60);
  EXPECT_EQ(extreme_e0, 30);
}

TEST(EnvelopeSampling, BoundedReferencesRespectTheirBoundsAtEveryTime) {
  const design::OperatingEnvelope env = BoundedEnvelope();
  EnvelopeSamplingOptions o;
  int tracking = 0, at_acceleration_bound = 0;
  for (int k = 0; k < 60; ++k) {
    const EnvelopeRun r = SampleEnvelopeRun(env, o, 7, k);
    ExpectRunInsideEnvelope(env, r);
    if (!r.reference.IsSetPoint()) ++tracking;
    if (r.kind == EnvelopeDrawKind::kExtreme) {
      // The extreme runs use the largest |qdd_r| the bounds allow (up to the rounding room):
      // joint 1 reaches rdd_max at w = sqrt(rdd_max / h) inside the frequency range.
      const double a = r.reference.amplitude(0, 0), w = r.reference.frequency(0, 0);
      at_acceleration_bound += std::abs(a * w * w - env.rdd_max(0)) <= 1e-6 * env.rdd_max(0);
    }
    // Phases are drawn, so q_r(0) is not always the centre.
    EXPECT_GE(r.reference.phase.minCoeff(), 0.0);
    EXPECT_LT(r.reference.phase.maxCoeff(), 2.0 * std::numbers::pi);
  }
  EXPECT_EQ(tracking, 60);
  EXPECT_EQ(at_acceleration_bound, 20);
  // A narrow frequency range keeps every frequency in it.
  o.frequency_min = 0.5;
  o.frequency_max = 0.6;
  for (int k = 0; k < 30; ++k) {
    const EnvelopeRun r = SampleEnvelopeRun(env, o, 3, k);
    ExpectRunInsideEnvelope(env, r);
    EXPECT_GE(r.reference.frequency.minCoeff(), 0.5);
    EXPECT_LE(r.reference.frequency.maxCoeff(), 0.6);
  }
}

TEST(EnvelopeSampling, ARunIsAFunctionOfSeedAndIndexOnly) {
  const design::OperatingEnvelope env = BoundedEnvelope();
  const EnvelopeSamplingOptions o;
  const EnvelopeRun a = SampleEnvelopeRun(env, o, 11, 5);
  SampleEnvelopeRun(env, o, 11, 4);  // nothing carries over between draws
  const EnvelopeRun b = SampleEnvelopeRun(env, o, 11, 5);
  EXPECT_EQ(a.x0, b.x0);
  EXPECT_EQ(a.xhat0, b.xhat0);
  EXPECT_EQ(a.reference.phase, b.reference.phase);
  EXPECT_EQ(a.arm.m1, b.arm.m1);
  EXPECT_EQ(a.payload, b.payload);
  std::set<double> m1;
  for (int k = 0; k < 12; k += 3) m1.insert(SampleEnvelopeRun(env, o, 11, k).arm.m1);  // interior runs differ
  EXPECT_EQ(m1.size(), 4u);
  EXPECT_NE(SampleEnvelopeRun(env, o, 12, 5).x0, a.x0);
}

TEST(EnvelopeSampling, InvalidInputIsRefused) {
  const design::OperatingEnvelope env = BoundedEnvelope();
  EnvelopeSamplingOptions o;
  o.frequency_min = 0.0;
  EXPECT_THROW(SampleEnvelopeRun(env, o, 1, 0), InputError);
  o = {};
  o.amplitude_fraction_max = 1.5;
  EXPECT_THROW(SampleEnvelopeRun(env, o, 1, 0), InputError);
  design::OperatingEnvelope bad = env;
  bad.e0_min(0) = 1.0;  // inverted box
  EXPECT_THROW(SampleEnvelopeRun(bad, {}, 1, 0), InputError);
  EXPECT_THROW(SampleEnvelopeRun(env, {}, 1, -1), InputError);
}

}  // namespace
}  // namespace fzlmi::certify
