// The typed verdict of a scaled-set certificate and the one rule that decides it
// (design::DecideCertificateStatus, what certify and design both apply).
#include "fzlmi/design/certificate_status.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/certification.hpp"

namespace fzlmi::design {
namespace {

TEST(CertificateStatus, ToStringAndParseAreInverse) {
  for (CertificateStatus s :
       {CertificateStatus::kConditionHolds, CertificateStatus::kScaledDiagnostic, CertificateStatus::kNotCertified})
    EXPECT_EQ(ParseCertificateStatus(ToString(s), "status"), s);
  EXPECT_STREQ(ToString(CertificateStatus::kConditionHolds), "condition_holds");
  EXPECT_STREQ(ToString(CertificateStatus::kScaledDiagnostic), "scaled_diagnostic");
  EXPECT_STREQ(ToString(CertificateStatus::kNotCertified), "not_certified");
  EXPECT_TRUE(ConditionHoldsOnItsSet(CertificateStatus::kConditionHolds));
  EXPECT_TRUE(ConditionHoldsOnItsSet(CertificateStatus::kScaledDiagnostic));
  EXPECT_FALSE(ConditionHoldsOnItsSet(CertificateStatus::kNotCertified));
}

TEST(CertificateStatus, ParseRejectsOtherWordsNamingTheKey) {
  // "certified" is what an envelope certificate says; a scaled-set one never does.
  for (const char* text : {"certified", "", "Condition_Holds", "condition_holds "}) {
    try {
      ParseCertificateStatus(text, "certificate: key 'status'");
      ADD_FAILURE() << "took '" << text << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()),
                "certificate: key 'status': expected condition_holds, scaled_diagnostic or not_certified, got '" +
                    std::string(text) + "'");
    }
  }
}

TEST(UncertaintyModeText, ToStringAndParse) {
  EXPECT_EQ(ParseUncertaintyMode("grid", "--mode"), UncertaintyMode::kGrid);
  EXPECT_EQ(ParseUncertaintyMode("vertex", "--mode"), UncertaintyMode::kVertex);
  EXPECT_STREQ(ToString(UncertaintyMode::kRandom), "random");
  // A random set is a re-check, never the mode a certificate is made in.
  EXPECT_THROW(ParseUncertaintyMode("random", "--mode"), InputError);
}

// A certificate whose every check passed at `scale`.
Certificate Passing(double scale) {
  Certificate c;
  c.scale = scale;
  c.margin = 0.5;
  c.scale_margin = scale * 1.5;
  c.verification.passed = true;
  c.rechecks.push_back({"finer grid", 10, 0.1, {}, true});
  return c;
}

CertifyOptions Options(Route route, double scale) {
  CertifyOptions o;
  o.route = route;
  o.scale = scale;
  return o;
}

TEST(DecideCertificateStatus, HoldsAtScaleOneAndIsADiagnosticElsewhere) {
  for (Route route : {Route::kSynthesis, Route::kLyapunov}) {
    Certificate c = Passing(1.0);
    DecideCertificateStatus(Options(route, 1.0), &c);
    EXPECT_EQ(c.status, CertificateStatus::kConditionHolds);
    EXPECT_TRUE(c.reasons.empty());
    Certificate d = Passing(0.25);
    DecideCertificateStatus(Options(route, 0.25), &d);
    EXPECT_EQ(d.status, CertificateStatus::kScaledDiagnostic);
  }
}

TEST(DecideCertificateStatus, EveryFailedCheckIsAReason) {
  const CertifyOptions o = Options(Route::kSynthesis, 1.0);
  struct Case {
    const char* what;
    void (*spoil)(Certificate*);
    const char* reason;
  };
  const Case cases[] = {
      {"t* at the tolerance", [](Certificate* c) { c->margin = 1e-7; }, "the LMI margin t* = "},
      {"t* not a number", [](Certificate* c) { c->margin = std::nan(""); }, "the LMI margin t* = "},
      {"verification", [](Certificate* c) { c->verification.passed = false; }, "verification failed"},
      {"re-check", [](Certificate* c) { c->rechecks[0].passed = false; }, "re-check on finer grid failed"},
      // On the synthesis route too: design applied this rule and certify did not (issue 15).
      {"s* below the factor", [](Certificate* c) { c->scale_margin = 0.999; }, "the scale margin s* = "},
      {"a reason given before", [](Certificate* c) { c->reasons.push_back("assumption 2 violated"); },
       "assumption 2 violated"},
  };
  for (const Case& k : cases) {
    Certificate c = Passing(1.0);
    k.spoil(&c);
    DecideCertificateStatus(o, &c);
    EXPECT_EQ(c.status, CertificateStatus::kNotCertified) << k.what;
    ASSERT_EQ(c.reasons.size(), 1u) << k.what;
    EXPECT_EQ(c.reasons[0].rfind(k.reason, 0), 0u) << k.what << ": " << c.reasons[0];
  }
}

TEST(DecideCertificateStatus, TheLyapunovRouteHasNoSynthesisMargin) {
  // t* there is min eigenvalue / max(|P|, |P0|), a report; the eigenvalue checks decide.
  Certificate c = Passing(1.0);
  c.margin = -1.0;
  DecideCertificateStatus(Options(Route::kLyapunov, 1.0), &c);
  EXPECT_EQ(c.status, CertificateStatus::kConditionHolds);
}

TEST(DecideCertificateStatus, SStarWithinItsToleranceOfTheFactorHolds) {
  Certificate c = Passing(1.0);
  c.scale_margin = 1.0 - 1e-10;
  DecideCertificateStatus(Options(Route::kSynthesis, 1.0), &c);
  EXPECT_EQ(c.status, CertificateStatus::kConditionHolds);
}

}  // namespace
}  // namespace fzlmi::design
