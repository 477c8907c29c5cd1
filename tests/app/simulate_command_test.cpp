// End-to-end checks of `fzlmi simulate` through the real executable.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct Result {
  int status;
  std::string err;
};

fs::path Scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fzlmi-simtest-" + std::to_string(::getpid()) + "-" + name);
  fs::remove_all(p);
  return p;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

Result RunCli(const std::string& args) {
  const fs::path err = Scratch("stderr.txt");
  const std::string cmd = std::string(FZLMI_CLI) + " simulate " + args + " --quiet 2> " + err.string() + " > /dev/null";
  const int rc = std::system(cmd.c_str());
  Result r{WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, ReadFile(err)};
  fs::remove(err);
  return r;
}

std::string PaperConfig() { return std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml"; }

/// The paper's config with one line replaced (or appended when `from` is empty).
fs::path Variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = ReadFile(PaperConfig());
  if (from.empty()) {
    text += to + "\n";
  } else {
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
  }
  const fs::path p = Scratch(name + ".yaml");
  std::ofstream(p) << text;
  return p;
}

TEST(SimulateCommand, WritesTheOutputsAndTwoRunsAreByteIdentical) {
  const fs::path a = Scratch("a"), b = Scratch("b");
  ASSERT_EQ(RunCli(PaperConfig() + " --reference tracking --uncertainty both --t-end 2 --out " + a.string()).status, 0);
  ASSERT_EQ(RunCli(PaperConfig() + " --reference tracking --uncertainty both --t-end 2 --no-plots --out " + b.string()).status, 0);
  const std::string ta = ReadFile(a / "trajectory.csv"), tb = ReadFile(b / "trajectory.csv");
  ASSERT_FALSE(ta.empty());
  EXPECT_EQ(ta, tb);
  EXPECT_EQ(ta.substr(0, ta.find('\n')),
            "t,q_1,q_2,qd_1,qd_2,q_hat_1,q_hat_2,qd_hat_1,qd_hat_2,q_r_1,q_r_2,u_1,u_2,norm_theta_f,norm_theta_g,"
            "qd_r_1,qd_r_2,g_hat_1,g_hat_2,f_hat_1,f_hat_2");
  EXPECT_EQ(std::count(ta.begin(), ta.end(), '\n'), 1 + 201);  // header + t = 0, 0.01, ..., 2
  for (const char* png : {"positions.png", "velocities.png", "torques.png", "parameters.png"}) {
    EXPECT_TRUE(fs::exists(a / png)) << png;
    EXPECT_GT(fs::file_size(a / png), 5000u) << png;
    EXPECT_FALSE(fs::exists(b / png)) << png;
  }
  const auto j = nlohmann::json::parse(ReadFile(a / "summary.json"));
  EXPECT_EQ(j["reference"], "tracking");
  EXPECT_EQ(j["uncertainty"], "both");
  EXPECT_EQ(j["mode"], "observer");
  EXPECT_EQ(j["model"], "two_link/lagrangian");
  EXPECT_EQ(j["t_end"], 2.0);
  EXPECT_EQ(j["steps"], 20000);
  EXPECT_EQ(j["diverged"], false);
  EXPECT_EQ(j["adaptation"]["theta_g_bound"], "elementwise");
  EXPECT_EQ(j["adaptation"]["projection"], "standard");
  for (const char* key : {"tail_max_abs_error", "tail_rms_error", "max_abs_u", "max_abs_velocity_estimation_error"})
    EXPECT_EQ(j[key].size(), 2u) << key;
  EXPECT_TRUE(j.contains("final_norm_theta_f"));
  EXPECT_TRUE(j.contains("final_norm_theta_g"));
  EXPECT_TRUE(j.contains("wall_s"));
  // Only the four outputs and the plots: no staging leftovers.
  int files = 0;
  for (const auto& e : fs::directory_iterator(a)) {
    ++files;
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
  EXPECT_EQ(files, 6);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(SimulateCommand, PerJointBoundsAreReportedAndKept) {
  // Section 5's arm: g_11 in [0.5, 1], g_22 = 2 g_11 in [1, 2]; theta_g(0) inside each box.
  std::string text = ReadFile(PaperConfig());
  for (auto [from, to] : {std::pair<std::string, std::string>{"  g_m: 0.5\n", "  g_m: [0.5, 1.0]\n"},
                          {"  g_M: 2.5\n", "  g_M: [1.0, 2.0]\n"},
                          {"    theta_g: 1.0 ", "    theta_g: [0.75, 1.5] "}}) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  }
  const fs::path cfg = Scratch("per_joint.yaml"), a = Scratch("per_joint");
  std::ofstream(cfg) << text;
  ASSERT_EQ(RunCli(cfg.string() + " --reference tracking --t-end 2 --no-plots --out " + a.string()).status, 0);
  const auto j = nlohmann::json::parse(ReadFile(a / "summary.json"));
  const auto& ad = j["adaptation"];
  EXPECT_EQ(ad["g_m"], 0.5);
  EXPECT_EQ(ad["g_M"], 2.0);
  EXPECT_EQ(ad["g_bounds_per_joint"], true);
  EXPECT_EQ(ad["g_m_joint"], nlohmann::json::parse("[0.5, 1.0]"));
  EXPECT_EQ(ad["g_M_joint"], nlohmann::json::parse("[1.0, 2.0]"));
  EXPECT_EQ(ad["theta_g0"], nlohmann::json::parse("[0.75, 1.5]"));
  // g-hat_2 column of the trajectory inside [1, 2], g-hat_1 inside [0.5, 1].
  std::istringstream csv(ReadFile(a / "trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream ls(line);
    for (std::string cell; std::getline(ls, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 21u);
    EXPECT_GE(v[17], 0.5);
    EXPECT_LE(v[17], 1.0);
    EXPECT_GE(v[18], 1.0);
    EXPECT_LE(v[18], 2.0);
    ++rows;
  }
  EXPECT_EQ(rows, 201);
  // A scalar config reports the same bound for every joint.
  const fs::path b = Scratch("scalar_joint");
  ASSERT_EQ(RunCli(PaperConfig() + " --t-end 0.01 --no-plots --out " + b.string()).status, 0);
  const auto k = nlohmann::json::parse(ReadFile(b / "summary.json"));
  EXPECT_EQ(k["adaptation"]["g_bounds_per_joint"], false);
  EXPECT_EQ(k["adaptation"]["g_m_joint"], nlohmann::json::parse("[0.5, 0.5]"));
  EXPECT_EQ(k["adaptation"]["theta_g0"], 1.0);
  fs::remove_all(a);
  fs::remove_all(b);
  fs::remove(cfg);
}

TEST(SimulateCommand, FlagsOverrideTheConfig) {
  const fs::path a = Scratch("flags");
  ASSERT_EQ(RunCli(PaperConfig() + " --mode state --uncertainty tau_d --integrator dopri5 --t-end 1 --no-plots --out " +
                a.string()).status, 0);
  const auto j = nlohmann::json::parse(ReadFile(a / "summary.json"));
  EXPECT_EQ(j["mode"], "state");
  EXPECT_EQ(j["uncertainty"], "tau_d");
  EXPECT_EQ(j["integrator"], "dopri5");
  EXPECT_EQ(j["reference"], "regulation");
  fs::remove_all(a);
}

struct BadCase {
  const char* name;
  const char* from;  // "" appends `to`
  const char* to;
  const char* expect;  // substring of the one-line message
};

TEST(SimulateCommand, BadInputExitsTwoWithOneLineAndWritesNothing) {
  const BadCase cases[] = {
      {"unknown_key", "", "colour: red", "colour"},
      {"unknown_nested", "  gamma1: 1.0", "  gamma1: 1.0\n  gamma3: 2", "controller.gamma3"},
      {"missing_K", "  K: [[16, 8], [16, 8]]", "", "controller.K"},
      {"wrong_type", "  gamma2: 0.1", "  gamma2: fast", "controller.gamma2"},
      {"nan", "  f_M: 20.0", "  f_M: .nan", "controller.f_M"},
      {"inf", "  t_end: 20.0", "  t_end: .inf", "simulation.t_end"},
      {"zero_mass", "masses: [1.0, 1.0]", "masses: [1.0, 0.0]", "robot.masses"},
      {"negative_length", "lengths: [1.0, 1.0]", "lengths: [-1.0, 1.0]", "robot.lengths"},
      {"zero_width", "widths: [1.0, 1.0, 1.0]", "widths: [1.0, 0.0, 1.0]", "fuzzy.sets.position.widths"},
      {"not_hurwitz", "  K: [[16, 8], [16, 8]]", "  K: [[16, -8], [16, 8]]", "Hurwitz"},
      {"bad_observer", "  L: [[50, 2500], [50, 2500]]", "  L: [[50, -2500], [50, 2500]]", "controller.L"},
      {"bad_choice", "  integrator: rk4", "  integrator: euler", "simulation.integrator"},
      {"g_order", "  g_M: 2.5", "  g_M: 0.4", "controller.g_M"},
      {"bad_yaml", "robot:", "robot: [", "malformed"},
      {"x0_size", "    x: [0.5, 2.0, -0.5, 1.0]", "    x: [0.5, 2.0, -0.5]", "simulation.initial.x"},
      {"q_not_spd", "  Q: 100", "  Q: [[1, 2, 0, 0], [2, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]", "controller.Q"},
      {"frobenius_theta_g0", "theta_g_bound: elementwise", "theta_g_bound: frobenius", "simulation.initial.theta_g"},
      {"theta_g0_range", "    theta_g: 1.0 ", "    theta_g: 3.0 ", "simulation.initial.theta_g"},
      {"theta_f0_norm", "    theta_f: 0.0 ", "    theta_f: 5.0 ", "simulation.initial.theta_f"},
      // Per-joint bounds (paper-notes 8): the key, the element and the joint.
      {"g_joint_order", "  g_M: 2.5", "  g_M: [2.5, 0.4]", "key 'controller.g_M[1]': joint 2"},
      {"g_joint_count", "  g_m: 0.5", "  g_m: [0.5, 0.5, 0.5]", "key 'controller.g_m'"},
      {"g_joint_zero", "  g_m: 0.5", "  g_m: [0.0, 0.5]", "key 'controller.g_m[0]': joint 1"},
      {"theta_g0_outside_joint_box", "  g_M: 2.5", "  g_M: [2.5, 0.9]", "key 'simulation.initial.theta_g': joint 2"},
      {"theta_g0_joint_range", "    theta_g: 1.0 ", "    theta_g: [1.0, 3.0] ", "key 'simulation.initial.theta_g[1]': joint 2"},
      {"theta_g0_joint_count", "    theta_g: 1.0 ", "    theta_g: [1.0] ", "key 'simulation.initial.theta_g'"},
      {"negative_set_point", "  set_point: [0.0, 0.0]", "  set_point: [0.0, .inf]", "simulation.set_point"},
      {"missing_masses", "  masses: [1.0, 1.0]           # m1, m2 (kg)\n", "", "robot.masses"},
  };
  for (const BadCase& c : cases) {
    const fs::path cfg = Variant(c.name, c.from, c.to);
    const fs::path out = Scratch(std::string("out-") + c.name);
    const Result r = RunCli(cfg.string() + " --out " + out.string());
    EXPECT_EQ(r.status, 2) << c.name << ": " << r.err;
    EXPECT_NE(r.err.find(c.expect), std::string::npos) << c.name << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c.name;
    fs::remove(cfg);
  }
  // Unreadable file, bad flag values.
  const fs::path out = Scratch("out-flags");
  const char* flag_cases[] = {"/nonexistent/config.yaml", " --t-end -1", " --dt 0", " --reference circle",
                              " --uncertainty lots", " --dt 50", " --mode both"};
  for (const char* fc : flag_cases) {
    const std::string args = (fc[0] == '/' ? std::string(fc) : PaperConfig() + fc) + " --out " + out.string();
    const Result r = RunCli(args);
    EXPECT_EQ(r.status, 2) << fc << ": " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << fc << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << fc;
  }
}

// A run that spends its step budget ends with a status (issue 15 item 7): exit 1, one line
// on standard error (even with --quiet), the outputs written, summary.json says why.
TEST(SimulateCommand, ARunThatSpendsItsStepBudgetStopsWithAStatus) {
  // 0.5 s at output_dt = 0.01 fits 50 steps up front; regulation under tau_d needs more.
  fs::path cfg = Variant("budget", "  t_end: 20.0 ", "  t_end: 0.5 ");
  {
    std::string text = ReadFile(cfg);
    const auto at = text.find("  integrator: rk4 ");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 18, "  integrator: dopri5\n  max_steps: 50\n ");
    std::ofstream(cfg) << text;
  }
  const fs::path out = Scratch("out-budget");
  const Result r = RunCli(cfg.string() + " --no-plots --out " + out.string());
  EXPECT_EQ(r.status, 1) << r.err;
  ASSERT_TRUE(fs::exists(out / "summary.json"));
  EXPECT_TRUE(fs::exists(out / "trajectory.csv"));
  const auto j = nlohmann::json::parse(ReadFile(out / "summary.json"));
  EXPECT_EQ(j["termination"], "max_steps");
  EXPECT_EQ(j["max_steps"], 50);
  EXPECT_EQ(j["steps"].get<long long>() + j["rejected_steps"].get<long long>(), 50);
  std::ostringstream t;
  t << j["t_final"].get<double>();
  EXPECT_EQ(r.err, "fzlmi simulate: the run stopped early at t = " + t.str() +
                       " s (termination: max_steps): the step budget max_steps = 50 (accepted + rejected steps) was "
                       "spent at t = " + t.str() + " s, before t_end = 0.5 s; outputs in " + out.string() + "/\n");
  fs::remove_all(out);
  // One step fewer than the output grid needs: refused up front, nothing written.
  const Result up_front = RunCli(cfg.string() + " --t-end 0.51 --no-plots --out " + out.string());
  EXPECT_EQ(up_front.status, 2) << up_front.err;
  EXPECT_NE(up_front.err.find("--t-end: t_end / min(dt_max, output_dt) = 0.51 / 0.01 = 51 dopri5 steps at least"),
            std::string::npos)
      << up_front.err;
  EXPECT_FALSE(fs::exists(out));
  fs::remove(cfg);
}

}  // namespace
