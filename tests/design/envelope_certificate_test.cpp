// The envelope certificate (docs/derivation.md, "The envelope certificate"): the error
// dynamics it rests on against the closed-loop equations, the vertex set, the rigorous
// pieces (decrease blocks in balls, proved reaches, the initial-set maximum), the verdict
// rule, and end-to-end certifications that must and must not certify.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "design/envelope_internal.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_certificate.hpp"
#include "support/small_envelope.hpp"

namespace fzlmi::design {
namespace {

using testing_support::SmallEnvelope;

using internal::EnvelopeVertex;
using internal::ErrorDynamics;

Gains MakeGains(double kp, double kd, double l1, double l2) {
  Gains g;
  g.pd = Eigen::MatrixXd(2, 2);
  g.pd << kp, kd, kp * 1.3, kd * 0.8;
  g.observer = Eigen::MatrixXd(2, 2);
  g.observer << l1, l2, l1 * 1.1, l2 * 0.9;
  return g;
}

// (E1): for the observer loop (37) with the observer (33) and the plant (2),
// z = (x-bar, e) obeys z-dot = A_cl(E) z + B_a a + B_r r exactly, whatever f-hat and g-hat
// are; likewise e for the state-feedback loop (9).
TEST(EnvelopeErrorDynamics, MatchesTheClosedLoopEquations) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (const EnvelopeLoop loop : {EnvelopeLoop::kObserver, EnvelopeLoop::kStateFeedback}) {
    for (int trial = 0; trial < 50; ++trial) {
      const Gains gains = MakeGains(50 + 40 * u(rng), 10 + 5 * u(rng), 80 + 10 * u(rng), 3000 + 500 * u(rng));
      const ErrorDynamics dyn = ErrorDynamics::Make(loop, gains);
      const LoopMatrices& m = dyn.m;
      Eigen::VectorXd x(4), xh(4), xr(4), qddr(2), F(2), d(2), fhat(2), ghat(2);
      for (int i = 0; i < 4; ++i) {
        x(i) = u(rng);
        xh(i) = u(rng);
        xr(i) = u(rng);
      }
      for (int i = 0; i < 2; ++i) {
        qddr(i) = 3 * u(rng);
        F(i) = 20 * u(rng);
        d(i) = 2 * u(rng);
        fhat(i) = 5 * u(rng);
        ghat(i) = 1.5 + u(rng);
      }
      Eigen::Matrix2d Mi;
      Mi << 2.0 + 0.3 * u(rng), 0.6 * u(rng), 0, 1.0 + 0.2 * u(rng);
      Mi(1, 0) = Mi(0, 1);
      const Eigen::MatrixXd G = Mi.inverse();
      const Eigen::MatrixXd D = ghat.cwiseInverse().asDiagonal();
      const Eigen::VectorXd e = xr - x, ehat = xr - xh;
      const bool obs = loop == EnvelopeLoop::kObserver;
      const Eigen::VectorXd w = qddr - fhat;
      const Eigen::VectorXd uu = D * (w + m.K * (obs ? ehat : e));
      const Eigen::VectorXd xdot = m.A * x + m.B * (F + G * uu + d);
      const Eigen::VectorXd xhdot = m.A * xh + m.L * m.C * (x - xh);
      const Eigen::VectorXd xrdot = m.A * xr + m.B * qddr;
      Eigen::VectorXd z, zdot;
      if (obs) {
        z.resize(8);
        z << x - xh, e;
        zdot.resize(8);
        zdot << xdot - xhdot, xrdot - xdot;
      } else {
        z = e;
        zdot = xrdot - xdot;
      }
      EnvelopeVertex v{G, ghat.cwiseInverse()};
      const Eigen::MatrixXd E = internal::InputGainError(v, 1.0);
      const Eigen::VectorXd a = F + d + G * D * w;
      const Eigen::VectorXd model = dyn.Closed(E) * z + dyn.Ba * a + dyn.Br * qddr;
      EXPECT_LE((model - zdot).norm(), 1e-10 * (1 + zdot.norm())) << ToString(loop) << " trial " << trial;
      // And z -> K e-hat, z -> e as the certificate's bounds read them.
      EXPECT_LE((dyn.Ku * z - m.K * (obs ? ehat : e)).norm(), 1e-12 * (1 + z.norm()));
      EXPECT_LE((dyn.Ce * z - e).norm(), 1e-15);
    }
  }
}

TEST(EnvelopeVertices, EveryEndOfEveryCell) {
  std::vector<robot::InputMatrixCell> cells(3);
  for (int k = 0; k < 3; ++k) {
    cells[k].G[0][0] = {0.5 + k, 0.6 + k};
    cells[k].G[0][1] = cells[k].G[1][0] = {-0.2, -0.1};
    cells[k].G[1][1] = {1.0, 1.0};  // a point: one end
  }
  Eigen::VectorXd lo(2), hi(2);
  lo << 0.5, 0.25;
  hi << 1.0, 0.25;  // d2 a point
  const auto v = internal::VertexSet(cells, lo, hi);
  ASSERT_EQ(v.size(), 3u * 8u);  // G11, G12, d1 free
  for (const auto& x : v) {
    EXPECT_EQ(x.G(0, 1), x.G(1, 0));
    EXPECT_EQ(x.G(1, 1), 1.0);
    EXPECT_EQ(x.d(1), 0.25);
    EXPECT_TRUE(x.d(0) == 0.5 || x.d(0) == 1.0);
  }
}

// The s* diagnostics scale the parts of E = G D - I apart: the coupling (off-diagonal) and
// the input-gain error (diagonal); (1, 1) is the vertex itself and (0, 0) gives E = 0.
TEST(EnvelopeVertices, ScaledPartsScaleEachPartOfEApart) {
  const std::vector<EnvelopeVertex> v = {
      {(Eigen::Matrix2d() << 1.0, -0.7, -0.7, 2.0).finished(), Eigen::Vector2d(1.0 / 1.1, 0.45)},
      {(Eigen::Matrix2d() << 0.6, -0.3, -0.3, 1.2).finished(), Eigen::Vector2d(1.05, 0.55)}};
  for (const auto& [sc, sd] : std::vector<std::pair<double, double>>{{1, 1}, {0, 0}, {2.5, 1}, {1, 0.3}, {0.7, 3}}) {
    const auto w = internal::ScaledParts(v, sc, sd);
    ASSERT_EQ(w.size(), v.size());
    for (size_t k = 0; k < v.size(); ++k) {
      const Eigen::MatrixXd E = internal::InputGainError(v[k], 1.0), Es = internal::InputGainError(w[k], 1.0);
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          EXPECT_NEAR(Es(i, j), (i == j ? sd : sc) * E(i, j), 1e-15) << sc << " " << sd << " " << i << j;
      EXPECT_EQ(w[k].d, v[k].d);
      EXPECT_EQ(w[k].G(0, 1), w[k].G(1, 0));
    }
  }
}

TEST(EnvelopeRigour, DecreaseBlockRadiusCoversTheDoubleEvaluation) {
  const ErrorDynamics dyn = ErrorDynamics::Make(EnvelopeLoop::kObserver, MakeGains(100, 20, 200, 1e4));
  EnvelopeVertex v{(Eigen::Matrix2d() << 1.0, -0.7, -0.7, 2.0).finished(), Eigen::Vector2d(1.0 / 3, 0.7)};
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(8, 8);
  P = P * P.transpose() + Eigen::MatrixXd::Identity(8, 8);
  Eigen::MatrixXd mid, rad;
  internal::DecreaseBlock(dyn, v, 1.0, P, 0.7, 0.3, 0.2, 12.0, 3.0, &mid, &rad);
  ASSERT_EQ(mid.rows(), 12);
  const Eigen::MatrixXd A = dyn.Closed(internal::InputGainError(v, 1.0));
  Eigen::MatrixXd ref = Eigen::MatrixXd::Zero(12, 12);
  ref.topLeftCorner(8, 8) = -(A.transpose() * P + P * A + 0.7 * P);
  ref.block(0, 8, 8, 2) = -12.0 * P * dyn.Ba;
  ref.block(0, 10, 8, 2) = -3.0 * P * dyn.Br;
  ref.block(8, 0, 2, 8) = ref.block(0, 8, 8, 2).transpose();
  ref.block(10, 0, 2, 8) = ref.block(0, 10, 8, 2).transpose();
  ref.block(8, 8, 2, 2) = 0.3 * Eigen::Matrix2d::Identity();
  ref.block(10, 10, 2, 2) = 0.2 * Eigen::Matrix2d::Identity();
  EXPECT_EQ(rad.minCoeff() >= 0, true);
  // The double evaluation is within a few roundings of the ball midpoint, so inside mid +- (rad + tiny).
  EXPECT_LE(((ref - mid).cwiseAbs() - rad).maxCoeff(), 1e-9 * ref.cwiseAbs().maxCoeff());
  EXPECT_GT(rad.maxCoeff(), 0.0);  // not exact: the products round
}

TEST(EnvelopeRigour, ProvedReachBoundsTheEllipsoid) {
  std::mt19937_64 rng(3);
  Eigen::MatrixXd P = Eigen::MatrixXd::Random(6, 6);
  P = P * P.transpose() + 0.1 * Eigen::MatrixXd::Identity(6, 6);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(2, 6);
  C(0, 1) = 1;
  C(1, 4) = 2;
  const double b = internal::ProvedReach(P, C);
  const Eigen::MatrixXd S = C * P.inverse() * C.transpose();
  const double exact = std::sqrt(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().maxCoeff());
  EXPECT_GE(b, exact);
  EXPECT_LE(b, exact * (1 + 1e-6));
  // Sampled points of the ellipsoid's boundary never exceed it.
  Eigen::LLT<Eigen::MatrixXd> llt(P);
  std::normal_distribution<double> g;
  for (int k = 0; k < 2000; ++k) {
    Eigen::VectorXd y(6);
    for (int i = 0; i < 6; ++i) y(i) = g(rng);
    const Eigen::VectorXd z = llt.matrixU().solve(y.normalized());  // z^T P z = 1
    EXPECT_LE((C * z).norm(), b);
  }
  // Not positive definite: nothing is proved.
  Eigen::MatrixXd N = P;
  N(0, 0) = -1;
  EXPECT_TRUE(std::isinf(internal::ProvedReach(N, C)));
}

TEST(EnvelopeRigour, MaxOverBoxVerticesIsTheMaximum) {
  Eigen::MatrixXd P(3, 3);
  P << 2, 0.5, 0, 0.5, 1, -0.3, 0, -0.3, 3;
  Eigen::VectorXd lo(3), hi(3);
  lo << -1, 0.2, -0.5;
  hi << 0.5, 0.2, 1.0;
  const double m = internal::MaxOverBoxVertices(P, lo, hi);
  double best = 0;
  std::mt19937_64 rng(1);
  for (int k = 0; k < 5000; ++k) {
    Eigen::VectorXd z(3);
    for (int i = 0; i < 3; ++i) z(i) = lo(i) + (hi(i) - lo(i)) * std::uniform_real_distribution<double>()(rng);
    best = std::max(best, z.dot(P * z));
    EXPECT_LE(z.dot(P * z), m);
  }
  Eigen::VectorXd c(3);
  c << -1, 0.2, 1.0;  // the maximising vertex
  EXPECT_NEAR(m, c.dot(P * c), 1e-12 * m);
}

// The high-gain controller of the shared small envelope's setup.
ControllerBounds HighGain() { return testing_support::SmallSetup().controller; }

EnvelopeCertifyOptions Fast() {
  EnvelopeCertifyOptions o;
  o.loop = EnvelopeLoop::kStateFeedback;
  o.enclosure.cells_per_joint = 12;
  o.margin_quantities.clear();
  o.s_star_bisections = 0;
  return o;
}

TEST(EnvelopeCertify, HighGainStateFeedbackCertifies) {
  const EnvelopeCertificate c = CertifyEnvelope(SmallEnvelope(), HighGain(), Fast());
  ASSERT_EQ(c.verdict, Verdict::kCertified) << (c.reasons.empty() ? "" : c.reasons.front());
  EXPECT_TRUE(c.invariant.verified);
  EXPECT_TRUE(c.ultimate.verified);
  EXPECT_TRUE(c.initial_set_contained);
  EXPECT_LT(c.invariance_ratio, 1.0);
  // The claimed reaches fit the room, and the ultimate |e| is below the invariant one.
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(c.invariant.e_q_reach(i), c.room(2 * i));
    EXPECT_LT(c.invariant.e_qd_reach(i), c.room(2 * i + 1));
  }
  EXPECT_LE(c.ultimate.e_bound, c.invariant.e_bound * 1.01);
  EXPECT_GT(c.a0, 30.0);  // sup |F + d| over the envelope is about 40: enclosed, not assumed
  // The same inputs give the same certificate, bit for bit.
  const EnvelopeCertificate again = CertifyEnvelope(SmallEnvelope(), HighGain(), Fast());
  EXPECT_EQ(again.invariant.P, c.invariant.P);
  EXPECT_EQ(again.ultimate.e_bound, c.ultimate.e_bound);
}

// s*, per part (a diagnostic): found by bisection, the factor holds and the failing one
// does not (checked again through the internal test), and it never changes the verdict.
TEST(EnvelopeCertify, SStarPerPartIsADiagnostic) {
  EnvelopeCertifyOptions o = Fast();
  o.s_star_bisections = 3;
  const EnvelopeCertificate c = CertifyEnvelope(SmallEnvelope(), HighGain(), o);
  ASSERT_EQ(c.verdict, Verdict::kCertified);
  ASSERT_EQ(c.s_star.size(), 2u);
  EXPECT_EQ(c.s_star[0].part, "coupling");
  EXPECT_EQ(c.s_star[1].part, "input_gain");
  for (const auto& u : c.s_star) {
    EXPECT_GE(u.factor, 1.0) << u.part;  // the certified plant itself holds
    EXPECT_GT(u.solves, 0);
    EXPECT_TRUE(internal::UncertaintyScaleHolds(c, u.part, u.factor, o)) << u.part;
    if (u.failing > 0) {
      EXPECT_GT(u.failing, u.factor);
      EXPECT_FALSE(internal::UncertaintyScaleHolds(c, u.part, u.failing, o)) << u.part;
    } else {
      EXPECT_EQ(u.factor, o.s_star_max_factor);
    }
  }
  // Far beyond any stable loop, nothing holds; an unknown part is an input error.
  EXPECT_FALSE(internal::UncertaintyScaleHolds(c, "input_gain", 1e3, o));
  EXPECT_THROW(internal::UncertaintyScaleHolds(c, "both", 1.0, o), InputError);
  // Off: no diagnostics, the same certificate.
  o.s_star_bisections = 0;
  const EnvelopeCertificate none = CertifyEnvelope(SmallEnvelope(), HighGain(), o);
  EXPECT_TRUE(none.s_star.empty());
  EXPECT_EQ(none.invariant.P, c.invariant.P);
}

TEST(EnvelopeCertify, PaperGainsDoNotCertifyAndSayWhy) {
  ControllerBounds paper;
  paper.gains = Gains::Paper(2);
  paper.f_M = 20;
  paper.g_m = Eigen::Vector2d(0.5, 0.5);
  paper.g_M = Eigen::Vector2d(2.5, 2.5);
  EnvelopeCertifyOptions o = Fast();
  o.enclosure.cells_per_joint = 4;
  const EnvelopeCertificate c = CertifyEnvelope(SmallEnvelope(), paper, o);
  EXPECT_EQ(c.verdict, Verdict::kNotCertified);
  ASSERT_FALSE(c.reasons.empty());
  // With [g_m, g_M] = [0.5, 2.5] shared by both joints the input-gain error spans a factor of 5.
  EXPECT_GT(c.d_max(0) / c.d_min(0), 4.99);
}

TEST(EnvelopeCertify, ScaledRunIsADiagnosticNeverCertified) {
  EnvelopeCertifyOptions o = Fast();
  o.scale = 0.5;
  const EnvelopeCertificate c = CertifyEnvelope(SmallEnvelope(), HighGain(), o);
  EXPECT_EQ(c.verdict, Verdict::kScaledDiagnostic);
  ASSERT_FALSE(c.reasons.empty());
  EXPECT_NE(c.reasons.front().find("scale"), std::string::npos);
}

TEST(EnvelopeCertify, NoRoomNoCertificate) {
  OperatingEnvelope e = SmallEnvelope();
  e.r_max(0) = 0.5;  // the set points reach the position bound of joint 1
  const EnvelopeCertificate c = CertifyEnvelope(e, HighGain(), Fast());
  EXPECT_EQ(c.verdict, Verdict::kNotCertified);
  bool named = false;
  for (const auto& r : c.reasons) named |= r.find("no room for the position error of joint 1") != std::string::npos;
  EXPECT_TRUE(named);
}

TEST(EnvelopeVerdict, EveryItemIsNeeded) {
  EnvelopeCertificate c;
  c.scale = 1.0;
  c.room = Eigen::Vector4d(0.1, 1, 0.1, 1);
  c.invariant.P = Eigen::MatrixXd::Identity(4, 4);
  c.invariant.verified = c.ultimate.verified = true;
  c.initial_set_contained = c.invariance_closes = true;
  std::vector<std::string> why;
  EXPECT_EQ(DecideVerdict(c, &why), Verdict::kCertified);
  EXPECT_TRUE(why.empty());
  for (int item = 0; item < 5; ++item) {
    EnvelopeCertificate d = c;
    if (item == 0) d.invariant.verified = false;
    if (item == 1) d.ultimate.verified = false;
    if (item == 2) d.initial_set_contained = false;
    if (item == 3) d.invariance_closes = false;
    if (item == 4) d.controller.normalized_basis = false;
    EXPECT_EQ(DecideVerdict(d, &why), Verdict::kNotCertified) << item;
    EXPECT_EQ(why.size(), 1u) << item;
  }
  EnvelopeCertificate s = c;
  s.scale = 0.9;
  EXPECT_EQ(DecideVerdict(s, &why), Verdict::kScaledDiagnostic);
}

TEST(EnvelopeVerdict, TextRoundTrips) {
  for (const Verdict v : {Verdict::kCertified, Verdict::kNotCertified, Verdict::kScaledDiagnostic})
    EXPECT_EQ(ParseVerdict(ToString(v)), v);
  EXPECT_THROW(ParseVerdict("passed"), InputError);
  EnvelopeLoop l;
  EXPECT_TRUE(ParseEnvelopeCondition("ob_envelope", &l));
  EXPECT_EQ(l, EnvelopeLoop::kObserver);
  EXPECT_FALSE(ParseEnvelopeCondition("obd", &l));
}

}  // namespace
}  // namespace fzlmi::design

namespace fzlmi::design {
namespace {

// The observer-based controller (37) over the shipped envelope (data/two_link_certified_observer.yaml):
// certified, its ellipsoids proved, and its claims tighter than the envelope's room. About a minute
// in Release (the observer's LMIs: blocks of 10, 37 variables, 4,608 vertex blocks).
TEST(EnvelopeCertify, ObserverLoopCertifiesTheShippedEnvelope) {
  ControllerBounds c = HighGain();
  EnvelopeCertifyOptions o = Fast();
  o.loop = EnvelopeLoop::kObserver;
  OperatingEnvelope e = SmallEnvelope();
  e.parameters.m1 = {0.98, 1.02};
  e.parameters.m2 = {0.98, 1.02};
  e.parameters.l1 = {0.99, 1.01};
  e.parameters.l2 = {0.99, 1.01};
  e.parameters.payload = {0.0, 0.05};
  for (int i = 0; i < 2; ++i) {
    e.parameters.viscous[i] = {0.9 * e.parameters.viscous[i].lo, 1.1 * e.parameters.viscous[i].hi};
    e.parameters.amplitude[i] = {0.9 * e.parameters.amplitude[i].lo, 1.1 * e.parameters.amplitude[i].hi};
    e.parameters.coulomb[i] = {0.9 * e.parameters.coulomb[i].lo, 1.1 * e.parameters.coulomb[i].hi};
  }
  const EnvelopeCertificate cert = CertifyEnvelope(e, c, o);
  ASSERT_EQ(cert.verdict, Verdict::kCertified) << (cert.reasons.empty() ? "" : cert.reasons.front());
  EXPECT_EQ(cert.invariant.P.rows(), 8);
  EXPECT_GT(cert.invariant.verified_min_eigenvalue, 0.0);
  EXPECT_LT(cert.invariance_ratio, 1.0);
  EXPECT_GE(cert.invariant.z_bound, cert.invariant.e_bound);  // |z| >= |e|: z holds x-bar too
}

}  // namespace
}  // namespace fzlmi::design
