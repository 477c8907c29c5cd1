#pragma once
/// @file
/// A certificate is input, and nothing it says about itself is trusted: CheckEnvelopeCertificate
/// rebuilds the premises from the config (the same enclosures `certify` computes), re-verifies
/// the certificate's ellipsoids (P, alpha, beta) rigorously against them, recomputes every
/// bound, the initial-set containment, invariance and the verdict, and compares each with
/// what the certificate claims. What `fzlmi check` and `fzlmi verify` run first.

#include <string>
#include <vector>

#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct EnvelopeCheckResult {
  /// The certificate is about this config: digest, envelope, controller and condition equal.
  bool matches_config = false;
  /// Every claim holds when recomputed, and the recomputed verdict is the claimed one.
  bool consistent = false;
  /// The recomputed verdict (certified only when the ellipsoids are proved again here).
  Verdict verdict = Verdict::kNotCertified;
  /// Each mismatch or failure, named ("invariant.e_bound: claimed 1.2 < proved 1.5").
  std::vector<std::string> problems;
  /// The certificate rebuilt from the config's premises around the claimed ellipsoids.
  EnvelopeCertificate recomputed;
  /// matches_config && consistent && verdict == certified.
  bool Holds() const { return matches_config && consistent && verdict == Verdict::kCertified; }
};

/// Checks `claimed` against the config's `setup` (read by ReadEnvelopeSetup) whose canonical
/// digest is `config_sha256`. Throws InputError only for a setup that is itself invalid.
EnvelopeCheckResult CheckEnvelopeCertificate(const EnvelopeCertificate& claimed, const EnvelopeSetup& setup,
                                             const std::string& config_sha256);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
