#include "fzlmi/sim/batch_simulator.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "core/vector_math.hpp"
#include "fzlmi/certify/verifier.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "sim/batch_simulator_internal.hpp"

namespace fzlmi::sim {
namespace {

Scenario Paper() {
  auto cfg = io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  return io::ReadScenario(cfg);
}

/// Everything a run's observers see, folded into sums and a hash of the bits.
class Digest final : public SampleObserver<2> {
 public:
  void OnSample(const ClosedLoopSample<2>& s) override {
    ++samples;
    sum_u += s.u.sum();
    sum_e += s.e.sum();
    for (double v : {s.t, s.u(0), s.u(1), s.e(0), s.e(2), s.e_hat(1), s.s(0), s.s(1), s.g_hat(0), s.g_hat_raw(1),
                     s.f_hat(0), s.f_hat(1), s.robot.G(0, 1), s.robot.F(1), s.robot.d(0), s.ThetaF().sum(),
                     s.ThetaG().sum(), s.x_r(1), s.qdd_r(0), s.x_hat(3), s.robot.M(0, 1), s.robot.M(1, 1),
                     s.robot.c(0), s.robot.g(1), s.robot.tau_c(0), s.robot.tau_d(1), s.robot.sin_q(0),
                     s.robot.cos_q(1), s.robot.G(1, 1)})
      hash = (hash ^ std::bit_cast<std::uint64_t>(v)) * 1099511628211ULL;
    for (const Eigen::VectorXd* v : {&s.basis.mu, &s.basis.phi, &s.basis.psi})
      for (Eigen::Index k = 0; k < v->size(); ++k) hash = (hash ^ std::bit_cast<std::uint64_t>((*v)[k])) * 1099511628211ULL;
    clipped += s.g_clipped + s.g_hat_clamped + s.f_projection_active;
  }
  long long samples = 0, clipped = 0;
  double sum_u = 0, sum_e = 0;
  std::uint64_t hash = 1469598103934665603ULL;
};

struct Lane {
  std::shared_ptr<robot::BasicManipulator<2>> plant;
  std::unique_ptr<ClosedLoop<2>> loop;
  Eigen::VectorXd y0;
};

/// Scenario k of a set that differs in every per-run setting the batched kernel reads.
/// With `per_joint`, each lane also has its own box per joint [g_m,i, g_M,i] (paper-notes 8),
/// lane 3 a fixed estimate of g_22 (a zero-width box), and fast Theta_g adaptation so that
/// the boxes act.
Lane MakeLane(int k, double coupling = 1.0, bool per_joint = false) {
  Scenario sc = Paper();
  if (per_joint) {
    Eigen::Vector2d lo(0.5 + 0.05 * k, 0.9 + 0.05 * k), hi(1.1 + 0.1 * k, 2.0 + 0.1 * k);
    if (k % 4 == 3) lo(1) = hi(1) = 1.4;
    sc.controller.SetGBounds(lo, hi);
    sc.simulation.initial.theta_g_joint = Eigen::Vector2d(0.8, 1.4);
    sc.controller.gamma2 *= 1000;
  }
  const robot::UncertaintySelection u[] = {robot::UncertaintySelection::kBoth, robot::UncertaintySelection::kTauD,
                                           robot::UncertaintySelection::kTauC, robot::UncertaintySelection::kNone};
  sc.simulation.uncertainty = u[k % 4];
  sc.robot.m1 = 1.0 + 0.13 * k;
  sc.robot.m2 = 0.9 + 0.07 * k;
  sc.robot.l1 = 1.0 - 0.05 * k;
  sc.robot.l2 = 0.95 + 0.04 * k;
  if (k % 3 == 1) sc.robot.variant = robot::TwoLinkVariant::kPaper;
  if (k == 2) sc.robot.frequency = Eigen::Vector2d(2.5, 4.0);  // a direct sine and k = 4
  if (k == 5) sc.robot.sign_smoothing = 0.05;
  sc.simulation.mode = k % 2 ? ControlMode::kState : ControlMode::kObserver;
  if (k % 4 == 3) {
    sc.simulation.reference = Reference::Paper(2, Reference::Kind::kRegulation);
    sc.simulation.reference.set_point = Eigen::Vector2d(0.3, -0.2);
  } else {
    sc.simulation.reference = Reference::Paper(2, Reference::Kind::kTracking);
    sc.simulation.reference.amplitude = Eigen::Vector2d(2.0 - 0.2 * k, 1.5);
    sc.simulation.reference.frequency = Eigen::Vector2d(3.0, 2.0 + 0.5 * k);
    // A phased reference next to unphased ones in the same batch (each lane adds its own).
    if (k % 4 == 1) sc.simulation.reference.phase = Eigen::Vector2d(0.7 + 0.1 * k, -1.3);
  }
  sc.simulation.initial.x = Eigen::Vector4d(0.5 - 0.1 * k, 2.0, -0.5, 1.0 + 0.2 * k);
  sc.simulation.initial.x_hat = Eigen::Vector4d(0.5 - 0.1 * k, 0.0, -0.5, 0.1 * k);
  if (k == 4) sc.controller.projection = control::ProjectionForm::kPrinted;
  robot::TwoLinkArmOptions ro = sc.robot;
  ro.uncertainty = sc.simulation.uncertainty;
  auto arm = std::make_shared<robot::TwoLinkArm>(ro);
  Lane l;
  l.plant = arm;
  if (coupling != 1.0) l.plant = std::make_shared<certify::CouplingScaledArm>(arm, coupling);
  l.loop = std::make_unique<ClosedLoop<2>>(l.plant, fuzzy::FuzzyRuleBases(sc.fuzzy), sc.controller,
                                           sc.simulation.reference, sc.simulation.mode);
  const auto& fz = l.loop->fuzzy();
  l.y0 = l.loop->MakeState(sc.simulation.initial.x, sc.simulation.initial.x_hat,
                           Eigen::VectorXd::Constant(fz.total_f_rules(), sc.simulation.initial.theta_f),
                           sc.simulation.initial.StackedThetaG(fz));
  return l;
}

SimulationOptions Options(double t_end = 1.5) {
  SimulationOptions o;
  o.t_end = t_end;
  o.dt = 1e-4;
  return o;
}

bool SameBits(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return false;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a[i]) != std::bit_cast<std::uint64_t>(b[i])) return false;
  return true;
}

void ExpectSameSummary(const SimulationSummary& a, const SimulationSummary& b, int lane) {
  EXPECT_EQ(a.termination, b.termination) << "lane " << lane;
  EXPECT_EQ(a.message, b.message) << "lane " << lane;
  EXPECT_EQ(a.t_final, b.t_final) << "lane " << lane;
  EXPECT_EQ(a.steps, b.steps) << "lane " << lane;
  EXPECT_EQ(a.derivative_evaluations, b.derivative_evaluations) << "lane " << lane;
  EXPECT_EQ(a.min_step, b.min_step) << "lane " << lane;
  EXPECT_EQ(a.max_step, b.max_step) << "lane " << lane;
  EXPECT_EQ(a.restorations, b.restorations) << "lane " << lane;
  EXPECT_EQ(a.max_restoration, b.max_restoration) << "lane " << lane;
}

/// Runs `lanes` batched (with `variant`) and one by one; expects every lane bit for bit equal.
/// Returns the scalar summaries.
std::vector<SimulationSummary> CompareWithScalar(std::vector<Lane>& lanes, const SimulationOptions& opt,
                                                 internal::BatchVariant variant, bool expect_batched = true) {
  const std::size_t n = lanes.size();
  std::vector<ClosedLoop<2>*> loops;
  std::vector<Eigen::VectorXd> y0(n), yb(n), ys(n);
  for (std::size_t l = 0; l < n; ++l) {
    loops.push_back(lanes[l].loop.get());
    y0[l] = lanes[l].y0;
  }
  EXPECT_EQ(internal::BatchInScope(loops, opt), expect_batched);
  std::vector<Digest> db(n), ds(n);
  std::vector<std::vector<SampleObserver<2>*>> obs(n);
  for (std::size_t l = 0; l < n; ++l) obs[l] = {&db[l]};
  const auto batched = internal::SimulateBatchWith(variant, loops, y0, opt, obs, yb);
  std::vector<SimulationSummary> scalar;
  for (std::size_t l = 0; l < n; ++l) {
    scalar.push_back(Simulate<2>(*loops[l], y0[l], opt, {&ds[l]}, &ys[l]));
    const int li = static_cast<int>(l);
    ExpectSameSummary(batched[l], scalar[l], li);
    EXPECT_TRUE(SameBits(yb[l], ys[l])) << "final state, lane " << l;
    EXPECT_EQ(db[l].samples, ds[l].samples) << "lane " << l;
    EXPECT_EQ(db[l].hash, ds[l].hash) << "lane " << l;
    EXPECT_EQ(db[l].sum_u, ds[l].sum_u) << "lane " << l;
    EXPECT_EQ(db[l].sum_e, ds[l].sum_e) << "lane " << l;
    EXPECT_EQ(db[l].clipped, ds[l].clipped) << "lane " << l;
  }
  return scalar;
}

std::vector<internal::BatchVariant> Variants() {
  std::vector<internal::BatchVariant> v{internal::BatchVariant::kBaseline};
  if (internal::BatchAvx2Available()) v.push_back(internal::BatchVariant::kAvx2);
  return v;
}

TEST(SimulateBatch, FourDifferentRunsEqualTheScalarPathBitForBit) {
  for (auto variant : Variants()) {
    std::vector<Lane> lanes;
    lanes.push_back(MakeLane(0));
    lanes.push_back(MakeLane(1, 0.6));  // a coupling-scaled plant
    lanes.push_back(MakeLane(2));
    lanes.push_back(MakeLane(3, 0.25));
    const auto s = CompareWithScalar(lanes, Options(), variant);
    long long restorations = 0;
    for (const auto& r : s) {
      EXPECT_EQ(r.termination, Termination::kCompleted);
      restorations += r.restorations;
    }
    EXPECT_GT(restorations, 0);  // the batched Restore is exercised
  }
}

TEST(SimulateBatch, PerJointBoundsInEveryLaneEqualTheScalarPathBitForBit) {
  for (auto variant : Variants()) {
    std::vector<Lane> lanes;
    for (int k = 0; k < 4; ++k) lanes.push_back(MakeLane(k, k == 1 ? 0.6 : 1.0, true));
    ASSERT_TRUE(lanes[0].loop->controller().PerJointGBounds());
    ASSERT_EQ(lanes[3].loop->controller().GLower(1), lanes[3].loop->controller().GUpper(1));
    const auto s = CompareWithScalar(lanes, Options(), variant);
    long long restorations = 0;
    for (const auto& r : s) {
      EXPECT_EQ(r.termination, Termination::kCompleted);
      restorations += r.restorations;
    }
    EXPECT_GT(restorations, 0);
    // Lanes with per-joint boxes next to lanes with the shared one, in one batch.
    std::vector<Lane> mixed;
    for (int k = 0; k < 4; ++k) mixed.push_back(MakeLane(k + 2, 1.0, k % 2 == 0));
    CompareWithScalar(mixed, Options(0.5), variant);
  }
}

/// Each lane's theta_g,i in its own lane's box at every sample of the batched run.
TEST(SimulateBatch, EachLaneKeepsItsOwnJointBoxes) {
  struct Box final : SampleObserver<2> {
    explicit Box(const control::ControllerConfig& c) : c(c) {}
    void OnSample(const ClosedLoopSample<2>& s) override {
      const auto tg = s.ThetaG();
      for (int i = 0; i < 2; ++i) {
        const auto tgi = tg.segment(9 * i, 9);
        if (tgi.minCoeff() < c.GLower(i) || tgi.maxCoeff() > c.GUpper(i)) ++violations;
        if (s.g_hat(i) < c.GLower(i) || s.g_hat(i) > c.GUpper(i)) ++violations;
        if (tgi.maxCoeff() == c.GUpper(i) || tgi.minCoeff() == c.GLower(i)) ++on_bound;
      }
    }
    const control::ControllerConfig& c;
    long long violations = 0, on_bound = 0;
  };
  std::vector<Lane> lanes;
  for (int k = 0; k < 4; ++k) lanes.push_back(MakeLane(k, 1.0, true));
  std::vector<ClosedLoop<2>*> loops;
  std::vector<Eigen::VectorXd> y0;
  std::vector<std::unique_ptr<Box>> boxes;
  std::vector<std::vector<SampleObserver<2>*>> obs;
  for (auto& l : lanes) {
    loops.push_back(l.loop.get());
    y0.push_back(l.y0);
    boxes.push_back(std::make_unique<Box>(l.loop->controller()));
    obs.push_back({boxes.back().get()});
  }
  for (auto variant : Variants()) {
    internal::SimulateBatchWith(variant, loops, y0, Options(1.0), obs, {});
    for (std::size_t l = 0; l < lanes.size(); ++l) {
      EXPECT_EQ(boxes[l]->violations, 0) << "lane " << l;
      EXPECT_GT(boxes[l]->on_bound, 0) << "lane " << l;
    }
  }
}

TEST(SimulateBatch, ThreeAndOneLaneAndMoreThanOneBatch) {
  for (auto variant : Variants()) {
    std::vector<Lane> three;
    for (int k : {4, 5, 6}) three.push_back(MakeLane(k, k == 5 ? 0.5 : 1.0));
    CompareWithScalar(three, Options(1.0), variant);
    std::vector<Lane> one;
    one.push_back(MakeLane(7));
    CompareWithScalar(one, Options(1.0), variant);
    std::vector<Lane> six;
    for (int k = 0; k < 6; ++k) six.push_back(MakeLane(k));
    CompareWithScalar(six, Options(0.3), variant);
  }
}

TEST(SimulateBatch, ADivergingLaneEndsAsItsScalarRunAndLeavesTheOthersAlone) {
  for (auto variant : Variants()) {
    std::vector<Lane> lanes;
    for (int k = 0; k < 4; ++k) lanes.push_back(MakeLane(k));
    lanes[2].y0(4) = lanes[2].y0(0) - 4.0;  // the observer's qd-hat overshoots the limit below
    lanes[2].y0(6) = lanes[2].y0(2) + 4.0;
    SimulationOptions opt = Options(0.5);
    opt.divergence_limit = 45.0;
    const auto s = CompareWithScalar(lanes, opt, variant);
    EXPECT_EQ(s[2].termination, Termination::kDiverged);
    EXPECT_GT(s[2].steps, 0);
    for (int l : {0, 1, 3}) EXPECT_EQ(s[static_cast<std::size_t>(l)].termination, Termination::kCompleted);
    // Diverged at the start, and the cap on steps.
    lanes[1].y0(0) = std::nan("");
    opt.max_steps = 700;
    const auto t = CompareWithScalar(lanes, opt, variant);
    EXPECT_EQ(t[1].termination, Termination::kDiverged);
    EXPECT_EQ(t[0].termination, Termination::kMaxSteps);
  }
}

TEST(SimulateBatch, OutOfScopeLoopsFallBackToTheScalarPath) {
  std::vector<Lane> lanes;
  for (int k = 0; k < 3; ++k) lanes.push_back(MakeLane(k));
  lanes[1].loop->set_specialised(false);
  CompareWithScalar(lanes, Options(0.3), internal::BatchVariant::kAuto, false);
  lanes[1].loop->set_specialised(true);
  SimulationOptions dp = Options(0.3);
  dp.integrator = IntegratorKind::kDopri5;
  CompareWithScalar(lanes, dp, internal::BatchVariant::kAuto, false);
}

TEST(SimulateBatch, RejectsMismatchedInputs) {
  std::vector<Lane> lanes;
  lanes.push_back(MakeLane(0));
  std::vector<ClosedLoop<2>*> loops{lanes[0].loop.get()};
  std::vector<Eigen::VectorXd> y0{lanes[0].y0, lanes[0].y0};
  std::vector<std::vector<SampleObserver<2>*>> obs(1);
  EXPECT_THROW(SimulateBatch<2>(loops, y0, Options(), obs), InputError);
  y0.pop_back();
  y0[0].conservativeResize(5);
  EXPECT_THROW(SimulateBatch<2>(loops, y0, Options(), obs), InputError);
}

// The claim the lanes rest on: the two-lane exp, sin, cos give an argument the same value
// whichever lane it is in and whatever the other lane holds.
TEST(SimulateBatch, VectorMathIsElementwise) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> d(-30.0, 30.0);
  for (int i = 0; i < 20000; ++i) {
    const double a = d(rng) * (i % 7 == 0 ? 1e3 : 1.0), b = d(rng);
    const double ab[2] = {a, b}, ba[2] = {b, a};
    double e1[2], e2[2], s1[2], s2[2], c1[2], c2[2];
    fzlmi::internal::Exp2(ab, e1);
    fzlmi::internal::Exp2(ba, e2);
    fzlmi::internal::SinCos2(ab, s1, c1);
    fzlmi::internal::SinCos2(ba, s2, c2);
    ASSERT_EQ(std::bit_cast<std::uint64_t>(e1[0]), std::bit_cast<std::uint64_t>(e2[1]));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(s1[0]), std::bit_cast<std::uint64_t>(s2[1]));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(c1[1]), std::bit_cast<std::uint64_t>(c2[0]));
    ASSERT_EQ(std::bit_cast<std::uint64_t>(e1[0]), std::bit_cast<std::uint64_t>(fzlmi::internal::Exp1(a)));
  }
}

}  // namespace
}  // namespace fzlmi::sim
