#include "fzlmi/robot/two_link_enclosure.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "core/ball.hpp"
#include "fzlmi/core/error.hpp"
#include "robot/two_link_enclosure_internal.hpp"
#include "robot/two_link_terms.hpp"

namespace fzlmi::robot {
namespace {

using fzlmi::internal::Ball;
using Vec2 = Eigen::Vector2d;

Interval Around(double v, double rel) { return {v * (1.0 - rel), v * (1.0 + rel)}; }

/// The section-5 envelope: masses and lengths +-5 %, payload [0, 0.5] kg, tau_c and tau_d
/// with the section-5 coefficients +-10 %.
TwoLinkParameterBox Envelope(TwoLinkVariant variant = TwoLinkVariant::kLagrangian) {
  TwoLinkParameterBox p;
  p.variant = variant;
  p.m1 = Around(1.0, 0.05), p.m2 = Around(1.0, 0.05), p.l1 = Around(1.0, 0.05), p.l2 = Around(1.0, 0.05);
  p.payload = {0.0, 0.5};
  p.uncertainty = UncertaintySelection::kBoth;
  const double b[2] = {1.0, 1.2}, a[2] = {10.0, 5.0}, w[2] = {3.0, 2.0}, f[2] = {2.0, 1.0};
  for (int i = 0; i < 2; ++i) {
    p.viscous[i] = Around(b[i], 0.1), p.amplitude[i] = Around(a[i], 0.1);
    p.frequency[i] = Around(w[i], 0.1), p.coulomb[i] = Around(f[i], 0.1);
  }
  return p;
}

/// A point of [lo, hi]: an end one time in three, else uniform.
double Pick(std::mt19937_64& rng, const Interval& v) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double r = u(rng);
  if (r < 1.0 / 6.0) return v.lo;
  if (r < 1.0 / 3.0) return v.hi;
  return v.lo + (v.hi - v.lo) * u(rng);
}

/// A random arm of the box (m2 holds the payload) and the payload drawn.
TwoLinkArmOptions PickArm(std::mt19937_64& rng, const TwoLinkParameterBox& p) {
  TwoLinkArmOptions o;
  o.variant = p.variant;
  o.uncertainty = p.uncertainty;
  o.gravity = p.gravity;
  o.sign_smoothing = p.sign_smoothing;
  o.m1 = Pick(rng, p.m1), o.m2 = Pick(rng, p.m2) + Pick(rng, p.payload);
  o.l1 = Pick(rng, p.l1), o.l2 = Pick(rng, p.l2);
  for (int i = 0; i < 2; ++i) {
    o.viscous(i) = Pick(rng, p.viscous[i]), o.amplitude(i) = Pick(rng, p.amplitude[i]);
    o.frequency(i) = Pick(rng, p.frequency[i]), o.coulomb(i) = Pick(rng, p.coulomb[i]);
  }
  return o;
}

/// The terms at a point in Arb at 256 bits (an evaluation independent of the double arm's
/// rounding and of the 64-bit balls of the enclosure).
internal::TwoLinkTerms<Ball> Precise(const TwoLinkArmOptions& o, const Vec2& q, const Vec2& qd) {
  fzlmi::internal::ScopedBallPrecision precise(256);
  const auto pd = internal::PointParams(o);
  internal::TwoLinkParams<Ball> p;
  p.variant = pd.variant, p.uncertainty = pd.uncertainty, p.gravity = pd.gravity;
  p.sign_smoothing = pd.sign_smoothing;
  p.m1 = Ball(pd.m1), p.m2 = Ball(pd.m2), p.l1 = Ball(pd.l1), p.l2 = Ball(pd.l2), p.payload = Ball(0.0);
  for (int i = 0; i < 2; ++i) {
    p.viscous[i] = Ball(pd.viscous[i]), p.amplitude[i] = Ball(pd.amplitude[i]);
    p.frequency[i] = Ball(pd.frequency[i]), p.coulomb[i] = Ball(pd.coulomb[i]);
  }
  const Ball qb[2] = {Ball(q(0)), Ball(q(1))}, qdb[2] = {Ball(qd(0)), Ball(qd(1))};
  internal::TwoLinkTerms<Ball> t;
  internal::EvaluateTerms(p, qb, qdb, &t);
  return t;
}

bool Inside(const Interval& v, const Ball& b) { return v.lo <= b.Lower() && b.Upper() <= v.hi; }

// ---- CellEnclosures ----

void ExpectCellsContainSamples(const TwoLinkParameterBox& params, const Interval q_box[2],
                               const std::vector<InputMatrixCell>& cells, int n, std::mt19937_64& rng) {
  ASSERT_EQ(cells.size(), static_cast<size_t>(n) * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const InputMatrixCell& c = cells[static_cast<size_t>(i) * n + j];
      // Joint 1 slowest; the cells tile the box with shared edges.
      if (j > 0) {
        EXPECT_EQ(c.q[1].lo, cells[static_cast<size_t>(i) * n + j - 1].q[1].hi);
      }
      if (i > 0) {
        EXPECT_EQ(c.q[0].lo, cells[static_cast<size_t>(i - 1) * n + j].q[0].hi);
      }
      if (i == 0) {
        EXPECT_EQ(c.q[0].lo, q_box[0].lo);
      }
      if (j == n - 1) {
        EXPECT_EQ(c.q[1].hi, q_box[1].hi);
      }
      EXPECT_EQ(c.G[0][1].lo, c.G[1][0].lo);
      EXPECT_EQ(c.G[0][1].hi, c.G[1][0].hi);
      for (int s = 0; s < 40; ++s) {
        const TwoLinkArmOptions o = PickArm(rng, params);
        const Vec2 q(Pick(rng, c.q[0]), Pick(rng, c.q[1]));
        ModelTerms<2> t;
        TwoLinkArm(o).Evaluate(q, Vec2::Zero(), &t);
        const auto precise = Precise(o, q, Vec2::Zero());
        for (int a = 0; a < 2; ++a)
          for (int b = 0; b < 2; ++b) {
            EXPECT_TRUE(c.G[a][b].Contains(t.G(a, b)))
                << "cell " << i << "," << j << " G" << a << b << " = " << t.G(a, b) << " not in [" << c.G[a][b].lo
                << ", " << c.G[a][b].hi << "] at q = " << q.transpose() << ", m2' = " << o.m2;
            EXPECT_TRUE(Inside(c.G[a][b], precise.G[a][b]));
          }
      }
    }
}

TEST(CellEnclosures, ContainTheInverseInertiaOfSampledArmsAndPoses) {
  const auto params = Envelope();
  const Interval q_box[2] = {{-0.6, 0.6}, {-0.4, 0.8}};
  EnclosureOptions o;
  o.cells_per_joint = 6;
  std::mt19937_64 rng(21);
  ExpectCellsContainSamples(params, q_box, CellEnclosures(params, q_box, o), 6, rng);
  // The other parameter rule (one evaluation over the whole box) is an enclosure too.
  internal::CellMethod whole;
  whole.rule = internal::CellParameterRule::kWholeBox;
  ExpectCellsContainSamples(params, q_box, internal::CellEnclosuresWith(params, q_box, o, whole), 6, rng);
}

TEST(CellEnclosures, AreTightForAPointArm) {
  // A point parameter box, small cells: each enclosure is within a few times the range the
  // cell's sampled poses show (a loose but valid [-1e3, 1e3] would fail this).
  TwoLinkArmOptions arm;
  const auto params = TwoLinkParameterBox::Point(arm);
  const Interval q_box[2] = {{-1.0, 1.0}, {-1.0, 1.0}};
  EnclosureOptions o;
  o.cells_per_joint = 16;
  const auto cells = CellEnclosures(params, q_box, o);
  const TwoLinkArm model(arm);
  double worst = 0.0;
  for (const auto& c : cells) {
    for (int a = 0; a < 2; ++a)
      for (int b = a; b < 2; ++b) {
        double lo = INFINITY, hi = -INFINITY;
        for (int u = 0; u <= 4; ++u)
          for (int v = 0; v <= 4; ++v) {
            const Vec2 q(c.q[0].lo + c.q[0].Width() * u / 4.0, c.q[1].lo + c.q[1].Width() * v / 4.0);
            ModelTerms<2> t;
            model.Evaluate(q, Vec2::Zero(), &t);
            lo = std::min(lo, t.G(a, b)), hi = std::max(hi, t.G(a, b));
          }
        EXPECT_LE(c.G[a][b].lo, lo);
        EXPECT_GE(c.G[a][b].hi, hi);
        worst = std::max(worst, c.G[a][b].Width() / (hi - lo + 1e-6));
      }
  }
  EXPECT_LT(worst, 4.0);
}

TEST(CellEnclosures, HullOfCellsIsTheirEnvelope) {
  const auto params = Envelope();
  const Interval q_box[2] = {{-0.6, 0.6}, {-0.6, 0.6}};
  EnclosureOptions o;
  o.cells_per_joint = 5;
  const auto cells = CellEnclosures(params, q_box, o);
  Interval G[2][2];
  HullOfCells(cells, G);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      double lo = INFINITY, hi = -INFINITY;
      for (const auto& c : cells) lo = std::min(lo, c.G[a][b].lo), hi = std::max(hi, c.G[a][b].hi);
      EXPECT_EQ(G[a][b].lo, lo);
      EXPECT_EQ(G[a][b].hi, hi);
    }
  // G11 = 1 / (l1^2 (m1 + m2' sin^2)) is largest at the lightest, shortest arm, delta = 0.
  EXPECT_GE(G[0][0].hi, 1.0 / (0.95 * 0.95 * 0.95));
  EXPECT_LT(G[0][0].hi, 1.0 / (0.95 * 0.95 * 0.95) * 1.05);
  EXPECT_THROW(HullOfCells({}, G), InputError);
}

TEST(CellEnclosures, RejectInvalidInput) {
  const auto params = Envelope();
  const Interval good[2] = {{-0.6, 0.6}, {-0.6, 0.6}};
  EnclosureOptions o;
  for (int n : {0, -3, 1001}) {
    o.cells_per_joint = n;
    EXPECT_THROW(CellEnclosures(params, good, o), InputError) << n;
  }
  o.cells_per_joint = 4;
  const Interval inverted[2] = {{0.6, -0.6}, {-0.6, 0.6}};
  EXPECT_THROW(CellEnclosures(params, inverted, o), InputError);
  const Interval nan_box[2] = {{-0.6, 0.6}, {NAN, 0.6}};
  EXPECT_THROW(CellEnclosures(params, nan_box, o), InputError);
  auto bad = params;
  bad.m1 = {0.0, 1.0};  // a mass interval reaching 0
  EXPECT_THROW(CellEnclosures(bad, good, o), InputError);
  bad = params;
  bad.payload = {-0.1, 0.5};
  EXPECT_THROW(CellEnclosures(bad, good, o), InputError);
  bad = params;
  bad.l2 = {1.1, 1.0};
  EXPECT_THROW(CellEnclosures(bad, good, o), InputError);
  bad = params;
  bad.coulomb[1] = {-1.0, 1.0};
  EXPECT_THROW(CellEnclosures(bad, good, o), InputError);
  bad = params;
  bad.amplitude[0] = {INFINITY, INFINITY};
  EXPECT_THROW(CellEnclosures(bad, good, o), InputError);
  bad = params;
  bad.sign_smoothing = -1.0;
  EXPECT_THROW(CellEnclosures(bad, good, o), InputError);
  try {
    bad = params;
    bad.m2 = {1.0, NAN};
    CellEnclosures(bad, good, o);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("m2"), std::string::npos) << e.what();
  }
}

TEST(CellEnclosures, ThrowNumericalErrorWhereTheDeterminantBallHoldsZero) {
  // m1 = 1e-30 kg is valid (> 0), but where sin(q1 - q2) can be 0 the determinant
  // l1^2 l2^2 m2' (m1 + m2' sin^2) is below the 64-bit balls' resolution of the sum m1 +
  // m2' sin^2 (~1e-20 here): its ball holds 0, and the cell says so, by name.
  auto params = Envelope();
  params.m1 = {1e-30, 1e-30};
  const Interval q_box[2] = {{-0.6, 0.6}, {-0.6, 0.6}};
  EnclosureOptions o;
  o.cells_per_joint = 4;
  try {
    CellEnclosures(params, q_box, o);
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("q1 in ["), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("determinant"), std::string::npos) << e.what();
  }
  // Away from q1 = q2 the same arm is fine.
  const Interval apart[2] = {{0.5, 0.6}, {-0.6, -0.5}};
  EXPECT_NO_THROW(CellEnclosures(params, apart, o));
  // The guard itself.
  EXPECT_THROW(internal::CheckDeterminant(Ball::FromInterval(-1e-3, 1.0), "a box"), NumericalError);
  EXPECT_THROW(internal::CheckDeterminant(Ball::FromInterval(NAN, NAN), "a box"), NumericalError);
  EXPECT_NO_THROW(internal::CheckDeterminant(Ball::FromInterval(1e-3, 1.0), "a box"));
}

// ---- EncloseDriftNorm ----

StateBox Box(Interval q1, Interval q2, Interval qd1, Interval qd2) {
  StateBox s;
  s.q[0] = q1, s.q[1] = q2, s.qd[0] = qd1, s.qd[1] = qd2;
  return s;
}

/// The largest |F + d| and |F_i + d_i| over samples of the box (corners of the state box
/// included), each checked against the bound, the double arm's and the 256-bit values.
double ExpectBoundHoldsSamples(const TwoLinkParameterBox& params, const StateBox& s, const DriftBound& r,
                               int samples, std::mt19937_64& rng) {
  double best = 0.0;
  for (int k = 0; k < samples; ++k) {
    const TwoLinkArmOptions o = PickArm(rng, params);
    Vec2 q(Pick(rng, s.q[0]), Pick(rng, s.q[1])), qd(Pick(rng, s.qd[0]), Pick(rng, s.qd[1]));
    if (k < 16) {  // the state box's corners
      q << (k & 1 ? s.q[0].hi : s.q[0].lo), (k & 2 ? s.q[1].hi : s.q[1].lo);
      qd << (k & 4 ? s.qd[0].hi : s.qd[0].lo), (k & 8 ? s.qd[1].hi : s.qd[1].lo);
    }
    ModelTerms<2> t;
    TwoLinkArm(o).Evaluate(q, qd, &t);
    const Vec2 fd = t.F + t.d;
    EXPECT_LE(fd.norm(), r.upper) << "q = " << q.transpose() << " qd = " << qd.transpose();
    EXPECT_LE(std::abs(fd(0)), r.component_upper[0]);
    EXPECT_LE(std::abs(fd(1)), r.component_upper[1]);
    const auto precise = Precise(o, q, qd);
    EXPECT_LE(Sqrt(Sqr(precise.drift[0]) + Sqr(precise.drift[1])).Upper(), r.upper);
    best = std::max(best, fd.norm());
  }
  return best;
}

void ExpectWitnessInside(const StateBox& s, const DriftBound& r) {
  EXPECT_TRUE(s.q[0].Contains(r.witness(0)));
  EXPECT_TRUE(s.qd[0].Contains(r.witness(1)));
  EXPECT_TRUE(s.q[1].Contains(r.witness(2)));
  EXPECT_TRUE(s.qd[1].Contains(r.witness(3)));
}

TEST(EncloseDriftNorm, BoundsSampledDriftAndReachesTheGap) {
  const auto params = Envelope();
  const StateBox s = Box({0.1, 0.45}, {-0.3, 0.0}, {1.5, 3.0}, {-3.0, -1.5});
  EnclosureOptions o;
  o.relative_gap = 0.02;
  const DriftBound r = EncloseDriftNorm(params, s, o);
  EXPECT_TRUE(r.converged);
  EXPECT_LE(r.upper - r.lower, 0.02 * r.upper);
  EXPECT_GT(r.lower, 0.0);
  EXPECT_LE(r.boxes, o.max_boxes);
  ExpectWitnessInside(s, r);
  std::mt19937_64 rng(3);
  const double sampled = ExpectBoundHoldsSamples(params, s, r, 3000, rng);
  // The lower bound is |F + d| at a point of the box, so no sample can be that far above it
  // unless the bound is wrong somewhere; and it is a lower bound: a rigorous bound over the
  // witness' own state alone is not below it.
  EXPECT_GT(sampled, 0.8 * r.lower);
  const DriftBound at_witness = EncloseDriftNorm(
      params, Box({r.witness(0), r.witness(0)}, {r.witness(2), r.witness(2)}, {r.witness(1), r.witness(1)},
                  {r.witness(3), r.witness(3)}),
      o);
  EXPECT_LE(r.lower, at_witness.upper);
  EXPECT_LE(at_witness.upper, r.upper);
}

TEST(EncloseDriftNorm, GapShrinksAndUpperBoundDecreasesWithTheBudget) {
  const auto params = Envelope();
  const StateBox s = Box({-0.6, 0.6}, {-0.6, 0.6}, {-3.0, 3.0}, {-3.0, 3.0});
  EnclosureOptions o;
  o.relative_gap = 1e-4;  // not reached: every run ends on its budget
  double last_upper = INFINITY, last_lower = 0.0, first_gap = 0.0, gap = 0.0;
  for (int budget : {20, 200, 2000, 20000}) {
    o.max_boxes = budget;
    const DriftBound r = EncloseDriftNorm(params, s, o);
    EXPECT_FALSE(r.converged);
    EXPECT_LE(r.boxes, budget);       // a budget, never exceeded
    EXPECT_GE(r.boxes, budget - 20);  // (the search stops before a step that could pass it)
    EXPECT_LE(r.upper, last_upper) << budget;
    EXPECT_GE(r.lower, last_lower) << budget;
    gap = (r.upper - r.lower) / r.upper;
    if (budget == 20) first_gap = gap;
    last_upper = r.upper, last_lower = r.lower;
  }
  EXPECT_LT(gap, 0.5 * first_gap);
  EXPECT_LT(gap, 0.15);
}

TEST(EncloseDriftNorm, PayloadRangeCoversHeavyArms) {
  // Near q2 = 0 with both links swinging, the Coriolis and gravity terms of link 2 grow with
  // m2 faster than the inertia does: a payload at the tip raises |F + d| there.
  auto params = Envelope();
  params.uncertainty = UncertaintySelection::kNone;
  const StateBox s = Box({0.15, 0.25}, {-0.05, 0.05}, {-3.0, -2.8}, {-3.0, -2.8});
  EnclosureOptions o;
  params.payload = {0.0, 0.0};
  const DriftBound light = EncloseDriftNorm(params, s, o);
  params.payload = {0.0, 1.5};
  const DriftBound heavy = EncloseDriftNorm(params, s, o);
  EXPECT_TRUE(heavy.converged);
  std::mt19937_64 rng(17);
  ExpectBoundHoldsSamples(params, s, heavy, 1500, rng);
  // Some heavy arm exceeds the payload-free bound (so a bound that ignored the payload
  // would fail above), and the payload's bound holds it.
  double worst_heavy = 0.0;
  for (int k = 0; k < 400; ++k) {
    TwoLinkArmOptions a = PickArm(rng, params);
    a.m2 = Pick(rng, params.m2) + 1.5;
    const Vec2 q(Pick(rng, s.q[0]), Pick(rng, s.q[1])), qd(Pick(rng, s.qd[0]), Pick(rng, s.qd[1]));
    ModelTerms<2> t;
    TwoLinkArm(a).Evaluate(q, qd, &t);
    worst_heavy = std::max(worst_heavy, (t.F + t.d).norm());
  }
  EXPECT_GT(worst_heavy, light.upper);
  EXPECT_LE(worst_heavy, heavy.upper);
}

TEST(EncloseDriftNorm, CoulombFrictionAcrossZeroVelocityCoversBothSigns) {
  auto params = Envelope();
  params.coulomb[0] = {8.0, 10.0};  // a large jump at qd1 = 0
  const StateBox s = Box({0.0, 0.1}, {-0.1, 0.0}, {-0.2, 0.2}, {0.5, 0.6});
  EnclosureOptions o;
  const DriftBound r = EncloseDriftNorm(params, s, o);
  std::mt19937_64 rng(29);
  ExpectBoundHoldsSamples(params, s, r, 1500, rng);
  TwoLinkArmOptions a;
  a.uncertainty = UncertaintySelection::kBoth;
  a.coulomb(0) = 10.0;
  const TwoLinkArm arm(a);
  double value[3];
  const double rates[3] = {-1e-9, 0.0, 1e-9};
  for (int k = 0; k < 3; ++k) {
    ModelTerms<2> t;
    arm.Evaluate(Vec2(0.05, -0.05), Vec2(rates[k], 0.55), &t);
    value[k] = (t.F + t.d).norm();
    EXPECT_LE(value[k], r.upper);
  }
  // The two sides differ by the jump: the bound holds the larger one, whichever side it is.
  EXPECT_GT(std::abs(value[0] - value[2]), 1.0);
  // The same box without crossing 0 from one side is bounded lower than the crossing box
  // on the side that is smaller.
  const bool negative_larger = value[0] > value[2];
  const DriftBound side = EncloseDriftNorm(
      params, Box(s.q[0], s.q[1], negative_larger ? Interval{0.0, 0.2} : Interval{-0.2, 0.0}, s.qd[1]), o);
  EXPECT_LT(side.upper, r.upper);
}

TEST(EncloseDriftNorm, PaperVariantAndSmoothedSign) {
  const StateBox s = Box({0.2, 0.3}, {-0.2, -0.1}, {2.5, 3.0}, {-3.0, -2.5});
  EnclosureOptions o;
  std::mt19937_64 rng(31);
  const DriftBound lag = EncloseDriftNorm(Envelope(TwoLinkVariant::kLagrangian), s, o);
  const auto paper_params = Envelope(TwoLinkVariant::kPaper);
  const DriftBound paper = EncloseDriftNorm(paper_params, s, o);
  EXPECT_TRUE(paper.converged);
  ExpectBoundHoldsSamples(paper_params, s, paper, 800, rng);
  // The printed c2 has the other sign: a different supremum (each within its 2 % gap).
  EXPECT_GT(std::abs(paper.upper - lag.upper), 0.05 * lag.upper);
  auto smooth = Envelope();
  smooth.sign_smoothing = 0.05;
  const StateBox crossing = Box({0.2, 0.3}, {-0.2, -0.1}, {-0.3, 0.3}, {-3.0, -2.5});
  const DriftBound r = EncloseDriftNorm(smooth, crossing, o);
  EXPECT_TRUE(r.converged);
  ExpectBoundHoldsSamples(smooth, crossing, r, 800, rng);
}

TEST(EncloseDriftNorm, PointBoxIsTight) {
  TwoLinkArmOptions a;
  a.uncertainty = UncertaintySelection::kBoth;
  const auto params = TwoLinkParameterBox::Point(a);
  const StateBox s = Box({0.3, 0.3}, {-0.2, -0.2}, {1.0, 1.0}, {-2.0, -2.0});
  EnclosureOptions o;
  o.relative_gap = 0.0;
  const DriftBound r = EncloseDriftNorm(params, s, o);
  ModelTerms<2> t;
  TwoLinkArm(a).Evaluate(Vec2(0.3, -0.2), Vec2(1.0, -2.0), &t);
  const double v = (t.F + t.d).norm();
  EXPECT_LE(r.lower, v * (1 + 1e-14));
  EXPECT_GE(r.upper, v * (1 - 1e-14));
  EXPECT_LT(r.upper - r.lower, 1e-12 * v);
  EXPECT_LE(r.boxes, 2);
}

TEST(EncloseDriftNorm, IsDeterministic) {
  const auto params = Envelope();
  const StateBox s = Box({-0.3, 0.5}, {-0.6, 0.2}, {-1.0, 3.0}, {-3.0, 2.0});
  EnclosureOptions o;
  o.max_boxes = 5000;
  const DriftBound a = EncloseDriftNorm(params, s, o), b = EncloseDriftNorm(params, s, o);
  EXPECT_EQ(a.upper, b.upper);
  EXPECT_EQ(a.lower, b.lower);
  EXPECT_EQ(a.boxes, b.boxes);
  EXPECT_EQ(a.witness, b.witness);
  EXPECT_EQ(a.component_upper[0], b.component_upper[0]);
}

TEST(EncloseDriftNorm, RejectsInvalidInputAndReportsUnresolvableBoxes) {
  const auto params = Envelope();
  const StateBox good = Box({-0.6, 0.6}, {-0.6, 0.6}, {-3.0, 3.0}, {-3.0, 3.0});
  EnclosureOptions o;
  EXPECT_THROW(EncloseDriftNorm(params, Box({0.6, -0.6}, {0, 0}, {0, 0}, {0, 0}), o), InputError);
  EXPECT_THROW(EncloseDriftNorm(params, Box({0, 0}, {0, 0}, {NAN, 0}, {0, 0}), o), InputError);
  EXPECT_THROW(EncloseDriftNorm(params, Box({0, 0}, {0, 0}, {0, 0}, {0, INFINITY}), o), InputError);
  for (double gap : {-0.1, 1.0, static_cast<double>(NAN)}) {
    EnclosureOptions bad = o;
    bad.relative_gap = gap;
    EXPECT_THROW(EncloseDriftNorm(params, good, bad), InputError) << gap;
  }
  EnclosureOptions bad = o;
  bad.max_boxes = 0;
  EXPECT_THROW(EncloseDriftNorm(params, good, bad), InputError);
  auto m = params;
  m.m1 = {-1.0, 1.0};
  EXPECT_THROW(EncloseDriftNorm(m, good, o), InputError);
  // The 1e-30 kg link of the cell test: the boxes around q1 = q2 cannot be resolved by
  // splitting within the budget, and the search says where.
  m = params;
  m.m1 = {1e-30, 1e-30};
  o.max_boxes = 2000;
  try {
    EncloseDriftNorm(m, Box({-0.1, 0.1}, {-0.1, 0.1}, {1.0, 2.0}, {1.0, 2.0}), o);
    FAIL() << "no NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("q1 in ["), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fzlmi::robot
