#pragma once
/// @file
/// report.md and its plots for a certificate: the first lines say what was asked, the
/// verdict, s* and what the user can do next; then the margins, the worst point, the
/// re-checks, the bounds (printed and corrected, named) and every assumption.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fzlmi/design/certification.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct ReportContext {
  std::string command;   ///< the command line as asked
  std::string config;    ///< config file
  std::vector<std::string> notes;        ///< extra facts (model ranges, sources of the bounds)
  std::vector<std::string> plots;        ///< PNG file names written beside report.md
  std::string plots_missing;             ///< why there are no plots, when there are none
};

/// A number as every report prints it: `precision` significant digits, "inf" / "-inf".
std::string ReportNumber(double v, int precision = 6);

/// The Markdown text of report.md.
std::string CertificateReport(const Certificate& c, const ReportContext& ctx);

/// Writes the plots of `c` (the smallest eigenvalue of the condition over the coupling
/// entry and over the points; the search history of s*) with gnuplot, to
/// path_for(name) for each name; returns the names written. Throws NumericalError when
/// gnuplot fails.
std::vector<std::string> WriteCertificatePlots(const Certificate& c,
                                               const std::function<std::filesystem::path(const std::string&)>& path_for);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
