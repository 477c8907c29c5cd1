#pragma once
/// @file
/// Reads the `controller` section of a config (docs/config.md) into control's
/// ControllerConfig. The reader is io's (control knows no config: docs/architecture.md).

#include "fzlmi/control/controller_config.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// Reads the `controller` section for n joints. K, L, Q, Q0, gamma1, gamma2, f_M, g_m, g_M
/// are required; `projection` (standard | printed) and `theta_g_bound`
/// (elementwise | frobenius) default to standard and elementwise. Q and Q0 may be a number
/// (times the identity) or a 2n x 2n matrix. g_m and g_M may each be a number (every joint)
/// or a list of n numbers (per joint; refused with theta_g_bound: frobenius); every joint
/// needs 0 < g_m,i <= g_M,i (equal: a fixed estimate; frobenius needs g_m < g_M).
control::ControllerConfig ReadControllerConfig(const ConfigNode& controller, int n);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
