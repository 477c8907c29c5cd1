// design/envelope_check (CheckEnvelopeCertificate): a certificate is input. On a small
// state-feedback envelope that certifies in well under a second (the ~10 s shipped
// certificate with its fits is the certify tests' fixture, not used here; fits are off):
// a fresh certificate holds; each way it can be about another config (digest, condition,
// scale, envelope, gains) is named and breaks matches_config only; each tampered claim
// (a bound, the verdict, the premises, cells, margins, s* entries) is named and breaks
// `consistent` only; the recomputed certificate is the config's, never the claim's.
#include "fzlmi/design/envelope_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "fzlmi/core/version.hpp"
#include "design/support/small_envelope.hpp"

namespace fzlmi::design {
namespace {

using testing_support::SmallEnvelope;
using testing_support::SmallSetup;

const char* kSha = "0123456789abcdef";

const EnvelopeCertificate& Certified() {
  static const EnvelopeCertificate c = [] {
    const EnvelopeSetup s = SmallSetup();
    EnvelopeCertificate cert = CertifyEnvelope(s.envelope, s.controller, s.options);
    cert.config_sha256 = kSha;
    return cert;
  }();
  return c;
}

bool Has(const EnvelopeCheckResult& r, const std::string& start) {
  return std::any_of(r.problems.begin(), r.problems.end(), [&](const std::string& p) { return p.rfind(start, 0) == 0; });
}

std::string All(const EnvelopeCheckResult& r) {
  std::string s;
  for (const auto& p : r.problems) s += p + "\n";
  return s;
}

TEST(EnvelopeCheck, AFreshCertificateHolds) {
  ASSERT_EQ(Certified().verdict, Verdict::kCertified);
  const EnvelopeCheckResult r = CheckEnvelopeCertificate(Certified(), SmallSetup(), kSha);
  EXPECT_TRUE(r.matches_config) << All(r);
  EXPECT_TRUE(r.consistent) << All(r);
  EXPECT_EQ(r.verdict, Verdict::kCertified);
  EXPECT_TRUE(r.Holds());
  EXPECT_TRUE(r.problems.empty()) << All(r);
  EXPECT_EQ(r.recomputed.config_sha256, kSha);
  EXPECT_EQ(r.recomputed.fzlmi_version, Version());
  EXPECT_EQ(r.recomputed.invariant.P, Certified().invariant.P);  // the claimed ellipsoid, re-verified
  EXPECT_FALSE(r.recomputed.fits.has_value());
}

TEST(EnvelopeCheck, AnotherConfigIsNamedAndBreaksOnlyTheMatch) {
  {
    const EnvelopeCheckResult r = CheckEnvelopeCertificate(Certified(), SmallSetup(), "ffff");
    EXPECT_FALSE(r.matches_config);
    EXPECT_TRUE(r.consistent) << All(r);
    EXPECT_FALSE(r.Holds());
    ASSERT_EQ(r.problems.size(), 1u) << All(r);
    EXPECT_EQ(r.problems[0], "config_sha256: the certificate says '0123456789abcdef', recomputed 'ffff'");
  }
  {
    EnvelopeCertificate c = Certified();
    c.loop = EnvelopeLoop::kObserver;
    c.scale = 2.0;
    const EnvelopeCheckResult r = CheckEnvelopeCertificate(c, SmallSetup(), kSha);
    EXPECT_FALSE(r.matches_config);
    EXPECT_TRUE(Has(r, "condition: the certificate says 'ob_envelope', recomputed 'sf_envelope'")) << All(r);
    EXPECT_TRUE(Has(r, "scale: the certificate says 2, recomputed 1")) << All(r);
  }
  {
    EnvelopeCertificate c = Certified();
    c.envelope.qd_max(1) = 5.0;
    c.envelope.parameters.payload.hi = 0.1;
    c.controller.gains.pd(0, 0) = 9e3;
    c.controller.g_m(1) = 1.7;
    const EnvelopeCheckResult r = CheckEnvelopeCertificate(c, SmallSetup(), kSha);
    EXPECT_FALSE(r.matches_config);
    EXPECT_TRUE(Has(r, "envelope.qd_max[1]: the certificate says 5, recomputed 4")) << All(r);
    EXPECT_TRUE(Has(r, "envelope.parameters.payload.hi: the certificate says 0.1")) << All(r);
    EXPECT_TRUE(Has(r, "controller.K: differs from the config's")) << All(r);
    EXPECT_TRUE(Has(r, "controller.g_m[1]: the certificate says 1.7")) << All(r);
    EXPECT_FALSE(Has(r, "controller.L")) << All(r);
  }
}

TEST(EnvelopeCheck, TamperedClaimsAreNamedAndBreakConsistency) {
  EnvelopeCertificate c = Certified();
  c.invariant.e_bound *= 0.5;            // a better bound than proved
  c.ultimate.verified = false;
  c.invariance_closes = !c.invariance_closes;
  c.a0 *= 1.01;
  const EnvelopeCheckResult r = CheckEnvelopeCertificate(c, SmallSetup(), kSha);
  EXPECT_TRUE(r.matches_config) << All(r);
  EXPECT_FALSE(r.consistent);
  EXPECT_FALSE(r.Holds());
  EXPECT_EQ(r.verdict, Verdict::kCertified);  // the recomputed verdict: the claim's numbers are not used
  EXPECT_TRUE(Has(r, "invariant.e_bound: the certificate says ")) << All(r);
  EXPECT_TRUE(Has(r, "ultimate.verified: the certificate says false, recomputed true")) << All(r);
  EXPECT_TRUE(Has(r, "invariance_closes: the certificate says false, recomputed true")) << All(r);
  EXPECT_TRUE(Has(r, "a0: the certificate says ")) << All(r);
  EXPECT_EQ(r.recomputed.invariant.e_bound, Certified().invariant.e_bound);
  EXPECT_EQ(r.recomputed.a0, Certified().a0);
}

TEST(EnvelopeCheck, TheVerdictPremisesAndCellsAreClaims) {
  EnvelopeCertificate c = Certified();
  c.verdict = Verdict::kNotCertified;
  ASSERT_FALSE(c.premises.empty());
  const std::size_t premises = c.premises.size();
  c.premises.pop_back();
  ASSERT_FALSE(c.cells.empty());
  c.cells[0].G[0][1].hi += 1e-3;
  const EnvelopeCheckResult r = CheckEnvelopeCertificate(c, SmallSetup(), kSha);
  EXPECT_FALSE(r.consistent);
  EXPECT_TRUE(Has(r, "status: the certificate says 'not_certified', recomputed 'certified'")) << All(r);
  EXPECT_TRUE(Has(r, "premises: the certificate lists " + std::to_string(premises - 1) + ", recomputed " +
                         std::to_string(premises)))
      << All(r);
  EXPECT_TRUE(Has(r, "cells[0].G12.hi: the certificate says ")) << All(r);
  // A premise's value off by more than its 1e-9 slack.
  EnvelopeCertificate v = Certified();
  v.premises[0].value = v.premises[0].value * (1 + 1e-6) + 1e-6;
  const EnvelopeCheckResult rv = CheckEnvelopeCertificate(v, SmallSetup(), kSha);
  EXPECT_TRUE(Has(rv, "premises[0].value: the certificate says ")) << All(rv);
}

TEST(EnvelopeCheck, MalformedMarginAndSStarEntriesAreNamed) {
  EnvelopeCertificate c = Certified();
  PhysicalMargin m;
  m.quantity = "payload";
  m.factor = NAN;
  c.margins.push_back(m);
  PhysicalMargin unnamed;
  unnamed.factor = 1.0;
  c.margins.push_back(unnamed);
  UncertaintyScale u;
  u.part = "coupling";
  u.factor = 1.0;
  u.failing = -1.0;
  c.s_star.push_back(u);
  const EnvelopeCheckResult r = CheckEnvelopeCertificate(c, SmallSetup(), kSha);
  EXPECT_FALSE(r.consistent);
  EXPECT_TRUE(r.matches_config);
  EXPECT_TRUE(Has(r, "margins: malformed entry for 'payload'")) << All(r);
  EXPECT_TRUE(Has(r, "margins: malformed entry for ''")) << All(r);
  EXPECT_TRUE(Has(r, "s_star.coupling: malformed entry")) << All(r);
}

}  // namespace
}  // namespace fzlmi::design
