// `fzlmi certify` on the shipped certified example and `fzlmi check` of what it wrote: the
// certificate holds; every field edited by hand is caught (exit 1, the field named); a
// certificate of another config is refused; malformed input exits 2; a --scale run is a
// diagnostic, never certified.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>

#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

fs::path Certified() { return fs::path(FZLMI_SOURCE_DIR) / "data" / "two_link_certified.yaml"; }

struct Edit {
  const char* name;
  const char* field;  // what check must name
  std::function<void(json&)> edit;
  int status = 1;  // 1: does not hold; 2: no longer a well-formed certificate
  // Keep the approximation fits in the edited certificate (check recomputes them when they
  // are stated, about 3 s each): only for the edits of the fits themselves.
  bool keep_fits = false;
};

class CheckCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(Scratch("check", "suite"));
    const CliResult r = RunCli({"certify", Certified().string(), "--out", (*dir_ / "cert").string()});
    ASSERT_EQ(r.status, 0) << r.out << r.err;
    cert_ = new json(json::parse(Slurp(*dir_ / "cert" / "certificate.json")));
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete cert_;
  }
  static CliResult CheckEdited(const std::function<void(json&)>& edit, const fs::path& config = Certified(),
                               bool keep_fits = false) {
    json j = *cert_;
    if (!keep_fits) j.erase("approximation_fits");  // informational: absent means not computed
    edit(j);
    const fs::path p = *dir_ / "edited.json";
    std::ofstream(p) << j.dump(2);
    return RunCli({"check", p.string(), config.string()});
  }
  void EveryEditedFieldIsCaught();
  void AnotherConfigIsNotThisCertificate();
  void MalformedInputExitsTwo();
  static fs::path* dir_;
  static json* cert_;
};
fs::path* CheckCli::dir_ = nullptr;
json* CheckCli::cert_ = nullptr;

// One test holds the whole sequence: each ctest test is its own process, and the
// certification it rests on takes about 12 s.
TEST_F(CheckCli, HoldsAndCatchesEveryEdit) {
  EXPECT_EQ((*cert_)["status"], "certified");
  EXPECT_EQ((*cert_)["kind"], "fzlmi.envelope_certificate");
  EXPECT_EQ((*cert_)["config_sha256"].get<std::string>().size(), 64u);
  const CliResult r = RunCli({"check", (*dir_ / "cert" / "certificate.json").string(), Certified().string()});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("holds"), std::string::npos);
  // The report says what was asked and the verdict first.
  const std::string report = Slurp(*dir_ / "cert" / "report.md");
  EXPECT_NE(report.find("Verdict: **certified**"), std::string::npos);
  EXPECT_NE(report.find("sup |F + d|"), std::string::npos);
  EXPECT_NE(report.find("Approximation errors over the envelope"), std::string::npos);
  ASSERT_TRUE(cert_->contains("approximation_fits"));
  EXPECT_FALSE((*cert_)["approximation_fits"]["f"]["contains_minimax"].get<bool>());  // f_M = 2 over this envelope
  EveryEditedFieldIsCaught();
  AnotherConfigIsNotThisCertificate();
  MalformedInputExitsTwo();
}



void CheckCli::EveryEditedFieldIsCaught() {
  const std::vector<Edit> edits = {
      {"status", "status", [](json& j) { j["status"] = "not_certified"; }},
      {"digest", "config_sha256", [](json& j) { j["config_sha256"] = std::string(64, '0'); }},
      {"condition", "'P'", [](json& j) { j["condition"] = "ob_envelope"; }, 2},  // P no longer fits: malformed
      {"scale", "scale", [](json& j) { j["scale"] = 0.5; }},
      {"envelope", "envelope.q_max", [](json& j) { j["envelope"]["q_max"][0] = 0.6; }},
      {"payload", "envelope.parameters.payload", [](json& j) { j["envelope"]["parameters"]["payload"][1] = 0.0; }},
      {"gains", "controller.K", [](json& j) { j["controller"]["K"][0][0] = 9000.0; }},
      {"f_M", "controller.f_M", [](json& j) { j["controller"]["f_M"] = 1.0; }},
      {"premise", "premises[3].value", [](json& j) { j["premises"][3]["value"] = 10.0; }},
      {"cell", "cells[5].G12", [](json& j) { j["cells"][5]["G12"][0] = j["cells"][5]["G12"][0].get<double>() * 1.001; }},
      {"a0", "a0", [](json& j) { j["a0"] = j["a0"].get<double>() * 0.5; }},
      {"P", "invariant", [](json& j) { j["invariant"]["P"][1][1] = j["invariant"]["P"][1][1].get<double>() * 1.1; }},
      {"alpha", "invariant", [](json& j) { j["invariant"]["alpha"] = j["invariant"]["alpha"].get<double>() * 3; }},
      {"beta", "ultimate", [](json& j) { j["ultimate"]["beta_a"] = 0.0; }},
      {"e_bound", "ultimate.e_bound", [](json& j) { j["ultimate"]["e_bound"] = j["ultimate"]["e_bound"].get<double>() * 0.9; }},
      {"u_bound", "invariant.u_bound", [](json& j) { j["invariant"]["u_bound"] = 1.0; }},
      {"reach", "invariant.e_q_reach[1]", [](json& j) { j["invariant"]["e_q_reach"][1] = 0.001; }},
      {"ratio", "invariance_ratio", [](json& j) { j["invariance_ratio"] = 0.01; }},
      {"contained", "initial_set_contained", [](json& j) { j["initial_set_contained"] = false; }},
      {"room", "room", [](json& j) { j["room"][0] = 1.0; }},
      {"margin", "margins.reference", [](json& j) {
         for (auto& m : j["margins"])
           if (m["quantity"] == "reference") m["factor"] = 3.0;
       }},
      {"s_star", "s_star.coupling", [](json& j) {
         for (auto& u : j["s_star"])
           if (u["part"] == "coupling") u["factor"] = u["failing"].get<double>() * 1.5;
       }},
      {"s_star part", "s_star[]", [](json& j) { j["s_star"][0]["part"] = "both"; }, 2},
      {"fit bound", "approximation_fits.f.eps[1].upper",
       [](json& j) { j["approximation_fits"]["f"]["eps"][1]["upper"] = 1.0; }, 1, true},
      {"fit theta outside the set", "approximation_fits.g.theta",
       [](json& j) { j["approximation_fits"]["g"]["theta"][0][4] = 2.0; }, 1, true},
      {"fit theta", "approximation_fits.g.eps_samples[0]",
       [](json& j) {
         // Inside [g_m,1, g_M,1] = [0.855, 0.945], on the rule centred at q = 0 (active everywhere).
         auto& t = j["approximation_fits"]["g"]["theta"][0][4];
         t = t.get<double>() > 0.9 ? 0.86 : 0.94;
       }, 1, true},
      {"fit contains", "approximation_fits.f.contains_minimax",
       [](json& j) { j["approximation_fits"]["f"]["contains_minimax"] = true; }, 1, true},
      {"fit term", "approximation_fits.f", [](json& j) { j["approximation_fits"]["f"]["term"] = "g"; }, 2, true},
  };
  for (const auto& e : edits) {
    const CliResult r = CheckEdited(e.edit, Certified(), e.keep_fits);
    EXPECT_EQ(r.status, e.status) << e.name << ": " << r.out << r.err;
    EXPECT_NE((r.out + r.err).find(e.field), std::string::npos) << e.name << ": " << r.out << r.err;
  }
}

void CheckCli::AnotherConfigIsNotThisCertificate() {
  const fs::path d = Scratch("check", "other");
  const fs::path other = Variant(Certified(), d, "f_M: 2.0", "f_M: 2.5");
  const CliResult r = CheckEdited([](json&) {}, other);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("not about this config"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("config_sha256"), std::string::npos) << r.out;
  // A comment or a respelled number is the same config.
  const fs::path same = Variant(Certified(), d, "f_M: 2.0", "f_M: 2   # respelled");
  EXPECT_EQ(CheckEdited([](json&) {}, same).status, 0);
  fs::remove_all(d);
}

void CheckCli::MalformedInputExitsTwo() {
  const fs::path d = Scratch("check", "bad");
  std::ofstream(d / "junk.json") << "{not json";
  CliResult r = RunCli({"check", (d / "junk.json").string(), Certified().string()});
  EXPECT_EQ(r.status, 2);
  const fs::path old = fs::path(FZLMI_SOURCE_DIR) / "tests" / "certify" / "data" / "paper_obd_certificate.json";
  r = RunCli({"check", old.string(), Certified().string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("not an envelope certificate"), std::string::npos) << r.err;
  json j = *cert_;
  j["invariant"].erase("P");
  std::ofstream(d / "nop.json") << j.dump();
  r = RunCli({"check", (d / "nop.json").string(), Certified().string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'P'"), std::string::npos) << r.err;
  fs::remove_all(d);
}

TEST(CertifyEnvelopeCli, ScaledRunIsNeverCertified) {
  const fs::path d = Scratch("check", "scaled");
  const CliResult r = RunCli({"certify", Certified().string(), "--scale", "0.5", "--no-margins", "--out", (d / "o").string()});
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  const json j = json::parse(Slurp(d / "o" / "certificate.json"));
  EXPECT_EQ(j["status"], "scaled_diagnostic");
  fs::remove_all(d);
}

TEST(CertifyEnvelopeCli, BadEnvelopeWritesNothing) {
  const fs::path d = Scratch("check", "badenv");
  const fs::path bad = Variant(Certified(), d, "velocity: \\[4.0, 4.0\\]", "velocity: [4.0, -1.0]");
  const CliResult r = RunCli({"certify", bad.string(), "--out", (d / "o").string()});
  EXPECT_EQ(r.status, 2) << r.out << r.err;
  EXPECT_NE(r.err.find("envelope.velocity"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(d / "o"));
  fs::remove_all(d);
}

// An enclosure that cannot be completed (issue 12 item 9): a link mass of 1e-30 kg is valid
// input, but then det M(q) can be 0 over a cell, so the inverse diverges in ball arithmetic:
// exit 3, one line naming the sub-box, nothing written; never a silent "certified".
TEST(CertifyEnvelopeCli, AnEnclosureThatCannotBeCompletedExitsThreeNamingTheSubBox) {
  const fs::path d = Scratch("check", "singular");
  fs::path bad = Variant(Certified(), d, "masses: \\{lower: \\[0.98, 0.98\\], upper: \\[1.02, 1.02\\]\\}",
                         "masses: {lower: [1e-30, 0.98], upper: [1e-30, 1.02]}");
  bad = Variant(bad, d, "payload: \\[0.0, 0.05\\]", "payload: [0.0, 0.0]");
  bad = Variant(bad, d, "\n    masses: \\[1.0, 1.0\\]", "\n    masses: [1e-30, 1.0]");
  const CliResult r = RunCli({"certify", bad.string(), "--no-margins", "--out", (d / "o").string()});
  EXPECT_EQ(r.status, 3) << r.out << r.err;
  EXPECT_NE(r.err.find("determinant of M over q1 in ["), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(d / "o"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace fzlmi::testing
