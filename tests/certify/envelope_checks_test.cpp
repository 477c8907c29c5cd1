// The checks of an envelope campaign on hand-made samples: each ratio against its formula,
// violations counted where a claim or a premise fails (and only there), the cell lookup, the
// ultimate level, and the error-model residual, which is at rounding level exactly when the
// sample follows the control law (both loops) and large otherwise.
#include "fzlmi/certify/envelope_checks.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <cmath>
#include <limits>
#include <utility>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::certify {
namespace {

using design::EnvelopeLoop;

// A certificate by hand: the shipped envelope, 2 x 2 cells (the cell q1 >= 0, q2 >= 0 with a
// G12 interval of its own), made-up ellipsoids. Not a proof of anything: the checks only read it.
design::EnvelopeCertificate Synthetic(EnvelopeLoop loop) {
  design::EnvelopeCertificate c;
  const io::Config cfg = io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_certified.yaml");
  c.envelope = design::ReadEnvelopeSetup(cfg.Root(), {}).envelope;
  c.verdict = design::Verdict::kCertified;
  c.loop = loop;
  c.controller.gains.pd = (Eigen::MatrixXd(2, 2) << 16, 8, 25, 10).finished();
  c.controller.gains.observer = (Eigen::MatrixXd(2, 2) << 50, 2500, 60, 3600).finished();
  c.controller.f_M = 2.0;
  c.controller.g_m = Eigen::Vector2d(0.8, 1.6);
  c.controller.g_M = Eigen::Vector2d(1.0, 2.0);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      robot::InputMatrixCell cell;
      cell.q[0] = a == 0 ? robot::Interval{-0.5, 0.0} : robot::Interval{0.0, 0.5};
      cell.q[1] = b == 0 ? robot::Interval{-0.5, 0.0} : robot::Interval{0.0, 0.5};
      cell.G[0][0] = {0.8, 1.2};
      cell.G[1][1] = {1.5, 2.5};
      cell.G[0][1] = cell.G[1][0] = a == 1 && b == 1 ? robot::Interval{-1.0, -0.9} : robot::Interval{-0.95, -0.5};
      c.cells.push_back(cell);
    }
  for (const auto& [name, value] : {std::pair<const char*, double>{"drift", 40.0}, {"input_gain_norm", 5.0}}) {
    design::Premise p;
    p.name = name;
    p.value = value;
    c.premises.push_back(p);
  }
  c.a0 = 50.0;
  c.q0 = 0.0;
  const int N = loop == EnvelopeLoop::kObserver ? 8 : 4;
  for (auto* e : {&c.invariant, &c.ultimate}) {
    Eigen::VectorXd d(N);
    for (int i = 0; i < N; ++i) d(i) = 1.0 + i;
    e->P = d.asDiagonal();
    e->alpha = 2.0;
    e->beta_a = 1.5;
    e->beta_r = 0.0;
    e->e_bound = 1.0;
    e->z_bound = 1.2;
    e->u_bound = 100.0;
    e->e_q_reach = Eigen::Vector2d(0.5, 0.4);
    e->e_qd_reach = Eigen::Vector2d(0.9, 0.8);
    e->k_reach = 20.0;
    e->d_max = 1.25;
    e->verified = true;
  }
  c.ultimate.P *= 4.0;
  c.ultimate.alpha = 3.0;
  c.ultimate.e_bound = 0.5;
  return c;
}

// A sample that follows the control law of the loop: u = D (qdd_r - f-hat + K e_used).
EnvelopeSample LawSample(const EnvelopeClaims& k, const Eigen::Vector4d& e, const Eigen::Vector4d& xbar, double t = 0.1) {
  EnvelopeSample s;
  s.t = t;
  s.x_r << 0.2, 0.0, -0.1, 0.0;
  s.qdd_r << 0.0, 0.0;
  s.x = s.x_r - e;
  s.x_hat = s.x - xbar;
  s.f_hat << 0.3, -0.4;
  s.g_hat_raw << 0.9, 1.8;
  s.g_hat = s.g_hat_raw;
  s.G << 1.0, -0.7, -0.7, 2.0;
  s.F << -3.0, 12.0;
  s.d << 1.5, -0.5;
  const Eigen::Vector4d e_used = k.loop == EnvelopeLoop::kObserver ? Eigen::Vector4d(e + xbar) : e;
  for (int i = 0; i < 2; ++i)
    s.u(i) = (s.qdd_r(i) - s.f_hat(i) + k.K(i, 0) * e_used(2 * i) + k.K(i, 1) * e_used(2 * i + 1)) / s.g_hat(i);
  return s;
}

double Last(const EnvelopeRunChecker& c, EnvelopeCheck k) { return c.last_ratio(k); }

// The checker takes e = x_r - x and x-bar = x - x-hat from the sample's states, which round
// differently from the e and x-bar the sample was built from: compare to a relative 1e-13.
#define EXPECT_CLOSE(a, b) EXPECT_NEAR(a, b, 1e-13 * std::abs(b))

TEST(EnvelopeChecks, RatiosFollowTheirFormulas) {
  const design::EnvelopeCertificate cert = Synthetic(EnvelopeLoop::kStateFeedback);
  const EnvelopeClaims k = EnvelopeClaims::From(cert);
  const Eigen::Vector4d e(0.01, -0.2, 0.02, 0.1), xbar = Eigen::Vector4d::Zero();
  EnvelopeRunChecker c(k, e);
  const EnvelopeSample s = LawSample(k, e, xbar);
  c.Observe(s);
  const Eigen::VectorXd z = e;
  const double v1 = z.dot(cert.invariant.P * z);
  EXPECT_CLOSE(Last(c, EnvelopeCheck::kInvariantSet), v1);
  EXPECT_CLOSE(Last(c, EnvelopeCheck::kInvariantError), e.norm() / 1.0);
  EXPECT_CLOSE(Last(c, EnvelopeCheck::kInvariantInput), s.u.norm() / 100.0);
  EXPECT_CLOSE(Last(c, EnvelopeCheck::kInvariantReach), std::max({0.01 / 0.5, 0.2 / 0.9, 0.02 / 0.4, 0.1 / 0.8}));
  EXPECT_TRUE(std::isnan(Last(c, EnvelopeCheck::kInvariantState)));  // not checked for state feedback
  // q = (0.19, -0.12) in [-0.5, 0.5]^2; |qd| = (0.2, 0.1) against (4, 4).
  EXPECT_NEAR(Last(c, EnvelopeCheck::kPosition), 0.38, 1e-15);
  EXPECT_NEAR(Last(c, EnvelopeCheck::kVelocity), 0.05, 1e-15);
  // G12 = -0.7 in the hull [-1, -0.5] (radius 0.25 around -0.75); the cell q1 >= 0, q2 < 0 has [-0.95, -0.5].
  EXPECT_NEAR(Last(c, EnvelopeCheck::kPremiseG12), 0.05 / 0.25, 1e-14);
  EXPECT_NEAR(Last(c, EnvelopeCheck::kPremiseGCell), std::max({0.0 / 0.2, 0.025 / 0.225, 0.0 / 0.5}), 1e-14);
  const Eigen::Vector2d Fd = s.F + s.d;
  EXPECT_DOUBLE_EQ(Last(c, EnvelopeCheck::kPremiseDrift), Fd.norm() / 40.0);
  const Eigen::Matrix2d GD = s.G * s.g_hat.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Eigen::Matrix2d> svd(GD);
  EXPECT_NEAR(Last(c, EnvelopeCheck::kPremiseInputGainNorm), svd.singularValues()(0) / 5.0, 1e-14);
  EXPECT_DOUBLE_EQ(Last(c, EnvelopeCheck::kPremiseFuzzyEstimate), 0.5 / 2.0);
  EXPECT_DOUBLE_EQ(Last(c, EnvelopeCheck::kPremiseGHat), std::max({0.9 / 1.0, 0.8 / 0.9, 1.8 / 2.0, 1.6 / 1.8}));
  const Eigen::Vector2d a = Fd + GD * (s.qdd_r - s.f_hat);
  EXPECT_DOUBLE_EQ(Last(c, EnvelopeCheck::kPremiseDisturbance), a.norm() / 50.0);
  // dV1/dt = 2 z^T P z-dot with z-dot = x_r-dot - x-dot from the plant (2).
  const Eigen::Vector2d qdd = s.F + s.G * s.u + s.d;
  const Eigen::Vector4d zdot(s.x_r(1) - s.x(1), s.qdd_r(0) - qdd(0), s.x_r(3) - s.x(3), s.qdd_r(1) - qdd(1));
  const double dv1 = 2.0 * z.dot(cert.invariant.P * zdot);
  const double expected = (dv1 + 2.0 * v1) / (1.5 * a.squaredNorm() / 2500.0);
  EXPECT_NEAR(Last(c, EnvelopeCheck::kInvariantDecrease), expected, 1e-10 * std::abs(expected));
  // The sample follows the law: the certificate's error model reproduces z-dot.
  EXPECT_LT(c.residual().worst, 1e-14);
}

TEST(EnvelopeChecks, EachFailureIsCountedWhereItHappens) {
  const EnvelopeClaims k = EnvelopeClaims::From(Synthetic(EnvelopeLoop::kStateFeedback));
  const Eigen::Vector4d e(0.01, -0.2, 0.02, 0.1);
  {
    EnvelopeRunChecker c(k, e);
    c.Observe(LawSample(k, e, Eigen::Vector4d::Zero()));
    for (const EnvelopeCheck ok : {EnvelopeCheck::kInvariantError, EnvelopeCheck::kPosition, EnvelopeCheck::kPremiseGCell,
                                   EnvelopeCheck::kPremiseGHat, EnvelopeCheck::kPremiseDisturbance})
      EXPECT_EQ(c.worst()[static_cast<size_t>(ok)].violations, 0) << ToString(ok);
  }
  {  // |e| beyond the invariant bound (and the ellipsoid).
    const Eigen::Vector4d big(0.01, -1.3, 0.02, 0.1);
    EnvelopeRunChecker c(k, e);
    c.Observe(LawSample(k, big, Eigen::Vector4d::Zero()));
    EXPECT_EQ(c.worst()[static_cast<size_t>(EnvelopeCheck::kInvariantError)].violations, 1);
    EXPECT_GT(c.worst()[static_cast<size_t>(EnvelopeCheck::kInvariantSet)].ratio, 1.0);
    EXPECT_EQ(c.worst()[static_cast<size_t>(EnvelopeCheck::kPremiseDrift)].violations, 0);
    EXPECT_TRUE(c.violated());
  }
  {  // q outside the position box: no cell holds it.
    EnvelopeRunChecker c(k, e);
    EnvelopeSample s = LawSample(k, e, Eigen::Vector4d::Zero());
    s.x(0) = 0.6;
    c.Observe(s);
    EXPECT_GT(Last(c, EnvelopeCheck::kPosition), 1.0);
    EXPECT_EQ(Last(c, EnvelopeCheck::kPremiseGCell), std::numeric_limits<double>::infinity());
    EXPECT_EQ(c.worst()[static_cast<size_t>(EnvelopeCheck::kPremiseGCell)].violations, 1);
  }
  {  // G12 = -0.97 is in the hull but not in the cell q1 >= 0, q2 < 0; it is in the cell q1, q2 >= 0.
    EnvelopeRunChecker c(k, e);
    EnvelopeSample s = LawSample(k, e, Eigen::Vector4d::Zero());
    s.G(0, 1) = s.G(1, 0) = -0.97;
    c.Observe(s);
    EXPECT_LE(Last(c, EnvelopeCheck::kPremiseG12), 1.0);
    EXPECT_GT(Last(c, EnvelopeCheck::kPremiseGCell), 1.0);
    s.x(2) = 0.1;  // q2 >= 0
    c.Observe(s);
    EXPECT_LE(Last(c, EnvelopeCheck::kPremiseGCell), 1.0);
    s.x(2) = 0.0;  // on the face: the better of the two cells holding q
    c.Observe(s);
    EXPECT_LE(Last(c, EnvelopeCheck::kPremiseGCell), 1.0);
  }
  {  // g-hat below g_m, |f-hat| above f_M, a beyond a0.
    EnvelopeRunChecker c(k, e);
    EnvelopeSample s = LawSample(k, e, Eigen::Vector4d::Zero());
    s.g_hat_raw(1) = 1.5;
    s.f_hat << 3.0, 0.0;
    s.F << 60.0, 0.0;
    c.Observe(s);
    EXPECT_NEAR(Last(c, EnvelopeCheck::kPremiseGHat), 1.6 / 1.5, 1e-15);
    EXPECT_GT(Last(c, EnvelopeCheck::kPremiseFuzzyEstimate), 1.0);
    EXPECT_GT(Last(c, EnvelopeCheck::kPremiseDrift), 1.0);
    EXPECT_GT(Last(c, EnvelopeCheck::kPremiseDisturbance), 1.0);
  }
  {  // A non-finite sample is a violation, not a pass.
    EnvelopeRunChecker c(k, e);
    EnvelopeSample s = LawSample(k, e, Eigen::Vector4d::Zero());
    s.x(1) = std::numeric_limits<double>::quiet_NaN();
    c.Observe(s);
    EXPECT_GT(c.worst()[static_cast<size_t>(EnvelopeCheck::kInvariantSet)].violations, 0);
    EXPECT_TRUE(c.violated());
  }
}

TEST(EnvelopeChecks, TheUltimateLevelDecaysFromVTwoAtTheStart) {
  const design::EnvelopeCertificate cert = Synthetic(EnvelopeLoop::kStateFeedback);
  const EnvelopeClaims k = EnvelopeClaims::From(cert);
  const Eigen::Vector4d e0(0.05, 0.3, -0.05, 0.2);
  const double v20 = Eigen::VectorXd(e0).dot(cert.ultimate.P * Eigen::VectorXd(e0));
  ASSERT_GT(v20, 1.0);
  EXPECT_DOUBLE_EQ(k.UltimateLevel(v20, 0.0), v20);
  EXPECT_DOUBLE_EQ(k.UltimateLevel(v20, 0.5), 1.0 + (v20 - 1.0) * std::exp(-3.0 * 0.5));
  EXPECT_DOUBLE_EQ(k.UltimateLevel(0.5, 2.0), 1.0);
  EnvelopeRunChecker c(k, e0);
  c.Observe(LawSample(k, e0, Eigen::Vector4d::Zero(), 0.0));
  // At t = 0 the level is V2(z(0)): the ratio 1 is a definition, not an observation.
  EXPECT_EQ(c.worst()[static_cast<size_t>(EnvelopeCheck::kUltimateSet)].samples, 0);
  EXPECT_CLOSE(Last(c, EnvelopeCheck::kUltimateError), e0.norm() / (0.5 * std::sqrt(v20)));
  // The same error a second later is far above the level reached by then.
  c.Observe(LawSample(k, e0, Eigen::Vector4d::Zero(), 1.0));
  const double level = 1.0 + (v20 - 1.0) * std::exp(-3.0);
  EXPECT_NEAR(Last(c, EnvelopeCheck::kUltimateSet), v20 / level, 1e-12);
  EXPECT_EQ(c.worst()[static_cast<size_t>(EnvelopeCheck::kUltimateSet)].violations, 1);
  EXPECT_NEAR(Last(c, EnvelopeCheck::kUltimateInput),
              LawSample(k, e0, Eigen::Vector4d::Zero()).u.norm() / (1.25 * (0.0 + 2.0 + 20.0 * std::sqrt(level))), 1e-12);
}

TEST(EnvelopeChecks, TheErrorModelMatchesTheLawInBothLoopsAndOnlyThere) {
  for (const EnvelopeLoop loop : {EnvelopeLoop::kStateFeedback, EnvelopeLoop::kObserver}) {
    const design::EnvelopeCertificate cert = Synthetic(loop);
    const EnvelopeClaims k = EnvelopeClaims::From(cert);
    const Eigen::Vector4d e(0.01, -0.2, 0.02, 0.1), xbar(0.001, 0.05, -0.002, -0.03);
    Eigen::VectorXd z0(k.z_size());
    if (loop == EnvelopeLoop::kObserver) z0 << xbar, e;
    else z0 = e;
    {
      EnvelopeRunChecker c(k, z0);
      EnvelopeSample s = LawSample(k, e, xbar);
      s.qdd_r << 0.7, -1.1;  // a reference acceleration enters through B_r
      for (int i = 0; i < 2; ++i) s.u(i) += 0.7 * (i == 0) / s.g_hat(i) - 1.1 * (i == 1) / s.g_hat(i);
      c.Observe(s);
      EXPECT_LT(c.residual().worst, 1e-14) << ToString(loop);
      if (loop == EnvelopeLoop::kObserver) {
        EXPECT_CLOSE(Last(c, EnvelopeCheck::kInvariantState), z0.norm() / 1.2);
      }
    }
    {  // A torque that is not the law's: the model no longer describes the sample.
      EnvelopeRunChecker c(k, z0);
      EnvelopeSample s = LawSample(k, e, xbar);
      s.u(0) += 1.0;
      c.Observe(s);
      EXPECT_GT(c.residual().worst, 1e-3) << ToString(loop);
    }
  }
}

TEST(EnvelopeChecks, ClaimsComeOnlyFromACertifiedCertificate) {
  design::EnvelopeCertificate c = Synthetic(EnvelopeLoop::kStateFeedback);
  c.verdict = design::Verdict::kNotCertified;
  c.reasons = {"the initial set is not inside the invariant ellipsoid"};
  try {
    EnvelopeClaims::From(c);
    FAIL() << "a not-certified certificate gave claims";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not certified: nothing to verify"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("initial set"), std::string::npos) << e.what();
  }
  c = Synthetic(EnvelopeLoop::kStateFeedback);
  c.premises.clear();
  EXPECT_THROW(EnvelopeClaims::From(c), InputError);
  c = Synthetic(EnvelopeLoop::kObserver);
  c.invariant.P = Eigen::MatrixXd::Identity(4, 4);  // the state-feedback size for the observer loop
  EXPECT_THROW(EnvelopeClaims::From(c), InputError);
}

TEST(EnvelopeChecks, IntervalRatio) {
  EXPECT_DOUBLE_EQ(IntervalRatio(0.0, {-1.0, 1.0}), 0.0);
  EXPECT_DOUBLE_EQ(IntervalRatio(1.0, {-1.0, 1.0}), 1.0);
  EXPECT_DOUBLE_EQ(IntervalRatio(-1.5, {-1.0, 1.0}), 1.5);
  EXPECT_DOUBLE_EQ(IntervalRatio(2.0, {2.0, 2.0}), 0.0);
  EXPECT_EQ(IntervalRatio(2.1, {2.0, 2.0}), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace fzlmi::certify
