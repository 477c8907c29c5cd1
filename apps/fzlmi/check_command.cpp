// `fzlmi check CERT CONFIG`: is CERT a certificate of CONFIG, and does it hold? Nothing the
// certificate says about itself is trusted: the premises are enclosed again from the config,
// the certificate's ellipsoids are verified again against them, and every bound, margin and
// the verdict are recomputed and compared (design/envelope_check.hpp).
// Exit 0 only when it matches the config and holds; 1 when it does not (each problem named);
// 2 bad input; 3 numerical failure.
#include <fstream>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_certificate_json.hpp"
#include "fzlmi/design/envelope_check.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/digest.hpp"

namespace fzlmi::app {
namespace {

struct CheckFlags {
  std::string certificate, config;
};

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read the file");
  std::ostringstream s;
  s << in.rdbuf();
  if (s.str().size() > (64u << 20)) throw InputError(path + ": larger than 64 MiB: not a certificate");
  return s.str();
}

int RunCheck(const CheckFlags& f) {
  const std::string text = ReadText(f.certificate);
  if (!design::IsEnvelopeCertificateJson(text))
    throw InputError(f.certificate +
                     ": not an envelope certificate (key 'kind' is not fzlmi.envelope_certificate): only envelope "
                     "certificates (ob_envelope, sf_envelope) are claims about the real loop");
  const design::EnvelopeCertificate claimed = design::EnvelopeCertificateFromJson(text, f.certificate);
  const io::Config config = io::Config::Load(f.config);
  const io::ConfigNode root = config.Root();
  design::EnvelopeOverrides ov;
  ov.condition = design::ConditionName(claimed.loop);
  const design::EnvelopeSetup setup = design::ReadEnvelopeSetup(root, ov);
  for (const char* s : {"simulation", "design", "verify", "uncertainty_set"}) root.Skip(s);
  config.RejectUnknownKeys();
  const std::string sha = io::Sha256Hex(config.CanonicalText(design::CertifiedSections()));
  const design::EnvelopeCheckResult r = design::CheckEnvelopeCertificate(claimed, setup, sha);
  if (r.Holds()) {
    std::cout << "check: holds: " << f.certificate << " is a certificate of " << f.config << " ("
              << design::ConditionName(claimed.loop) << ", certified); every premise, ellipsoid, bound and margin recomputed\n";
    return kExitOk;
  }
  std::cout << "check: does not hold: " << f.certificate << " against " << f.config << " (recomputed verdict "
            << design::ToString(r.verdict) << (r.matches_config ? "" : "; the certificate is not about this config")
            << ")\n";
  for (const auto& p : r.problems) std::cout << "  " << p << "\n";
  if (r.verdict != design::Verdict::kCertified)
    for (const auto& p : r.recomputed.reasons) std::cout << "  reason: " << p << "\n";
  return kExitNegative;
}

std::function<int()> SetupCheck(CLI::App& parent) {
  auto flags = std::make_shared<CheckFlags>();
  CLI::App* c = parent.add_subcommand(
      "check", "Check a certificate against its config: recompute every claim, trust nothing it says about itself");
  c->add_option("certificate", flags->certificate, "certificate.json written by fzlmi certify")->required();
  c->add_option("config", flags->config, "The configuration file it claims to certify")->required();
  return [flags] { return RunCheck(*flags); };
}

RegisterCommand reg("check", SetupCheck);

}  // namespace
}  // namespace fzlmi::app
