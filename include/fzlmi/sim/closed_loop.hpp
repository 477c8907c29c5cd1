#pragma once
/// @file
/// The closed loop of the paper: the robot (2), the observer (33)-(34), the fuzzy systems
/// (62)-(65), the control law (9) (mode `state`) or (37) (mode `observer`) and the adaptive
/// laws (11), (12), (14) with their projection. One state vector
///   y = [x (2n), x_hat (2n), theta_f (sum of f rules), theta_g (sum of g rules)]
/// with x = [q_1, qd_1, ..., q_n, qd_n] as in (2).
///
/// Templated on the joint count N (Eigen::Dynamic for any n) so that the two-link arm runs on
/// fixed-size types; Derivative() allocates nothing. Not thread-safe: one object per thread.

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>

#include "fzlmi/control/controller_config.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/sim/reference.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

enum class ControlMode {
  kObserver,  ///< (37): the controller sees q and the observer's qd-hat (default)
  kState,     ///< (9): the controller sees q and qd (the observer still runs, unused)
};
const char* ToString(ControlMode m);

constexpr int TwiceDim(int N) { return N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N; }

/// Everything the closed loop computed at one (t, y): what a SampleObserver sees.
template <int N>
struct ClosedLoopSample {
  using Vec = Eigen::Matrix<double, N, 1>;
  using StateVec = Eigen::Matrix<double, TwiceDim(N), 1>;

  double t = 0.0;
  StateVec x;      ///< [q_i, qd_i] of the robot
  StateVec x_hat;  ///< observer state [q-hat_i, qd-hat_i]
  StateVec x_r;    ///< [q_r,i, qd_r,i]
  StateVec e;      ///< tracking error x_r - x
  StateVec e_hat;  ///< estimated tracking error x_r - x_hat (= e + x-bar)
  Vec qdd_r;       ///< reference acceleration
  Vec u;           ///< applied torque of (9)/(37)
  Vec f_hat;       ///< theta_f,i^T phi_i
  Vec g_hat_raw;   ///< theta_g,i^T psi_i
  Vec g_hat;       ///< g_hat_raw kept in joint i's [g_m,i, g_M,i] (what (9)/(37) divide by)
  Vec s;           ///< B^T P e_used: W_f,i = s_i phi_i^T, W_g,i = s_i u_i psi_i^T
  const double* theta_f = nullptr;  ///< stacked theta_f,i (points into y)
  const double* theta_g = nullptr;  ///< stacked theta_g,i (points into y)
  Eigen::Index theta_f_size = 0;
  Eigen::Index theta_g_size = 0;
  fuzzy::FuzzyRuleBases::Values basis;  ///< phi (Phi) and psi (Psi) at the controller's inputs
  robot::ModelTerms<N> robot;           ///< M, c, g, tau_c, tau_d and F, G, d of (2) at the true (q, qd)
  bool f_projection_active = false;     ///< the second line of (11) acted
  int g_clipped = 0;                    ///< elements of theta_g held by their bound ((12)/(14))
  int g_hat_clamped = 0;                ///< joints whose g_hat_raw left their [g_m,i, g_M,i]

  Eigen::Map<const Eigen::VectorXd> ThetaF() const { return {theta_f, theta_f_size}; }
  Eigen::Map<const Eigen::VectorXd> ThetaG() const { return {theta_g, theta_g_size}; }
};

/// Per-sample hook: the simulator calls OnSample at every accepted step (and at the start and
/// the end). Costs nothing when no observer is registered.
template <int N>
class SampleObserver {
 public:
  virtual ~SampleObserver() = default;
  virtual void OnSample(const ClosedLoopSample<N>& sample) = 0;
};

template <int N>
class ClosedLoop {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using StateVec = Eigen::Matrix<double, TwiceDim(N), 1>;

  /// Throws InputError when sizes disagree, the controller is invalid, Ac (or, in observer
  /// mode, A - L C) is not Hurwitz, or the Frobenius reading's set is empty
  /// (g_m^2 * rules >= g_M^2).
  ClosedLoop(std::shared_ptr<robot::BasicManipulator<N>> robot, fuzzy::FuzzyRuleBases fuzzy,
             control::ControllerConfig controller, Reference reference, ControlMode mode);

  int joints() const { return n_; }
  Eigen::Index state_size() const { return size_; }
  Eigen::Index theta_f_offset() const { return 4 * n_; }
  Eigen::Index theta_g_offset() const { return 4 * n_ + fuzzy_.total_f_rules(); }

  /// The initial state from x(0), x_hat(0) and theta_f(0), theta_g(0) (each a vector of the
  /// stacked parameters). Throws InputError when theta(0) is outside the projection's set.
  Eigen::VectorXd MakeState(const Eigen::VectorXd& x0, const Eigen::VectorXd& x_hat0, const Eigen::VectorXd& theta_f0,
                            const Eigen::VectorXd& theta_g0) const;

  /// dy/dt at (t, y); fills sample(). No allocation.
  void Derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy);
  /// True when Derivative runs the fixed-size kernel of the two-link layout (N = 2 and
  /// FuzzyRuleBases::two_joint_layout(): 27 + 27 + 9 + 9 rules). It performs the general
  /// path's floating-point operations in the same order, so both give the same values bit for
  /// bit (tests/sim/closed_loop_test.cpp); it only avoids the general path's run-time sizes.
  bool specialised() const { return specialised_; }
  /// Turns the specialised kernel off (or back on where it applies), to compare the two paths.
  void set_specialised(bool on) { specialised_ = on && specialisable_; }
  /// Discrete-time projection after an accepted step (projection.hpp). Returns the largest
  /// violation found before restoring (0 when y was inside the sets).
  double Restore(Eigen::VectorXd* y) const;
  /// True when theta_f, theta_g of y satisfy the bounds (with relative tolerance `tol`):
  /// element-wise reading, every element of theta_g,i in joint i's [g_m,i, g_M,i].
  bool ParametersInSet(const Eigen::VectorXd& y, double tol = 1e-12) const;

  const ClosedLoopSample<N>& sample() const { return sample_; }
  const control::ControllerConfig& controller() const { return controller_; }
  const control::ControllerMatrices& matrices() const { return matrices_; }
  const fuzzy::FuzzyRuleBases& fuzzy() const { return fuzzy_; }
  const Reference& reference() const { return reference_; }
  ControlMode mode() const { return mode_; }
  const robot::BasicManipulator<N>& robot() const { return *robot_; }

 private:
  void DerivativeGeneral(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy);
  void DerivativeTwoLink(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy);
  std::shared_ptr<robot::BasicManipulator<N>> robot_;
  fuzzy::FuzzyRuleBases fuzzy_;
  control::ControllerConfig controller_;
  control::ControllerMatrices matrices_;
  Reference reference_;
  ControlMode mode_;
  int n_;
  Eigen::Index size_;
  Eigen::Matrix<double, N, TwiceDim(N)> btp_;
  Eigen::Matrix<double, N, 2> K_, L_;
  ClosedLoopSample<N> sample_;
  Eigen::VectorXd z_, wf_, wg_;  // fuzzy inputs, W_f and W_g (stacked)
  Eigen::VectorXd qr_, qdr_, qddr_;
  Vec q_, qd_, qdd_;
  // Joint i's box [g_lo_(i), g_hi_(i)] of g-hat_i and of theta_g,i's elements (ControllerConfig's
  // GLower/GUpper), and its boundary tests with the relative tolerance kBoundaryTolerance.
  Vec g_lo_, g_hi_, box_lo_, box_hi_;
  double ref_t_ = std::numeric_limits<double>::quiet_NaN();  // time of the cached reference
  bool specialisable_ = false, specialised_ = false;
};

extern template class ClosedLoop<2>;
extern template class ClosedLoop<Eigen::Dynamic>;

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
