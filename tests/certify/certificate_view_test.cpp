// verify reads what the design library writes: a certificate made by design::Certify and
// written by design::CertificateToJson reads back with the same numbers; malformed input
// names the key.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fzlmi/certify/certificate_view.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "support/paper_certificate.hpp"

namespace fzlmi::certify {
namespace {

TEST(CertificateView, ReadsWhatTheDesignLibraryWrites) {
  const sim::Scenario sc = testing::PaperScenario();
  design::CertifyOptions o;
  o.condition = design::Condition::kSf;
  o.route = design::Route::kLyapunov;
  o.Q = sc.controller.Q;
  o.Q0 = sc.controller.Q0;
  o.scale = 0.05;
  design::BoundInputs b;
  b.g_m = 0.5;
  b.g_M = 2.5;
  b.f_M = 20;
  b.q0 = 5;
  b.omega0 = 6.5;
  b.gamma1 = 1;
  b.gamma2 = 0.1;
  b.theta_g_elements = 18;
  const design::MarginSolver none = [](const lmi::SdpProblem&) { return design::MarginSolution{}; };
  const design::Certificate c =
      design::Certify(design::MakeSpecGrid(design::ParseGridSpec("paper:5,2,2")), design::Gains{sc.controller.K, sc.controller.L},
                      b, o, none, {}, {});
  ASSERT_EQ(c.status, design::CertificateStatus::kScaledDiagnostic);
  const CertificateView v = ReadCertificateJson(design::CertificateToJson(c), "x.json");
  EXPECT_EQ(v.status, c.status);
  EXPECT_EQ(v.condition, design::Condition::kSf);
  EXPECT_FALSE(v.observer());
  EXPECT_DOUBLE_EQ(v.scale, c.scale);
  EXPECT_TRUE(v.P.isApprox(c.P, 1e-15));
  EXPECT_TRUE(v.K.isApprox(c.K, 1e-15));
  EXPECT_TRUE(v.bounds.available);
  EXPECT_DOUBLE_EQ(v.bounds.e, c.bounds.error);
  EXPECT_DOUBLE_EQ(v.bounds.u, c.bounds.torque);
  EXPECT_DOUBLE_EQ(v.bounds.printed_e, c.bounds.printed_error);
  EXPECT_DOUBLE_EQ(v.bounds.lambda, c.bounds.lambda);
  EXPECT_DOUBLE_EQ(v.bounds.forcing, c.bounds.forcing);
  EXPECT_DOUBLE_EQ(v.bounds.v_theta_max, c.bounds.v_theta_max);
  EXPECT_DOUBLE_EQ(v.bound_inputs.q0, 5.0);
  EXPECT_EQ(v.bound_inputs.theta_g_elements, 18);
  EXPECT_TRUE(v.bound_inputs.elementwise);
}

TEST(CertificateView, PerJointBoundsReadBackAndAreOptional) {
  // The fixtures predate per-joint bounds: every joint has [g_m, g_M].
  const CertificateView old = testing::SfCertificate();
  EXPECT_EQ(old.bound_inputs.g_m_joint.size(), 0);
  nlohmann::json j = testing::FixtureJson("paper_sf_certificate.json");
  j["bound_inputs"]["g_m_joint"] = {0.5, 1.0};
  j["bound_inputs"]["g_M_joint"] = {1.0, 2.5};
  const CertificateView v = ReadCertificateJson(j.dump(), "pj.json");
  EXPECT_EQ(v.bound_inputs.g_m_joint, Eigen::Vector2d(0.5, 1.0));
  EXPECT_EQ(v.bound_inputs.g_M_joint, Eigen::Vector2d(1.0, 2.5));
  struct Bad {
    const char* key;
    nlohmann::json value;
    const char* named;
  };
  for (const Bad& b : {Bad{"g_M_joint", nlohmann::json::array({1.0}), "bound_inputs.g_M_joint"},
                       Bad{"g_M_joint", nlohmann::json::array({1.0, 0.9}), "bound_inputs.g_M_joint"},
                       Bad{"g_m_joint", nlohmann::json::array({0.6, 1.0}), "bound_inputs.g_m_joint"},
                       Bad{"g_m_joint", "low", "bound_inputs.g_m_joint"}}) {
    nlohmann::json k = j;
    k["bound_inputs"][b.key] = b.value;
    try {
      ReadCertificateJson(k.dump(), "pj.json");
      ADD_FAILURE() << b.key << " " << b.value.dump();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("pj.json: key '") + b.named), std::string::npos) << e.what();
    }
  }
  nlohmann::json half = testing::FixtureJson("paper_sf_certificate.json");
  half["bound_inputs"]["g_m_joint"] = {0.5, 1.0};  // g_M_joint missing
  EXPECT_THROW(ReadCertificateJson(half.dump(), "half.json"), InputError);
}

TEST(CertificateView, FixturesReadAndMalformedInputNamesTheKey) {
  const CertificateView obd = testing::ObdCertificate();
  EXPECT_TRUE(obd.observer());
  EXPECT_EQ(obd.P0.rows(), 4);
  EXPECT_GT(obd.bounds.z, 0.0);
  nlohmann::json j = testing::FixtureJson("paper_obd_certificate.json");
  j["bounds"]["z"] = "big";
  try {
    ReadCertificateJson(j.dump(), "c.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("c.json: key 'bounds.z'"), std::string::npos) << e.what();
  }
  j = testing::FixtureJson("paper_obd_certificate.json");
  j["P"] = nlohmann::json::array({nlohmann::json::array({1.0, 2.0}), nlohmann::json::array({1.0})});
  EXPECT_THROW(ReadCertificateJson(j.dump(), "c.json"), InputError);
  EXPECT_THROW(ReadCertificateJson("[1, 2]", "c.json"), InputError);
  EXPECT_THROW(ReadCertificateJson("{", "c.json"), InputError);
  j = testing::FixtureJson("paper_obd_certificate.json");
  j["condition"] = "ob99";
  EXPECT_THROW(ReadCertificateJson(j.dump(), "c.json"), InputError);
}

}  // namespace
}  // namespace fzlmi::certify
