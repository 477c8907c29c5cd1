#pragma once
// The paper's example (data/two_link_paper.yaml) and certificates of it
// (tests/certify/data/README.md says how they were made).
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "fzlmi/certify/certificate_view.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::certify::testing {

inline std::string PaperConfigPath() { return std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml"; }
inline std::string FixturePath(const std::string& name) {
  return std::string(FZLMI_SOURCE_DIR) + "/tests/certify/data/" + name;
}

inline sim::Scenario PaperScenario() { return io::ReadScenario(io::Config::Load(PaperConfigPath())); }

inline std::string FixtureText(const std::string& name) {
  std::ifstream in(FixturePath(name), std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline nlohmann::json FixtureJson(const std::string& name) { return nlohmann::json::parse(FixtureText(name)); }

inline CertificateView Fixture(const std::string& name) { return ReadCertificateJson(FixtureText(name), name); }

/// sf (state feedback), Lyapunov route, paper:9,3,3 at 0.0858: certified.
inline CertificateView SfCertificate() { return Fixture("paper_sf_certificate.json"); }
/// obd (re-derived observer condition), CSDP synthesis, paper:5,2,2 at 0.05: certified.
inline CertificateView ObdCertificate() { return Fixture("paper_obd_certificate.json"); }

}  // namespace fzlmi::certify::testing
