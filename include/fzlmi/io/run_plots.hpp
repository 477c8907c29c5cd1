#pragma once
/// @file
/// The plots of one simulated run, like the paper's Figs. 3-6: positions against the
/// reference, real against estimated velocities, torques, and the adaptive parameters.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "fzlmi/sim/metrics.hpp"

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// Writes positions.png, velocities.png, torques.png and parameters.png of the recorded run
/// with gnuplot (WritePng) at `path_for(name)`; `what` describes the run in every title.
/// Returns the names written.
std::vector<std::string> WriteRunPlots(const sim::TrajectoryRecorder<2>& recorder, const std::string& what,
                                       const std::function<std::filesystem::path(const std::string&)>& path_for);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
