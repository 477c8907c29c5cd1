#pragma once
/// @file
/// report.md and the search-history plot of `fzlmi design` (the library owns its reports).

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fzlmi/design/certificate_report.hpp"
#include "fzlmi/design/design_run.hpp"

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Writes search_history.png (the objective per evaluation by phase, and the best so far)
/// and the chosen gains' certificate plots (WriteCertificatePlots) with gnuplot; returns
/// the file names written, for ctx.plots.
std::vector<std::string> WriteDesignPlots(const DesignRun& run,
                                          const std::function<std::filesystem::path(const std::string&)>& path_for);

/// The Markdown of report.md: the verdict, start and chosen gains, what to run next (naming
/// `out_folder`), the search phases, then the chosen gains' certificate report one heading
/// level down. `total_seconds` is the whole command's time.
std::string DesignReport(const DesignRun& run, const ReportContext& ctx, const std::string& out_folder,
                         double total_seconds);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
