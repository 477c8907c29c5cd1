#pragma once
/// @file
/// report.md of an envelope certificate: what was asked, the verdict and every failing
/// item first, then the premises with their values and where they bind, the argument (the
/// two ellipsoids), invariance against the room the envelope leaves, the bounds, the
/// physical margins and the notes. In design, beside the type it reports (as
/// certificate_report.hpp), so io stays below design (docs/architecture.md).

#include <string>
#include <vector>

#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct EnvelopeReportContext {
  std::string command;  ///< the command line
  std::string config;   ///< the config file
  std::vector<std::string> notes;
  double seconds = 0.0;  ///< wall time of the certification (not deterministic)
};

std::string EnvelopeCertificateReport(const design::EnvelopeCertificate& c, const EnvelopeReportContext& ctx);

/// One line for the terminal: "certified (ob_envelope): |e| <= ..., |u| <= ...".
std::string EnvelopeBriefReport(const design::EnvelopeCertificate& c);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
