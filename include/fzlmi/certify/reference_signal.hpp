#pragma once
/// @file
/// A reference trajectory for campaign runs: a constant set point plus a sum of
/// sinusoids per joint,
///   q_r,i(t) = c_i + sum_k a_ik sin(w_ik t + p_ik),
/// whose acceleration qdd_r,i = -sum_k a_ik w_ik^2 sin(w_ik t + p_ik) is bounded, for
/// every t, by sum_k |a_ik| w_ik^2; the vector bound sqrt(sum_i (sum_k |a_ik| w_ik^2)^2)
/// is what a run must keep below the q0 of the tracking problem (section 2.1 of the paper,
/// |qdd_r| <= q0). A set point is the case with no sinusoid.

#include <Eigen/Core>
#include <string>

#include "fzlmi/sim/reference.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

struct ReferenceSignal {
  Eigen::VectorXd offset;     ///< c_i, rad (n)
  Eigen::MatrixXd amplitude;  ///< a_ik, rad (n x K)
  Eigen::MatrixXd frequency;  ///< w_ik, rad/s (n x K)
  Eigen::MatrixXd phase;      ///< p_ik, rad (n x K)

  int joints() const { return static_cast<int>(offset.size()); }
  int terms() const { return static_cast<int>(amplitude.cols()); }
  bool IsSetPoint() const { return terms() == 0 || amplitude.cwiseAbs().maxCoeff() == 0.0; }

  /// q_r, qd_r and qdd_r at time t.
  void Evaluate(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) const;
  /// sqrt(sum_i (sum_k |a_ik| w_ik^2)^2): a bound on |qdd_r(t)| for every t.
  double AccelerationBound() const;
  /// Sizes agree, every value finite, frequencies >= 0.
  bool IsValid(std::string* why) const;

  static ReferenceSignal SetPoint(const Eigen::VectorXd& q);

  /// The simulator's reference for this signal: regulation for a set point, tracking with
  /// one sinusoid per joint otherwise (a phase only when some phase is not 0, so that a
  /// signal without one simulates as it always did). InputError for more than one sinusoid
  /// per joint (the simulator has one).
  sim::Reference ToSimulatorReference() const;
};

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
