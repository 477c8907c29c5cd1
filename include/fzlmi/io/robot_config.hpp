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
/// or an arm of any joint count from a URDF file (robot/urdf_chain.hpp, robot/serial_arm.hpp):
///   robot:
///     model: urdf
///     file: robots/puma560.urdf  # relative to the config file's directory (required)
///     base_link: base_link       # the fixed link the chain starts at (required)
///     tip_link: link6            # the last link of the chain (required)
///     gravity: 9.81              # m/s^2 along -z of base_link, or [gx, gy, gz] in its frame
///     tau_d: {sign_smoothing: 0} # tau_c = joint damping qd, tau_d = joint friction sign(qd)
/// Which terms act (none, tau_d, tau_c, both) is chosen by the simulation
/// (`simulation.uncertainty`), not here. The reader is io's (robot knows no config:
/// docs/architecture.md), the options it fills are robot's.

#include <memory>

#include "fzlmi/io/config.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/robot/serial_arm.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// The options of the two-link arm from the `robot` node. InputError naming the key on
/// any bad value (unknown model, non-positive mass or length, NaN, ...). With `model: urdf`
/// the URDF is read (so its errors come first), then refused: the callers of this reader
/// (simulate, verify, the envelope certificates) run the two-link arm's closed forms only.
robot::TwoLinkArmOptions ReadTwoLinkArmOptions(const ConfigNode& robot);

/// The options of a URDF arm (`model: urdf`) from the `robot` node: the chain read from
/// `file` (relative to the config's directory) between `base_link` and `tip_link`, with
/// `gravity`. InputError naming the key, or the URDF's file, line and element.
robot::SerialArmOptions ReadSerialArmOptions(const ConfigNode& robot);

/// The fixed-size model (what the simulator runs).
std::shared_ptr<robot::TwoLinkArm> ReadTwoLinkArm(const ConfigNode& robot);

/// The model behind the run-time-sized interface, for code written for any n: the two-link
/// arm, or a robot::SerialArm for `model: urdf`.
std::unique_ptr<robot::Manipulator> ReadManipulator(const ConfigNode& robot);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
