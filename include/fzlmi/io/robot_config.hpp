#pragma once
/// @file
/// Reads the `robot` section of a config (docs/config.md):
///   robot:
///     model: two_link            # the section-5 arm (the only model so far)
///     variant: lagrangian        # lagrangian (default) | paper
///     masses: [1.0, 1.0]         # m1, m2 in kg (required)
///     lengths: [1.0, 1.0]        # l1, l2 in m (required)
///     gravity: 9.81              # m/s^2 (default 9.81)
///     tau_c: {viscous: [1, 1.2], amplitude: [10, 5], frequency: [3, 2]}   # defaults of section 5
///     tau_d: {coulomb: [2, 1], sign_smoothing: 0}                          # defaults of section 5
/// Which terms act (none, tau_d, tau_c, both) is chosen by the simulation
/// (`simulation.uncertainty`), not here. The reader is io's (robot knows no config:
/// docs/architecture.md), the options it fills are robot's.

#include <memory>

#include "fzlmi/io/config.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// The options of the two-link arm from the `robot` node. InputError naming the key on
/// any bad value (unknown model, non-positive mass or length, NaN, ...).
robot::TwoLinkArmOptions ReadTwoLinkArmOptions(const ConfigNode& robot);

/// The fixed-size model (what the simulator runs).
std::shared_ptr<robot::TwoLinkArm> ReadTwoLinkArm(const ConfigNode& robot);

/// The same model behind the run-time-sized interface, for code written for any n.
std::unique_ptr<robot::Manipulator> ReadManipulator(const ConfigNode& robot);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
