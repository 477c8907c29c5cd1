// sim/reference: the references of section 5 (regulation, q_r,i = offset_i + a_i sin(w_i t + p_i)),
// their derivatives, the paired sin/cos evaluation and IsValid's reasons.
#include "fzlmi/sim/reference.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

namespace fzlmi::sim {
namespace {

TEST(Reference, PaperDefaults) {
  const Reference r = Reference::Paper(2, Reference::Kind::kTracking);
  EXPECT_EQ(r.kind, Reference::Kind::kTracking);
  EXPECT_EQ(r.joints(), 2);
  EXPECT_EQ(r.set_point, Eigen::Vector2d(0, 0));
  EXPECT_EQ(r.amplitude, Eigen::Vector2d(2, 2));
  EXPECT_EQ(r.frequency, Eigen::Vector2d(3, 3));
  EXPECT_EQ(r.offset, Eigen::Vector2d(0, 0));
  EXPECT_FALSE(r.HasPhase());
  std::string why;
  EXPECT_TRUE(r.IsValid(&why)) << why;
  EXPECT_EQ(Reference::Paper(5, Reference::Kind::kRegulation).joints(), 5);
}

TEST(Reference, KindNames) {
  EXPECT_STREQ(ToString(Reference::Kind::kRegulation), "regulation");
  EXPECT_STREQ(ToString(Reference::Kind::kTracking), "tracking");
}

TEST(Reference, RegulationHoldsTheSetPointWithZeroDerivatives) {
  Reference r = Reference::Paper(3, Reference::Kind::kRegulation);
  r.set_point = Eigen::Vector3d(0.25, -1.5, 2.0);
  r.amplitude.setConstant(7.0);  // tracking fields play no part in regulation
  double q[3], qd[3], qdd[3];
  for (double t : {0.0, 0.37, 12.0}) {
    r.Evaluate(t, q, qd, qdd);
    for (int i = 0; i < 3; ++i) {
      EXPECT_EQ(q[i], r.set_point[i]);
      EXPECT_EQ(qd[i], 0.0);
      EXPECT_EQ(qdd[i], 0.0);
    }
  }
}

TEST(Reference, PaperTrackingIsTwoSinThreeT) {
  // q_r = 2 sin 3t, qd_r = 6 cos 3t, qdd_r = -18 sin 3t (section 5).
  const Reference r = Reference::Paper(2, Reference::Kind::kTracking);
  double q[2], qd[2], qdd[2];
  for (double t : {0.0, 0.1, 0.5236, 1.0, 7.25}) {
    r.Evaluate(t, q, qd, qdd);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(q[i], 2 * std::sin(3 * t), 1e-14) << "t = " << t;
      EXPECT_NEAR(qd[i], 6 * std::cos(3 * t), 1e-13) << "t = " << t;
      EXPECT_NEAR(qdd[i], -18 * std::sin(3 * t), 1e-13) << "t = " << t;
    }
  }
  r.Evaluate(0.0, q, qd, qdd);
  EXPECT_EQ(q[0], 0.0);
  EXPECT_EQ(qd[0], 6.0);
}

TEST(Reference, OffsetAmplitudeFrequencyAndPhasePerJoint) {
  // Three joints: one pair and a joint on its own, each with its own figures.
  Reference r = Reference::Paper(3, Reference::Kind::kTracking);
  r.offset = Eigen::Vector3d(0.5, -0.25, 1.0);
  r.amplitude = Eigen::Vector3d(1.0, 0.5, 3.0);
  r.frequency = Eigen::Vector3d(2.0, 5.0, 0.5);
  r.phase = Eigen::Vector3d(0.3, -1.0, 2.0);
  std::string why;
  ASSERT_TRUE(r.IsValid(&why)) << why;
  EXPECT_TRUE(r.HasPhase());
  double q[3], qd[3], qdd[3];
  const double t = 0.8;
  r.Evaluate(t, q, qd, qdd);
  for (int i = 0; i < 3; ++i) {
    const double a = r.amplitude[i], w = r.frequency[i], arg = w * t + r.phase[i];
    EXPECT_NEAR(q[i], r.offset[i] + a * std::sin(arg), 1e-14) << "joint " << i;
    EXPECT_NEAR(qd[i], a * w * std::cos(arg), 1e-13) << "joint " << i;
    EXPECT_NEAR(qdd[i], -a * w * w * std::sin(arg), 1e-13) << "joint " << i;
  }
}

TEST(Reference, DerivativesAgreeWithCentralDifferences) {
  Reference r = Reference::Paper(2, Reference::Kind::kTracking);
  r.phase = Eigen::Vector2d(0.4, -0.9);
  r.frequency = Eigen::Vector2d(3.0, 1.7);
  const double t = 1.3, h = 1e-5;
  double qp[2], qdp[2], qddp[2], qm[2], qdm[2], qddm[2], q[2], qd[2], qdd[2];
  r.Evaluate(t + h, qp, qdp, qddp);
  r.Evaluate(t - h, qm, qdm, qddm);
  r.Evaluate(t, q, qd, qdd);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(qd[i], (qp[i] - qm[i]) / (2 * h), 1e-8);
    EXPECT_NEAR(qdd[i], (qdp[i] - qdm[i]) / (2 * h), 1e-7);
    // q'' = -w^2 (q - offset) for a sinusoid.
    EXPECT_NEAR(qdd[i], -r.frequency[i] * r.frequency[i] * (q[i] - r.offset[i]), 1e-13);
  }
}

TEST(Reference, ASharedSetOfFiguresGivesTheSameValueOnEveryJoint) {
  // The header's promise: the same (w, p) gives the same bits whichever joint or pair it is on,
  // including the lone fifth joint evaluated in a pair with itself.
  Reference r = Reference::Paper(5, Reference::Kind::kTracking);
  r.phase = Eigen::VectorXd::Constant(5, 0.7);
  double q[5], qd[5], qdd[5];
  for (double t : {0.0, 0.123, 4.56}) {
    r.Evaluate(t, q, qd, qdd);
    for (int i = 1; i < 5; ++i) {
      EXPECT_EQ(q[i], q[0]) << "t = " << t << ", joint " << i;
      EXPECT_EQ(qd[i], qd[0]) << "t = " << t << ", joint " << i;
      EXPECT_EQ(qdd[i], qdd[0]) << "t = " << t << ", joint " << i;
    }
  }
}

TEST(Reference, AZeroPhaseGivesTheValuesOfNoPhase) {
  const Reference plain = Reference::Paper(2, Reference::Kind::kTracking);
  Reference zero = plain;
  zero.phase = Eigen::Vector2d::Zero();
  double q1[2], qd1[2], qdd1[2], q2[2], qd2[2], qdd2[2];
  for (double t : {0.05, 0.9, 3.3}) {
    plain.Evaluate(t, q1, qd1, qdd1);
    zero.Evaluate(t, q2, qd2, qdd2);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(q1[i], q2[i]);
      EXPECT_EQ(qd1[i], qd2[i]);
      EXPECT_EQ(qdd1[i], qdd2[i]);
    }
  }
  // A phase of pi/2 turns sin into cos.
  Reference quarter = plain;
  quarter.phase = Eigen::Vector2d::Constant(M_PI / 2);
  quarter.Evaluate(0.0, q2, qd2, qdd2);
  EXPECT_NEAR(q2[0], 2.0, 1e-15);
  EXPECT_NEAR(qd2[0], 0.0, 1e-14);
  EXPECT_NEAR(qdd2[0], -18.0, 1e-13);
}

TEST(Reference, IsValidSaysWhatIsWrong) {
  std::string why;
  Reference empty;
  EXPECT_FALSE(empty.IsValid(&why));
  EXPECT_EQ(why, "set_point, amplitude, frequency and offset need one entry per joint");
  EXPECT_FALSE(empty.IsValid(nullptr));  // no reason wanted: still false, no crash

  Reference r = Reference::Paper(2, Reference::Kind::kTracking);
  r.frequency = Eigen::Vector3d(1, 2, 3);
  why.clear();
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "set_point, amplitude, frequency and offset need one entry per joint");

  r = Reference::Paper(2, Reference::Kind::kTracking);
  r.phase = Eigen::Vector3d(0, 0, 0);
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "phase needs one entry per joint (or none)");

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (int field = 0; field < 5; ++field) {
    r = Reference::Paper(2, Reference::Kind::kRegulation);
    r.phase = Eigen::Vector2d::Zero();
    Eigen::VectorXd* v[] = {&r.set_point, &r.amplitude, &r.frequency, &r.offset, &r.phase};
    (*v[field])(1) = field % 2 ? inf : nan;
    why.clear();
    EXPECT_FALSE(r.IsValid(&why)) << "field " << field;
    EXPECT_EQ(why, "reference values must be finite") << "field " << field;
  }
}

}  // namespace
}  // namespace fzlmi::sim
