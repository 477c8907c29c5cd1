#pragma once
/// @file
/// summary.json of a simulation run: what ran (model variant, projection form, Theta_g
/// reading, integrator, ...) and the figures of RunMetrics (docs/simulation.md lists the keys).

#include <string>

#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

/// The JSON text (pretty-printed, keys in a fixed order, so two identical runs differ only in
/// wall_s). `config_file` is recorded as given.
std::string RunSummaryJson(const Scenario& scenario, const ClosedLoop<2>& loop, const SimulationSummary& summary,
                           const RunMetrics<2>& metrics, const std::string& config_file);

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
