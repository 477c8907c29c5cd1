#pragma once
// The shipped certified example (data/two_link_certified.yaml, sf_envelope) and its
// certificate (with its approximation fits), for the envelope campaign's tests. Certifying takes about 10 s, and ctest runs
// every test in a process of its own, so the certificate.json is cached in the temporary
// folder under the config's digest. The cache is only an input: every use checks it against
// the config (design::CheckEnvelopeCertificate, as `fzlmi verify` does) and certifies afresh
// when it no longer holds (another build, another config), so a stale file cannot make a
// test pass.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fzlmi/design/envelope_certificate_json.hpp"
#include "fzlmi/design/envelope_check.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/digest.hpp"

namespace fzlmi::certify::testing {

inline std::string ShippedConfigPath() { return std::string(FZLMI_SOURCE_DIR) + "/data/two_link_certified.yaml"; }

struct ShippedCertificate {
  std::filesystem::path file;               ///< certificate.json (certified without margins)
  design::EnvelopeCertificate recomputed;   ///< CheckEnvelopeCertificate's, what verify uses
};

inline ShippedCertificate LoadShippedCertificate() {
  namespace fs = std::filesystem;
  const io::Config cfg = io::Config::Load(ShippedConfigPath());
  design::EnvelopeSetup setup = design::ReadEnvelopeSetup(cfg.Root(), {});
  setup.options.margin_quantities.clear();  // margins are not claims a run can check
  const std::string sha = io::Sha256Hex(cfg.CanonicalText(design::CertifiedSections()));
  ShippedCertificate out;
  out.file = fs::temp_directory_path() / ("fzlmi_test_shipped_envelope_" + sha.substr(0, 16) + ".json");
  auto holds = [&](const std::string& text) {
    try {
      const design::EnvelopeCertificate claimed = design::EnvelopeCertificateFromJson(text, out.file.string());
      if (!claimed.fits) return false;  // the campaign checks the fits' premises too
      design::EnvelopeCheckResult r = design::CheckEnvelopeCertificate(claimed, setup, sha);
      if (!r.Holds()) return false;
      out.recomputed = std::move(r.recomputed);
      return true;
    } catch (const std::exception&) {
      return false;
    }
  };
  {
    std::ifstream in(out.file, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    if (in && holds(ss.str())) return out;
  }
  design::EnvelopeCertificate cert = design::CertifyEnvelope(setup.envelope, setup.controller, setup.options);
  design::AddApproximationFits(setup, &cert);
  cert.config_sha256 = sha;
  const std::string text = design::EnvelopeCertificateToJson(cert);
  const fs::path tmp = out.file.string() + ".tmp" + std::to_string(::getpid());
  std::ofstream(tmp, std::ios::binary) << text;
  fs::rename(tmp, out.file);  // atomic: parallel tests read a whole file or none
  if (!holds(text)) out.recomputed = cert;  // the test then fails on the certificate itself
  return out;
}

/// Once per test program.
inline const ShippedCertificate& Shipped() {
  static const ShippedCertificate s = LoadShippedCertificate();
  return s;
}

}  // namespace fzlmi::certify::testing
