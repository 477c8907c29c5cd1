#pragma once
/// @file
/// Reads the `fuzzy` section (docs/config.md). Every key is optional; the defaults are those
/// of DefaultRuleBases() (Fig. 2 of the paper is not printed):
///   fuzzy:
///     normalized: true                 # weighted-centre defuzzifier (4); false = prod mu as printed
///     sets:
///       position: {centers: [-2, 0, 2], widths: [1, 1, 1]}   # every q_i (rad)
///       velocity: {centers: [-6, 0, 6], widths: [3, 3, 3]}   # every qd_i (rad/s)
///       q2: {centers: [...], widths: [...]}                  # optional override of one variable
///     f_inputs: [[q1, q2, qd2], [q1, q2, qd1]]               # (60), (61)
///     g_inputs: [[q1, q2], [q1, q2]]                         # (58), (59)
/// The reader is io's (fuzzy knows no config: docs/architecture.md), the options are fuzzy's.

#include <optional>

#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::io {

/// `fuzzy` may be absent (all defaults). InputError naming the key on any bad value.
fuzzy::FuzzyRuleBases::Options ReadFuzzyRuleBases(const std::optional<ConfigNode>& fuzzy, int n);

/// "q1".."qn" for v < n, "qd1".."qdn" for v >= n: the names `f_inputs` and `g_inputs` list.
std::string VariableName(int v, int n);

}  // namespace fzlmi::io

FZLMI_PUBLIC_END
