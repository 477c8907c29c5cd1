// design::CertificateReport and ReportNumber: report.md of a scaled-set certificate says what
// the certificate holds (verdict, margins, reasons, P, bounds) and what it is not.
#include "fzlmi/design/certificate_report.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::design {
namespace {

Certificate Certified(double scale) {
  std::ifstream in(std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  const io::Config config = io::Config::Parse(s.str(), "paper.yaml");
  CertifyOverrides ov;
  ov.condition = "sf";
  ov.grid = "paper:2,2,2";
  ov.route = "lyapunov";
  ov.scale = scale;
  return CertifyAsConfigured(ReadCertifySetup(config.Root(), ov));
}

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

TEST(CertificateReport, ReportNumberIsSignificantDigitsAndSpellsInfinity) {
  EXPECT_EQ(ReportNumber(0.123456789), "0.123457");
  EXPECT_EQ(ReportNumber(0.123456789, 3), "0.123");
  EXPECT_EQ(ReportNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(ReportNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

TEST(CertificateReport, SaysTheVerdictTheMarginsAndWhatTheCertificateIsNot) {
  for (double scale : {0.05, 100.0}) {
    const Certificate c = Certified(scale);
    ReportContext ctx;
    ctx.command = "fzlmi certify paper.yaml";
    ctx.config = "paper.yaml";
    ctx.notes = {"a note of the caller"};
    ctx.plots_missing = "--no-plots";
    const std::string r = CertificateReport(c, ctx);
    SCOPED_TRACE(r);
    EXPECT_EQ(r.rfind("# fzlmi certify (scaled-set condition sf): " + std::string(ToString(c.status)) + "\n", 0), 0u);
    EXPECT_TRUE(Has(r, "not a certificate of the real loop"));
    EXPECT_TRUE(Has(r, "Verdict: **" + std::string(ToString(c.status)) + "**"));
    EXPECT_TRUE(Has(r, "Scale margin s* = **" + ReportNumber(c.scale_margin) + "**"));
    EXPECT_TRUE(Has(r, "Command: `fzlmi certify paper.yaml`"));
    EXPECT_TRUE(Has(r, "- a note of the caller"));
    EXPECT_TRUE(Has(r, "No plots: --no-plots."));
    EXPECT_TRUE(Has(r, "\n## Certificate\n\nP =\n\n    ["));
    for (const auto& a : c.assumptions) EXPECT_TRUE(Has(r, "- " + a));
    // Every reason of a failed certificate is listed under its heading; none when it holds.
    EXPECT_EQ(Has(r, "## Why not certified"), !c.reasons.empty());
    for (const auto& why : c.reasons) EXPECT_TRUE(Has(r, "- " + why));
    EXPECT_EQ(Has(r, "What next: run `fzlmi verify`"), ConditionHoldsOnItsSet(c.status));
  }
  // The two scales give the two verdicts (the test covers both branches).
  EXPECT_TRUE(ConditionHoldsOnItsSet(Certified(0.05).status));
  EXPECT_FALSE(ConditionHoldsOnItsSet(Certified(100.0).status));
}

}  // namespace
}  // namespace fzlmi::design
