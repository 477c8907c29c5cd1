#pragma once
/// @file
/// Reads the `verify` section of a config (docs/config.md), every key optional:
///
///   verify:
///     runs: 1000                 # campaign size (the --runs flag overrides)
///     seed: 1                    # (--seed)
///     t_end: 20.0                # s; default simulation.t_end
///     dt: 1.0e-4                 # s; default simulation.dt
///     bounds: corrected          # corrected (docs/derivation.md) | printed ((30)/(32), (51)/(52))
///     diagnostic_stride: 250     # samples between diagnostic eigenvalue evaluations
///     initial_state: {lower: [...], upper: [...]}     # box of x(0); default simulation.initial.x +- (0.2 rad, 0.5 rad/s)
///     estimation_error: {lower: [...], upper: [...]}  # box of x(0) - x_hat(0); default the config's +- (0.05 rad, 0.5 rad/s)
///     set_point: {lower: [...], upper: [...]}         # box of the reference offsets; default [-1.5, 1.5] rad
///     reference:
///       sinusoids: 1             # per joint (1: replayable by fzlmi simulate)
///       acceleration_fraction: [0.25, 1.0]   # of q0 used by a tracking reference
///       frequency: [0.3, 3.0]    # rad/s
///       setpoint_probability: 0.3
///     uncertainty_cases: [none, tau_d, tau_c, both]
///     perturbation: {masses: 0.05, lengths: 0.05, coupling_extremes: true}   # relative tolerances
/// Unknown keys and bad values are InputErrors naming the key.

#include "fzlmi/certify/verifier.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// The settings from `verify` (absent: every default), defaults taken from `scenario`.
VerifySettings ReadVerifySettings(const io::Config& config, const sim::Scenario& scenario);

/// The default settings for a scenario (what an absent section gives).
VerifySettings DefaultVerifySettings(const sim::Scenario& scenario);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
