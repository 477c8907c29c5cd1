#pragma once
/// @file
/// Reads a complete simulation scenario (sim::Scenario) from one config file
/// (docs/config.md): the `robot`, `fuzzy`, `controller` and `simulation` sections. The
/// sections other subcommands own (`uncertainty_set`, `certify`, `design`, `verify`) are
/// skipped, and any other unknown key is an error. The reader is io's (sim knows no config:
/// docs/architecture.md).

#include <optional>

#include "fzlmi/io/config.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// Reads the `simulation` section for n joints (it may be absent: all defaults for n = 2).
sim::SimulationConfig ReadSimulationConfig(const std::optional<ConfigNode>& simulation, int n);

/// Reads robot, fuzzy, controller and simulation; skips the other subcommands' sections;
/// rejects unknown keys. InputError (FILE:LINE:COL: key '...': problem) on bad input.
sim::Scenario ReadScenario(const Config& config);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
