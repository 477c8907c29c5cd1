#pragma once
/// @file
/// Reads the `verify` section of a config for an envelope certificate (docs/config.md), every
/// key optional:
///
///   verify:
///     runs: 1000                      # campaign size (--runs overrides)
///     seed: 1                         # (--seed)
///     t_end: 5.0                      # s; default simulation.t_end (--t-end)
///     dt: 1.0e-4                      # s; default simulation.dt (--dt)
///     tolerance: 1.0e-9               # relative tolerance of every check
///     reference_frequency: [0.1, 10]  # rad/s, sinusoids of a bounded reference (log-uniform)
///     amplitude_fraction: [0.5, 1.0]  # of the largest amplitude a bounded reference may have
///
/// Runs are drawn from the certificate's envelope only: the keys of the scaled-set campaign
/// that set boxes or cases of their own (initial_state, estimation_error, set_point,
/// reference, uncertainty_cases, perturbation, bounds, diagnostic_stride) are InputErrors
/// naming the key and saying why. Unknown keys are InputErrors too.

#include "fzlmi/certify/envelope_verifier.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

EnvelopeVerifySettings ReadEnvelopeVerifySettings(const io::ConfigNode& root);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
