#pragma once
/// @file
/// Rigorous enclosures of the two-link arm's terms of (2) over boxes of states and
/// parameters: the entries of G = M^-1(q) and the drift F + d = -M^-1 (c + g + tau_c + tau_d),
/// valid at every point of the box (not a maximum over samples). Evaluated in Arb's ball
/// arithmetic (outward rounding, rigorous sin/cos/exp/tanh: docs/architecture.md) over
/// sub-boxes, with subdivision until the requested gap or budget is reached.
///
/// These are the premises a certificate about the real closed loop rests on
/// (docs/derivation.md, "The envelope certificate").

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

/// A closed interval [lo, hi] of doubles (lo <= hi; lo == hi is a point).
struct Interval {
  double lo = 0.0;
  double hi = 0.0;
  double Width() const { return hi - lo; }
  double Mid() const { return 0.5 * (lo + hi); }
  double MaxAbs() const;  ///< max(|lo|, |hi|)
  bool Contains(double x) const { return lo <= x && x <= hi; }
};

/// The robot's parameters over the envelope: every physical quantity of TwoLinkArmOptions
/// as an interval, plus a payload (a point mass at the tip of link 2, which for the
/// section-5 point-mass arm adds to m2). Uncertainty terms not selected in `uncertainty`
/// are zero.
struct TwoLinkParameterBox {
  TwoLinkVariant variant = TwoLinkVariant::kLagrangian;
  Interval m1{1.0, 1.0}, m2{1.0, 1.0}, l1{1.0, 1.0}, l2{1.0, 1.0};
  Interval payload{0.0, 0.0};  ///< kg at the tip of link 2
  double gravity = 9.81;
  UncertaintySelection uncertainty = UncertaintySelection::kBoth;
  Interval viscous[2] = {{1.0, 1.0}, {1.2, 1.2}};
  Interval amplitude[2] = {{10.0, 10.0}, {5.0, 5.0}};
  Interval frequency[2] = {{3.0, 3.0}, {2.0, 2.0}};
  Interval coulomb[2] = {{2.0, 2.0}, {1.0, 1.0}};
  double sign_smoothing = 0.0;  ///< 0: sign() with sign(0) = 0; s > 0: tanh(qd / s)
  /// False (with the reason) for an empty or non-finite interval, a non-positive mass or
  /// length, a negative payload, coulomb or viscous coefficient.
  bool IsValid(std::string* why) const;
  /// The box holding exactly the arm `o` (payload 0).
  static TwoLinkParameterBox Point(const TwoLinkArmOptions& o);
};

/// A box of the state: q_i in q[i], qd_i in qd[i].
struct StateBox {
  Interval q[2];
  Interval qd[2];
};

/// One cell of a subdivided position box with the enclosure of G over it (and over the
/// whole parameter box).
struct InputMatrixCell {
  Interval q[2];
  Interval G[2][2];  ///< G[i][j] encloses [M^-1(q)]_ij; G[0][1] == G[1][0]
};

/// Options of the enclosures.
struct EnclosureOptions {
  /// Cells per joint of the position box for CellEnclosures.
  int cells_per_joint = 8;
  /// Branch and bound of sup |F + d|: stop when (upper - lower) <= relative_gap * upper.
  double relative_gap = 0.02;
  /// Most boxes the branch and bound may evaluate (a budget, never a silent result: a run
  /// that ends on the budget says so in DriftBound::converged).
  int max_boxes = 200000;
  bool IsValid(std::string* why) const;
};

/// The enclosure of G over a q box, subdivided into options.cells_per_joint^2 cells, joint 1
/// slowest. Throws NumericalError naming the sub-box when an evaluation diverges (an
/// interval determinant that contains 0), InputError for an invalid box.
std::vector<InputMatrixCell> CellEnclosures(const TwoLinkParameterBox& params, const Interval q_box[2],
                                            const EnclosureOptions& options);

/// Hull of the cells' G (InputError for no cells).
void HullOfCells(const std::vector<InputMatrixCell>& cells, Interval G[2][2]);

/// A rigorous upper bound on sup |F + d| (Euclidean norm) over a state box and the
/// parameter box, by branch and bound. Throws InputError for an invalid box or options, and
/// NumericalError naming the box when a box whose determinant ball holds 0 (or whose drift
/// is not finite) cannot be resolved by splitting within options.max_boxes.
struct DriftBound {
  double upper = 0.0;          ///< sup |F + d| <= upper, rigorously
  double lower = 0.0;          ///< |F + d| at `witness` and a point of the parameter box (rounded down): sup >= lower
  Eigen::Vector4d witness = Eigen::Vector4d::Zero();  ///< (q1, qd1, q2, qd2) of the best point found
  double component_upper[2] = {0.0, 0.0};  ///< sup |F_i + d_i| <= component_upper[i]
  int boxes = 0;               ///< boxes evaluated
  bool converged = false;      ///< the relative gap was reached within the budget
};
DriftBound EncloseDriftNorm(const TwoLinkParameterBox& params, const StateBox& box, const EnclosureOptions& options);

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
