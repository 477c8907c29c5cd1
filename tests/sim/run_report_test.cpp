// sim/run_report: summary.json of a short run of the paper's scenario (0.02 s): the keys in
// their order, the figures as the run and its metrics computed them, what varies with the
// reference, the integrator and theta_g(0), and that two identical runs differ only in wall_s.
#include "fzlmi/sim/run_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "support/files.hpp"

namespace fzlmi::sim {
namespace {

Scenario ShortPaper() {
  Scenario sc = io::ReadScenario(io::Config::Load(testing::PaperConfig().string()));
  sc.simulation.options.t_end = 0.02;  // 200 RK4 steps of 1e-4 s
  return sc;
}

struct Report {
  std::string text;
  nlohmann::ordered_json j;
  SimulationSummary summary;
  RunMetrics<2> metrics{2, 0, 1};
  Eigen::Matrix2d K;
};

Report RunAndReport(const Scenario& sc, const std::string& config_file = "some/dir/run.yaml") {
  auto built = BuildScenario(sc);
  Report r;
  r.metrics = RunMetrics<2>(2, sc.simulation.options.t_end / 2, 1.0);
  r.summary = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&r.metrics});
  r.text = RunSummaryJson(sc, *built.loop, r.summary, r.metrics, config_file);
  r.j = nlohmann::ordered_json::parse(r.text);
  return r;
}

std::vector<double> Numbers(const nlohmann::ordered_json& a) { return a.get<std::vector<double>>(); }
std::vector<double> Numbers(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

// The windows written are the ones the metrics were measured over, not a convention.
TEST(RunSummaryJson, WindowsAreTheMetricsOwn) {
  const Scenario sc = ShortPaper();
  auto built = BuildScenario(sc);
  RunMetrics<2> m(2, 0.015, 0.004);
  const SimulationSummary sum = Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&m});
  const auto j = nlohmann::ordered_json::parse(RunSummaryJson(sc, *built.loop, sum, m, "x.yaml"));
  EXPECT_EQ(Numbers(j["tail_window_s"]), (std::vector<double>{0.015, 0.02}));
  EXPECT_EQ(j["velocity_error_window_start_s"].get<double>(), 0.004);
}

TEST(RunSummaryJson, PaperRegulationRun) {
  const Scenario sc = ShortPaper();
  const Report r = RunAndReport(sc);
  ASSERT_EQ(r.summary.termination, Termination::kCompleted);
  const auto& j = r.j;
  EXPECT_EQ(r.text.back(), '\n');
  EXPECT_EQ(j["config"], "some/dir/run.yaml");
  EXPECT_EQ(j["reference"], "regulation");
  EXPECT_EQ(Numbers(j["set_point"]), (std::vector<double>{0.0, 0.0}));
  EXPECT_FALSE(j.contains("tracking"));
  EXPECT_EQ(j["uncertainty"], "both");
  EXPECT_EQ(j["mode"], "observer");
  EXPECT_EQ(j["integrator"], "rk4");
  EXPECT_EQ(j["dt"].get<double>(), 1e-4);
  EXPECT_FALSE(j.contains("rtol"));
  EXPECT_FALSE(j.contains("rejected_steps"));
  EXPECT_EQ(j["t_end"].get<double>(), 0.02);
  EXPECT_EQ(j["steps"].get<long long>(), 200);
  EXPECT_EQ(j["derivative_evaluations"].get<long long>(), r.summary.derivative_evaluations);
  EXPECT_EQ(j["termination"], "completed");
  EXPECT_EQ(j["diverged"], false);
  EXPECT_DOUBLE_EQ(j["t_final"].get<double>(), 0.02);
  EXPECT_EQ(Numbers(j["tail_window_s"]), (std::vector<double>{0.01, 0.02}));
  // The metrics' figures, exactly (JSON numbers round-trip doubles).
  EXPECT_EQ(Numbers(j["tail_max_abs_error"]), Numbers(r.metrics.tail_max_abs_error));
  EXPECT_EQ(Numbers(j["tail_rms_error"]), Numbers(r.metrics.tail_rms_error));
  EXPECT_EQ(Numbers(j["max_abs_u"]), Numbers(r.metrics.max_abs_u));
  EXPECT_EQ(j["final_norm_theta_g"].get<double>(), r.metrics.final_norm_theta_g);
  EXPECT_EQ(Numbers(j["g_hat_range"]), (std::vector<double>{r.metrics.min_g_hat, r.metrics.max_g_hat}));
  // At t = 0 the error is x_r - x(0) = [-0.5, 0.5]: over 0.02 s the tail error is below that but not 0.
  EXPECT_GT(r.metrics.tail_max_abs_error.minCoeff(), 0.0);
  EXPECT_LT(r.metrics.tail_max_abs_error.maxCoeff(), 0.6);
  const auto& a = j["adaptation"];
  EXPECT_EQ(a["projection"], "standard");
  EXPECT_EQ(a["theta_g_bound"], "elementwise");
  EXPECT_EQ(a["theta_g0"].get<double>(), 1.0);
  EXPECT_EQ(a["theta_f0"].get<double>(), 0.0);
  EXPECT_EQ(a["f_M"].get<double>(), sc.controller.f_M);
  EXPECT_EQ(a["g_bounds_per_joint"], false);
  EXPECT_EQ(a["samples"].get<long long>(), 201);  // the start and each of 200 steps
  EXPECT_EQ(a["samples"].get<long long>(), r.metrics.samples);
  EXPECT_EQ(j["fuzzy"]["f_rules"], nlohmann::ordered_json({27, 27}));
  EXPECT_EQ(j["fuzzy"]["g_rules"], nlohmann::ordered_json({9, 9}));
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(j["controller"]["K"][i][k].get<double>(), sc.controller.K(i, k));
  EXPECT_LT(j["lyapunov_P"]["relative_residual"].get<double>(), 1e-10);
  EXPECT_GT(j["lyapunov_P"]["min_eigenvalue"].get<double>(), 0.0);
  EXPECT_EQ(j["wall_s"].get<double>(), r.summary.wall_s);
}

TEST(RunSummaryJson, KeysComeInAFixedOrder) {
  const Report r = RunAndReport(ShortPaper());
  std::vector<std::string> keys;
  for (auto it = r.j.begin(); it != r.j.end(); ++it) keys.push_back(it.key());
  const std::vector<std::string> head = {"config", "reference", "set_point", "uncertainty", "mode", "model",
                                         "t_end",  "integrator", "dt", "max_steps", "steps"};
  ASSERT_GE(keys.size(), head.size());
  EXPECT_EQ(std::vector<std::string>(keys.begin(), keys.begin() + head.size()), head);
  EXPECT_EQ(keys.back(), "wall_s");
}

TEST(RunSummaryJson, TwoIdenticalRunsDifferOnlyInWallTime) {
  const Scenario sc = ShortPaper();
  Report a = RunAndReport(sc), b = RunAndReport(sc);
  a.j.erase("wall_s");
  b.j.erase("wall_s");
  EXPECT_EQ(a.j.dump(2), b.j.dump(2));
}

TEST(RunSummaryJson, TrackingPhaseDopri5AndPerJointThetaG) {
  Scenario sc = ShortPaper();
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.options.integrator = IntegratorKind::kDopri5;
  sc.simulation.initial.theta_g_joint = Eigen::Vector2d(1.0, 1.25);
  Report r = RunAndReport(sc, "x.yaml");
  EXPECT_EQ(r.j["reference"], "tracking");
  EXPECT_FALSE(r.j.contains("set_point"));
  EXPECT_EQ(Numbers(r.j["tracking"]["amplitude"]), (std::vector<double>{2.0, 2.0}));
  EXPECT_EQ(Numbers(r.j["tracking"]["frequency"]), (std::vector<double>{3.0, 3.0}));
  EXPECT_FALSE(r.j["tracking"].contains("phase"));
  EXPECT_EQ(r.j["integrator"], "dopri5");
  EXPECT_EQ(r.j["rtol"].get<double>(), sc.simulation.options.rtol);
  EXPECT_EQ(r.j["atol"].get<double>(), sc.simulation.options.atol);
  EXPECT_EQ(r.j["rejected_steps"].get<long long>(), r.summary.rejected_steps);
  EXPECT_EQ(r.j["steps"].get<long long>(), r.summary.steps);
  EXPECT_EQ(Numbers(r.j["adaptation"]["theta_g0"]), (std::vector<double>{1.0, 1.25}));

  sc.simulation.reference.phase = Eigen::Vector2d(0.5, -0.5);
  sc.simulation.options.integrator = IntegratorKind::kRk4;
  r = RunAndReport(sc);
  EXPECT_EQ(Numbers(r.j["tracking"]["phase"]), (std::vector<double>{0.5, -0.5}));
}

TEST(RunSummaryJson, SignHandlingFollowsTheRobotsSmoothing) {
  Scenario sc = ShortPaper();
  sc.simulation.options.t_end = 0.001;
  sc.robot.sign_smoothing = 0.0;
  EXPECT_NE(RunAndReport(sc).j["sign_handling"].get<std::string>().find("exact sign()"), std::string::npos);
  sc.robot.sign_smoothing = 0.01;
  EXPECT_EQ(RunAndReport(sc).j["sign_handling"], "tau_d uses tanh(qd / sign_smoothing)");
}

}  // namespace
}  // namespace fzlmi::sim
