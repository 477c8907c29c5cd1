// design/envelope (fzlmi/design/envelope.hpp): the operating envelope type itself (its YAML
// reader is envelope_config_test.cpp): the reference-class words, the acceleration bound,
// IsValid's reasons (each naming the envelope key, with the values) for every kind of bad
// envelope, and Scaled's boxes computed by hand (about the centre, or about zero for errors).
#include "fzlmi/design/envelope.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

using testing::InputErrorOf;

OperatingEnvelope Valid() {
  OperatingEnvelope e;
  e.n = 2;
  e.q_min = Eigen::Vector2d(-0.5, -0.4);
  e.q_max = Eigen::Vector2d(0.5, 0.5);
  e.qd_max = Eigen::Vector2d(4.0, 3.0);
  e.reference = ReferenceClass::kBounded;
  e.r_min = Eigen::Vector2d(-0.3, -0.2);
  e.r_max = Eigen::Vector2d(0.1, 0.4);
  e.rd_max = Eigen::Vector2d(1.0, 0.5);
  e.rdd_max = Eigen::Vector2d(3.0, 4.0);
  e.e0_min = Eigen::Vector4d(0.01, -0.1, -0.02, 0.0);
  e.e0_max = Eigen::Vector4d(0.03, 0.1, 0.02, 0.0);
  e.xbar0_min = Eigen::Vector4d(-0.01, 0.0, 0.0, 0.0);
  e.xbar0_max = Eigen::Vector4d(0.01, 0.0, 0.0, 0.0);
  e.parameters.payload = {0.0, 0.05};
  return e;
}

std::string Why(const OperatingEnvelope& e) {
  std::string why;
  return e.IsValid(&why) ? "(valid)" : why;
}

TEST(ReferenceClass, WordsRoundTripAndOthersAreRefused) {
  for (const ReferenceClass c : {ReferenceClass::kSetPoint, ReferenceClass::kBounded})
    EXPECT_EQ(ParseReferenceClass(ToString(c)), c);
  EXPECT_STREQ(ToString(ReferenceClass::kSetPoint), "set_point");
  EXPECT_STREQ(ToString(ReferenceClass::kBounded), "bounded");
  EXPECT_EQ(InputErrorOf([] { ParseReferenceClass("setpoint"); }),
            "reference class 'setpoint': expected set_point or bounded");
}

TEST(OperatingEnvelope, AccelerationBoundIsTheEuclideanNorm) {
  OperatingEnvelope e = Valid();
  EXPECT_DOUBLE_EQ(e.AccelerationBound(), 5.0);  // |(3, 4)|
  e.rdd_max.resize(0);
  EXPECT_EQ(e.AccelerationBound(), 0.0);
}

TEST(OperatingEnvelope, AValidEnvelopeAndASetPointOne) {
  EXPECT_EQ(Why(Valid()), "(valid)");
  OperatingEnvelope s = Valid();
  s.reference = ReferenceClass::kSetPoint;
  s.rd_max.setZero();
  s.rdd_max.setZero();
  EXPECT_EQ(Why(s), "(valid)");
  // A reference box touching the position box is inside it.
  OperatingEnvelope t = Valid();
  t.r_min = t.q_min;
  t.r_max = t.q_max;
  EXPECT_EQ(Why(t), "(valid)");
}

TEST(OperatingEnvelope, EachReasonNamesItsKey) {
  struct Case {
    void (*edit)(OperatingEnvelope*);
    const char* why;
  };
  const Case cases[] = {
      {[](OperatingEnvelope* e) { e->n = 3; }, "envelope: only the two-link arm (n = 2) is supported so far, got n = 3"},
      {[](OperatingEnvelope* e) { e->q_min.resize(1); },
       "envelope.position: expected 2 values in lower and upper, got 1 and 2"},
      {[](OperatingEnvelope* e) { e->q_max(0) = NAN; }, "envelope.position: values must be finite"},
      {[](OperatingEnvelope* e) { e->q_min(1) = 0.6; },
       "envelope.position: lower[1] = 0.6 > upper[1] = 0.5 (an inverted box)"},
      {[](OperatingEnvelope* e) { e->qd_max(0) = 0.0; }, "envelope.velocity[0] = 0: must be finite and > 0"},
      {[](OperatingEnvelope* e) { e->qd_max.resize(3); }, "envelope.velocity: expected 2 values, got 3"},
      {[](OperatingEnvelope* e) { e->r_min(1) = 0.5; },
       "envelope.reference.position: lower[1] = 0.5 > upper[1] = 0.4 (an inverted box)"},
      {[](OperatingEnvelope* e) {
         e->reference = ReferenceClass::kSetPoint;
         e->r_max(0) = -0.4;
       },
       "envelope.reference.set_point: lower[0] = -0.3 > upper[0] = -0.4 (an inverted box)"},
      {[](OperatingEnvelope* e) { e->rd_max(1) = -0.5; }, "envelope.reference.velocity[1] = -0.5: must be finite and >= 0"},
      {[](OperatingEnvelope* e) { e->rdd_max(0) = INFINITY; },
       "envelope.reference.acceleration[0] = inf: must be finite and >= 0"},
      {[](OperatingEnvelope* e) { e->reference = ReferenceClass::kSetPoint; },
       "envelope.reference: a set point has zero velocity and acceleration"},
      {[](OperatingEnvelope* e) { e->r_min(1) = -0.45; },
       "envelope.reference: the reference box of joint 2 [-0.45, 0.4] is not inside envelope.position [-0.4, 0.5]"},
      {[](OperatingEnvelope* e) { e->r_max(0) = 0.6; },
       "envelope.reference: the reference box of joint 1 [-0.3, 0.6] is not inside envelope.position [-0.5, 0.5]"},
      {[](OperatingEnvelope* e) { e->rd_max(1) = 3.0; },
       "envelope.reference.velocity[1] = 3 is not below envelope.velocity[1] = 3"},
      {[](OperatingEnvelope* e) { e->e0_max.resize(2); },
       "envelope.initial.tracking_error: expected 4 values in lower and upper, got 4 and 2"},
      {[](OperatingEnvelope* e) { e->xbar0_min(3) = 1.0; },
       "envelope.initial.estimation_error: lower[3] = 1 > upper[3] = 0 (an inverted box)"},
  };
  for (const Case& c : cases) {
    OperatingEnvelope e = Valid();
    c.edit(&e);
    EXPECT_EQ(Why(e), c.why);
  }
  OperatingEnvelope p = Valid();
  p.parameters.m1 = {0.0, 1.0};  // a mass must be > 0
  EXPECT_EQ(Why(p).rfind("envelope.parameters: ", 0), 0u) << Why(p);
  p = Valid();
  p.parameters.payload = {-0.1, 0.05};
  EXPECT_EQ(Why(p).rfind("envelope.parameters: ", 0), 0u) << Why(p);
  EXPECT_FALSE(p.IsValid(nullptr));  // no reason asked for
}

void ExpectVec(const Eigen::VectorXd& got, const Eigen::VectorXd& want) {
  ASSERT_EQ(got.size(), want.size());
  for (Eigen::Index i = 0; i < want.size(); ++i) EXPECT_NEAR(got(i), want(i), 1e-15) << "entry " << i;
}

TEST(OperatingEnvelope, ScaledReferenceAboutTheBoxCentre) {
  const OperatingEnvelope e = Valid().Scaled("reference", 0.5);
  // [-0.3, 0.1]: centre -0.1, half-width 0.2 -> [-0.2, 0]; [-0.2, 0.4]: centre 0.1, 0.3 -> [-0.05, 0.25].
  ExpectVec(e.r_min, Eigen::Vector2d(-0.2, -0.05));
  ExpectVec(e.r_max, Eigen::Vector2d(0.0, 0.25));
  ExpectVec(e.rd_max, Eigen::Vector2d(0.5, 0.25));
  ExpectVec(e.rdd_max, Eigen::Vector2d(1.5, 2.0));
  ExpectVec(e.q_min, Valid().q_min);  // nothing else moves
  ExpectVec(e.e0_max, Valid().e0_max);
  EXPECT_EQ(e.parameters.payload.hi, 0.05);
  const OperatingEnvelope z = Valid().Scaled("reference", 0.0);
  ExpectVec(z.r_min, Eigen::Vector2d(-0.1, 0.1));  // the centre
  ExpectVec(z.r_max, Eigen::Vector2d(-0.1, 0.1));
}

TEST(OperatingEnvelope, ScaledErrorsPayloadAndVelocityAboutZero) {
  const OperatingEnvelope e = Valid().Scaled("initial_error", 2.0);
  ExpectVec(e.e0_min, Eigen::Vector4d(0.02, -0.2, -0.04, 0.0));  // not about the centre 0.02
  ExpectVec(e.e0_max, Eigen::Vector4d(0.06, 0.2, 0.04, 0.0));
  ExpectVec(e.xbar0_min, Eigen::Vector4d(-0.02, 0, 0, 0));
  ExpectVec(e.xbar0_max, Eigen::Vector4d(0.02, 0, 0, 0));
  ExpectVec(e.r_min, Valid().r_min);
  const OperatingEnvelope p = Valid().Scaled("payload", 3.0);
  EXPECT_EQ(p.parameters.payload.lo, 0.0);
  EXPECT_NEAR(p.parameters.payload.hi, 0.15, 1e-15);
  EXPECT_EQ(p.parameters.m1.lo, 1.0);
  const OperatingEnvelope v = Valid().Scaled("velocity", 1.5);
  ExpectVec(v.qd_max, Eigen::Vector2d(6.0, 4.5));
  ExpectVec(v.rd_max, Valid().rd_max);
  // Factor 1 changes nothing.
  for (const char* w : {"reference", "initial_error", "payload", "velocity"}) {
    const OperatingEnvelope one = Valid().Scaled(w, 1.0);
    ExpectVec(one.r_min, Valid().r_min);
    ExpectVec(one.e0_min, Valid().e0_min);
    ExpectVec(one.qd_max, Valid().qd_max);
    EXPECT_EQ(one.parameters.payload.hi, 0.05);
  }
  // A shrunken velocity bound can make the envelope invalid (reference velocity not below it).
  EXPECT_EQ(Why(Valid().Scaled("velocity", 0.1)),
            "envelope.reference.velocity[0] = 1 is not below envelope.velocity[0] = 0.4");
}

TEST(OperatingEnvelope, ScaledRefusesUnknownQuantitiesAndBadFactors) {
  EXPECT_EQ(InputErrorOf([] { Valid().Scaled("mass", 2.0); }),
            "envelope scaling: unknown quantity 'mass' (expected reference, initial_error, payload, velocity)");
  EXPECT_EQ(InputErrorOf([] { Valid().Scaled("payload", -1.0); }), "envelope scaling: factor must be finite and >= 0");
  EXPECT_EQ(InputErrorOf([] { Valid().Scaled("payload", NAN); }), "envelope scaling: factor must be finite and >= 0");
  EXPECT_EQ(InputErrorOf([] { Valid().Scaled("payload", INFINITY); }),
            "envelope scaling: factor must be finite and >= 0");
}

}  // namespace
}  // namespace fzlmi::design
