#include "robot/two_link_terms.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "core/ball.hpp"
#include "fzlmi/robot/two_link_arm.hpp"

namespace fzlmi::robot::internal {
namespace {

using fzlmi::internal::Ball;
using Vec2 = Eigen::Vector2d;

TwoLinkArmOptions RandomArm(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.3, 2.5), c(0.2, 4.0);
  TwoLinkArmOptions o;
  o.m1 = u(rng), o.m2 = u(rng), o.l1 = u(rng), o.l2 = u(rng);
  for (int i = 0; i < 2; ++i) {
    o.viscous(i) = c(rng), o.amplitude(i) = 3.0 * c(rng), o.frequency(i) = c(rng), o.coulomb(i) = c(rng);
  }
  return o;
}

double Norm(const double v[2]) { return std::hypot(v[0], v[1]); }

// The template at S = double against TwoLinkArm::Evaluate, whose G is the adjugate over
// a d - b^2 and whose F + d is -G (c + g + tau_c) - G tau_d as printed: 1e-13 relative.
TEST(TwoLinkTerms, DoubleInstantiationMatchesEvaluate) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-4.0, 4.0);
  int compared = 0;
  for (auto variant : {TwoLinkVariant::kLagrangian, TwoLinkVariant::kPaper}) {
    for (auto sel : {UncertaintySelection::kNone, UncertaintySelection::kTauC, UncertaintySelection::kTauD,
                     UncertaintySelection::kBoth}) {
      for (double smoothing : {0.0, 0.05}) {
        for (int trial = 0; trial < 50; ++trial) {
          TwoLinkArmOptions o = trial == 0 ? TwoLinkArmOptions{} : RandomArm(rng);
          o.variant = variant, o.uncertainty = sel, o.sign_smoothing = smoothing;
          const TwoLinkArm arm(o);
          const Vec2 q(angle(rng), angle(rng));
          Vec2 qd(rate(rng), rate(rng));
          if (trial == 1) qd(0) = 0.0;  // sign(0) = 0
          ModelTerms<2> ref;
          arm.Evaluate(q, qd, &ref);
          const auto p = PointParams(o);
          const double qa[2] = {q(0), q(1)}, qda[2] = {qd(0), qd(1)};
          TwoLinkTerms<double> t;
          EvaluateTerms(p, qa, qda, &t);
          const double g_scale = ref.G.norm();
          for (int i = 0; i < 2; ++i)
            for (int j = 0; j < 2; ++j) {
              EXPECT_NEAR(t.G[i][j], ref.G(i, j), 1e-13 * g_scale);
              EXPECT_NEAR(t.M[i][j], ref.M(i, j), 1e-13 * ref.M.norm());
            }
          EXPECT_NEAR(t.det, ref.M.determinant(), 1e-12 * ref.M.norm() * ref.M.norm());
          const Vec2 fd = ref.F + ref.d;
          // The scale of the sum F + d is made of: |G| |c + g + tau_c + tau_d|.
          const double scale = std::max(fd.norm(), g_scale * (ref.c + ref.g + ref.tau_c + ref.tau_d).norm());
          for (int i = 0; i < 2; ++i) {
            EXPECT_NEAR(t.c[i], ref.c(i), 1e-13 * (1.0 + ref.c.norm()));
            EXPECT_NEAR(t.g[i], ref.g(i), 1e-13 * ref.g.norm());
            EXPECT_NEAR(t.tau_c[i], ref.tau_c(i), 1e-13 * (1.0 + ref.tau_c.norm()));
            EXPECT_NEAR(t.tau_d[i], ref.tau_d(i), 1e-13 * (1.0 + ref.tau_d.norm()));
            EXPECT_NEAR(t.drift[i], fd(i), 1e-13 * scale) << ToString(variant) << " " << ToString(sel) << " s "
                                                          << smoothing << " trial " << trial;
          }
          ++compared;
        }
      }
    }
  }
  EXPECT_EQ(compared, 2 * 4 * 2 * 50);
}

TEST(TwoLinkTerms, PayloadAddsToTheSecondMass) {
  TwoLinkArmOptions o;
  o.uncertainty = UncertaintySelection::kBoth;
  o.m2 = 1.4;
  const TwoLinkArm heavy(o);
  o.m2 = 1.0;
  auto p = PointParams(o);
  p.payload = 0.4;
  const double q[2] = {0.3, -0.7}, qd[2] = {1.5, -2.0};
  TwoLinkTerms<double> t;
  EvaluateTerms(p, q, qd, &t);
  ModelTerms<2> ref;
  heavy.Evaluate(Vec2(q[0], q[1]), Vec2(qd[0], qd[1]), &ref);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(t.drift[i], (ref.F + ref.d)(i), 1e-12);
    EXPECT_NEAR(t.g[i], ref.g(i), 1e-12);
    EXPECT_NEAR(t.c[i], ref.c(i), 1e-12);
  }
  EXPECT_NEAR(t.G[1][1], ref.G(1, 1), 1e-13);
  // And it matters: without it the drift differs.
  p.payload = 0.0;
  TwoLinkTerms<double> light;
  EvaluateTerms(p, q, qd, &light);
  EXPECT_GT(std::abs(light.drift[1] - t.drift[1]), 1e-3);
}

// The ball instantiation at points holds the double one; at 256 bits its balls are inside the
// 64-bit ones (an independent evaluation of the same formulas at a far higher precision).
TEST(TwoLinkTerms, BallInstantiationAtPointsHoldsTheValues) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-4.0, 4.0);
  for (int trial = 0; trial < 100; ++trial) {
    TwoLinkArmOptions o = RandomArm(rng);
    o.uncertainty = UncertaintySelection::kBoth;
    o.variant = trial % 2 ? TwoLinkVariant::kPaper : TwoLinkVariant::kLagrangian;
    o.sign_smoothing = trial % 3 == 0 ? 0.1 : 0.0;
    const auto pd = PointParams(o);
    TwoLinkParams<Ball> pb;
    pb.variant = pd.variant, pb.uncertainty = pd.uncertainty, pb.gravity = pd.gravity;
    pb.sign_smoothing = pd.sign_smoothing;
    pb.m1 = Ball(pd.m1), pb.m2 = Ball(pd.m2), pb.l1 = Ball(pd.l1), pb.l2 = Ball(pd.l2), pb.payload = Ball(0.0);
    for (int i = 0; i < 2; ++i) {
      pb.viscous[i] = Ball(pd.viscous[i]), pb.amplitude[i] = Ball(pd.amplitude[i]);
      pb.frequency[i] = Ball(pd.frequency[i]), pb.coulomb[i] = Ball(pd.coulomb[i]);
    }
    const double q[2] = {angle(rng), angle(rng)}, qd[2] = {rate(rng), rate(rng)};
    const Ball qb[2] = {Ball(q[0]), Ball(q[1])}, qdb[2] = {Ball(qd[0]), Ball(qd[1])};
    TwoLinkTerms<double> t;
    EvaluateTerms(pd, q, qd, &t);
    TwoLinkTerms<Ball> b64, b256;
    EvaluateTerms(pb, qb, qdb, &b64);
    {
      fzlmi::internal::ScopedBallPrecision precise(256);
      EvaluateTerms(pb, qb, qdb, &b256);
    }
    for (int i = 0; i < 2; ++i) {
      EXPECT_TRUE(b64.drift[i].Contains(b256.drift[i]));
      EXPECT_LT(b256.drift[i].Radius(), 1e-60 * (1.0 + std::abs(t.drift[i])));
      // The double value is within its rounding of the exact one.
      EXPECT_NEAR(t.drift[i], b256.drift[i].Mid(), 1e-12 * (1.0 + Norm(t.drift)));
      for (int j = 0; j < 2; ++j) EXPECT_TRUE(b64.G[i][j].Contains(b256.G[i][j]));
    }
    EXPECT_TRUE(b64.det.Contains(b256.det));
    EXPECT_GT(b256.det.Lower(), 0.0);
  }
}

}  // namespace
}  // namespace fzlmi::robot::internal
