#pragma once
/// @file
/// The design values of the controller (9)/(37), the observer (33)-(34) and the adaptive
/// laws (11), (12), (14), and the matrices of the paper built from them: A, B, C of
/// (2)/(34), Ac = A - B K of (9), A0 = A + B K - L C of (39) as printed, A - L C of the
/// observer error, and P of (13), P0 of (44) by the Lyapunov solver. The `controller`
/// section (docs/config.md) is read by io::ReadControllerConfig (fzlmi/io/controller_config.hpp).

#include <Eigen/Core>
#include <string>

#include "fzlmi/control/projection.hpp"
#include "fzlmi/linalg/lyapunov.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::control {

struct ControllerConfig {
  int n = 2;             ///< joints
  Eigen::MatrixXd K;     ///< n x 2, row i = K_i = [k_p k_d] (section 5: [16 8])
  Eigen::MatrixXd L;     ///< n x 2, row i = L_i^T = [l_1 l_2] (section 5: [50 2500])
  Eigen::MatrixXd Q;     ///< 2n x 2n SPD, for P of (13) (section 5: 100 I_4)
  Eigen::MatrixXd Q0;    ///< 2n x 2n SPD, for P0 of (44) (section 5: 100 I_4)
  double gamma1 = 1.0;   ///< adaptation gain of Theta_f (11) (section 5: 1)
  double gamma2 = 0.1;   ///< adaptation gain of Theta_g (12), (14) (section 5: 0.1)
  double f_M = 20.0;     ///< |Theta_f| <= f_M (section 5: 20)
  /// The smallest lower bound of Theta_g over the joints (section 5: 0.5, every joint).
  double g_m = 0.5;
  /// The largest upper bound of Theta_g over the joints (section 5: 2.5, every joint).
  double g_M = 2.5;
  /// Per-joint bounds (paper-notes 8): under the element-wise reading every element of
  /// theta_g,i lies in [g_m_joint(i), g_M_joint(i)], so g-hat_i = theta_g,i^T psi_i does too.
  /// Size n, or both empty: every joint has [g_m, g_M] (a config built by hand with the
  /// scalars only; GLower/GUpper apply that rule). io::ReadControllerConfig always fills them
  /// (a number in the config fills every joint). When filled, g_m and g_M must be their
  /// minimum and maximum (IsValid): change both together, with SetGBounds.
  /// g_m_joint(i) == g_M_joint(i) is allowed (element-wise reading): a fixed estimate
  /// g-hat_i = g_m_joint(i), its adaptive law held at every step (docs/simulation.md).
  Eigen::VectorXd g_m_joint, g_M_joint;
  ProjectionForm projection = ProjectionForm::kStandard;
  ThetaGBound theta_g_bound = ThetaGBound::kElementwise;

  /// The bounds of joint i's box (g_m_joint(i), g_M_joint(i), or g_m, g_M when empty).
  double GLower(int i) const { return JointBound(g_m_joint, g_m, i); }
  double GUpper(int i) const { return JointBound(g_M_joint, g_M, i); }
  /// GLower(i), GUpper(i) for i = 0..n-1.
  Eigen::VectorXd GLowerJoints() const;
  Eigen::VectorXd GUpperJoints() const;
  /// True when some joint's box differs from [g_m, g_M].
  bool PerJointGBounds() const;
  /// Every joint in [lower, upper] (fills g_m_joint, g_M_joint with n copies).
  void SetGBounds(double lower, double upper);
  /// Joint i in [lower(i), upper(i)] (size n each); g_m, g_M become their min and max.
  void SetGBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper);

  /// False (with the reason) for wrong sizes, non-finite entries, non-positive gains or
  /// bounds, a joint with g_m,i > g_M,i (or g_m >= g_M under the Frobenius reading, whose
  /// set is shared by every joint and must be uniform), g_m / g_M not the min / max of the
  /// per-joint bounds, Q or Q0 not symmetric positive definite.
  bool IsValid(std::string* why) const;
};

/// Per-joint blocks of the paper's matrices (x_i = [q_i, qd_i], interleaved).
struct ControllerMatrices {
  Eigen::MatrixXd A, B, C;  ///< (2), (34)
  Eigen::MatrixXd Kfull;    ///< K = blkdiag(K_i), n x 2n
  Eigen::MatrixXd Lfull;    ///< L = blkdiag(L_i), 2n x n
  Eigen::MatrixXd Ac;       ///< A - B K (9)
  Eigen::MatrixXd A0;       ///< A + B K - L C, (39) as printed
  Eigen::MatrixXd Aobs;     ///< A - L C: the observer error matrix of (33) without input
  Eigen::MatrixXd P;        ///< (13): Ac^T P + P Ac = -Q
  linalg::LyapunovResult p_solve;
  /// (44): A0^T P0 + P0 A0 = -Q0, when A0 is Hurwitz (else empty, with the reason).
  Eigen::MatrixXd P0;
  linalg::LyapunovResult p0_solve;
  std::string p0_message;
  /// B^T P (n x 2n): the row that forms s = B^T P e of W_f and W_g.
  Eigen::MatrixXd BtP;
};

/// Builds the matrices. Throws InputError when Ac is not Hurwitz (a K that does not
/// stabilise), when A - L C is not Hurwitz and `need_observer`, or when the config is invalid.
ControllerMatrices BuildControllerMatrices(const ControllerConfig& config, bool need_observer);

/// |M - M^T| <= 1e-12 max(1, |M|) and a positive smallest eigenvalue: IsValid's test of Q
/// and Q0, which the config reader applies too (to report at the key), so the two agree.
bool IsSymmetricPositiveDefinite(const Eigen::MatrixXd& M);

/// A = blkdiag([[0,1],[0,0]]), B = blkdiag([0;1]), C = blkdiag([1 0]) for n joints.
void PlantMatrices(int n, Eigen::MatrixXd* A, Eigen::MatrixXd* B, Eigen::MatrixXd* C);

}  // namespace fzlmi::control

FZLMI_PUBLIC_END
