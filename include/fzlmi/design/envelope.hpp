#pragma once
/// @file
/// The operating envelope of a certificate, in physical terms (docs/config.md, `envelope`):
/// the set of real situations a certificate makes a claim about. Every premise of the
/// envelope certificate (docs/derivation.md, "The envelope certificate") is computed over
/// it, and `fzlmi verify` draws its runs from it and from nothing else.
///
/// States are ordered x = (q1, qd1, ..., qn, qdn) as everywhere in fzlmi; errors as in the
/// paper: e = x_r - x (tracking), x-bar = x - x-hat (estimation).

#include <Eigen/Core>
#include <string>

#include "fzlmi/robot/two_link_enclosure.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The class of references q_r(t) the certificate covers.
enum class ReferenceClass {
  kSetPoint,  ///< q_r constant in a box (regulation): qd_r = qdd_r = 0
  kBounded,   ///< any C^2 reference with q_r(t) in a box, |qd_r,i| <= v_i, |qdd_r,i| <= a_i
};
const char* ToString(ReferenceClass c);
/// "set_point" | "bounded"; InputError otherwise.
ReferenceClass ParseReferenceClass(const std::string& text);

struct OperatingEnvelope {
  int n = 2;
  /// The joint-position box: q_min <= q(t) <= q_max for every t (claimed, and where the
  /// premises are enclosed).
  Eigen::VectorXd q_min, q_max;
  /// |qd_i(t)| <= qd_max_i for every t.
  Eigen::VectorXd qd_max;
  ReferenceClass reference = ReferenceClass::kSetPoint;
  /// The box of q_r(t) (set points, or the positions of a bounded reference).
  Eigen::VectorXd r_min, r_max;
  /// |qd_r,i(t)| <= rd_max_i and |qdd_r,i(t)| <= rdd_max_i (zero for set points).
  Eigen::VectorXd rd_max, rdd_max;
  /// Box of the initial tracking error e(0) = x_r(0) - x(0) (2n, interleaved).
  Eigen::VectorXd e0_min, e0_max;
  /// Box of the initial estimation error x-bar(0) = x(0) - x-hat(0) (2n, interleaved).
  Eigen::VectorXd xbar0_min, xbar0_max;
  /// The robot's parameters (masses, lengths, payload) and the disturbance classes
  /// (tau_c, tau_d coefficients), as intervals.
  robot::TwoLinkParameterBox parameters;

  /// |qdd_r(t)| <= q0 for every reference of the class (Euclidean): |rdd_max|.
  double AccelerationBound() const;
  /// False (with the reason naming the envelope key) for wrong sizes, non-finite values,
  /// empty or inverted boxes, negative bounds, a reference box outside the position box.
  bool IsValid(std::string* why) const;
  /// The envelope with every box around its centre scaled by `factor` for the quantity
  /// `which` (a physical margin's bisection variable: "reference", "initial_error",
  /// "payload", "velocity"); InputError for an unknown name.
  OperatingEnvelope Scaled(const std::string& which, double factor) const;
};

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
