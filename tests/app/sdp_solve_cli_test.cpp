// `fzlmi sdp solve`: output keys, exit statuses, malformed files and flags.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fzlmi/lmi/random_sdp.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::lmi {
namespace {

namespace fs = std::filesystem;
using fzlmi::testing::CliResult;
using fzlmi::testing::RunCli;

class SdpSolveCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fzlmi_sdp_solve_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path Write(const std::string& name, const std::string& text) {
    const fs::path f = dir_ / name;
    std::ofstream(f) << text;
    return f;
  }
  fs::path dir_;
};

TEST_F(SdpSolveCli, JsonHasTheDocumentedKeys) {
  RandomSdpOptions o;
  o.seed = 3;
  const fs::path f = dir_ / "p.dat-s";
  WriteSdpaFile(GenerateRandomSdp(o).problem, f);
  CliResult r = RunCli({"sdp", "solve", f.string(), "--json"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* k : {"status", "objective", "iterations", "solve_s", "primal_objective", "dual_objective", "gap",
                        "residuals", "verification"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_TRUE(j["residuals"].contains("primal"));
  EXPECT_TRUE(j["residuals"].contains("dual"));
  EXPECT_TRUE(j["verification"].contains("certified"));
  EXPECT_EQ(j["exit_status"], 0);
  // Text output names the same things.
  CliResult t = RunCli({"sdp", "solve", f.string()});
  EXPECT_EQ(t.status, 0);
  for (const char* k : {"status:", "objective:", "iterations:", "solve_s:", "verification:"}) {
    EXPECT_NE(t.out.find(k), std::string::npos) << k;
  }
}

TEST_F(SdpSolveCli, MalformedFileExit2WithLineAndColumn) {
  const fs::path f = Write("bad.dat-s", "2\n1\n2\n1 1\n1 1 1 3 1\n");
  CliResult r = RunCli({"sdp", "solve", f.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(f.string() + ":5:7:"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
  CliResult missing = RunCli({"sdp", "solve", (dir_ / "none.dat-s").string()});
  EXPECT_EQ(missing.status, 2);
}

TEST_F(SdpSolveCli, BadFlagsExit2) {
  RandomSdpOptions o;
  const fs::path f = dir_ / "p.dat-s";
  WriteSdpaFile(GenerateRandomSdp(o).problem, f);
  const std::vector<std::vector<std::string>> bad = {
      {"--gap-tol", "0"},        {"--gap-tol", "nan"},       {"--feas-tol", "-1"}, {"--infeas-tol", "inf"},
      {"--max-iterations", "0"}, {"--max-iterations", "x"}, {"--schur", "magic"}, {"--min-radius", "0"},
      {"--margin"},  // c is not -e_t
      {"--margin-tol", "-1"},
  };
  for (auto args : bad) {
    args.insert(args.begin(), {"sdp", "solve", f.string()});
    CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << args[3] << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
  }
}

TEST_F(SdpSolveCli, InfeasibleAndUnboundedExit1) {
  RandomSdpOptions o;
  o.kind = RandomSdpOptions::Kind::kInfeasible;
  const fs::path fi = dir_ / "i.dat-s";
  WriteSdpaFile(GenerateRandomSdp(o).problem, fi);
  CliResult r = RunCli({"sdp", "solve", fi.string(), "--json"});
  EXPECT_EQ(r.status, 1) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "infeasible");
  EXPECT_EQ(j["verification"]["kind"], "farkas_certificate");
  EXPECT_EQ(j["verification"]["certified"], true);
  // Asking for an absurd radius: the same certificate is then not reported as certified.
  CliResult strict = RunCli({"sdp", "solve", fi.string(), "--json", "--min-radius", "1e300"});
  EXPECT_EQ(nlohmann::json::parse(strict.out)["verification"]["certified"], false);
}

TEST_F(SdpSolveCli, SpecFileInMarginMode) {
  const fs::path f = dir_ / "sfS.dat-s";
  ASSERT_EQ(RunCli({"sdp", "export", "--family", "sf", "--grid", "paper:5,2,2", "--scale", "0.3", "-o", f.string()})
                .status,
            0);
  CliResult r = RunCli({"sdp", "solve", f.string(), "--json", "--margin"});
  ASSERT_EQ(r.status, 0) << r.err << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["mode"], "maximise_margin");
  ASSERT_TRUE(j["margin"].is_number());
  EXPECT_GT(j["margin"].get<double>(), 0.0);
  EXPECT_NEAR(j["margin"].get<double>(), -j["objective"].get<double>(), 1e-12);
}

// Issue 6 item 4: every status of `fzlmi sdp solve` is produced through the command line,
// with its exit code, and none of the non-optimal ones is printed as optimal or certified.
// (optimal: JsonHasTheDocumentedKeys; infeasible with a verified Farkas certificate:
// InfeasibleAndUnboundedExit1.)

TEST_F(SdpSolveCli, UnboundedExit1WithARay) {
  RandomSdpOptions o;
  o.kind = RandomSdpOptions::Kind::kUnbounded;
  o.seed = 5;
  const fs::path f = dir_ / "u.dat-s";
  WriteSdpaFile(GenerateRandomSdp(o).problem, f);
  CliResult r = RunCli({"sdp", "solve", f.string(), "--json"});
  EXPECT_EQ(r.status, 1) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "unbounded");
  EXPECT_EQ(j["exit_status"], 1);
  EXPECT_EQ(j["verification"]["kind"], "primal_ray");
  CliResult t = RunCli({"sdp", "solve", f.string()});
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.out.find("status: unbounded"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("status: optimal"), std::string::npos) << t.out;
}

TEST_F(SdpSolveCli, MarginalExit1OnTheDegenerateOb57Family) {
  // OB57 at scale 1 has t* = 0 exactly (SPEC.md); a small grid keeps the test fast.
  const fs::path f = dir_ / "ob57.dat-s";
  ASSERT_EQ(RunCli({"sdp", "export", "--family", "ob57", "--grid", "paper:3,2,2", "-o", f.string()}).status, 0);
  CliResult r = RunCli({"sdp", "solve", f.string(), "--json", "--margin"});
  EXPECT_EQ(r.status, 1) << r.err << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "marginal");
  EXPECT_EQ(j["exit_status"], 1);
  ASSERT_TRUE(j["margin"].is_number());
  EXPECT_LE(std::abs(j["margin"].get<double>()), 1e-7);
  // The point itself may verify as feasible (its t is ~ -1e-10), but the verified enclosure
  // of c^T x = -t claims no positive margin.
  ASSERT_TRUE(j["verification"]["objective_upper_bound"].is_number()) << j["verification"].dump(1);
  EXPECT_GE(j["verification"]["objective_upper_bound"].get<double>(), -1e-7);
  CliResult t = RunCli({"sdp", "solve", f.string(), "--margin"});
  EXPECT_EQ(t.status, 1);
  EXPECT_NE(t.out.find("status: marginal"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("status: optimal"), std::string::npos) << t.out;
}

TEST_F(SdpSolveCli, IterationLimitExit3) {
  RandomSdpOptions o;
  o.seed = 3;
  const fs::path f = dir_ / "p.dat-s";
  WriteSdpaFile(GenerateRandomSdp(o).problem, f);
  CliResult r = RunCli({"sdp", "solve", f.string(), "--json", "--max-iterations", "2"});
  EXPECT_EQ(r.status, 3) << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "iteration_limit");
  EXPECT_EQ(j["exit_status"], 3);
  EXPECT_EQ(j["iterations"], 2);
  // Far from the optimum after two iterations: the gap says so.
  EXPECT_GT(j["relative_gap"].get<double>(), 1e-3);
  CliResult t = RunCli({"sdp", "solve", f.string(), "--max-iterations", "2"});
  EXPECT_EQ(t.status, 3);
  EXPECT_NE(t.out.find("status: iteration_limit"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("status: optimal"), std::string::npos) << t.out;
}

TEST_F(SdpSolveCli, NumericalFailureExit3OnAWeaklyInfeasibleLmi) {
  // [[x, 1], [1, 0]] >= 0 has no solution (det = -1), yet it is within any distance of
  // feasibility ([[x, 1], [1, 1/x]] >= 0) and no Farkas certificate exists (Y >= 0 with
  // Y11 = 0 forces Y12 = 0, so F0 . Y = 0): no status but an honest failure is right.
  const fs::path f = Write("weak.dat-s",
                           "\"weakly infeasible\n1\n1\n2\n1\n0 1 1 2 -1\n1 1 1 1 1\n");
  CliResult r = RunCli({"sdp", "solve", f.string(), "--json"});
  EXPECT_EQ(r.status, 3) << r.err << r.out;
  nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["status"], "numerical_failure");
  EXPECT_EQ(j["exit_status"], 3);
  EXPECT_EQ(j["verification"]["certified"], false) << j["verification"].dump(1);
  CliResult t = RunCli({"sdp", "solve", f.string()});
  EXPECT_EQ(t.status, 3);
  EXPECT_NE(t.out.find("status: numerical_failure"), std::string::npos) << t.out;
  EXPECT_EQ(t.out.find("status: optimal"), std::string::npos) << t.out;
}

}  // namespace
}  // namespace fzlmi::lmi
