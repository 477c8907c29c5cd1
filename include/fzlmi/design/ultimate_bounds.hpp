#pragma once
/// @file
/// Ultimate bounds on the tracking error, the observer-case state z = (x-bar, e) and the
/// torque, from a certificate (P, P0) over an uncertainty set: the printed forms (30),
/// (32) (state feedback) and (51), (52) (observer) beside the corrected forms of
/// docs/derivation.md (steps 8 and "The state-feedback route"), each named.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The bounds the ultimate bounds need (paper Assumptions 1-3 and section 2.1).
struct BoundInputs {
  /// Bounds of the fuzzy estimates of g_ii: the smallest lower and the largest upper bound
  /// over the joints (1/g_m = max_i 1/g_m,i is what the torque bounds divide by).
  double g_m = 0.0, g_M = 0.0;
  /// Joint i's box [g_m_joint(i), g_M_joint(i)] of theta_g,i (paper-notes 8); both empty:
  /// every joint has [g_m, g_M] (control::JointBound).
  Eigen::VectorXd g_m_joint, g_M_joint;
  double f_M = 0.0;             ///< |Theta_f| <= f_M
  double q0 = 0.0;              ///< |qdd_r| <= q0
  double omega0 = 0.0;          ///< |omega| <= omega_0 (approximation error of f plus d)
  double gamma1 = 0.0, gamma2 = 0.0;
  int theta_g_elements = 0;     ///< number of elements of Theta_g (sum of rules)
  /// Elements of each theta_g,i (rules of g_ii; they sum to theta_g_elements). Empty: not
  /// known, and a per-joint |Theta_g-bar| bound gives every element the widest box.
  std::vector<int> theta_g_joint_elements;
  bool elementwise = true;      ///< element-wise reading of the Theta_g bounds (paper-notes 3b)
  bool IsValid(std::string* why) const;
  double GLower(int i) const;
  double GUpper(int i) const;
  /// True when the per-joint boxes are given and some differs from [g_m, g_M].
  bool PerJoint() const;
  /// The largest |Theta_g - Theta_g*|^2 over the projection set with Theta_g* inside it:
  /// element-wise sum_i R_i (g_M,i - g_m,i)^2 (R_i elements of joint i), Frobenius 4 g_M^2.
  double ThetaGErrorBound2() const;
};

struct UltimateBounds {
  bool available = false;   ///< false when the condition does not hold (lambda <= 0) or for ob57
  std::string note;         ///< why not, or which forms
  double lambda = 0.0;      ///< sf: min lambda_min(Q1_k); obd: min lambda_min(M_k)
  double lambda0 = 0.0;     ///< largest spectral norm of Lambda over the (scaled) set
  double delta0 = 0.0;      ///< the same for Delta (obd)
  double forcing = 0.0;     ///< sf: zeta2_0 = |zeta2| bound; obd: Gamma_0 = |Gamma| bound
  double v_theta_max = 0.0; ///< bound of the parameter-error part of V
  // Printed forms.
  double printed_error = 0.0;   ///< (30) |zeta2|/sqrt(lambda) or (51) |Gamma|/lambda
  double printed_torque = 0.0;  ///< (32) or (52)
  // Corrected forms.
  double region_radius = 0.0;   ///< where dV/dt may be >= 0: |e| (sf) or |z| (obd) <= this
  double error = 0.0;           ///< ultimate bound on |e|
  double state = 0.0;           ///< ultimate bound on |z| (obd; = error for sf)
  double torque = 0.0;          ///< ultimate bound on |u|
};

/// Evaluates the bounds at the certificate for the set scaled by `scale`.
UltimateBounds ComputeUltimateBounds(Condition c, const LambdaSet& set, const LoopMatrices& m,
                                     const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0, double scale,
                                     const BoundInputs& in);

/// The assumptions behind the bounds, one sentence each, for reports.
std::vector<std::string> BoundAssumptions(Condition c, const BoundInputs& in);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
