#include "fzlmi/design/certificate_status.hpp"

#include "fzlmi/core/error.hpp"
#include "fzlmi/core/word_list.hpp"

namespace fzlmi::design {

const char* ToString(CertificateStatus s) {
  switch (s) {
    case CertificateStatus::kConditionHolds: return "condition_holds";
    case CertificateStatus::kScaledDiagnostic: return "scaled_diagnostic";
    case CertificateStatus::kNotCertified: return "not_certified";
  }
  return "?";
}

CertificateStatus ParseCertificateStatus(const std::string& text, const std::string& what) {
  for (CertificateStatus s :
       {CertificateStatus::kConditionHolds, CertificateStatus::kScaledDiagnostic, CertificateStatus::kNotCertified})
    if (text == ToString(s)) return s;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"condition_holds", "scaled_diagnostic", "not_certified"}, text));
}

bool ConditionHoldsOnItsSet(CertificateStatus s) {
  return s == CertificateStatus::kConditionHolds || s == CertificateStatus::kScaledDiagnostic;
}

}  // namespace fzlmi::design
