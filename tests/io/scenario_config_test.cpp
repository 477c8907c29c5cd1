// A scenario read from one config: simulation.initial.theta_g as a number or per joint,
// checked against each joint's box [g_m,i, g_M,i] (paper-notes 8) at the key that sets it.
#include "fzlmi/io/scenario_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "support/errors.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "support/files.hpp"

namespace fzlmi::sim {
namespace {

// The paper's config with each `from` replaced by its `to`.
std::string Paper(const std::vector<std::pair<std::string, std::string>>& edits = {}) {
  std::string text = testing::Slurp(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  for (const auto& [from, to] : edits) {
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
  }
  return text;
}

Scenario Read(const std::string& text) { return io::ReadScenario(io::Config::Parse(text, "sc.yaml")); }

std::string ErrorOf(const std::string& text) { return testing::InputErrorOf([&] { Read(text); }); }

const std::pair<std::string, std::string> kPerJointLower{"  g_m: 0.5\n", "  g_m: [0.5, 1.0]\n"};
const std::pair<std::string, std::string> kPerJointUpper{"  g_M: 2.5\n", "  g_M: [1.0, 2.0]\n"};

TEST(Scenario, InitialThetaGIsANumberForEveryJointOrAListPerJoint) {
  const Scenario a = Read(Paper());
  EXPECT_EQ(a.simulation.initial.theta_g, 1.0);
  EXPECT_EQ(a.simulation.initial.theta_g_joint.size(), 0);
  EXPECT_EQ(a.simulation.initial.ThetaG(1), 1.0);
  const Scenario b = Read(Paper({kPerJointLower, kPerJointUpper, {"    theta_g: 1.0 ", "    theta_g: [0.75, 1.5] "}}));
  ASSERT_EQ(b.simulation.initial.theta_g_joint.size(), 2);
  EXPECT_EQ(b.simulation.initial.ThetaG(0), 0.75);
  EXPECT_EQ(b.simulation.initial.ThetaG(1), 1.5);
  const fuzzy::FuzzyRuleBases rb(b.fuzzy);
  const Eigen::VectorXd stacked = b.simulation.initial.StackedThetaG(rb);
  ASSERT_EQ(stacked.size(), 18);
  EXPECT_EQ(stacked.head(9), Eigen::VectorXd::Constant(9, 0.75));
  EXPECT_EQ(stacked.tail(9), Eigen::VectorXd::Constant(9, 1.5));
  const BuiltScenario built = BuildScenario(b);
  EXPECT_EQ(built.y0.tail(18), stacked);
  // A scenario built by hand: the number, every joint.
  Scenario c = a;
  c.simulation.initial.theta_g = 0.8;
  EXPECT_EQ(c.simulation.initial.StackedThetaG(rb), Eigen::VectorXd::Constant(18, 0.8));
  c.simulation.initial.theta_g_joint = Eigen::Vector3d(1, 1, 1);
  EXPECT_THROW(c.simulation.initial.StackedThetaG(rb), InputError);
}

TEST(Scenario, InitialThetaGMustLieInEachJointsBox) {
  // theta_g(0) = 1 is on joint 1's upper and joint 2's lower bound: inside both.
  EXPECT_EQ(ErrorOf(Paper({kPerJointLower, kPerJointUpper})), "");
  struct Case {
    std::vector<std::pair<std::string, std::string>> edits;
    std::string key, joint;
  };
  const std::vector<Case> cases = {
      // A number outside joint 2's box: the number's key, joint 2.
      {{kPerJointLower, kPerJointUpper, {"    theta_g: 1.0 ", "    theta_g: 0.9 "}}, "key 'simulation.initial.theta_g'",
       "joint 2"},
      // A list: the element's key.
      {{kPerJointLower, kPerJointUpper, {"    theta_g: 1.0 ", "    theta_g: [0.75, 2.5] "}},
       "key 'simulation.initial.theta_g[1]'", "joint 2"},
      {{{"    theta_g: 1.0 ", "    theta_g: [0.4, 1.0] "}}, "key 'simulation.initial.theta_g[0]'", "joint 1"},
      {{{"    theta_g: 1.0 ", "    theta_g: [1.0, 1.0, 1.0] "}}, "key 'simulation.initial.theta_g'", "list of 2"},
      {{{"    theta_g: 1.0 ", "    theta_g: {a: 1} "}}, "key 'simulation.initial.theta_g'", "list of 2"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf(Paper(c.edits));
    EXPECT_EQ(e.rfind("sc.yaml:", 0), 0u) << e;
    EXPECT_NE(e.find(c.key), std::string::npos) << e;
    EXPECT_NE(e.find(c.joint), std::string::npos) << e;
  }
}

TEST(Scenario, AFixedEstimateNeedsThetaG0OnItsPoint) {
  const std::pair<std::string, std::string> lo{"  g_m: 0.5\n", "  g_m: [0.5, 1.5]\n"}, hi{"  g_M: 2.5\n", "  g_M: [2.5, 1.5]\n"};
  const std::string e = ErrorOf(Paper({lo, hi}));
  EXPECT_NE(e.find("key 'simulation.initial.theta_g'"), std::string::npos) << e;
  EXPECT_NE(e.find("joint 2"), std::string::npos) << e;
  const Scenario sc = Read(Paper({lo, hi, {"    theta_g: 1.0 ", "    theta_g: [1.0, 1.5] "}}));
  EXPECT_EQ(sc.controller.GLower(1), sc.controller.GUpper(1));
  EXPECT_NO_THROW(BuildScenario(sc));
}

TEST(Scenario, APerJointInitialThetaGUnderTheFrobeniusReadingIsCheckedAgainstTheBall) {
  const std::pair<std::string, std::string> frob{"theta_g_bound: elementwise", "theta_g_bound: frobenius"};
  // 9 (0.55^2 + 0.6^2) = 5.96 <= 2.5^2: inside; every element >= g_m = 0.5.
  const Scenario sc = Read(Paper({frob, {"    theta_g: 1.0 ", "    theta_g: [0.55, 0.6] "}}));
  EXPECT_NO_THROW(BuildScenario(sc));
  // 9 (0.55^2 + 0.7^2) = 7.13 > 6.25.
  const std::string e = ErrorOf(Paper({frob, {"    theta_g: 1.0 ", "    theta_g: [0.55, 0.7] "}}));
  EXPECT_NE(e.find("key 'simulation.initial.theta_g'"), std::string::npos) << e;
  EXPECT_NE(e.find("|Theta_g(0)|"), std::string::npos) << e;
}

// simulation.tracking.phase: q_r,i = offset_i + a_i sin(w_i t + p_i); absent, no phase at all.
TEST(Scenario, TrackingPhaseIsReadAndShiftsTheSine) {
  const Scenario none = Read(Paper({{"  reference: regulation", "  reference: tracking"}}));
  EXPECT_FALSE(none.simulation.reference.HasPhase());
  const Scenario a = Read(Paper({{"  reference: regulation", "  reference: tracking"},
                                 {"  tracking:", "  tracking:\n    phase: [0.5, -1.0]"}}));
  const Reference& r = a.simulation.reference;
  ASSERT_TRUE(r.HasPhase());
  for (double t : {0.0, 0.37, 2.5}) {
    double q[2], qd[2], qdd[2];
    r.Evaluate(t, q, qd, qdd);
    for (int i = 0; i < 2; ++i) {
      const double arg = r.frequency[i] * t + r.phase[i];
      EXPECT_NEAR(q[i], r.offset[i] + r.amplitude[i] * std::sin(arg), 1e-14) << t;
      EXPECT_NEAR(qd[i], r.amplitude[i] * r.frequency[i] * std::cos(arg), 1e-13) << t;
      EXPECT_NEAR(qdd[i], -r.amplitude[i] * r.frequency[i] * r.frequency[i] * std::sin(arg), 1e-12) << t;
    }
  }
  EXPECT_NE(ErrorOf(Paper({{"  reference: regulation", "  reference: tracking"},
                           {"  tracking:", "  tracking:\n    phase: [0.5]"}}))
                .find("simulation.tracking.phase"),
            std::string::npos);
}

// Simulation options are checked at the key that sets them (issue 15 item 7).
TEST(Scenario, SimulationLimitsAreReportedAtTheirKey) {
  EXPECT_EQ(ErrorOf(Paper({{"  integrator: rk4 ", "  rtol: 1.0e-20\n  integrator: rk4 "}})),
            "sc.yaml:55:9: key 'simulation.rtol': rtol = 1e-20 is below 1e-13 (an error estimate that fine is rounding "
            "noise; docs/simulation.md)");
  EXPECT_EQ(ErrorOf(Paper({{"  t_end: 20.0 ", "  t_end: 2000.0 "}})),
            "sc.yaml:53:10: key 'simulation.t_end': t_end / dt = 2000 / 0.0001 = 2e+07 RK4 steps exceeds the step "
            "budget max_steps = 10000000 (shorten t_end, lengthen dt or raise max_steps)");
  // A larger budget makes the same run valid; a budget outside [1, 1e9] or written as a
  // string is refused at max_steps.
  EXPECT_EQ(ErrorOf(Paper({{"  t_end: 20.0 ", "  t_end: 2000.0\n  max_steps: 20000000 "}})), "");
  EXPECT_EQ(ErrorOf(Paper({{"  t_end: 20.0 ", "  t_end: 20.0\n  max_steps: 0 "}})),
            "sc.yaml:54:14: key 'simulation.max_steps': max_steps must be in [1, 1e+09], got 0");
  EXPECT_EQ(ErrorOf(Paper({{"  t_end: 20.0 ", "  t_end: 20.0\n  max_steps: \"1000000\" "}})),
            "sc.yaml:54:14: key 'simulation.max_steps': expected an integer, got the quoted string \"1000000\"");
  // A budget below the run's step count: reported at t_end, which the config writes.
  EXPECT_EQ(ErrorOf(Paper({{"  t_end: 20.0 ", "  t_end: 20.0\n  max_steps: 1000 "}})).rfind("sc.yaml:53:10: key "
                                                                                           "'simulation.t_end': t_end / dt",
                                                                                           0),
            0u);
  // dopri5: at least t_end / min(dt_max, output_dt) steps.
  EXPECT_EQ(ErrorOf(Paper({{"  integrator: rk4 ", "  integrator: dopri5 "}, {"  t_end: 20.0 ", "  t_end: 2.0e5 "}}))
                .rfind("sc.yaml:53:10: key 'simulation.t_end': t_end / min(dt_max, output_dt) = 200000 / 0.01 = 2e+07 "
                       "dopri5 steps at least exceeds",
                       0),
            0u);
}

}  // namespace
}  // namespace fzlmi::sim
