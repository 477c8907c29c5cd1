// The integrators' limits (issue 15 item 7): tolerance floors, the step budget checked up
// front, and the budget and the minimum step ending a run with a status, never a spin.
#include "fzlmi/sim/simulator.hpp"

#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::sim {
namespace {

Scenario Paper() {
  auto cfg = io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  return io::ReadScenario(cfg);
}

TEST(SimulatorLimits, TolerancesHaveAFloor) {
  SimulationOptions o;
  std::string why, field;
  o.rtol = 1e-14;
  EXPECT_FALSE(o.IsValid(&why, &field));
  EXPECT_EQ(field, "rtol");
  EXPECT_EQ(why, "rtol = 1e-14 is below 1e-13 (an error estimate that fine is rounding noise; docs/simulation.md)");
  o = SimulationOptions{};
  o.atol = 5e-14;
  EXPECT_FALSE(o.IsValid(&why, &field));
  EXPECT_EQ(field, "atol");
  o.atol = SimulationOptions::kMinTolerance;
  EXPECT_TRUE(o.IsValid(&why, &field)) << why;
}

TEST(SimulatorLimits, Dopri5sFirstStepIsNotBelowTheMinimumStep) {
  SimulationOptions o;
  std::string why, field;
  o.integrator = IntegratorKind::kDopri5;
  o.dt_min = 1e-6;
  o.dt = 1e-7;
  EXPECT_FALSE(o.IsValid(&why, &field));
  EXPECT_EQ(field, "dt");
  EXPECT_EQ(why, "dt = 1e-07 is below dt_min = 1e-06 (dopri5's first step is dt)");
  o.dt = 1e-6;
  EXPECT_TRUE(o.IsValid(&why, &field)) << why;
  o.integrator = IntegratorKind::kRk4;  // RK4 has no minimum step
  o.dt = 1e-7;
  EXPECT_TRUE(o.IsValid(&why, &field)) << why;
}

TEST(SimulatorLimits, MaxStepsIsBounded) {
  SimulationOptions o;
  std::string why, field;
  EXPECT_EQ(o.max_steps, 10'000'000LL);
  o.max_steps = 0;
  EXPECT_FALSE(o.IsValid(&why, &field));
  EXPECT_EQ(field, "max_steps");
  o.max_steps = SimulationOptions::kMaxMaxSteps + 1;
  EXPECT_FALSE(o.IsValid(&why, &field));
  EXPECT_EQ(field, "max_steps");
  o.max_steps = SimulationOptions::kMaxMaxSteps;
  EXPECT_TRUE(o.IsValid(&why, &field)) << why;
}

TEST(SimulatorLimits, TheStepBudgetIsCheckedUpFront) {
  SimulationOptions o;  // RK4, dt = 1e-4: 1e7 steps is t_end = 1000 s
  std::string why, field;
  o.t_end = 1000.0;
  EXPECT_TRUE(o.FitsStepBudget(&why, &field)) << why;
  o.t_end = 1000.1;
  EXPECT_FALSE(o.FitsStepBudget(&why, &field));
  EXPECT_EQ(field, "t_end");
  EXPECT_EQ(why,
            "t_end / dt = 1000.1 / 0.0001 = 1.0001e+07 RK4 steps exceeds the step budget max_steps = 10000000 "
            "(shorten t_end, lengthen dt or raise max_steps)");
  o.max_steps = 20'000'000;
  EXPECT_TRUE(o.FitsStepBudget(&why, &field)) << why;
  // dopri5 takes at least t_end / min(dt_max, output_dt) steps.
  o = SimulationOptions{};
  o.integrator = IntegratorKind::kDopri5;
  o.t_end = 2e5;  // 2e7 steps of output_dt = 0.01
  EXPECT_FALSE(o.FitsStepBudget(&why, &field));
  EXPECT_EQ(field, "t_end");
  EXPECT_NE(why.find("dopri5 steps at least exceeds the step budget max_steps = 10000000"), std::string::npos) << why;
  o.output_dt = 0.0;
  o.dt_max = 0.1;  // 2e6 steps at least
  EXPECT_TRUE(o.FitsStepBudget(&why, &field)) << why;
  // Invalid options are not within budget either.
  o.rtol = 0.0;
  EXPECT_FALSE(o.FitsStepBudget(&why, &field));
  EXPECT_EQ(field, "rtol");
}

TEST(SimulatorLimits, Dopri5StopsWithAStatusWhenTheBudgetIsSpent) {
  Scenario sc = Paper();
  auto built = BuildScenario(sc);
  SimulationOptions o = sc.simulation.options;
  o.integrator = IntegratorKind::kDopri5;
  o.t_end = 2.0;
  o.max_steps = 50;
  const SimulationSummary sum = Simulate<2>(*built.loop, built.y0, o, {});
  EXPECT_EQ(sum.termination, Termination::kMaxSteps);
  EXPECT_EQ(sum.steps + sum.rejected_steps, 50);
  EXPECT_LT(sum.t_final, 2.0);
  EXPECT_EQ(sum.message, "the step budget max_steps = 50 (accepted + rejected steps) was spent at t = " +
                             [&] {
                               std::ostringstream os;
                               os << sum.t_final;
                               return os.str();
                             }() +
                             " s, before t_end = 2 s");
  EXPECT_NE(sum.BriefReport().find("simulation max_steps at t = "), std::string::npos) << sum.BriefReport();
}

TEST(SimulatorLimits, Rk4StopsWithAStatusWhenTheBudgetIsSpent) {
  Scenario sc = Paper();
  auto built = BuildScenario(sc);
  SimulationOptions o = sc.simulation.options;
  o.t_end = 1.0;  // 1e4 steps
  o.max_steps = 123;
  const SimulationSummary sum = Simulate<2>(*built.loop, built.y0, o, {});
  EXPECT_EQ(sum.termination, Termination::kMaxSteps);
  EXPECT_EQ(sum.steps, 123);
  EXPECT_DOUBLE_EQ(sum.t_final, 123 * o.dt);
}

TEST(SimulatorLimits, Dopri5StopsWithAStatusBelowTheMinimumStep) {
  // Tolerances at the floor need steps far below dt_min = 1e-3 on this loop (its observer
  // poles are near -50).
  Scenario sc = Paper();
  auto built = BuildScenario(sc);
  SimulationOptions o = sc.simulation.options;
  o.integrator = IntegratorKind::kDopri5;
  o.t_end = 1.0;
  o.rtol = o.atol = SimulationOptions::kMinTolerance;
  o.dt_min = 1e-3;
  o.dt = 1e-3;  // the first step may not be below dt_min
  const SimulationSummary sum = Simulate<2>(*built.loop, built.y0, o, {});
  EXPECT_EQ(sum.termination, Termination::kStepSizeTooSmall);
  EXPECT_LT(sum.t_final, 1.0);
  EXPECT_NE(sum.message.find("below the minimum dt_min = 0.001 s"), std::string::npos) << sum.message;
}

}  // namespace
}  // namespace fzlmi::sim
