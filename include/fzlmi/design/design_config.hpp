#pragma once
/// @file
/// The `design` section of a configuration (docs/config.md), read strictly:
///
///   design:
///     objective: scale_margin        # scale_margin | margin | bound
///     search:                        # box of each gain, one [min, max] row per joint
///       kp: [[1, 400], [1, 400]]
///       kd: [[0.5, 80], [0.5, 80]]
///       l1: [[1, 1000], [1, 1000]]   # observer gains: ignored for sf
///       l2: [[1, 1.0e6], [1, 1.0e6]]
///     budget: 60                     # inner evaluations of the NLopt phases
///     seed: 1
///     global: {algorithm: GN_DIRECT_L, fraction: 0.4}
///     local: {algorithm: LN_BOBYQA, x_tolerance: 1.0e-4}
///     inner_tolerance: 1.0e-3        # of s* during the search (the final certificate uses certify's)
///     refine: {enabled: true, rounds: 2, max_points: 48, max_iterations: 60,
///              barrier_weights: [0.1, 0.01, 0.001]}

#include "fzlmi/design/design_search.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Reads the section for n joints into `o` (o.search.condition, scale and scale_margin
/// are the caller's; inner_tolerance replaces o.search.scale_margin.tolerance).
/// InputError naming the key on any problem (an inverted box names its gain and joint).
void ReadDesignSection(const io::ConfigNode& node, int n, DesignOptions* o);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
