// certify::RunEnvelopeVerify, the library call behind `fzlmi verify` for envelope
// certificates, on the shipped certified example (data/two_link_certified.yaml, sf_envelope):
// a certificate that holds runs its campaign and owns its reports (the JSON it writes is its
// ToJson, report.md's verdict is its BriefReport); a certificate with an edited claim, a
// config that does not certify and a bad key each end before any run, the first two as an
// outcome with its one-line message, the last as an InputError before the inputs_read hook.
#include "fzlmi/certify/envelope_verify_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"
#include "support/shipped_envelope.hpp"

namespace fzlmi::certify {
namespace {
namespace fs = std::filesystem;
using ::fzlmi::testing::InputErrorOf;
using ::fzlmi::testing::Slurp;

class EnvelopeVerifyRun : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = ::fzlmi::testing::Scratch("envverifyrun", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A small campaign of the shipped certificate; `inputs_read` counts its calls.
  EnvelopeVerifyRequest CertificateRequest(const std::string& text, const std::string& file) {
    EnvelopeVerifyRequest r;
    r.input_file = file;
    r.certificate_given = true;
    r.input_text = text;
    r.config_file = testing::ShippedConfigPath();
    r.overrides.runs = 4;
    r.overrides.t_end = 0.2;
    r.overrides.jobs = 2;
    r.plots = false;
    r.inputs_read = [this] { ++inputs_read_; };
    return r;
  }
  EnvelopeVerifyRequest ConfigRequest(const fs::path& config) {
    EnvelopeVerifyRequest r = CertificateRequest("", config.string());
    r.certificate_given = false;
    r.config_file = config.string();
    return r;
  }
  fs::path dir_;
  int inputs_read_ = 0;
};

TEST(EnvelopeVerifyOutcome, EveryOutcomeHasItsWord) {
  EXPECT_EQ(ToString(EnvelopeVerifyOutcome::kPassed), "passed");
  EXPECT_EQ(ToString(EnvelopeVerifyOutcome::kViolated), "violated");
  EXPECT_EQ(ToString(EnvelopeVerifyOutcome::kNotCertified), "not_certified");
  EXPECT_EQ(ToString(EnvelopeVerifyOutcome::kClaimsDoNotHold), "claims_do_not_hold");
}

TEST_F(EnvelopeVerifyRun, AHoldingCertificateRunsAndOwnsItsReports) {
  const fs::path cert = testing::Shipped().file;
  const EnvelopeVerification v = RunEnvelopeVerify(CertificateRequest(Slurp(cert), cert.string()));
  EXPECT_EQ(inputs_read_, 1);
  ASSERT_TRUE(v.ran()) << v.message();
  EXPECT_EQ(v.outcome(), EnvelopeVerifyOutcome::kPassed);
  EXPECT_TRUE(v.message().empty());
  EXPECT_FALSE(v.inputs().certified_here);
  EXPECT_EQ(v.inputs().input_file, cert.string());
  // The overrides are the campaign's settings.
  EXPECT_EQ(v.verifier().settings().runs, 4);
  EXPECT_EQ(v.verifier().settings().t_end, 0.2);
  EXPECT_EQ(v.verifier().settings().jobs, 2);
  EXPECT_EQ(v.result().runs, 4);
  const nlohmann::json j = nlohmann::json::parse(v.ToJson());
  EXPECT_EQ(j["verdict"], "passed");
  EXPECT_EQ(j["runs"], 4);
  EXPECT_EQ(j["certified_here"], false);
  EXPECT_EQ(v.BriefReport().rfind("passed: 4 runs of 0.2 s", 0), 0u) << v.BriefReport();
  EXPECT_NE(v.WorstLines().find("  invariant_set: worst ratio "), std::string::npos) << v.WorstLines();

  StagedOutput out(dir_ / "out");
  v.WriteOutputs(&out);
  out.Commit();
  EXPECT_EQ(Slurp(dir_ / "out" / "verify.json"), v.ToJson());
  EXPECT_NE(Slurp(dir_ / "out" / "report.md").find("Verdict: " + v.BriefReport() + "\n"), std::string::npos);
  for (const char* f : {"worst_run.yaml", "worst_run.csv"}) EXPECT_TRUE(fs::exists(dir_ / "out" / f)) << f;
  EXPECT_FALSE(fs::exists(dir_ / "out" / "worst_run.png"));  // plots = false
}

TEST_F(EnvelopeVerifyRun, AnEditedClaimIsRefusedBeforeAnyRun) {
  nlohmann::json c = nlohmann::json::parse(Slurp(testing::Shipped().file));
  c["invariant"]["e_bound"] = c["invariant"]["e_bound"].get<double>() / 2;
  const fs::path cert = dir_ / "edited.json";
  std::ofstream(cert) << c.dump(2);
  const EnvelopeVerification v = RunEnvelopeVerify(CertificateRequest(Slurp(cert), cert.string()));
  EXPECT_EQ(inputs_read_, 1);
  EXPECT_FALSE(v.ran());
  EXPECT_EQ(v.outcome(), EnvelopeVerifyOutcome::kClaimsDoNotHold);
  EXPECT_EQ(v.message().rfind(cert.string() + ": FAILED: the certificate's claims do not hold when recomputed from " +
                                  testing::ShippedConfigPath() + " (",
                              0),
            0u)
      << v.message();
  EXPECT_NE(v.message().find("invariant.e_bound"), std::string::npos) << v.message();
  EXPECT_THROW(v.verifier(), std::logic_error);
  EXPECT_THROW(v.result(), std::logic_error);
  EXPECT_THROW(v.ToJson(), std::logic_error);
}

TEST_F(EnvelopeVerifyRun, AConfigThatDoesNotCertifyRunsNothing) {
  // Four cells a joint enclose G too loosely for an invariant ellipsoid.
  const fs::path config = ::fzlmi::testing::Variant(testing::ShippedConfigPath(), dir_, "cells_per_joint: [0-9]+",
                                                    "cells_per_joint: 4");
  const EnvelopeVerification v = RunEnvelopeVerify(ConfigRequest(config));
  EXPECT_EQ(inputs_read_, 1);
  EXPECT_FALSE(v.ran());
  EXPECT_EQ(v.outcome(), EnvelopeVerifyOutcome::kNotCertified);
  EXPECT_EQ(v.message().rfind(config.string() + ": not certified: nothing to verify (", 0), 0u) << v.message();
  EXPECT_TRUE(v.inputs().certified_here);
}

TEST_F(EnvelopeVerifyRun, ABadKeyIsAnInputErrorBeforeTheHook) {
  const fs::path config =
      ::fzlmi::testing::Variant(testing::ShippedConfigPath(), dir_, "\nverify:\n", "\nverify:\n  runz: 3\n");
  const std::string e = InputErrorOf([&] { RunEnvelopeVerify(ConfigRequest(config)); });
  EXPECT_NE(e.find("runz"), std::string::npos) << e;
  EXPECT_EQ(inputs_read_, 0);
}

TEST_F(EnvelopeVerifyRun, TheHooksInputErrorEndsTheCall) {
  const fs::path cert = testing::Shipped().file;
  EnvelopeVerifyRequest r = CertificateRequest(Slurp(cert), cert.string());
  int progress = 0;
  r.progress = [&](const CampaignProgress&) { ++progress; };
  r.inputs_read = [] { throw InputError("--out: cannot write here"); };
  EXPECT_EQ(InputErrorOf([&] { RunEnvelopeVerify(r); }), "--out: cannot write here");
  EXPECT_EQ(progress, 0);
}

TEST_F(EnvelopeVerifyRun, ACertificateForAnotherConfigIsAnInputError) {
  // Another payload range: another config digest, the same loop.
  const fs::path config = ::fzlmi::testing::Variant(testing::ShippedConfigPath(), dir_, "payload: \\[0\\.0, 0\\.05\\]",
                                                    "payload: [0.0, 0.04]");
  ASSERT_NE(Slurp(config), Slurp(testing::ShippedConfigPath()));
  const fs::path cert = testing::Shipped().file;
  EnvelopeVerifyRequest r = CertificateRequest(Slurp(cert), cert.string());
  r.config_file = config.string();
  const std::string e = InputErrorOf([&] { RunEnvelopeVerify(r); });
  EXPECT_EQ(e.rfind(cert.string() + ": a certificate for another config than " + config.string(), 0), 0u) << e;
}

}  // namespace
}  // namespace fzlmi::certify
