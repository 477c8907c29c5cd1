// sim/scenario: BuildScenario's closed loop and initial state y0 = [x(0), x_hat(0), theta_f(0),
// theta_g(0)], InitialState::StackedThetaG, and the errors naming 'simulation.initial'.
// (Reading a scenario from a config: tests/io/scenario_config_test.cpp.)
#include "fzlmi/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"

namespace fzlmi::sim {
namespace {

Scenario Paper() { return io::ReadScenario(io::Config::Load(testing::PaperConfig().string())); }

TEST(BuildScenario, InitialStateLayout) {
  Scenario sc = Paper();
  sc.simulation.initial.theta_f = 0.25;
  sc.simulation.initial.theta_g_joint = Eigen::Vector2d(0.75, 1.5);
  const BuiltScenario b = BuildScenario(sc);
  const auto& loop = *b.loop;
  // Section 5: 27 + 27 f rules, 9 + 9 g rules: 8 + 54 + 18 = 80 states.
  ASSERT_EQ(loop.fuzzy().total_f_rules(), 54);
  ASSERT_EQ(loop.fuzzy().total_g_rules(), 18);
  ASSERT_EQ(b.y0.size(), 80);
  EXPECT_EQ(loop.state_size(), 80);
  EXPECT_EQ(b.y0.head(4), Eigen::Vector4d(0.5, 2.0, -0.5, 1.0));
  EXPECT_EQ(b.y0.segment(4, 4), Eigen::Vector4d(0.5, 0.0, -0.5, 0.0));
  EXPECT_EQ(loop.theta_f_offset(), 8);
  EXPECT_EQ(b.y0.segment(8, 54), Eigen::VectorXd::Constant(54, 0.25));
  EXPECT_EQ(loop.theta_g_offset(), 62);
  EXPECT_EQ(b.y0.segment(62, 9), Eigen::VectorXd::Constant(9, 0.75));
  EXPECT_EQ(b.y0.segment(71, 9), Eigen::VectorXd::Constant(9, 1.5));
  EXPECT_TRUE(loop.ParametersInSet(b.y0));
  EXPECT_TRUE(loop.specialised());  // the two-link layout runs the fixed-size kernel
}

TEST(BuildScenario, TheSimulationSectionChoosesUncertaintyReferenceAndMode) {
  Scenario sc = Paper();
  sc.robot.uncertainty = robot::UncertaintySelection::kNone;  // overridden by simulation.uncertainty
  sc.simulation.uncertainty = robot::UncertaintySelection::kTauC;
  sc.simulation.mode = ControlMode::kState;
  sc.simulation.reference = Reference::Paper(2, Reference::Kind::kTracking);
  sc.simulation.reference.amplitude = Eigen::Vector2d(1.0, 0.5);
  const BuiltScenario b = BuildScenario(sc);
  EXPECT_EQ(b.arm->uncertainty(), robot::UncertaintySelection::kTauC);
  EXPECT_EQ(b.loop->robot().uncertainty(), robot::UncertaintySelection::kTauC);
  EXPECT_EQ(b.loop->mode(), ControlMode::kState);
  EXPECT_EQ(b.loop->reference().kind, Reference::Kind::kTracking);
  EXPECT_EQ(b.loop->reference().amplitude, Eigen::Vector2d(1.0, 0.5));
  // The loop shares the arm it returns.
  EXPECT_EQ(&b.loop->robot(), b.arm.get());
  // The scenario passed in is not changed.
  EXPECT_EQ(sc.robot.uncertainty, robot::UncertaintySelection::kNone);
}

TEST(BuildScenario, ErrorsInTheInitialStateNameTheKey) {
  Scenario sc = Paper();
  sc.simulation.initial.x = Eigen::Vector3d(0, 0, 0);
  EXPECT_EQ(testing::InputErrorOf([&] { BuildScenario(sc); }),
            "key 'simulation.initial': initial state: x(0) and x_hat(0) need 2n entries");
  sc = Paper();
  sc.simulation.initial.x_hat(2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(testing::InputErrorOf([&] { BuildScenario(sc); }),
            "key 'simulation.initial': initial state: values must be finite");
  sc = Paper();
  sc.simulation.initial.theta_g = 3.0;  // above g_M = 2.5
  std::string e = testing::InputErrorOf([&] { BuildScenario(sc); });
  EXPECT_EQ(e.rfind("key 'simulation.initial': initial parameters outside the projection's set", 0), 0u) << e;
  sc = Paper();
  sc.simulation.initial.theta_f = 20.0 / std::sqrt(54.0) * 1.01;  // |Theta_f(0)| = 1.01 f_M
  e = testing::InputErrorOf([&] { BuildScenario(sc); });
  EXPECT_NE(e.find("(f_M = 20)"), std::string::npos) << e;
  sc.simulation.initial.theta_f = 20.0 / std::sqrt(54.0) * 0.99;
  EXPECT_EQ(testing::InputErrorOf([&] { BuildScenario(sc); }, "none"), "none");
  sc = Paper();
  sc.simulation.initial.theta_g_joint = Eigen::Vector3d(1, 1, 1);
  EXPECT_EQ(testing::InputErrorOf([&] { BuildScenario(sc); }),
            "key 'simulation.initial': initial state: theta_g(0) has 3 per-joint values for 2 joints");
}

TEST(InitialState, ThetaGPerJointOrOneNumber) {
  InitialState s;
  EXPECT_EQ(s.theta_g, 1.0);  // the paper's reading: g_hat_ii(0) = 1
  EXPECT_EQ(s.ThetaG(0), 1.0);
  s.theta_g = 0.6;
  EXPECT_EQ(s.ThetaG(1), 0.6);
  s.theta_g_joint = Eigen::Vector2d(0.9, 1.1);
  EXPECT_EQ(s.ThetaG(0), 0.9);
  EXPECT_EQ(s.ThetaG(1), 1.1);
  const fuzzy::FuzzyRuleBases bases(Paper().fuzzy);
  const Eigen::VectorXd v = s.StackedThetaG(bases);
  ASSERT_EQ(v.size(), bases.total_g_rules());
  const auto& go = bases.g_offsets();
  for (int i = 0; i < 2; ++i)
    for (int k = go[i]; k < go[i + 1]; ++k) EXPECT_EQ(v(k), s.ThetaG(i)) << "element " << k;
}

}  // namespace
}  // namespace fzlmi::sim
