#pragma once
/// @file
/// Reference trajectories of section 5: regulation to a set point, or tracking
/// q_r,i(t) = offset_i + a_i sin(w_i t + p_i) (the paper's q_r = [2 sin 3t, 2 sin 3t]: p = 0).

#include <Eigen/Core>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

struct Reference {
  enum class Kind { kRegulation, kTracking };
  Kind kind = Kind::kRegulation;
  Eigen::VectorXd set_point;  ///< regulation target q_r (rad); default 0
  Eigen::VectorXd amplitude;  ///< tracking a_i (rad); default 2
  Eigen::VectorXd frequency;  ///< tracking w_i (rad/s); default 3
  Eigen::VectorXd offset;     ///< tracking offset_i (rad); default 0
  /// Tracking phase p_i (rad). Empty (the default): no phase, and the argument w_i t is not
  /// changed by an added 0 (so references without a phase give the values they always gave).
  Eigen::VectorXd phase;

  /// The paper's references for n joints (set point 0; a = 2, w = 3, offset 0).
  static Reference Paper(int n, Kind kind);
  int joints() const { return static_cast<int>(set_point.size()); }
  bool IsValid(std::string* why) const;

  /// True when a phase is given (phase has one entry per joint).
  bool HasPhase() const { return phase.size() != 0; }
  /// q_r, qd_r, qdd_r at time t (arrays of joints() entries). sin(w_i t + p_i), cos(...) come
  /// from the vector math of src/core/vector_math.hpp, two joints per call (the same value for a
  /// phase whichever joint or pair it is evaluated with).
  void Evaluate(double t, double* q, double* qd, double* qdd) const;
};

const char* ToString(Reference::Kind k);

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
