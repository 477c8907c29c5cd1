#pragma once
/// @file
/// Reads the `envelope` section of a config (docs/config.md, `envelope`): the operating
/// envelope every certificate is about. Required: `position`, `velocity`, `reference`,
/// `initial`; `parameters` and `disturbances` default to the robot section's values (no
/// uncertainty, both terms acting). A missing required bound is an error naming the key.

#include "fzlmi/design/envelope.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The envelope from its node, for the arm `robot` (the defaults of `parameters` and
/// `disturbances`). InputError naming the key (FILE:LINE:COL) on any bad value.
OperatingEnvelope ReadOperatingEnvelope(const io::ConfigNode& envelope, const robot::TwoLinkArmOptions& robot);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
