// `fzlmi verify CERT --config C` for envelope certificates, end to end: outputs, replay of the
// saved run, the same verify.json for --jobs 1 and 2; hand-edited certificates refused or
// failed, a config that is not the certificate's refused with exit 2; scaled-set
// certificates refused without --diagnostic.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/files.hpp"
#include "certify/support/paper_certificate.hpp"
#include "support/run_cli.hpp"
#include "certify/support/shipped_envelope.hpp"

namespace fzlmi::certify {
namespace {
namespace fs = std::filesystem;
using ::fzlmi::testing::LineCount;
using ::fzlmi::testing::RunCli;
using ::fzlmi::testing::Slurp;

class EnvelopeVerifyCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::fzlmi::testing::Scratch("envverify", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }
  static nlohmann::json Certificate() { return nlohmann::json::parse(Slurp(testing::Shipped().file)); }
  fs::path Write(const nlohmann::json& j, const std::string& name) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << j.dump(2);
    return p;
  }
  std::vector<std::string> Args(const fs::path& cert, const fs::path& out, const std::string& jobs = "2",
                                const std::string& config = testing::ShippedConfigPath()) {
    return {"verify", cert.string(), "--config", config, "--runs", "8", "--t-end", "0.5", "--jobs", jobs,
            "--out", out.string(), "--no-plots", "--quiet"};
  }
  // Exit 1 or 2 with one line naming `needle`, and no outputs.
  void ExpectRefused(const std::vector<std::string>& args, int status, const std::string& needle, const fs::path& out) {
    const auto r = RunCli(args);
    EXPECT_EQ(r.status, status) << r.err << r.out;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << needle;
  }
  fs::path dir_;
};

TEST_F(EnvelopeVerifyCommand, PassesWritesEveryOutputAndTheSavedRunReplays) {
  const fs::path cert = testing::Shipped().file;
  const fs::path out = dir_ / "out";
  const auto r = RunCli(Args(cert, out));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "verify.json"));
  EXPECT_EQ(j["kind"], "fzlmi.envelope_verification");
  EXPECT_EQ(j["verdict"], "passed");
  EXPECT_EQ(j["runs"], 8);
  EXPECT_EQ(j["violations"], 0);
  EXPECT_EQ(j["incomplete_runs"], 0);
  EXPECT_EQ(j["certified_here"], false);
  EXPECT_NE(j["claims_from"].get<std::string>().find("recomputed"), std::string::npos);
  EXPECT_EQ(j["checked"]["mode"], "state");
  EXPECT_EQ(j["per_run"].size(), 8u);
  for (const char* k : {"invariant_set", "invariant_e", "invariant_u", "ultimate_set", "ultimate_e", "ultimate_u",
                        "position", "velocity", "premise_G12", "premise_G_cell", "premise_drift", "premise_disturbance",
                        "premise_g_hat", "premise_fuzzy_estimate", "invariant_decrease", "ultimate_decrease"}) {
    ASSERT_TRUE(j["worst"].contains(k)) << k;
    EXPECT_LE(j["worst"][k]["ratio"].get<double>(), 1.0 + 1e-9) << k;
    EXPECT_GT(j["worst"][k]["samples"].get<long long>(), 0) << k;
    EXPECT_EQ(j["worst"][k]["violations"], 0) << k;
  }
  EXPECT_FALSE(j["worst"].contains("invariant_z"));  // state feedback: z = e
  for (const char* f : {"report.md", "worst_run.yaml", "worst_run.csv"}) EXPECT_TRUE(fs::exists(out / f)) << f;
  // The saved run replays exactly with `fzlmi simulate`.
  const fs::path replay = dir_ / "replay";
  const auto s = RunCli({"simulate", (out / "worst_run.yaml").string(), "--out", replay.string(), "--no-plots", "--quiet"});
  ASSERT_EQ(s.status, 0) << s.err;
  EXPECT_EQ(Slurp(replay / "trajectory.csv"), Slurp(out / "worst_run.csv"));
  // The same numbers with one thread (verify.json records the thread count, nothing else differs).
  const fs::path out1 = dir_ / "out1";
  ASSERT_EQ(RunCli(Args(cert, out1, "1")).status, 0);
  auto j1 = nlohmann::json::parse(Slurp(out1 / "verify.json"));
  auto j2 = j;
  EXPECT_EQ(j1["jobs"], 1);
  j1.erase("jobs");
  j2.erase("jobs");
  j1.erase("input");
  j2.erase("input");
  EXPECT_EQ(j1.dump(), j2.dump());
}

TEST_F(EnvelopeVerifyCommand, HandEditedCertificatesAreRefusedOrFail) {
  const fs::path out = dir_ / "out";
  {  // A smaller |e| bound than its ellipsoid proves: the claims do not hold.
    nlohmann::json c = Certificate();
    c["invariant"]["e_bound"] = c["invariant"]["e_bound"].get<double>() / 10.0;
    ExpectRefused(Args(Write(c, "e_bound.json"), out), 1, "invariant.e_bound", out);
  }
  {  // Another P: its decrease blocks are not proved again, so nothing is certified.
    nlohmann::json c = Certificate();
    auto& P = c["invariant"]["P"];
    for (size_t i = 0; i < P.size(); ++i) P[i][i] = P[i][i].get<double>() * 0.01;
    ExpectRefused(Args(Write(c, "P.json"), out), 1, "not certified: nothing to verify", out);
  }
  {  // Another envelope: a certificate for another config.
    nlohmann::json c = Certificate();
    c["envelope"]["q_max"][0] = 0.6;
    ExpectRefused(Args(Write(c, "envelope.json"), out), 2, "envelope.q_max", out);
  }
}

TEST_F(EnvelopeVerifyCommand, AConfigThatIsNotTheCertificatesIsRefused) {
  const fs::path out = dir_ / "out";
  const fs::path other = ::fzlmi::testing::Variant(testing::ShippedConfigPath(), dir_, "K: \\[\\[10000, 400\\]",
                                                   "K: [[10001, 400]");
  ASSERT_NE(Slurp(other), Slurp(testing::ShippedConfigPath()));
  ExpectRefused(Args(testing::Shipped().file, out, "2", other.string()), 2, "a certificate for another config", out);
  // A scaled-set campaign's box in the verify section: runs come from the envelope only.
  const fs::path boxed = dir_ / "boxed.yaml";
  std::ofstream(boxed) << Slurp(testing::ShippedConfigPath())
                       << "  initial_state: {lower: [0, 0, 0, 0], upper: [0.1, 0, 0.1, 0]}\n";
  ExpectRefused(Args(testing::Shipped().file, out, "2", boxed.string()), 2, "verify.initial_state", out);
}

TEST_F(EnvelopeVerifyCommand, AnEnvelopeConfigIsCertifiedHereFirst) {
  const fs::path out = dir_ / "out";
  const auto r = RunCli({"verify", testing::ShippedConfigPath(), "--runs", "2", "--t-end", "0.1", "--out", out.string(),
                         "--no-plots", "--quiet"});
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(Slurp(out / "verify.json"));
  EXPECT_EQ(j["certified_here"], true);
  EXPECT_EQ(j["verdict"], "passed");
  EXPECT_EQ(j["certificate"]["verdict"], "certified");
}

TEST_F(EnvelopeVerifyCommand, ScaledSetCertificatesNeedDiagnostic) {
  const fs::path cert = testing::FixturePath("paper_sf_certificate.json");
  const fs::path out = dir_ / "out";
  std::vector<std::string> args = {"verify", cert.string(), "--config", testing::PaperConfigPath(), "--runs", "2",
                                   "--t-end", "0.2", "--dt", "1e-3", "--out", out.string(), "--no-plots", "--quiet"};
  const auto refused = RunCli(args);
  EXPECT_EQ(refused.status, 1) << refused.err;
  EXPECT_EQ(LineCount(refused.err), 1) << refused.err;
  for (const char* needle : {"not the real robot", "--diagnostic", "envelope"})
    EXPECT_NE(refused.err.find(needle), std::string::npos) << refused.err;
  EXPECT_FALSE(fs::exists(out));
  // A scaled-set config is refused the same way.
  const auto config = RunCli({"verify", testing::PaperConfigPath(), "--runs", "2", "--out", out.string(), "--quiet"});
  EXPECT_EQ(config.status, 1) << config.err;
  EXPECT_NE(config.err.find("--diagnostic"), std::string::npos) << config.err;
  EXPECT_FALSE(fs::exists(out));
  // With --diagnostic it runs, and its report says first that it is not about the real robot.
  args.push_back("--diagnostic");
  const auto ran = RunCli(args);
  ASSERT_EQ(ran.status, 0) << ran.err;
  const std::string report = Slurp(out / "report.md");
  const std::string first = report.substr(0, report.find('\n'));
  EXPECT_NE(first.find("scaled plant, not the real robot"), std::string::npos) << first;
  // --diagnostic on an envelope certificate is bad input.
  const fs::path out2 = dir_ / "out2";
  auto env = Args(testing::Shipped().file, out2);
  env.push_back("--diagnostic");
  ExpectRefused(env, 2, "--diagnostic", out2);
}

}  // namespace
}  // namespace fzlmi::certify
