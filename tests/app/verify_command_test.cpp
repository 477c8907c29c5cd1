// `fzlmi verify --diagnostic` (scaled-set certificates) end to end: outputs, exit statuses,
// bad input, and the replay of the saved worst run by `fzlmi simulate`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "certify/support/paper_certificate.hpp"
#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::certify {
namespace {
namespace fs = std::filesystem;
using ::fzlmi::testing::Slurp;
using fzlmi::testing::RunCli;

class VerifyCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fzlmi_verify_cli_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path WriteCertificate(const nlohmann::json& c, const std::string& name) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << c.dump(2);
    return p;
  }
  std::vector<std::string> Args(const fs::path& cert, const fs::path& out, const std::string& runs = "16") {
    return {"verify", cert.string(), "--config", testing::PaperConfigPath(), "--runs", runs, "--t-end", "1",
            "--dt", "1e-3", "--jobs", "2", "--out", out.string(), "--no-plots", "--quiet", "--diagnostic"};
  }
  fs::path dir_;
};

TEST_F(VerifyCommand, PassingCampaignWritesEveryOutput) {
  const fs::path cert = WriteCertificate(testing::FixtureJson("paper_sf_certificate.json"), "cert.json");
  const fs::path out = dir_ / "out";
  const auto r = RunCli(Args(cert, out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "verify.json"));
  EXPECT_EQ(j["runs"], 16);
  EXPECT_EQ(j["violations"], 0);
  EXPECT_EQ(j["seed"], 1);
  EXPECT_EQ(j["verdict"], "passed");
  EXPECT_EQ(j["per_run"].size(), 16u);
  for (const char* k : {"e_ultimate", "u_bound", "theta_f", "theta_g", "lyapunov_rate"}) {
    ASSERT_TRUE(j["worst"].contains(k)) << k;
    EXPECT_LT(j["worst"][k]["ratio"].get<double>(), 1.0 + 1e-9) << k;
    EXPECT_TRUE(j["worst"][k]["run"].is_number()) << k;
    EXPECT_TRUE(j["worst"][k]["time"].is_number()) << k;
  }
  EXPECT_EQ(j["checked"]["bound_forms"], "corrected");
  for (const char* f : {"report.md", "worst_run.yaml", "worst_run.csv"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  // Same seed, same numbers (up to the wall time, which verify.json does not hold).
  const fs::path out2 = dir_ / "out2";
  ASSERT_EQ(RunCli(Args(cert, out2)).status, 0);
  EXPECT_EQ(Slurp(out / "verify.json"), Slurp(out2 / "verify.json"));
}

TEST_F(VerifyCommand, ViolationExitsOneAndTheWorstRunReplaysExactly) {
  // A certificate that claims the whole set (scale 1: the unscaled arm, which `fzlmi
  // simulate` can replay) with a bound on |e| ten times too small.
  nlohmann::json c = testing::FixtureJson("paper_sf_certificate.json");
  c["scale"] = 1.0;
  c["bounds"]["e"] = c["bounds"]["e"].get<double>() / 10.0;
  const fs::path cert = WriteCertificate(c, "bad.json");
  const fs::path out = dir_ / "out";
  const auto r = RunCli(Args(cert, out, "8"));
  ASSERT_EQ(r.status, 1) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "verify.json"));
  EXPECT_GT(j["violations"].get<int>(), 0);
  EXPECT_EQ(j["verdict"], "violated");
  EXPECT_GT(j["worst"]["e_ultimate"]["ratio"].get<double>(), 1.0);
  const int worst = j["worst_violating_run"].get<int>();
  const std::string yaml = Slurp(out / "worst_run.yaml");
  EXPECT_NE(yaml.find("run " + std::to_string(worst) + " of the campaign with seed 1"), std::string::npos) << yaml;
  const fs::path replay = dir_ / "replay";
  const auto s = RunCli({"simulate", (out / "worst_run.yaml").string(), "--out", replay.string(), "--no-plots", "--quiet"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(Slurp(replay / "trajectory.csv"), Slurp(out / "worst_run.csv"));
}

TEST_F(VerifyCommand, BadInputExitsTwoWithOneLineAndNoFiles) {
  const fs::path cert = WriteCertificate(testing::FixtureJson("paper_sf_certificate.json"), "cert.json");
  const fs::path out = dir_ / "out";
  struct Case {
    std::vector<std::string> args;
    std::string needle;
  };
  std::vector<Case> cases = {
      {{"verify", cert.string(), "--out", out.string(), "--diagnostic"}, "--config"},
      {{"verify", (dir_ / "missing.json").string(), "--out", out.string(), "--diagnostic"}, "missing.json"},
      {Args(cert, out, "0"), "--runs"},
  };
  // Not certified: refused.
  const nlohmann::json nc = testing::FixtureJson("paper_sf_not_certified.json");
  ASSERT_EQ(nc["status"], "not_certified");
  cases.push_back({Args(WriteCertificate(nc, "nc.json"), out), "does not hold"});
  // A malformed certificate names the key.
  nlohmann::json broken = testing::FixtureJson("paper_sf_certificate.json");
  broken["bounds"].erase("lambda");
  cases.push_back({Args(WriteCertificate(broken, "broken.json"), out), "bounds.lambda"});
  // A typo in the verify section of the config (written into the config's own section: a
  // second `verify:` would be a key written twice).
  const fs::path cfg = dir_ / "typo.yaml";
  std::string typo = Slurp(testing::PaperConfigPath());
  const auto verify_at = typo.find("\nverify:\n");
  ASSERT_NE(verify_at, std::string::npos);
  typo.insert(verify_at + 9, "  runz: 3\n");
  std::ofstream(cfg) << typo;
  cases.push_back({{"verify", cert.string(), "--config", cfg.string(), "--out", out.string(), "--diagnostic"}, "verify.runz"});
  for (const auto& c : cases) {
    const auto r = RunCli(c.args);
    EXPECT_EQ(r.status, 2) << c.needle << ": " << r.err;
    EXPECT_EQ(fzlmi::testing::LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out / "verify.json")) << c.needle;
  }
}


// Given a config, verify certifies it as `fzlmi certify` would and checks that
// certificate: the same numbers as certify-then-verify; a config that does not certify is
// refused with the reason and no files.
TEST_F(VerifyCommand, AConfigIsCertifiedFirstAsCertifyWould) {
  std::string text = Slurp(testing::PaperConfigPath());
  const std::string key = "\n  scale: 1.0";
  const auto at = text.find(key);
  ASSERT_NE(at, std::string::npos) << "the paper's config has no certify.scale: 1.0";
  const fs::path unscaled = dir_ / "scale1.yaml";
  std::ofstream(unscaled) << text;
  text.replace(at, key.size(), "\n  scale: 0.25");
  const fs::path cfg = dir_ / "scale025.yaml";
  std::ofstream(cfg) << text;
  auto args = [&](const fs::path& input, const fs::path& out, bool with_config) {
    std::vector<std::string> a = {"verify", input.string()};
    if (with_config) a.insert(a.end(), {"--config", cfg.string()});
    a.insert(a.end(), {"--runs", "4", "--t-end", "1", "--dt", "1e-3", "--jobs", "2", "--out", out.string(),
                       "--no-plots", "--quiet", "--diagnostic"});
    return a;
  };
  const auto direct = RunCli(args(cfg, dir_ / "direct", false));
  ASSERT_EQ(direct.status, 0) << direct.err;
  const auto jd = nlohmann::json::parse(Slurp(dir_ / "direct" / "verify.json"));
  EXPECT_EQ(jd["certified_here"], true);
  EXPECT_EQ(jd["runs"], 4);
  const auto c = RunCli({"certify", cfg.string(), "--out", (dir_ / "cert").string(), "--no-plots"});
  ASSERT_EQ(c.status, 1) << c.err;  // scale 0.25: a scaled-set diagnostic
  const auto two = RunCli(args(dir_ / "cert" / "certificate.json", dir_ / "two", true));
  ASSERT_EQ(two.status, 0) << two.err;
  const auto jt = nlohmann::json::parse(Slurp(dir_ / "two" / "verify.json"));
  EXPECT_EQ(jt["certified_here"], false);
  EXPECT_EQ(jd["worst"].dump(), jt["worst"].dump());
  EXPECT_EQ(jd["per_run"].dump(), jt["per_run"].dump());
  // The model draws are kept in the config's own set on both paths (its coupling from the
  // model over q1 - q2 in [0, pi]: g12 in [-1, 1]; obd: the input gains too).
  for (const auto* j : {&jd, &jt}) {
    const auto& env = (*j)["sampling"]["model_envelope"];
    ASSERT_EQ(env["available"], true) << env.dump();
    EXPECT_EQ(env["source"], (*j)["certificate"]["set"]);
    EXPECT_NEAR(env["coupling"][0].get<double>(), -1.0, 1e-12);
    EXPECT_NEAR(env["coupling"][1].get<double>(), 1.0, 1e-12);
    EXPECT_TRUE(env["input_gain"].is_object());
  }
  EXPECT_EQ(jd["sampling"]["model_envelope"].dump(), jt["sampling"]["model_envelope"].dump());

  const auto refused = RunCli(args(unscaled, dir_ / "refused", false));
  EXPECT_EQ(refused.status, 2) << refused.err;
  EXPECT_EQ(fzlmi::testing::LineCount(refused.err), 1) << refused.err;
  EXPECT_NE(refused.err.find("nothing to verify"), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(dir_ / "refused"));
}

}  // namespace
}  // namespace fzlmi::certify
