#pragma once
/// @file
/// The checks a campaign run makes at every sample against what a certificate claims
/// (docs/verification.md):
///  - `e_ultimate`: |e(t)| <= the certified ultimate bound on |e|, for t >= T (transient);
///  - `z_ultimate` (observer mode): |z(t)| <= the certified bound on |z|, z = (x-bar, e), t >= T;
///  - `u_bound`: |u(t)| <= the certified torque bound ((32)/(52) or their corrected forms), t >= T;
///  - `theta_f`: |Theta_f(t)| <= f_M, every t (projection (11));
///  - `theta_g`: Theta_g(t) in its set, every t ((12)/(14): every element of theta_g,i in
///    joint i's [g_m,i, g_M,i] (paper-notes 8; one shared [g_m, g_M] unless per-joint bounds
///    are given), or |Theta_g| <= g_M and every element >= g_m under the Frobenius reading);
///  - `lyapunov_rate`: dV/dt <= -a |z|^2 + b |z| + c, the certified decrease of V
///    (docs/derivation.md (D10): a = mu/2, b = Gamma_0, c = 0; state feedback (29):
///    a = lambda_1/2, b = 0, c = zeta2_0^2/2), every t.
/// Each check reports its worst ratio observed/certified (> 1: violated) and when.
///
/// The transient T is derived from the certificate's Lyapunov data, never from the bound
/// being checked (so a wrong bound cannot hide behind its own transient): with
/// r the root of -a r^2 + b r + c = 0 and rho = (1 + kappa) r, V decreases at least at
/// delta = a rho^2 - b rho - c > 0 while V > 1/2 lambda_max(P_z) rho^2 + V_theta,max, so
/// V is below that level for t >= T = max(0, V_z(0) - 1/2 lambda_max(P_z) rho^2) / delta
/// (V_theta(0) <= V_theta,max cancels). The bound that level implies,
/// sqrt((lambda_max rho^2 + 2 V_theta,max) / lambda_min), is (D11) with r -> rho.

#include <Eigen/Core>
#include <array>
#include <limits>
#include <string>

#include "fzlmi/control/projection.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

enum class CheckKind { kErrorUltimate, kStateUltimate, kInputBound, kThetaF, kThetaG, kLyapunovRate };
inline constexpr int kCheckCount = 6;
/// "e_ultimate", "z_ultimate", "u_bound", "theta_f", "theta_g", "lyapunov_rate".
const char* ToString(CheckKind k);
CheckKind CheckFromIndex(int i);

/// What a certificate claims, in the numbers the checks need.
struct CertifiedClaims {
  bool observer = true;  ///< observer-based (37) (z = (x-bar, e)) or state feedback (9) (z = e)
  double e_bound = 0.0;  ///< ultimate bound on |e|
  double z_bound = 0.0;  ///< ultimate bound on |z| (observer); ignored otherwise
  double u_bound = 0.0;  ///< bound on |u| after the transient
  double f_M = 0.0;      ///< projection bound on |Theta_f|
  double g_m = 0.0, g_M = 0.0;  ///< smallest lower and largest upper bound over the joints
  /// Joint i's box [g_m_joint(i), g_M_joint(i)] (element-wise reading); both empty: every
  /// joint has [g_m, g_M] (control::JointBound).
  Eigen::VectorXd g_m_joint, g_M_joint;
  bool theta_g_elementwise = true;  ///< paper-notes 3b reading
  /// The decrease inequality dV/dt <= -a |z|^2 + b |z| + c.
  double rate_a = 0.0, rate_b = 0.0, rate_c = 0.0;
  /// P_z = blkdiag(P0, P) (observer) or P: V_z = 1/2 z^T P_z z.
  Eigen::MatrixXd P_z;
  double v_theta_max = 0.0;  ///< bound on the parameter part of V (D11)
  /// Relative slack kappa on the radius for a finite transient (rho = (1 + kappa) r).
  double kappa = 0.05;
  /// Relative tolerance of every comparison (rounding of the integrator and the bounds).
  double tolerance = 1e-9;

  bool IsValid(std::string* why) const;
  double GLower(int i) const { return control::JointBound(g_m_joint, g_m, i); }
  double GUpper(int i) const { return control::JointBound(g_M_joint, g_M, i); }
  /// Radius r where the decrease bound changes sign.
  double DecreaseRadius() const;
  /// The transient T for an initial z(0) (seconds; +inf if the data give none).
  double TransientTime(const Eigen::VectorXd& z0) const;
};

/// One sample of a run, as the checks see it.
struct CheckSample {
  double t = 0.0;
  double e_norm = 0.0;  ///< |e|
  double z_norm = 0.0;  ///< |z| (= |e| in state feedback)
  double u_norm = 0.0;  ///< |u|
  double theta_f_norm = 0.0;
  double theta_g_norm = 0.0;
  double theta_g_min = 0.0, theta_g_max = 0.0;  ///< smallest and largest element
  /// Smallest and largest element of each joint's theta_g,i (size n). Empty: the element-wise
  /// check compares theta_g_min, theta_g_max with the hull [g_m, g_M] of the joints' boxes.
  Eigen::VectorXd theta_g_min_joint, theta_g_max_joint;
  double dvdt = 0.0;    ///< dV/dt along the run (docs/verification.md, how it is computed)
  bool has_dvdt = true;
};

/// The worst of one check over a run or a campaign.
struct CheckWorst {
  double ratio = -std::numeric_limits<double>::infinity();  ///< observed / certified (> 1: violated)
  double time = 0.0;                                        ///< when (s)
  int run = -1;                                             ///< which run (campaign level)
  long long samples = 0;                                    ///< samples checked
  long long violations = 0;                                 ///< samples with ratio > 1 + tolerance
  bool checked() const { return samples > 0; }
};

/// Per-run accumulation of every check.
class RunChecker {
 public:
  /// `z0` is z(0) = (x-bar(0), e(0)) (observer) or e(0).
  RunChecker(const CertifiedClaims& claims, const Eigen::VectorXd& z0);

  void Observe(const CheckSample& s);
  /// The dV/dt margin (certified right-hand side minus dV/dt) of the last sample.
  double last_rate_margin() const { return last_margin_; }
  /// The ratio of `k` at the last sample (NaN when it was not checked there).
  double last_ratio(CheckKind k) const { return last_[static_cast<size_t>(k)]; }

  double transient() const { return transient_; }
  const std::array<CheckWorst, kCheckCount>& worst() const { return worst_; }
  bool violated() const;

 private:
  void Record(CheckKind k, double ratio, double t);
  CertifiedClaims claims_;
  double transient_;
  std::array<CheckWorst, kCheckCount> worst_{};
  std::array<double, kCheckCount> last_{};
  double last_margin_ = 0.0;
};

/// ratio = observed / bound with the conventions of the checks: 0 when both are 0,
/// +inf when only the bound is 0.
double Ratio(double observed, double bound);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
