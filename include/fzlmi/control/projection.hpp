#pragma once
/// @file
/// Parameter projection of the adaptive laws (11), (12) and (14) of the paper, in
/// continuous time (the right-hand side of the update law) and in discrete time (the
/// restoration applied after every accepted integration step, so that the bounds hold at
/// every sample whatever the step: paper-notes items 3 and 3b, docs/simulation.md).
///
/// Vectors hold the stacked parameters theta = (theta_1; ...; theta_n) of a block-diagonal
/// Theta = blkdiag(theta_1^T, ..., theta_n^T), so |Theta| (Frobenius) = |theta| (Euclidean)
/// and tr[W Theta^T] = w . theta.

#include <Eigen/Core>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::control {

/// The second line of (11)/(12), used on the boundary when the unprojected update points
/// outwards (tr[W Theta^T] < 0):
///  - kStandard: -gamma W + gamma tr[W Theta^T] / |Theta|^2 Theta  (tangent: d|Theta|/dt = 0);
///  - kPrinted:  -gamma W + gamma tr[W Theta^T] ((1 + |Theta|) / M)^2 Theta, as printed
///    (pushes inwards: d|Theta|^2/dt = 2 gamma tr[W Theta^T] ((1 + M)^2 - 1) < 0 at |Theta| = M).
enum class ProjectionForm { kStandard, kPrinted };

/// Which set bounds Theta_g (paper-notes 3b):
///  - kElementwise (default): every element in [g_m, g_M] (with the normalised basis this
///    keeps theta_g^T psi in [g_m, g_M]; the only reading consistent with section 5);
///  - kFrobenius: |Theta_g| <= g_M by (12) and every element >= g_m by (14), as printed.
enum class ThetaGBound { kElementwise, kFrobenius };

const char* ToString(ProjectionForm f);
const char* ToString(ThetaGBound b);

/// The bound of joint i of a per-joint bound vector (paper-notes 8: [g_m,i, g_M,i] around
/// each g_ii): per_joint(i), or `every_joint` when `per_joint` is empty (a config built by
/// hand with the one scalar pair). The one place that rule is written.
inline double JointBound(const Eigen::VectorXd& per_joint, double every_joint, Eigen::Index i) {
  return per_joint.size() == 0 ? every_joint : per_joint(i);
}

/// Relative tolerance of the boundary tests |Theta| >= M and theta_ij <= g_m: the discrete
/// restoration puts parameters exactly on the boundary, up to rounding.
inline constexpr double kBoundaryTolerance = 1e-12;

/// The coefficient c of the second line of (11)/(12), theta_dot = -gamma W + c theta, from
/// |theta|^2 and tr[W Theta^T] = W . theta; 0 when the first line applies (interior, or the
/// update points inwards or along the boundary).
double NormBallCorrection(double norm2, double w_dot_theta, double gamma, double bound, ProjectionForm form);

/// (11) (or (12) in the Frobenius reading): theta_dot from theta and W, for the ball
/// |theta| <= bound. Returns true when the second line (the projection) was active.
bool ProjectNormBall(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& W,
                     double gamma, double bound, ProjectionForm form, Eigen::Ref<Eigen::VectorXd> theta_dot);

/// Element-wise box [lower, upper] (the element-wise reading of Theta_g; the lower side is
/// (14)): theta_dot_ij = -gamma W_ij unless theta_ij sits on a bound and the update points
/// out of the box, then 0. Returns the number of clipped elements. With per-joint bounds
/// (paper-notes 8) it applies to one joint's theta_g,i with that joint's [g_m,i, g_M,i];
/// lower == upper (a fixed estimate) holds every element whose update is not 0.
int ProjectBox(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& W,
               double gamma, double lower, double upper, Eigen::Ref<Eigen::VectorXd> theta_dot);

/// (14) on its own: elements at the lower bound whose update points below it get 0
/// (applied after (12) in the Frobenius reading). Returns the number of clipped elements.
int ApplyLowerBound14(const Eigen::Ref<const Eigen::VectorXd>& theta, const Eigen::Ref<const Eigen::VectorXd>& W,
                      double gamma, double lower, Eigen::Ref<Eigen::VectorXd> theta_dot);

/// Discrete-time restoration onto |theta| <= bound (radial scaling, the Euclidean projection).
/// Returns how far outside the set theta was (|theta| - bound, or 0).
double RestoreNormBall(double bound, Eigen::Ref<Eigen::VectorXd> theta);
/// Clamps every element into [lower, upper] (one joint's theta_g,i and its box, with
/// per-joint bounds). Returns the largest violation (or 0).
double RestoreBox(double lower, double upper, Eigen::Ref<Eigen::VectorXd> theta);
/// Restores {theta_ij >= lower} and {|theta| <= bound} together (the Frobenius reading):
/// clamps below, then, if |theta| > bound, moves theta towards c = lower * 1 (inside the set)
/// until |theta| = bound, which keeps every element >= lower. Needs lower^2 * size < bound^2.
/// Returns the largest violation (or 0).
double RestoreFrobeniusWithLowerBound(double lower, double bound, Eigen::Ref<Eigen::VectorXd> theta);

}  // namespace fzlmi::control

FZLMI_PUBLIC_END
