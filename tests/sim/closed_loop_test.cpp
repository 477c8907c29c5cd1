#include "fzlmi/sim/closed_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "support/files.hpp"

namespace fzlmi::sim {
namespace {

Scenario Paper() {
  auto cfg = io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  return io::ReadScenario(cfg);
}

/// Checks, at every sample, what the hook promises: bounds of the projection, g_hat in
/// [g_m, g_M], u of (37)/(9), and equation (2) with the true F, G, d.
class InvariantChecker final : public SampleObserver<2> {
 public:
  explicit InvariantChecker(const ClosedLoop<2>& loop) : loop_(loop) {}
  void OnSample(const ClosedLoopSample<2>& s) override {
    const auto& c = loop_.controller();
    ++samples;
    Eigen::VectorXd y(loop_.state_size());
    y << s.x, s.x_hat, s.ThetaF(), s.ThetaG();
    if (!loop_.ParametersInSet(y, 1e-12)) ++violations;
    for (int i = 0; i < 2; ++i) {
      if (s.g_hat(i) < c.g_m || s.g_hat(i) > c.g_M) ++violations;
      const auto& e = loop_.mode() == ControlMode::kObserver ? s.e_hat : s.e;
      const double u = (-s.f_hat(i) + s.qdd_r(i) + c.K(i, 0) * e(2 * i) + c.K(i, 1) * e(2 * i + 1)) / s.g_hat(i);
      max_u_mismatch = std::max(max_u_mismatch, std::abs(u - s.u(i)));
    }
    // (1) <-> (2): M (F + G u + d) + c + g + tau_c + tau_d = u.
    const Eigen::Vector2d qdd = s.robot.F + s.robot.G * s.u + s.robot.d;
    const Eigen::Vector2d res =
        s.robot.M * qdd + s.robot.c + s.robot.g + s.robot.tau_c + s.robot.tau_d - s.u;
    max_model_residual = std::max(max_model_residual, res.norm() / (1 + s.u.norm()));
    if (std::abs(s.basis.phi.head(27).sum() - 1) > 1e-12 || std::abs(s.basis.psi.tail(9).sum() - 1) > 1e-12)
      ++violations;
  }
  const ClosedLoop<2>& loop_;
  long long samples = 0, violations = 0;
  double max_u_mismatch = 0, max_model_residual = 0;
};

struct RunResult {
  SimulationSummary summary;
  RunMetrics<2> metrics{2, 0, 1};
  long long samples = 0, violations = 0;
};

RunResult RunScenario(Scenario sc) {
  auto built = BuildScenario(sc);
  RunResult r;
  r.metrics = RunMetrics<2>(2, sc.simulation.options.t_end / 2, 1.0);
  InvariantChecker checker(*built.loop);
  r.summary = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&r.metrics, &checker});
  r.samples = checker.samples;
  r.violations = checker.violations;
  EXPECT_LT(checker.max_u_mismatch, 1e-9);
  EXPECT_LT(checker.max_model_residual, 1e-10);
  return r;
}

TEST(ClosedLoop, PaperRegulationUnderBothUncertaintiesStaysBounded) {
  Scenario sc = Paper();
  sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
  sc.simulation.options.t_end = 10.0;
  const RunResult r = RunScenario(sc);
  EXPECT_EQ(r.summary.termination, Termination::kCompleted);
  EXPECT_EQ(r.summary.steps, 100000);
  EXPECT_EQ(r.samples, 100001);
  EXPECT_EQ(r.violations, 0);
  // Figures seen (docs/simulation.md): tail max error ~0.06 rad on joint 1 at t_end = 10 s.
  EXPECT_LT(r.metrics.tail_max_abs_error.maxCoeff(), 0.15);
  EXPECT_LT(r.metrics.max_abs_u.maxCoeff(), 100.0);
}

TEST(ClosedLoop, BoundedTrackingUnderBoth) {
  Scenario sc = Paper();
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
  const RunResult r = RunScenario(sc);  // the full 20 s
  EXPECT_EQ(r.summary.termination, Termination::kCompleted);
  EXPECT_EQ(r.violations, 0);
  // Figures seen with the default fuzzy sets (docs/simulation.md): tail max |e| = [0.46, 0.28]
  // rad, max |u| = [77, 101] N m. The bounds below leave room for other platforms' libm.
  EXPECT_LT(r.metrics.tail_max_abs_error.maxCoeff(), 0.7);
  EXPECT_LT(r.metrics.tail_rms_error.maxCoeff(), 0.45);
  EXPECT_LT(r.metrics.max_abs_u.maxCoeff(), 150.0);
  EXPECT_LE(r.metrics.max_norm_theta_f, 20.0 * (1 + 1e-12));
}

TEST(ClosedLoop, ObserverConvergesInTheNominalCase) {
  Scenario sc = Paper();
  sc.simulation.uncertainty = robot::UncertaintySelection::kNone;
  sc.simulation.options.t_end = 5.0;
  auto built = BuildScenario(sc);
  // Velocity estimation error |qd - qd_hat| early (t < 0.2 s) and late (t > 3 s).
  struct Obs final : SampleObserver<2> {
    double early = 0, late = 0, late_pos = 0;
    void OnSample(const ClosedLoopSample<2>& s) override {
      const Eigen::Vector2d ev(s.x(1) - s.x_hat(1), s.x(3) - s.x_hat(3));
      const Eigen::Vector2d ep(s.x(0) - s.x_hat(0), s.x(2) - s.x_hat(2));
      if (s.t < 0.2) early = std::max(early, ev.cwiseAbs().maxCoeff());
      if (s.t > 3.0) {
        late = std::max(late, ev.cwiseAbs().maxCoeff());
        late_pos = std::max(late_pos, ep.cwiseAbs().maxCoeff());
      }
    }
  } obs;
  const auto sum = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&obs});
  ASSERT_EQ(sum.termination, Termination::kCompleted);
  EXPECT_GT(obs.early, 0.5);          // x_hat(0) has zero velocities, x(0) has [2, 1]
  EXPECT_LT(obs.late, 1e-2);          // regulation: the arm settles, the estimate follows
  EXPECT_LT(obs.late_pos, 1e-4);
  EXPECT_LT(obs.late, 1e-2 * obs.early);
}

TEST(ClosedLoop, ProjectionHoldsAtEveryStepWithAggressiveAdaptation) {
  // Adaptation gains x1000 drive both parameter sets onto their bounds; every reading and
  // every projection form must keep them there at every sample.
  for (auto bound : {control::ThetaGBound::kElementwise, control::ThetaGBound::kFrobenius}) {
    for (auto form : {control::ProjectionForm::kStandard, control::ProjectionForm::kPrinted}) {
      Scenario sc = Paper();
      sc.simulation.reference.kind = Reference::Kind::kTracking;
      sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
      sc.simulation.options.t_end = 2.0;
      sc.controller.gamma1 = 1000.0;
      sc.controller.gamma2 = 100.0;
      sc.controller.projection = form;
      sc.controller.theta_g_bound = bound;
      if (bound == control::ThetaGBound::kFrobenius) sc.simulation.initial.theta_g = 0.55;  // inside that set
      const RunResult r = RunScenario(sc);
      EXPECT_EQ(r.violations, 0) << control::ToString(bound) << "/" << control::ToString(form);
      EXPECT_GT(r.metrics.f_projection_samples + r.metrics.g_clip_samples, 0);
      if (!r.summary.diverged()) {
        EXPECT_EQ(r.summary.termination, Termination::kCompleted);
      }
    }
  }
}

TEST(ClosedLoop, PaperThetaG0IsOutsideTheFrobeniusSet) {
  Scenario sc = Paper();
  sc.controller.theta_g_bound = control::ThetaGBound::kFrobenius;
  // Every element 1: |Theta_g(0)| = sqrt(18) = 4.24 > g_M = 2.5 (paper-notes 3b).
  EXPECT_THROW(BuildScenario(sc), InputError);
  sc.controller.SetGBounds(0.7, 2.5);  // 0.7 sqrt(18) = 2.97 > 2.5: the set is empty
  sc.simulation.initial.theta_g = 0.7;
  EXPECT_THROW(BuildScenario(sc), InputError);
}

TEST(ClosedLoop, FixedAndDynamicSizesGiveTheSameTrajectory) {
  Scenario sc = Paper();
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
  sc.simulation.options.t_end = 0.5;
  auto built = BuildScenario(sc);
  Eigen::VectorXd y2, yd;
  Simulate<2>(*built.loop, built.y0, sc.simulation.options, {}, &y2);
  auto dyn = std::make_shared<robot::DynamicManipulator<2>>(built.arm);
  ClosedLoop<Eigen::Dynamic> loop(dyn, fuzzy::FuzzyRuleBases(sc.fuzzy), sc.controller, sc.simulation.reference,
                                  sc.simulation.mode);
  Simulate<Eigen::Dynamic>(loop, built.y0, sc.simulation.options, {}, &yd);
  EXPECT_LT((y2 - yd).cwiseAbs().maxCoeff(), 1e-12);
}

// Records everything a sample carries, to compare two runs sample by sample.
class SampleLog final : public SampleObserver<2> {
 public:
  void OnSample(const ClosedLoopSample<2>& s) override {
    std::vector<double> r{s.t};
    for (const auto* v : {&s.x, &s.x_hat, &s.x_r, &s.e, &s.e_hat}) r.insert(r.end(), v->data(), v->data() + 4);
    for (const auto* v : {&s.qdd_r, &s.u, &s.f_hat, &s.g_hat_raw, &s.g_hat, &s.s, &s.robot.F, &s.robot.d})
      r.insert(r.end(), v->data(), v->data() + 2);
    r.insert(r.end(), s.robot.G.data(), s.robot.G.data() + 4);
    r.insert(r.end(), s.basis.phi.data(), s.basis.phi.data() + s.basis.phi.size());
    r.insert(r.end(), s.basis.psi.data(), s.basis.psi.data() + s.basis.psi.size());
    r.insert(r.end(), s.theta_f, s.theta_f + s.theta_f_size);
    r.insert(r.end(), s.theta_g, s.theta_g + s.theta_g_size);
    r.push_back(s.f_projection_active);
    r.push_back(s.g_clipped);
    r.push_back(s.g_hat_clamped);
    rows.push_back(std::move(r));
  }
  std::vector<std::vector<double>> rows;
};

TEST(ClosedLoop, SpecialisedKernelEqualsTheGeneralPathBitForBit) {
  // 2 s runs, every sample compared exactly (tolerance 0): the kernel's operations are the
  // general path's, in the same order.
  for (int variant = 0; variant < 4; ++variant) {
    Scenario sc = Paper();
    sc.simulation.reference.kind = Reference::Kind::kTracking;
    sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
    sc.simulation.options.t_end = 2.0;
    if (variant == 1) sc.simulation.mode = ControlMode::kState;
    if (variant == 2) {  // the Frobenius reading and the printed projection, adaptation x 1000
      sc.controller.theta_g_bound = control::ThetaGBound::kFrobenius;
      sc.controller.projection = control::ProjectionForm::kPrinted;
      sc.simulation.initial.theta_g = 0.55;
      sc.controller.gamma1 *= 1000;
      sc.controller.gamma2 *= 1000;
    }
    if (variant == 3) {  // the boxes and the ball active often
      sc.controller.gamma1 *= 1000;
      sc.controller.gamma2 *= 1000;
    }
    auto fast = BuildScenario(sc);
    auto general = BuildScenario(sc);
    ASSERT_TRUE(fast.loop->specialised());
    general.loop->set_specialised(false);
    ASSERT_FALSE(general.loop->specialised());
    SampleLog a, b;
    Eigen::VectorXd ya, yb;
    const auto sa = Simulate<2>(*fast.loop, fast.y0, sc.simulation.options, {&a}, &ya);
    const auto sb = Simulate<2>(*general.loop, general.y0, sc.simulation.options, {&b}, &yb);
    EXPECT_EQ(sa.restorations, sb.restorations);
    EXPECT_EQ(sa.max_restoration, sb.max_restoration);
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(a.rows[k], b.rows[k]) << "variant " << variant << " sample " << k;
    EXPECT_EQ(ya, yb);
    if (variant == 3) {
      EXPECT_GT(sa.restorations, 0);
    }
  }
  // Other layouts take the general path.
  Scenario sc = Paper();
  sc.fuzzy.f_inputs = {{1, 0, 3}, {0, 1, 2}};
  EXPECT_FALSE(BuildScenario(sc).loop->specialised());
}

TEST(ClosedLoop, Rk4AndDopri5Agree) {
  Scenario sc = Paper();
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.uncertainty = robot::UncertaintySelection::kTauC;  // smooth right-hand side
  sc.simulation.options.t_end = 2.0;
  auto built = BuildScenario(sc);
  Eigen::VectorXd yr, yp;
  Simulate<2>(*built.loop, built.y0, sc.simulation.options, {}, &yr);
  SimulationOptions o = sc.simulation.options;
  o.integrator = IntegratorKind::kDopri5;
  o.rtol = 1e-9;
  o.atol = 1e-11;
  const auto sum = Simulate<2>(*built.loop, built.y0, o, {}, &yp);
  ASSERT_EQ(sum.termination, Termination::kCompleted);
  EXPECT_LT(sum.steps, 20000);  // far fewer than RK4's
  EXPECT_LT((yr.head(8) - yp.head(8)).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(ClosedLoop, StateFeedbackModeTracksAboutAsWellAsTheObserver) {
  Scenario sc = Paper();
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.options.t_end = 10.0;
  sc.simulation.mode = ControlMode::kState;
  const RunResult st = RunScenario(sc);
  EXPECT_EQ(st.violations, 0);
  EXPECT_EQ(st.summary.termination, Termination::kCompleted);
  sc.simulation.mode = ControlMode::kObserver;
  const RunResult ob = RunScenario(sc);
  EXPECT_LT(st.metrics.tail_rms_error.maxCoeff(), ob.metrics.tail_rms_error.maxCoeff() * 1.5);
}

TEST(ClosedLoop, DivergenceStopsTheRunWithAStatus) {
  Scenario sc = Paper();
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.reference.amplitude = Eigen::Vector2d(50, 50);
  sc.simulation.options.divergence_limit = 10.0;
  sc.simulation.options.t_end = 5.0;
  auto built = BuildScenario(sc);
  const auto sum = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {});
  EXPECT_TRUE(sum.diverged());
  EXPECT_LT(sum.t_final, 5.0);
  SimulationOptions o = sc.simulation.options;
  o.integrator = IntegratorKind::kDopri5;
  EXPECT_TRUE(Simulate<2>(*built.loop, built.y0, o, {}).diverged());
}

// ---- per-joint bounds [g_m,i, g_M,i] (paper-notes 8) ----

// Section 5's arm has g_11 in [0.5, 1] and g_22 = 2 g_11 in [1, 2]: one box per joint around
// each, theta_g(0) inside each (not on a bound).
Scenario PerJoint() {
  Scenario sc = Paper();
  sc.controller.SetGBounds(Eigen::Vector2d(0.5, 1.0), Eigen::Vector2d(1.0, 2.0));
  sc.simulation.initial.theta_g_joint = Eigen::Vector2d(0.75, 1.5);
  return sc;
}

/// Joint i's theta_g,i and g-hat_i against joint i's own box at every sample, with the range
/// each joint's elements visited.
class JointBoxChecker final : public SampleObserver<2> {
 public:
  JointBoxChecker(const ClosedLoop<2>& loop) : loop_(loop) {}
  void OnSample(const ClosedLoopSample<2>& s) override {
    const auto& c = loop_.controller();
    const auto& go = loop_.fuzzy().g_offsets();
    const auto tg = s.ThetaG();
    ++samples;
    for (int i = 0; i < 2; ++i) {
      const auto tgi = tg.segment(go[i], go[i + 1] - go[i]);
      const double lo = c.GLower(i), hi = c.GUpper(i);
      if (tgi.minCoeff() < lo * (1 - 1e-12) || tgi.maxCoeff() > hi * (1 + 1e-12)) ++violations;
      if (s.g_hat(i) < lo || s.g_hat(i) > hi) ++violations;
      min_el[i] = std::min(min_el[i], tgi.minCoeff());
      max_el[i] = std::max(max_el[i], tgi.maxCoeff());
      if (s.t > 0 && (tgi.minCoeff() == lo || tgi.maxCoeff() == hi)) ++on_bound[i];
    }
  }
  const ClosedLoop<2>& loop_;
  long long samples = 0, violations = 0, on_bound[2] = {0, 0};
  double min_el[2] = {1e300, 1e300}, max_el[2] = {-1e300, -1e300};
};

TEST(ClosedLoop, EachJointsBoxHoldsAtEverySampleWithAggressiveAdaptation) {
  for (auto form : {control::ProjectionForm::kStandard, control::ProjectionForm::kPrinted}) {
    for (bool specialised : {true, false}) {
      Scenario sc = PerJoint();
      sc.simulation.reference.kind = Reference::Kind::kTracking;
      sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
      sc.simulation.options.t_end = 2.0;
      sc.controller.gamma1 = 1000.0;
      sc.controller.gamma2 = 100.0;
      sc.controller.projection = form;
      auto built = BuildScenario(sc);
      built.loop->set_specialised(specialised);
      JointBoxChecker box(*built.loop);
      InvariantChecker inv(*built.loop);  // ParametersInSet, u of (37), the model
      const auto sum = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&box, &inv});
      const std::string what = std::string(control::ToString(form)) + (specialised ? "/fixed" : "/general");
      EXPECT_EQ(sum.termination, Termination::kCompleted) << what;
      EXPECT_EQ(box.samples, 20001) << what;
      EXPECT_EQ(box.violations, 0) << what;
      EXPECT_EQ(inv.violations, 0) << what;
      EXPECT_GT(sum.restorations, 0) << what;
      // Both joints' own bounds act (a shared box would not stop joint 2 at 1 or joint 1 at 1).
      EXPECT_GT(box.on_bound[0], 0) << what;
      EXPECT_GT(box.on_bound[1], 0) << what;
      EXPECT_EQ(box.min_el[1], 1.0) << what;  // joint 2 held on its own lower bound
    }
  }
  // The control experiment: with the shared box [0.5, 2] (the per-joint boxes' hull) joint 2's
  // elements do go below 1, so the per-joint run above is held by joint 2's own bound.
  Scenario sc = PerJoint();
  sc.controller.SetGBounds(0.5, 2.0);
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
  sc.simulation.options.t_end = 2.0;
  sc.controller.gamma1 = 1000.0;
  sc.controller.gamma2 = 100.0;
  auto built = BuildScenario(sc);
  JointBoxChecker box(*built.loop);
  Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&box});
  EXPECT_LT(box.min_el[1], 1.0);
}

TEST(ClosedLoop, SpecialisedKernelEqualsTheGeneralPathBitForBitWithPerJointBounds) {
  for (int variant = 0; variant < 4; ++variant) {
    Scenario sc = PerJoint();
    sc.simulation.reference.kind = Reference::Kind::kTracking;
    sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
    sc.simulation.options.t_end = 2.0;
    sc.controller.gamma1 *= 1000;  // the boxes and the ball active often
    sc.controller.gamma2 *= 1000;
    if (variant == 1) sc.controller.projection = control::ProjectionForm::kPrinted;
    if (variant == 2) sc.simulation.mode = ControlMode::kState;
    if (variant == 3) {  // joint 2's estimate fixed
      sc.controller.SetGBounds(Eigen::Vector2d(0.5, 1.5), Eigen::Vector2d(1.0, 1.5));
      sc.simulation.initial.theta_g_joint = Eigen::Vector2d(0.75, 1.5);
    }
    auto fast = BuildScenario(sc);
    auto general = BuildScenario(sc);
    ASSERT_TRUE(fast.loop->specialised());
    general.loop->set_specialised(false);
    SampleLog a, b;
    Eigen::VectorXd ya, yb;
    const auto sa = Simulate<2>(*fast.loop, fast.y0, sc.simulation.options, {&a}, &ya);
    const auto sb = Simulate<2>(*general.loop, general.y0, sc.simulation.options, {&b}, &yb);
    EXPECT_EQ(sa.termination, Termination::kCompleted) << "variant " << variant;
    EXPECT_GT(sa.restorations, 0) << "variant " << variant;
    EXPECT_EQ(sa.restorations, sb.restorations);
    EXPECT_EQ(sa.max_restoration, sb.max_restoration);
    ASSERT_EQ(a.rows.size(), b.rows.size());
    for (std::size_t k = 0; k < a.rows.size(); ++k) ASSERT_EQ(a.rows[k], b.rows[k]) << "variant " << variant << " sample " << k;
    EXPECT_EQ(ya, yb);
    // The dynamic-size loop takes the general path too.
    auto dyn = std::make_shared<robot::DynamicManipulator<2>>(fast.arm);
    ClosedLoop<Eigen::Dynamic> loop(dyn, fuzzy::FuzzyRuleBases(sc.fuzzy), sc.controller, sc.simulation.reference,
                                    sc.simulation.mode);
    Eigen::VectorXd yd;
    Simulate<Eigen::Dynamic>(loop, fast.y0, sc.simulation.options, {}, &yd);
    EXPECT_LT((ya - yd).cwiseAbs().maxCoeff(), 1e-9) << "variant " << variant;
  }
}

TEST(ClosedLoop, AListOfEqualBoundsGivesTheNumbersOfTheScalarConfig) {
  const std::string text = testing::Slurp(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  auto replace = [](std::string t, const std::string& a, const std::string& b) {
    const auto at = t.find(a);
    EXPECT_NE(at, std::string::npos) << a;
    return t.replace(at, a.size(), b);
  };
  const std::string listed =
      replace(replace(replace(text, "  g_m: 0.5\n", "  g_m: [0.5, 0.5]\n"), "  g_M: 2.5\n", "  g_M: [2.5, 2.5]\n"),
              "    theta_g: 1.0 ", "    theta_g: [1.0, 1.0] ");
  Scenario a = io::ReadScenario(io::Config::Parse(text, "scalar.yaml"));
  Scenario b = io::ReadScenario(io::Config::Parse(listed, "listed.yaml"));
  EXPECT_EQ(b.simulation.initial.theta_g_joint.size(), 2);
  for (Scenario* sc : {&a, &b}) {
    sc->simulation.reference.kind = Reference::Kind::kTracking;
    sc->simulation.options.t_end = 1.0;
    sc->controller.gamma2 *= 1000;
  }
  auto ba = BuildScenario(a), bb = BuildScenario(b);
  EXPECT_EQ(ba.y0, bb.y0);
  SampleLog la, lb;
  Eigen::VectorXd ya, yb;
  Simulate<2>(*ba.loop, ba.y0, a.simulation.options, {&la}, &ya);
  Simulate<2>(*bb.loop, bb.y0, b.simulation.options, {&lb}, &yb);
  ASSERT_EQ(la.rows.size(), lb.rows.size());
  for (std::size_t k = 0; k < la.rows.size(); ++k) ASSERT_EQ(la.rows[k], lb.rows[k]) << "sample " << k;
  EXPECT_EQ(ya, yb);
}

TEST(ClosedLoop, AZeroWidthBoxFixesThatJointsEstimate) {
  // g_m,2 = g_M,2 = 1.5: g-hat_2 = 1.5 at every sample, theta_g,2 never moves, joint 1 adapts.
  const std::string text = testing::Slurp(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  std::string t = text;
  t.replace(t.find("  g_m: 0.5\n"), 11, "  g_m: [0.5, 1.5]\n");
  t.replace(t.find("  g_M: 2.5\n"), 11, "  g_M: [2.5, 1.5]\n");
  t.replace(t.find("    theta_g: 1.0 "), 17, "    theta_g: [1.0, 1.5] ");
  for (auto form : {control::ProjectionForm::kStandard, control::ProjectionForm::kPrinted}) {
    for (bool specialised : {true, false}) {
      Scenario sc = io::ReadScenario(io::Config::Parse(t, "fixed.yaml"));
      ASSERT_EQ(sc.controller.GLower(1), 1.5);
      ASSERT_EQ(sc.controller.GUpper(1), 1.5);
      sc.controller.projection = form;
      sc.simulation.reference.kind = Reference::Kind::kTracking;
      sc.simulation.options.t_end = 2.0;
      sc.controller.gamma2 *= 100;
      auto built = BuildScenario(sc);
      built.loop->set_specialised(specialised);
      struct Fixed final : SampleObserver<2> {
        long long samples = 0, moved = 0, not_fixed = 0;
        double joint1_change = 0.0;
        void OnSample(const ClosedLoopSample<2>& s) override {
          ++samples;
          const auto tg = s.ThetaG();
          for (int k = 9; k < 18; ++k) moved += tg(k) != 1.5;
          not_fixed += s.g_hat(1) != 1.5;
          for (int k = 0; k < 9; ++k) joint1_change = std::max(joint1_change, std::abs(tg(k) - 1.0));
        }
      } obs;
      JointBoxChecker box(*built.loop);
      const auto sum = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&obs, &box});
      EXPECT_EQ(sum.termination, Termination::kCompleted);
      EXPECT_EQ(obs.samples, 20001);
      EXPECT_EQ(obs.moved, 0);      // theta_g,2 exactly 1.5 in every element at every sample
      EXPECT_EQ(obs.not_fixed, 0);  // g-hat_2 exactly 1.5
      EXPECT_GT(obs.joint1_change, 1e-3);
      EXPECT_EQ(box.violations, 0);
      // The law itself holds theta_g,2 (not only the restoration after a step): its derivative
      // is exactly 0 wherever the loop is, while joint 1's is not.
      std::mt19937 rng(7);
      std::uniform_real_distribution<double> U(-3.0, 3.0);
      Eigen::VectorXd y = built.y0, dy(y.size());
      const Eigen::Index g0 = built.loop->theta_g_offset();
      double joint1 = 0.0;
      for (int k = 0; k < 50; ++k) {
        for (int j = 0; j < 8; ++j) y(j) = U(rng);
        built.loop->Derivative(0.1 * k, y, &dy);
        for (int e = 9; e < 18; ++e) ASSERT_EQ(dy(g0 + e), 0.0) << "state " << k << " element " << e;
        joint1 = std::max(joint1, dy.segment(g0, 9).cwiseAbs().maxCoeff());
      }
      EXPECT_GT(joint1, 0.0);
    }
  }
}

TEST(ClosedLoop, ParametersInSetMakeStateAndRestoreUseEachJointsBox) {
  Scenario sc = PerJoint();
  auto built = BuildScenario(sc);
  for (bool specialised : {true, false}) {
    ClosedLoop<2>& loop = *built.loop;
    loop.set_specialised(specialised);
    const Eigen::Index g0 = loop.theta_g_offset();
    Eigen::VectorXd y = built.y0;
    EXPECT_TRUE(loop.ParametersInSet(y));
    y(g0 + 2) = 1.2;  // joint 1 above its 1.0, inside the hull [0.5, 2]
    EXPECT_FALSE(loop.ParametersInSet(y));
    y(g0 + 11) = 0.9;  // joint 2 below its 1.0
    EXPECT_NEAR(loop.Restore(&y), 0.2, 1e-15);  // joint 1's 1.2 - 1 (joint 2's is 0.1)
    EXPECT_EQ(y(g0 + 2), 1.0);
    EXPECT_EQ(y(g0 + 11), 1.0);
    EXPECT_TRUE(loop.ParametersInSet(y));
    Eigen::VectorXd z = built.y0;
    z(g0 + 4) = 1.3;
    z(g0 + 13) = 0.6;
    const double worst = loop.Restore(&z);
    EXPECT_NEAR(worst, 0.4, 1e-15);  // joint 2's 1 - 0.6
    EXPECT_EQ(z(g0 + 4), 1.0);
    EXPECT_EQ(z(g0 + 13), 1.0);
  }
  const auto& fz = built.loop->fuzzy();
  Eigen::VectorXd tg = Eigen::VectorXd::Constant(fz.total_g_rules(), 1.0);
  tg.head(9).setConstant(1.5);  // joint 1 above its box
  EXPECT_THROW(built.loop->MakeState(sc.simulation.initial.x, sc.simulation.initial.x_hat,
                                     Eigen::VectorXd::Zero(fz.total_f_rules()), tg),
               InputError);
  EXPECT_NO_THROW(built.loop->MakeState(sc.simulation.initial.x, sc.simulation.initial.x_hat,
                                        Eigen::VectorXd::Zero(fz.total_f_rules()),
                                        sc.simulation.initial.StackedThetaG(fz)));
}

TEST(SimulationOptions, Validation) {
  SimulationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.dt = -1;
  EXPECT_FALSE(o.IsValid(&why));
  o = SimulationOptions{};
  o.t_end = std::nan("");
  EXPECT_FALSE(o.IsValid(&why));
  o = SimulationOptions{};
  o.dt = 30;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("dt"), std::string::npos);
}

}  // namespace
}  // namespace fzlmi::sim
