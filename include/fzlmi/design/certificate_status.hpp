#pragma once
/// @file
/// The verdict of a scaled-set certificate (design::Certificate), typed: what certify's and
/// design's exit codes, reports and certificate.json are decided from.

#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// A scaled-set condition (sf, ob57, obd) rests on premises the config asserts (eps0, omega0,
/// q0): it never certifies the real loop; only the envelope conditions do
/// (envelope_certificate.hpp, whose verdict is design::Verdict).
enum class CertificateStatus {
  /// The condition holds over the stated set at scale 1.
  kConditionHolds,
  /// It holds over the set scaled by a factor != 1: a diagnostic of no real plant.
  kScaledDiagnostic,
  /// It does not hold, or a check of it failed (the certificate's reasons say which).
  kNotCertified,
};

/// "condition_holds" | "scaled_diagnostic" | "not_certified" (certificate.json's `status`).
const char* ToString(CertificateStatus s);
/// The inverse of ToString; InputError naming `what` (the key) otherwise.
CertificateStatus ParseCertificateStatus(const std::string& text, const std::string& what);

/// True for the statuses whose condition holds on its (possibly scaled) set.
bool ConditionHoldsOnItsSet(CertificateStatus s);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
