// The fits of f and g over the operating envelope (design/envelope_fits.hpp): the minimax LPs,
// the enclosure of the fitted error (containment against dense sampling and a 256-bit
// evaluation), the projection-set findings, and the branch and bound itself.
#include "fzlmi/design/envelope_fits.hpp"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <random>

#include "design/abs_max_search.hpp"
#include "design/minimax_fit.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/robot/two_link_arm.hpp"

namespace fzlmi::design {
namespace {

using fzlmi::internal::Ball;

OperatingEnvelope Envelope() {
  OperatingEnvelope e;
  e.n = 2;
  e.q_min = Eigen::Vector2d(-0.5, -0.5);
  e.q_max = Eigen::Vector2d(0.5, 0.5);
  e.qd_max = Eigen::Vector2d(4, 4);
  e.r_min = Eigen::Vector2d(-0.3, -0.3);
  e.r_max = Eigen::Vector2d(0.3, 0.3);
  e.rd_max = e.rdd_max = Eigen::Vector2d::Zero();
  e.e0_min = Eigen::Vector4d(-0.02, 0, -0.02, 0);
  e.e0_max = Eigen::Vector4d(0.02, 0, 0.02, 0);
  e.xbar0_min = e.xbar0_max = Eigen::Vector4d::Zero();
  e.parameters = robot::TwoLinkParameterBox::Point(robot::TwoLinkArmOptions());
  e.parameters.m1 = {0.98, 1.02};
  e.parameters.m2 = {0.98, 1.02};
  e.parameters.l1 = {0.99, 1.01};
  e.parameters.l2 = {0.99, 1.01};
  e.parameters.payload = {0.0, 0.05};
  e.parameters.uncertainty = robot::UncertaintySelection::kBoth;  // section 5's tau_c (in F) and tau_d (in d)
  for (int i = 0; i < 2; ++i) {
    e.parameters.viscous[i] = {0.9 * e.parameters.viscous[i].lo, 1.1 * e.parameters.viscous[i].hi};
    e.parameters.amplitude[i] = {0.9 * e.parameters.amplitude[i].lo, 1.1 * e.parameters.amplitude[i].hi};
  }
  return e;
}

ControllerBounds Bounds(double f_M) {
  ControllerBounds c;
  c.gains.pd = (Eigen::MatrixXd(2, 2) << 1e4, 400, 1e4, 400).finished();
  c.gains.observer = (Eigen::MatrixXd(2, 2) << 2000, 1e6, 2000, 1e6).finished();
  c.f_M = f_M;
  c.g_m = Eigen::Vector2d(0.855, 1.71);
  c.g_M = Eigen::Vector2d(0.945, 1.89);
  return c;
}

EnvelopeFitOptions Fast() {
  EnvelopeFitOptions o;
  o.samples = 4;
  o.max_boxes = 4000;
  return o;
}

const fuzzy::FuzzyRuleBases& Bases() {
  static const fuzzy::FuzzyRuleBases b(fuzzy::DefaultRuleBases(2));
  return b;
}

// The model's term at a point, in doubles (TwoLinkArm, an independent form of M and F).
double ModelAt(const std::string& term, int joint, const Eigen::VectorXd& x) {
  robot::TwoLinkArmOptions a;
  const int s = term == "f" ? 4 : 2;
  a.m1 = x(s);
  a.m2 = x(s + 1);  // m2 + payload as m2
  a.l1 = x(s + 2);
  a.l2 = x(s + 3);
  a.uncertainty = robot::UncertaintySelection::kNone;
  if (term == "f") {
    a.uncertainty = robot::UncertaintySelection::kTauC;  // F of (2) holds tau_c
    a.viscous = Eigen::Vector2d(x(s + 4), x(s + 5));
    a.amplitude = Eigen::Vector2d(x(s + 6), x(s + 7));
    a.frequency = Eigen::Vector2d(x(s + 8), x(s + 9));
  }
  const robot::TwoLinkArm arm(a);
  const robot::TwoLinkArm::Vec q(x(0), x(1));
  robot::TwoLinkArm::Mat M;
  arm.Inertia(q, &M);
  const Eigen::Matrix2d G = M.inverse();
  if (term == "g") return G(joint, joint);
  const robot::TwoLinkArm::Vec qd(x(2), x(3));
  robot::ModelTerms<2> t;
  arm.Evaluate(q, qd, &t);
  return t.F(joint);
}

double Approx(const std::string& term, int joint, const Eigen::VectorXd& theta, const Eigen::VectorXd& x) {
  auto v = Bases().MakeValues();
  double z[4] = {x(0), x(1), term == "f" ? x(2) : 0.0, term == "f" ? x(3) : 0.0};
  Bases().Evaluate(z, &v);
  const auto& off = term == "f" ? Bases().f_offsets() : Bases().g_offsets();
  const Eigen::VectorXd& b = term == "f" ? v.phi : v.psi;
  return theta.dot(b.segment(off[joint], off[joint + 1] - off[joint]));
}

TEST(MinimaxFit, RecoversAnExactFitAndRespectsTheBall) {
  // y = theta0^T b exactly: the free fit reaches error ~0; the ball of radius |theta0| / 2 cannot.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  internal::FitSamples s;
  s.basis.resize(60, 3);
  for (int k = 0; k < 60; ++k) s.basis.row(k) << u(rng), u(rng), u(rng);
  const Eigen::Vector3d theta0(1.0, -2.0, 0.5);
  s.y = s.basis * theta0;
  internal::FitSetSpec free;
  free.set = internal::FitSet::kFree;
  free.free_bound = 100;
  const auto f = internal::SolveMinimaxFit({s}, free, {});
  EXPECT_LT(internal::MaxSampleError(s, f.theta[0]), 1e-6);
  internal::FitSetSpec ball;
  ball.set = internal::FitSet::kBall;
  ball.radius = theta0.norm() / 2;
  const auto b = internal::SolveMinimaxFit({s}, ball, {});
  EXPECT_LE(b.theta[0].norm(), ball.radius);
  EXPECT_GT(internal::MaxSampleError(s, b.theta[0]), 1e-3);
  // The smallest ball that reaches the free error holds theta0 (the exact fit) and no less.
  const auto need = internal::SolveSmallestSet({s}, Eigen::VectorXd::Constant(1, 1e-6), ball, {});
  EXPECT_NEAR(need.radius, theta0.norm(), 1e-3);
}

// Many samples: the fit is solved by row generation (a subset, then the samples it violates);
// its answer is the minimax over all of them. y = 0.5 + 2 s + 0.1 sin(40 s) on [-1, 1]: the best
// line is 0.5 + 2 s with error 0.1 (the sine equioscillates), within the samples' resolution.
TEST(MinimaxFit, RowGenerationReachesTheMinimaxOfEverySample) {
  internal::FitSamples s;
  const int n = 6000;
  s.basis.resize(n, 2);
  s.y.resize(n);
  for (int k = 0; k < n; ++k) {
    const double x = -1.0 + 2.0 * k / (n - 1);
    s.basis.row(k) << 1.0, x;
    s.y(k) = 0.5 + 2.0 * x + 0.1 * std::sin(40.0 * x);
  }
  internal::FitSetSpec free;
  free.set = internal::FitSet::kFree;
  free.free_bound = 100;
  const auto f = internal::SolveMinimaxFit({s}, free, {});
  const double e = internal::MaxSampleError(s, f.theta[0]);
  EXPECT_LE(e, 0.1 * (1 + 1e-6));
  EXPECT_GE(e, 0.1 * (1 - 1e-4));
  EXPECT_NEAR(f.theta[0](0), 0.5, 1e-3);
  EXPECT_NEAR(f.theta[0](1), 2.0, 1e-3);
  // Inside a box that excludes the slope, the fit is the best line with slope 1.5.
  internal::FitSetSpec box;
  box.set = internal::FitSet::kBox;
  box.lo = Eigen::VectorXd::Constant(1, -1.5);
  box.hi = Eigen::VectorXd::Constant(1, 1.5);
  const auto b = internal::SolveMinimaxFit({s}, box, {});
  EXPECT_LE(b.theta[0].maxCoeff(), 1.5);
  // The slope sits on its bound (the true one is 2); the best offset by brute force over a fine grid.
  double brute = INFINITY;
  for (int j = 0; j <= 20000; ++j) {
    Eigen::Vector2d th(0.4 + 1e-5 * j, 1.5);
    brute = std::min(brute, internal::MaxSampleError(s, th));
  }
  EXPECT_NEAR(b.theta[0](1), 1.5, 1e-6);
  EXPECT_LE(internal::MaxSampleError(s, b.theta[0]), brute * (1 + 1e-6));
  EXPECT_GE(internal::MaxSampleError(s, b.theta[0]), brute - 1e-5);
}

TEST(MinimaxFit, SmallestBoxesEnlargeOnlyWhatTheFitNeeds) {
  internal::FitSamples s;
  s.basis = Eigen::MatrixXd::Identity(2, 2);
  s.y = Eigen::Vector2d(0.5, 2.5);  // theta = y exactly
  internal::FitSetSpec box;
  box.set = internal::FitSet::kBox;
  box.lo = Eigen::VectorXd::Constant(1, 1.0);
  box.hi = Eigen::VectorXd::Constant(1, 2.0);
  const auto need = internal::SolveSmallestSet({s}, Eigen::VectorXd::Constant(1, 0.1), box, {});
  EXPECT_NEAR(need.lo(0), 0.6, 1e-4);
  EXPECT_NEAR(need.hi(0), 2.4, 1e-4);
  EXPECT_THROW(internal::SolveSmallestSet({s}, Eigen::VectorXd::Constant(1, 0.1), internal::FitSetSpec{}, {}),
               InputError);
}

TEST(AbsMaxSearch, EnclosesAKnownSupremum) {
  // h(x, y) = sin(3x) cos(2y) - x y on [-1, 1]^2: the bound holds and the gap closes.
  const auto h = [](const std::vector<Ball>& v) { return Sin(3.0 * v[0]) * Cos(2.0 * v[1]) - v[0] * v[1]; };
  const auto r = internal::SupAbs({-1, -1}, {1, 1}, h, 0.01, 100000, {"x", "y"});
  EXPECT_TRUE(r.converged);
  double sampled = 0;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) {
      const double x = -1 + i / 200.0, y = -1 + j / 200.0;
      sampled = std::max(sampled, std::abs(std::sin(3 * x) * std::cos(2 * y) - x * y));
    }
  EXPECT_GE(r.upper, sampled);
  EXPECT_LE(r.lower, sampled + 1e-12);
  EXPECT_LE(r.upper - r.lower, 0.01 * r.upper + 1e-15);
  // Budgets are never exceeded, and a budget-stopped search still bounds from above.
  const auto b = internal::SupAbs({-1, -1}, {1, 1}, h, 1e-9, 51, {"x", "y"});
  EXPECT_LE(b.boxes, 51);
  EXPECT_FALSE(b.converged);
  EXPECT_GE(b.upper, sampled);
  EXPECT_THROW(internal::SupAbs({1}, {0}, h, 0.1, 10, {}), InputError);
}

TEST(AbsMaxSearch, NamesTheBoxWhereTheFunctionIsNotFinite) {
  const auto h = [](const std::vector<Ball>& v) { return Ball(1.0) / v[0]; };
  try {
    internal::SupAbs({0.0}, {1.0}, h, 0.01, 200, {"x"});
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("x in [0"), std::string::npos) << e.what();
  }
}

TEST(EnvelopeFits, EnclosuresContainDenseSamplesAndHighPrecisionValues) {
  const OperatingEnvelope env = Envelope();
  const EnvelopeFits fits = FitOverEnvelope(env, Bases(), Bounds(2.0), Fast());
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const TermFit* t : {&fits.f, &fits.g}) {
    ASSERT_EQ(t->theta.size(), 2u);
    ASSERT_EQ(t->eps.size(), 2u);
    const bool f = t->term == "f";
    Eigen::VectorXd lo(f ? 14 : 12), hi(f ? 14 : 12);
    // The parameters tau_c's coefficients last (g does not depend on them: their centres).
    if (f)
      lo << -0.5, -0.5, -4, -4, 0.98, 0.98, 0.99, 0.99, 0.9, 1.08, 9, 4.5, 3, 2,
          hi << 0.5, 0.5, 4, 4, 1.02, 1.07, 1.01, 1.01, 1.1, 1.32, 11, 5.5, 3, 2;
    else
      lo << -0.5, -0.5, 0.98, 0.98, 0.99, 0.99, 1, 1.2, 10, 5, 3, 2,
          hi << 0.5, 0.5, 1.02, 1.07, 1.01, 1.01, 1, 1.2, 10, 5, 3, 2;
    for (int i = 0; i < 2; ++i) {
      const FitErrorBound& b = t->eps[i];
      EXPECT_LE(b.lower, b.upper);
      EXPECT_GE(b.upper, t->eps_samples(i) * (1 - 1e-12)) << t->term << i;  // the samples are in the box
      // The witness attains the lower bound (the point form, an independent model: TwoLinkArm).
      ASSERT_EQ(b.witness.size(), lo.size());
      const double at_witness = std::abs(ModelAt(t->term, i, b.witness) - Approx(t->term, i, t->theta[i], b.witness));
      EXPECT_NEAR(at_witness, b.lower, 1e-9 * (1 + b.lower));
      for (int k = 0; k < 3000; ++k) {
        Eigen::VectorXd x(lo.size());
        for (Eigen::Index d = 0; d < x.size(); ++d) x(d) = lo(d) + u(rng) * (hi(d) - lo(d));
        const double e = ModelAt(t->term, i, x) - Approx(t->term, i, t->theta[i], x);
        ASSERT_LE(std::abs(e), b.upper) << t->term << i << " at sample " << k;
        if (k % 300 == 0) {
          // The ball form at 256 bits holds the double evaluation and lies inside the bound.
          const auto [l, h] = internal::FitErrorAt(env, Bases(), t->term, i, t->theta[i], x, 256);
          EXPECT_LE(l, e + 1e-10 * (1 + std::abs(e)));
          EXPECT_GE(h, e - 1e-10 * (1 + std::abs(e)));
          EXPECT_LE(std::max(std::abs(l), std::abs(h)), b.upper);
        }
      }
    }
  }
}

TEST(EnvelopeFits, ThetaStaysInTheProjectionSetsAndFindingsNameTheBound) {
  const OperatingEnvelope env = Envelope();
  const ControllerBounds c = Bounds(2.0);
  const EnvelopeFits fits = FitOverEnvelope(env, Bases(), c, Fast());
  double sq = 0;
  for (const auto& t : fits.f.theta) sq += t.squaredNorm();
  EXPECT_LE(std::sqrt(sq), c.f_M);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(fits.g.theta[i].minCoeff(), c.g_m(i));
    EXPECT_LE(fits.g.theta[i].maxCoeff(), c.g_M(i));
    EXPECT_LE(fits.f.eps_unconstrained(i), fits.f.eps_samples(i) * (1 + 1e-6) + 1e-9);
    EXPECT_LE(fits.g.eps_unconstrained(i), fits.g.eps_samples(i) * (1 + 1e-6) + 1e-9);
  }
  // |F| reaches tens over this envelope (gravity, Coriolis at 4 rad/s): f_M = 2 cannot contain
  // Theta_f*, and the finding gives the f_M that would.
  EXPECT_FALSE(fits.f.contains_minimax);
  EXPECT_GT(fits.f.radius_needed, c.f_M);
  const auto findings = FitFindings(fits, c);
  ASSERT_FALSE(findings.empty());
  EXPECT_NE(findings.front().find("f_M >= "), std::string::npos) << findings.front();
  // With f_M at the needed radius (and a little room), the ball contains it.
  const EnvelopeFits wide = FitOverEnvelope(env, Bases(), Bounds(fits.f.radius_needed * 1.01), Fast());
  EXPECT_TRUE(wide.f.contains_minimax);
  for (int i = 0; i < 2; ++i)
    EXPECT_LE(wide.f.eps_samples(i), wide.f.eps_unconstrained(i) * (1 + 1e-3) + 1e-6);
  // Deterministic.
  const EnvelopeFits again = FitOverEnvelope(env, Bases(), c, Fast());
  EXPECT_EQ(again.f.theta[0], fits.f.theta[0]);
  EXPECT_EQ(again.g.eps[1].upper, fits.g.eps[1].upper);
}

TEST(EnvelopeFits, RejectsInvalidOptions) {
  EnvelopeFitOptions o = Fast();
  o.samples = 1;
  EXPECT_THROW(FitOverEnvelope(Envelope(), Bases(), Bounds(2.0), o), InputError);
  o = Fast();
  o.relative_gap = 0;
  EXPECT_THROW(FitOverEnvelope(Envelope(), Bases(), Bounds(2.0), o), InputError);
}

}  // namespace
}  // namespace fzlmi::design
