#pragma once
/// @file
/// The strategies behind robot/two_link_enclosure.hpp, exposed to tests and benches so that
/// each choice is measured against its alternative (docs/performance.md) and the guard is
/// tested on its own.

#include <string>
#include <vector>

#include "core/ball.hpp"
#include "fzlmi/robot/two_link_enclosure.hpp"

namespace fzlmi::robot::internal {

/// How a cell's G covers the parameter box.
enum class CellParameterRule {
  /// One ball evaluation over (cell x whole parameter box).
  kWholeBox,
  /// Two ball evaluations over the cell, at the parameter box's lower corner (m1, m2, payload,
  /// l1, l2 all at their lower ends) and at its upper corner, hulled. Valid because at every
  /// fixed q each G_ij lies between its values at the two corners: with D = m1 + m2' s^2
  /// (s = sin(q1 - q2), m2' = m2 + payload),
  ///   G11 = 1 / (l1^2 D) and 1 / (l1 l2 D) are non-increasing in every parameter,
  ///   G12 = -cos(q1 - q2) / (l1 l2 D) is a fixed number times the latter, and
  ///   G22 = (m1 + m2') / (m2' l2^2 D) is non-increasing in l2 and in m1 and m2':
  ///   d/dm1 of (m1 + m2') / D has the sign of D - (m1 + m2') = -m2' (1 - s^2) <= 0, and
  ///   d/dm2' of (m1 + m2') / (m2' D) has the sign of -(m1^2 + 2 m1 m2' s^2 + m2'^2 s^2) <= 0.
  /// (docs/derivation.md, "Rigorous enclosures of the two-link arm".)
  kMonotoneCorners,
};

struct CellMethod {
  int sub_cells = 2;  ///< each cell bisected into sub_cells^2 sub-cells, their enclosures hulled
  CellParameterRule rule = CellParameterRule::kMonotoneCorners;
};

std::vector<InputMatrixCell> CellEnclosuresWith(const TwoLinkParameterBox& params, const Interval q_box[2],
                                                const EnclosureOptions& options, const CellMethod& method);

/// Which dimension a box of the branch and bound is split along.
enum class SplitRule {
  /// Every candidate dimension is tried: both halves are evaluated and the dimension whose
  /// worse half has the smallest bound wins (its halves are kept; the others count as
  /// evaluated boxes too).
  kBestBound,
  /// The dimension widest relative to its width in the initial box.
  kWidestRelative,
  /// The dimension with the largest share of the bound's excess: every `rescore_every`
  /// splits, each dimension is collapsed to its midpoint in turn and the bound's decrease
  /// measured (one evaluation per dimension); in between, the shares are inherited and the
  /// split dimension's halved.
  kScored,
};

/// Which parameter intervals the branch and bound may bisect (the others stay whole).
enum class ParameterSplits {
  kNone,
  kInertial,  ///< m1, m2 + payload, l1, l2 (they appear several times in F + d)
  kAll,       ///< also the viscous, amplitude, frequency and coulomb coefficients
};

struct DriftSearch {
  SplitRule split = SplitRule::kScored;
  int rescore_every = 4;
  ParameterSplits parameter_splits = ParameterSplits::kInertial;
  /// Lower bounds: the popped box's midpoint is improved by coordinate ascent over the ends
  /// of its intervals (state and parameters, evaluated in double; the point found is then
  /// evaluated in balls and rounded down); false: the midpoint (state and parameters).
  bool parameter_ascent = true;
  /// The monotonicity test on every box popped for the first time (one evaluation with
  /// partial derivatives, core/ball_gradient.hpp): dimensions along which |F + d| is monotone
  /// over the box collapse to the face that holds the supremum.
  bool monotonicity = true;
  /// Boxes fewer bisections from the root than this skip the test and its mean value form:
  /// over wide boxes the partials' balls are too wide to conclude anything, and the
  /// evaluation with partials costs several plain ones. 20 (about 2.5 bisections of each of
  /// the 8 dimensions that split) is the best of 0, 4, ..., 40 on the section-5 envelope
  /// (docs/performance.md); 0 tests every box.
  int gradient_depth = 20;
  /// Every box's bound also by the form centred in the angles (one more evaluation, and one
  /// with the two angles' partials), the smaller kept.
  bool centered_q = false;
};

DriftBound EncloseDriftNormWith(const TwoLinkParameterBox& params, const StateBox& box, const EnclosureOptions& options,
                                const DriftSearch& search);

/// Throws NumericalError naming `where` when the determinant ball is not finite or holds 0.
void CheckDeterminant(const fzlmi::internal::Ball& det, const std::string& where);

}  // namespace fzlmi::robot::internal
