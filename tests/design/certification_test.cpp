#include "fzlmi/design/certification.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "design/support/csdp_solver.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/uncertainty_config.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/robot_config.hpp"
#include "fzlmi/linalg/lyapunov.hpp"

namespace fzlmi::design {
namespace {

BoundInputs PaperBounds() {
  BoundInputs b;
  b.g_m = 0.5;
  b.g_M = 2.5;
  b.f_M = 20;
  b.q0 = 18 * std::sqrt(2.0);
  b.omega0 = 3.0;
  b.gamma1 = 1.0;
  b.gamma2 = 0.1;
  b.theta_g_elements = 18;
  return b;
}

Gains OneJoint(double kp, double kd, double l1 = 50, double l2 = 2500) {
  Gains g;
  g.pd.resize(1, 2);
  g.pd << kp, kd;
  g.observer.resize(1, 2);
  g.observer << l1, l2;
  return g;
}

LambdaSet SinglePoint(double h, double d, double gstar) {
  LambdaSet s;
  s.n = 1;
  s.mode = UncertaintyMode::kGrid;
  s.description = "one point";
  s.coordinate_names = {"h"};
  UncertaintyPoint p;
  p.H = Eigen::MatrixXd::Constant(1, 1, h);
  p.d = Eigen::VectorXd::Constant(1, d);
  p.g_star = Eigen::VectorXd::Constant(1, gstar);
  p.coords = Eigen::VectorXd::Constant(1, h);
  s.points.push_back(p);
  return s;
}

// One joint, Q = q I: the Lyapunov solution of (13) in closed form.
TEST(ClosedForm, OneJointLyapunovRoute) {
  const double kp = 16, kd = 8, q = 100;
  const LoopMatrices m = LoopMatrices::From(OneJoint(kp, kd));
  const Eigen::MatrixXd P = linalg::SolveStableLyapunov(m.Ac, q * Eigen::MatrixXd::Identity(2, 2)).X;
  const double b = q / (2 * kp), c = q * (1 + kp) / (2 * kp * kd), a = kd * b + kp * c;
  EXPECT_NEAR(P(0, 0), a, 1e-10 * a);
  EXPECT_NEAR(P(0, 1), b, 1e-10 * a);
  EXPECT_NEAR(P(1, 1), c, 1e-10 * a);
  // No coupling, exact estimate (eps = 0): Lambda = 0, the condition does not depend on s.
  const FixedScaleMargin none = ComputeFixedScaleMargin(Condition::kSf, SinglePoint(0.0, 1.0, 1.0), m, P, P, 1e3);
  EXPECT_TRUE(none.capped);
  EXPECT_DOUBLE_EQ(none.s, 1e3);
}

// One joint, one point Lambda = h d: Q1(s) = Q + s (P B Z + Z^T B^T P) - P B B^T P is a 2 x 2
// matrix affine in s, so s* is the smallest positive root of det Q1(s) = 0.
TEST(ClosedForm, OneJointScaleMarginIsARootOfTheDeterminant) {
  const LoopMatrices m = LoopMatrices::From(OneJoint(16, 8));
  for (double q : {1.0, 3.0, 10.0}) {
    const Eigen::MatrixXd P = linalg::SolveStableLyapunov(m.Ac, q * Eigen::MatrixXd::Identity(2, 2)).X;
    for (double h : {-0.3, 0.2, 0.7}) {
      const double d = 1.5;
      const LambdaSet set = SinglePoint(h, d, 1.0);
      const Eigen::MatrixXd A0 = StateFeedbackQ1(m, P, Eigen::MatrixXd::Zero(1, 1));
      const Eigen::MatrixXd B1 = StateFeedbackQ1(m, P, Eigen::MatrixXd::Constant(1, 1, h * d)) - A0;
      if (Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A0).eigenvalues()(0) <= 0) continue;
      const double c0 = A0.determinant();
      const double c1 = A0(0, 0) * B1(1, 1) + A0(1, 1) * B1(0, 0) - 2 * A0(0, 1) * B1(0, 1);
      const double c2 = B1.determinant();
      double root = INFINITY;
      if (std::abs(c2) < 1e-14) {
        if (c1 < 0) root = -c0 / c1;
      } else {
        const double disc = c1 * c1 - 4 * c2 * c0;
        if (disc >= 0)
          for (double r : {(-c1 - std::sqrt(disc)) / (2 * c2), (-c1 + std::sqrt(disc)) / (2 * c2)})
            if (r > 0) root = std::min(root, r);
      }
      const FixedScaleMargin f = ComputeFixedScaleMargin(Condition::kSf, set, m, P, P, 1e9);
      if (std::isinf(root)) {
        EXPECT_TRUE(f.capped);
      } else {
        EXPECT_NEAR(f.s, root, 1e-8 * root) << "q=" << q << " h=" << h;
      }
    }
  }
}

TEST(ClosedForm, OneJointSynthesisWithoutCouplingHasUnboundedScale) {
  if (!testing::CsdpAvailable()) GTEST_SKIP();
  CertifyOptions o;
  o.condition = Condition::kSf;
  o.scale_margin.s_max = 50;
  BoundInputs b = PaperBounds();
  b.theta_g_elements = 9;
  const Certificate c = Certify(SinglePoint(0.0, 1.0, 1.0), OneJoint(16, 8), b, o, testing::SolveWithCsdp, {}, {});
  EXPECT_EQ(c.status, CertificateStatus::kConditionHolds);
  EXPECT_GT(c.margin, 0.0);
  EXPECT_DOUBLE_EQ(c.scale_margin, 50.0);
  EXPECT_TRUE(c.bounds.available);
  EXPECT_GT(c.bounds.error, c.bounds.region_radius);  // the parameter part of V widens the bound
}

UncertaintySetConfig BoundsConfig(int samples) {
  UncertaintySetConfig cfg;
  cfg.coupling_source = CouplingSource::kBounds;
  cfg.h_min = -0.4;
  cfg.h_max = 0.3;
  cfg.coupling_samples = samples;
  cfg.eps0 = Eigen::Vector2d(0.1, 0.05);
  cfg.eps_samples = samples;
  cfg.d_samples = samples;
  return cfg;
}

TEST(VertexMode, AgreesWithADenseGridOnABox) {
  const Gains gains = Gains::Paper(2);
  const LoopMatrices m = LoopMatrices::From(gains);
  const LambdaSet dense = BuildConfiguredSet(BoundsConfig(4), 2, nullptr, 0.5, 2.5, 1, nullptr);
  const Eigen::MatrixXd Q = 100 * Eigen::MatrixXd::Identity(4, 4);
  const Eigen::MatrixXd P = linalg::SolveStableLyapunov(m.Ac, Q).X;
  const Eigen::MatrixXd P0 = linalg::SolveStableLyapunov(m.A0, Q).X;
  for (Condition c : {Condition::kSf, Condition::kOb57, Condition::kObd}) {
    const LambdaSet vert = BoundingBoxVertices(dense, c);
    EXPECT_EQ(vert.points.size(), c == Condition::kObd ? 128u : 32u);
    for (double s : {0.05, 0.3}) {
      const auto ed = PointMinEigenvalues(c, dense, m, P, P0, s);
      const auto ev = PointMinEigenvalues(c, vert, m, P, P0, s);
      const double md = *std::min_element(ed.begin(), ed.end()), mv = *std::min_element(ev.begin(), ev.end());
      EXPECT_NEAR(md, mv, 1e-9 * (1 + std::abs(md))) << ConditionName(c) << " s=" << s;
    }
  }
  if (!testing::CsdpAvailable()) return;
  // Synthesis: the same t* on the vertices and on a dense grid of the box (one joint, so
  // that the dense problem stays small: eps x d x g* on 5 x 5 x 5 points).
  UncertaintySetConfig one;
  one.coupling_source = CouplingSource::kBounds;
  one.eps0 = Eigen::VectorXd::Constant(1, 0.2);
  one.eps_samples = 5;
  one.d_samples = 5;
  const LambdaSet dense1 = BuildConfiguredSet(one, 1, nullptr, 0.5, 2.5, 1, nullptr);
  ASSERT_EQ(dense1.points.size(), 125u);
  const Gains g1 = OneJoint(16, 8);
  for (Condition c : {Condition::kSf, Condition::kObd}) {
    const double s = c == Condition::kSf ? 1.0 : 0.05;
    const auto td = testing::SolveWithCsdp(BuildSpecFamily(c, dense1, g1, s));
    const LambdaSet v1 = BoundingBoxVertices(dense1, c);
    EXPECT_EQ(v1.points.size(), c == Condition::kObd ? 8u : 4u);
    const auto tv = testing::SolveWithCsdp(BuildSpecFamily(c, v1, g1, s));
    EXPECT_NEAR(td.t, tv.t, 1e-6) << ConditionName(c);
    EXPECT_GT(td.t, 1e-6) << ConditionName(c);
  }
}

TEST(VertexMode, TooManyVerticesIsBadInput) {
  const LambdaSet h = MakeSpecGrid(ParseGridSpec("halton:8,50"));
  EXPECT_THROW(BoundingBoxVertices(h, Condition::kObd), InputError);
}

std::unique_ptr<robot::Manipulator> PaperArm() {
  const io::Config c = io::Config::Parse("robot: {model: two_link, masses: [1, 1], lengths: [1, 1]}\n", "arm.yaml");
  return io::ReadManipulator(c.Root()["robot"]);
}

UncertaintySetConfig ModelConfig() {
  UncertaintySetConfig cfg;
  cfg.coupling_source = CouplingSource::kModel;
  cfg.q_min = Eigen::Vector2d(0.0, 0.0);
  cfg.q_max = Eigen::Vector2d(M_PI, 0.0);
  cfg.coupling_samples = 9;
  cfg.eps0 = Eigen::Vector2d(0.1, 0.1);
  return cfg;
}

TEST(ModelSet, ReproducesThePaperGridPointForPoint) {
  const auto arm = PaperArm();
  ModelCheck check;
  const LambdaSet s = BuildConfiguredSet(ModelConfig(), 2, arm.get(), 0.5, 2.5, 1, &check);
  const LambdaSet p = MakeSpecGrid(ParseGridSpec("paper:9,3,3"));
  ASSERT_EQ(s.points.size(), p.points.size());
  for (size_t k = 0; k < s.points.size(); ++k) {
    EXPECT_LT((s.points[k].H - p.points[k].H).cwiseAbs().maxCoeff(), 1e-12) << k;
    EXPECT_LT((s.points[k].d - p.points[k].d).cwiseAbs().maxCoeff(), 1e-14) << k;
    EXPECT_LT((s.points[k].g_star - p.points[k].g_star).cwiseAbs().maxCoeff(), 1e-12) << k;
  }
  EXPECT_TRUE(check.violations.empty());
  EXPECT_NEAR(check.g_diag_min(0), 0.5, 1e-12);  // g11 = 1 / (2 - cos^2): [0.5, 1]
  EXPECT_NEAR(check.g_diag_max(1), 2.0, 1e-12);  // g22 = 2 / (2 - cos^2): [1, 2]
}

TEST(ModelSet, BoundsTheModelViolatesAreFlagged) {
  const auto arm = PaperArm();
  ModelCheck check;
  BuildConfiguredSet(ModelConfig(), 2, arm.get(), 0.6, 2.5, 1, &check);  // g_m above min g11 = 0.5
  ASSERT_EQ(check.violations.size(), 1u);
  EXPECT_NE(check.violations[0].find("g_11"), std::string::npos) << check.violations[0];
  check = ModelCheck();
  BuildConfiguredSet(ModelConfig(), 2, arm.get(), 0.4, 1.5, 1, &check);  // g_M below max g22 = 2
  ASSERT_EQ(check.violations.size(), 1u);
  EXPECT_NE(check.violations[0].find("g_22"), std::string::npos);
  // And a certificate with a violation is not certified, whatever the LMI says.
  CertifyOptions o;
  o.condition = Condition::kSf;
  o.route = Route::kLyapunov;
  o.Q = o.Q0 = 100 * Eigen::MatrixXd::Identity(4, 4);
  const LambdaSet set = BuildConfiguredSet(ModelConfig(), 2, arm.get(), 0.4, 1.5, 1, nullptr);
  const Certificate c = Certify(set, Gains::Paper(2), PaperBounds(), o, nullptr, {}, check.violations);
  EXPECT_EQ(c.status, CertificateStatus::kNotCertified);
  EXPECT_EQ(c.reasons.front(), check.violations.front());
}

TEST(ModelSet, ReadsTheSectionStrictly) {
  const io::Config ok = io::Config::Parse(
      "uncertainty_set:\n  mode: vertex\n  coupling: {source: model, q_min: [0, 0], q_max: [3.14, 0], samples: 5}\n"
      "  approximation_error: {eps0: [0.1, 0.2], samples: 2}\n  inverse_gain_samples: 4\n"
      "  recheck: {refine: 3, random_samples: 10, seed: 7}\n",
      "u.yaml");
  const UncertaintySetConfig c = ReadUncertaintySetConfig(ok.Root()["uncertainty_set"], 2);
  EXPECT_EQ(c.mode, UncertaintyMode::kVertex);
  EXPECT_EQ(c.coupling_samples, 5);
  EXPECT_EQ(c.refine, 3);
  EXPECT_NO_THROW(ok.RejectUnknownKeys());
  for (const char* bad : {
           "uncertainty_set: {coupling: {source: model, q_min: [0, 0], q_max: [-1, 0]}, approximation_error: {eps0: [0.1, 0.1]}}",
           "uncertainty_set: {coupling: {source: guess}, approximation_error: {eps0: [0.1, 0.1]}}",
           "uncertainty_set: {coupling: {source: bounds, h_min: 0, h_max: 1}, approximation_error: {eps0: [0.1]}}",
           "uncertainty_set: {coupling: {source: bounds, h_min: 0, h_max: 1}, approximation_error: {eps0: [0.1, -1]}}",
           "uncertainty_set: {coupling: {source: bounds, h_min: 0, h_max: 1, samples: 0}, approximation_error: {eps0: [0.1, 0.1]}}",
           "uncertainty_set: {mode: box, coupling: {source: bounds, h_min: 0, h_max: 1}, approximation_error: {eps0: [0.1, 0.1]}}",
       }) {
    const io::Config c2 = io::Config::Parse(bad, "bad.yaml");
    EXPECT_THROW(ReadUncertaintySetConfig(c2.Root()["uncertainty_set"], 2), InputError) << bad;
  }
}

// The bound inputs (Lambda0, Delta0 of the ultimate bounds) are taken over every point the
// certificate looked at, the re-check sets included, not over the primary points only.
TEST(Certificate, BoundInputsCoverTheRecheckSets) {
  CertifyOptions o;
  o.condition = Condition::kObd;
  o.route = Route::kLyapunov;
  o.scale = 0.01;
  o.Q = o.Q0 = 100 * Eigen::MatrixXd::Identity(4, 4);
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("S"));
  LambdaSet wider = set;
  wider.description = "the S grid with every entry of H and every (d g* - 1) tripled";
  for (auto& pt : wider.points) {
    pt.H *= 3.0;
    pt.d = ((pt.d.cwiseProduct(pt.g_star).array() - 1.0) * 3.0 + 1.0).matrix().cwiseQuotient(pt.g_star);
  }
  const Certificate alone = Certify(set, Gains::Paper(2), PaperBounds(), o, nullptr, {}, {});
  const Certificate with = Certify(set, Gains::Paper(2), PaperBounds(), o, nullptr, {wider}, {});
  ASSERT_GT(alone.bounds.lambda0, 0.0);
  ASSERT_GT(alone.bounds.delta0, 0.0);
  EXPECT_GT(with.bounds.lambda0, 2.0 * alone.bounds.lambda0);
  EXPECT_GT(with.bounds.delta0, 2.0 * alone.bounds.delta0);
  // A re-check set inside the primary one changes nothing.
  const Certificate inside = Certify(set, Gains::Paper(2), PaperBounds(), o, nullptr, {set}, {});
  EXPECT_EQ(inside.bounds.lambda0, alone.bounds.lambda0);
  EXPECT_EQ(inside.bounds.delta0, alone.bounds.delta0);
}

TEST(Certificate, JsonRoundTrip) {
  CertifyOptions o;
  o.condition = Condition::kObd;
  o.route = Route::kLyapunov;
  o.scale = 0.01;
  o.Q = o.Q0 = 100 * Eigen::MatrixXd::Identity(4, 4);
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("S"));
  const Certificate c = Certify(set, Gains::Paper(2), PaperBounds(), o, nullptr,
                                {RandomSpecSamples(ParseGridSpec("S"), 50, 3)}, {});
  const std::string j1 = CertificateToJson(c);
  const Certificate back = CertificateFromJson(j1);
  EXPECT_EQ(CertificateToJson(back), j1);
  EXPECT_EQ(back.status, c.status);
  EXPECT_TRUE(back.P.isApprox(c.P, 0.0));
  EXPECT_EQ(back.worst_point.coords, c.worst_point.coords);
  for (const char* key : {"\"status\"", "\"condition\"", "\"mode\"", "\"points\"", "\"margin\"", "\"scale_margin\"",
                          "\"P\"", "\"P0\"", "\"K\"", "\"L\"", "\"worst_point\"", "\"verification\"", "\"bounds\"",
                          "\"assumptions\""})
    EXPECT_NE(j1.find(key), std::string::npos) << key;
  EXPECT_THROW(CertificateFromJson("{"), InputError);
  EXPECT_THROW(CertificateFromJson("[]"), InputError);
  std::string broken = j1;
  broken.replace(broken.find("\"status\": \""), 11, "\"status\": \"x");
  EXPECT_THROW(CertificateFromJson(broken), InputError);
}

}  // namespace
}  // namespace fzlmi::design
