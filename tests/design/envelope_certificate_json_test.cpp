// design::EnvelopeCertificateToJson / FromJson: certificate.json of an envelope certificate
// reads back as the certificate it was written from, and a file is read as input (every key
// checked, named in the error).
#include "fzlmi/design/envelope_certificate_json.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "design/support/small_envelope.hpp"
#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

const EnvelopeCertificate& Certified() {
  static const EnvelopeCertificate c = [] {
    const EnvelopeSetup s = testing_support::SmallSetup();
    EnvelopeCertificate cert = CertifyEnvelope(s.envelope, s.controller, s.options);
    cert.config_sha256 = "00ff";
    return cert;
  }();
  return c;
}

TEST(EnvelopeCertificateJson, RoundTripsExactly) {
  const EnvelopeCertificate& c = Certified();
  ASSERT_EQ(c.verdict, Verdict::kCertified);
  const std::string text = EnvelopeCertificateToJson(c);
  EXPECT_TRUE(IsEnvelopeCertificateJson(text));
  const EnvelopeCertificate back = EnvelopeCertificateFromJson(text, "c.json");
  EXPECT_EQ(back.verdict, c.verdict);
  EXPECT_EQ(back.loop, c.loop);
  EXPECT_EQ(back.config_sha256, "00ff");
  EXPECT_EQ(back.invariant.P, c.invariant.P);  // JSON numbers round-trip doubles
  EXPECT_EQ(back.ultimate.e_bound, c.ultimate.e_bound);
  EXPECT_EQ(back.invariant.u_bound, c.invariant.u_bound);
  EXPECT_EQ(back.premises.size(), c.premises.size());
  EXPECT_EQ(back.cells.size(), c.cells.size());
  EXPECT_EQ(back.envelope.q_max, c.envelope.q_max);
  // Written again, the same document: nothing is lost (compared key by key, so that a
  // difference names its key).
  const nlohmann::json a = nlohmann::json::parse(text), b = nlohmann::json::parse(EnvelopeCertificateToJson(back));
  for (const auto& [key, value] : a.items()) EXPECT_EQ(b.at(key), value) << key;
  EXPECT_EQ(a.size(), b.size());
}

TEST(EnvelopeCertificateJson, AFileIsInput) {
  EXPECT_FALSE(IsEnvelopeCertificateJson("{\"status\": \"condition_holds\"}"));
  EXPECT_FALSE(IsEnvelopeCertificateJson("not json"));
  nlohmann::json j = nlohmann::json::parse(EnvelopeCertificateToJson(Certified()));
  auto error = [](const nlohmann::json& doc) {
    return testing::InputErrorOf([&] { EnvelopeCertificateFromJson(doc.dump(), "c.json"); });
  };
  nlohmann::json no_status = j;
  no_status.erase("status");
  EXPECT_NE(error(no_status).find("status"), std::string::npos) << error(no_status);
  nlohmann::json bad_status = j;
  bad_status["status"] = "proved";
  EXPECT_EQ(error(bad_status),
            "c.json: key 'status': expected certified, not_certified or scaled_diagnostic, got 'proved'");
  nlohmann::json bad_history = j;
  bad_history["alpha_history"] = {{1.0}};
  EXPECT_NE(error(bad_history).find("alpha_history"), std::string::npos) << error(bad_history);
  nlohmann::json bad_p = j;
  bad_p["invariant"]["P"][0][0] = "x";
  EXPECT_NE(error(bad_p).find("P"), std::string::npos) << error(bad_p);
  EXPECT_NE(testing::InputErrorOf([] { EnvelopeCertificateFromJson("{", "c.json"); }).find("c.json"), std::string::npos);
  EXPECT_NE(testing::InputErrorOf([] { EnvelopeCertificateFromJson("[1, 2]", "c.json"); }), "");
}

}  // namespace
}  // namespace fzlmi::design
