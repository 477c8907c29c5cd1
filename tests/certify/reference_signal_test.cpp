// certify/reference_signal: q_r,i(t) = c_i + sum_k a_ik sin(w_ik t + p_ik), its derivatives, the
// bound sqrt(sum_i (sum_k |a_ik| w_ik^2)^2) on |qdd_r|, IsValid's reasons and the conversion
// to the simulator's reference.
#include "fzlmi/certify/reference_signal.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"

namespace fzlmi::certify {
namespace {

// Two joints, two sinusoids each.
ReferenceSignal TwoByTwo() {
  ReferenceSignal r;
  r.offset = Eigen::Vector2d(0.1, -0.3);
  r.amplitude.resize(2, 2);
  r.amplitude << 1.0, 0.5, -2.0, 0.0;
  r.frequency.resize(2, 2);
  r.frequency << 2.0, 4.0, 1.0, 3.0;
  r.phase.resize(2, 2);
  r.phase << 0.0, 0.7, -0.2, 1.0;
  return r;
}

TEST(ReferenceSignal, EvaluatesTheSumOfSinusoids) {
  const ReferenceSignal r = TwoByTwo();
  std::string why;
  ASSERT_TRUE(r.IsValid(&why)) << why;
  EXPECT_EQ(r.joints(), 2);
  EXPECT_EQ(r.terms(), 2);
  EXPECT_FALSE(r.IsSetPoint());
  Eigen::VectorXd q, qd, qdd;
  const double t = 0.9;
  r.Evaluate(t, &q, &qd, &qdd);
  ASSERT_EQ(q.size(), 2);
  EXPECT_NEAR(q(0), 0.1 + std::sin(2 * t) + 0.5 * std::sin(4 * t + 0.7), 1e-15);
  EXPECT_NEAR(qd(0), 2 * std::cos(2 * t) + 0.5 * 4 * std::cos(4 * t + 0.7), 1e-14);
  EXPECT_NEAR(qdd(0), -4 * std::sin(2 * t) - 0.5 * 16 * std::sin(4 * t + 0.7), 1e-14);
  EXPECT_NEAR(q(1), -0.3 - 2 * std::sin(t - 0.2), 1e-15);
  EXPECT_NEAR(qd(1), -2 * std::cos(t - 0.2), 1e-14);
  EXPECT_NEAR(qdd(1), 2 * std::sin(t - 0.2), 1e-14);
}

TEST(ReferenceSignal, AccelerationBound) {
  // Joint 1: 1 * 2^2 + 0.5 * 4^2 = 12; joint 2: |-2| * 1 + 0 * 9 = 2.
  const ReferenceSignal r = TwoByTwo();
  EXPECT_DOUBLE_EQ(r.AccelerationBound(), std::sqrt(12.0 * 12.0 + 2.0 * 2.0));
  // It bounds |qdd_r(t)|, and is nearly reached when the terms line up.
  double worst = 0;
  Eigen::VectorXd q, qd, qdd;
  for (int k = 0; k <= 20000; ++k) {
    r.Evaluate(k * 1e-3, &q, &qd, &qdd);
    worst = std::max(worst, qdd.norm());
  }
  EXPECT_LE(worst, r.AccelerationBound());
  EXPECT_GT(worst, 0.9 * r.AccelerationBound());
  EXPECT_EQ(ReferenceSignal::SetPoint(Eigen::Vector2d(1, 2)).AccelerationBound(), 0.0);
}

TEST(ReferenceSignal, SetPoint) {
  const ReferenceSignal r = ReferenceSignal::SetPoint(Eigen::Vector3d(0.5, -1.0, 2.0));
  std::string why;
  EXPECT_TRUE(r.IsValid(&why)) << why;
  EXPECT_TRUE(r.IsSetPoint());
  EXPECT_EQ(r.terms(), 0);
  Eigen::VectorXd q, qd, qdd;
  r.Evaluate(3.7, &q, &qd, &qdd);
  EXPECT_EQ(q, Eigen::Vector3d(0.5, -1.0, 2.0));
  EXPECT_EQ(qd, Eigen::Vector3d::Zero());
  EXPECT_EQ(qdd, Eigen::Vector3d::Zero());
  // Sinusoids of amplitude 0 are a set point too.
  ReferenceSignal z = TwoByTwo();
  z.amplitude.setZero();
  EXPECT_TRUE(z.IsSetPoint());
}

TEST(ReferenceSignal, IsValidSaysWhatIsWrong) {
  std::string why;
  EXPECT_FALSE(ReferenceSignal{}.IsValid(&why));
  EXPECT_EQ(why, "reference: no joint");
  ReferenceSignal r = TwoByTwo();
  r.phase.resize(2, 1);
  r.phase.setZero();
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "reference: amplitude, frequency and phase must all be n x K");
  r = TwoByTwo();
  r.frequency.resize(3, 2);
  r.frequency.setOnes();
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "reference: amplitude, frequency and phase must all be n x K");
  r = TwoByTwo();
  r.offset(1) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "reference: a value is not finite");
  r = TwoByTwo();
  r.phase(0, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "reference: a value is not finite");
  r = TwoByTwo();
  r.frequency(1, 1) = -0.5;
  EXPECT_FALSE(r.IsValid(&why));
  EXPECT_EQ(why, "reference: a frequency is negative");
  r.frequency(1, 1) = 0.0;  // a constant term is allowed
  EXPECT_TRUE(r.IsValid(nullptr));
}

TEST(ReferenceSignal, ToSimulatorReference) {
  // A set point: regulation to the offset.
  const sim::Reference sp = ReferenceSignal::SetPoint(Eigen::Vector2d(0.2, -0.4)).ToSimulatorReference();
  EXPECT_EQ(sp.kind, sim::Reference::Kind::kRegulation);
  EXPECT_EQ(sp.set_point, Eigen::Vector2d(0.2, -0.4));
  // One sinusoid per joint: tracking with the same values (the simulator's paired sin/cos
  // agrees with std::sin to rounding).
  ReferenceSignal one;
  one.offset = Eigen::Vector2d(0.1, -0.3);
  one.amplitude = Eigen::Vector2d(1.0, 0.5);
  one.frequency = Eigen::Vector2d(2.0, 3.0);
  one.phase = Eigen::Vector2d(0.0, 0.0);
  sim::Reference tr = one.ToSimulatorReference();
  EXPECT_EQ(tr.kind, sim::Reference::Kind::kTracking);
  EXPECT_FALSE(tr.HasPhase());  // all phases 0: no phase, as before phases existed
  EXPECT_EQ(tr.offset, one.offset);
  one.phase = Eigen::Vector2d(0.0, 1.2);
  tr = one.ToSimulatorReference();
  ASSERT_TRUE(tr.HasPhase());
  EXPECT_EQ(tr.phase, Eigen::Vector2d(0.0, 1.2));
  std::string why;
  EXPECT_TRUE(tr.IsValid(&why)) << why;
  for (double t : {0.0, 0.33, 2.0}) {
    Eigen::VectorXd q, qd, qdd;
    one.Evaluate(t, &q, &qd, &qdd);
    double sq[2], sqd[2], sqdd[2];
    tr.Evaluate(t, sq, sqd, sqdd);
    for (int i = 0; i < 2; ++i) {
      EXPECT_NEAR(sq[i], q(i), 1e-14);
      EXPECT_NEAR(sqd[i], qd(i), 1e-13);
      EXPECT_NEAR(sqdd[i], qdd(i), 1e-13);
    }
  }
  // Two sinusoids per joint cannot be simulated.
  EXPECT_EQ(testing::InputErrorOf([] { TwoByTwo().ToSimulatorReference(); }),
            "verify: a reference with more than one sinusoid per joint cannot be simulated (sampling.sinusoids must be 1)");
  ReferenceSignal flat = TwoByTwo();
  flat.amplitude.setZero();
  EXPECT_EQ(flat.ToSimulatorReference().set_point, flat.offset);
}

}  // namespace
}  // namespace fzlmi::certify
