#pragma once
/// @file
/// A rigorous upper bound on sup |h(x)| over a box by branch and bound in ball arithmetic
/// (Arb, core/ball.hpp): h is evaluated over sub-boxes as balls (an enclosure of h over the
/// sub-box, so MaxAbs() bounds |h| there) and at their midpoints (a value attained: the lower
/// bound). The box with the largest upper bound is split along its widest dimension,
/// relative to the root's widths, until upper - lower <= relative_gap upper or the budget of
/// evaluations is spent (then the upper bound is still valid, and `converged` says so).
/// Deterministic: ties are broken by creation order.
///
/// Internal: used by the fits over the operating envelope (design/envelope_fits.hpp).

#include <functional>
#include <string>
#include <vector>

#include "core/ball.hpp"

namespace fzlmi::design::internal {

struct AbsMaxResult {
  double upper = 0.0;          ///< sup |h| <= upper over the whole box, rigorously
  double lower = 0.0;          ///< |h(witness)| >= lower (rounded down)
  std::vector<double> witness; ///< the point of the best lower bound
  int boxes = 0;               ///< evaluations over boxes
  bool converged = false;
};

/// h maps a box (one ball per dimension; a point ball for a point) to a ball holding h over it.
using BallFunction = std::function<fzlmi::internal::Ball(const std::vector<fzlmi::internal::Ball>&)>;

/// `seeds`: points of the box evaluated first (e.g. the worst samples of a fit): a good lower
/// bound from the start prunes more. Throws NumericalError naming the box when h is not
/// finite on a box that cannot be split any further or the budget ends with such a box on
/// top; InputError for an empty box or a seed outside it.
AbsMaxResult SupAbs(const std::vector<double>& lo, const std::vector<double>& hi, const BallFunction& h,
                    double relative_gap, int max_boxes, const std::vector<std::string>& dim_names,
                    const std::vector<std::vector<double>>& seeds = {});

}  // namespace fzlmi::design::internal
