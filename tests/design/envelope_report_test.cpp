// design::EnvelopeCertificateReport and EnvelopeBriefReport: report.md and the one-line summary
// of an envelope certificate say its verdict, bounds and argument, and what the caller adds.
#include "fzlmi/design/envelope_report.hpp"

#include <gtest/gtest.h>

#include "design/support/small_envelope.hpp"
#include "fzlmi/design/certificate_report.hpp"

namespace fzlmi::design {
namespace {

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

TEST(EnvelopeReport, VerdictBoundsAndTheCallersContext) {
  const EnvelopeSetup s = testing_support::SmallSetup();
  const EnvelopeCertificate c = CertifyEnvelope(s.envelope, s.controller, s.options);
  ASSERT_EQ(c.verdict, Verdict::kCertified);
  EnvelopeReportContext ctx;
  ctx.command = "fzlmi certify small.yaml";
  ctx.config = "small.yaml";
  ctx.notes = {"a note of the caller"};
  const std::string r = EnvelopeCertificateReport(c, ctx);
  SCOPED_TRACE(r);
  EXPECT_EQ(r.rfind("# Envelope certificate\n", 0), 0u);
  EXPECT_TRUE(Has(r, "state-feedback controller (9) of `small.yaml`"));
  EXPECT_TRUE(Has(r, "(`fzlmi certify small.yaml`)"));
  EXPECT_TRUE(Has(r, "Verdict: **certified**"));
  EXPECT_TRUE(Has(r, "## Premises (computed over the envelope)"));
  EXPECT_TRUE(Has(r, "- a note of the caller"));
  EXPECT_FALSE(Has(r, "Why not:"));
  // Four significant digits of each bound.
  const std::string brief = EnvelopeBriefReport(c);
  EXPECT_EQ(brief, "certified (sf_envelope): ultimately |e| <= " + ReportNumber(c.ultimate.e_bound, 4) + ", |u| <= " +
                       ReportNumber(c.ultimate.u_bound, 4) + "; for all t |e| <= " +
                       ReportNumber(c.invariant.e_bound, 4) + ", |u| <= " + ReportNumber(c.invariant.u_bound, 4) +
                       "; invariance ratio " + ReportNumber(c.invariance_ratio, 4));
}

TEST(EnvelopeReport, AFailedCertificateListsWhyNot) {
  // The report is a function of the certificate: a failed one, made from a certified one.
  const EnvelopeSetup s = testing_support::SmallSetup();
  EnvelopeCertificate c = CertifyEnvelope(s.envelope, s.controller, s.options);
  c.verdict = Verdict::kNotCertified;
  c.reasons = {"the invariant ellipsoid leaves the envelope (a reason of the test)"};
  const std::string r = EnvelopeCertificateReport(c, EnvelopeReportContext{});
  EXPECT_TRUE(Has(r, "Verdict: **" + std::string(ToString(c.verdict)) + "**.\n"));
  EXPECT_TRUE(Has(r, "Why not:\n\n- " + c.reasons.front() + "\n"));
  EXPECT_EQ(EnvelopeBriefReport(c).rfind(std::string(ToString(c.verdict)) + " (sf_envelope)", 0), 0u);
}

}  // namespace
}  // namespace fzlmi::design
