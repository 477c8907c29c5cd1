#pragma once
/// @file
/// dV/dt along a simulated run, for V of (43) (observer) or (17) (state feedback), computed
/// from the closed-loop equations at one sample (docs/verification.md, "dV/dt"):
///   dV/dt = e^T P e-dot + x-bar^T P0 x-bar-dot + sum_i s_i [(f*_i - f-hat_i) + (g*_i - g-hat_i) u_i]
/// with e-dot, x-bar-dot from the true plant (2) (F, G, d of the robot model), the observer
/// (33) and the reference, s = B^T P_law e_used the signal of the adaptive laws (11)/(12)
/// (their interior branch; on the projection branches the laws add terms <= 0 when
/// Theta* is in the projection set, so this is an upper bound there), and the optimal
/// fuzzy estimates taken as the model's own functions: f*_i = F_i at the controller's
/// inputs, g*_i = G_ii (the ideal approximator; its approximation errors are then zero
/// and all of the mismatch is seen by the check as coupling, disturbance and S terms).

#include <Eigen/Core>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// The constant matrices of the loop and of V.
struct LyapunovRateData {
  bool observer = true;
  Eigen::MatrixXd A, B, C, L;  ///< (2), (33)-(34)
  Eigen::MatrixXd P, P0;       ///< V's matrices (the certificate's)
};

/// One sample of the loop (all vectors of the run-time size).
struct LoopSnapshot {
  Eigen::VectorXd x, x_hat, x_r;  ///< 2n
  Eigen::VectorXd qdd_r, u;       ///< n
  Eigen::VectorXd F, d;           ///< n: the true F, d of (2) at (q, qd)
  Eigen::MatrixXd G;              ///< n x n: the true G = M^-1
  Eigen::VectorXd f_hat, g_hat;   ///< n: Theta_f Phi-hat, Theta_g Psi (raw, unclamped)
  Eigen::VectorXd f_star;         ///< n: F at the controller's inputs (q, qd-hat) or (q, qd)
  Eigen::VectorXd s;              ///< n: B^T P_law e_used of the laws
};

/// dV/dt at the sample. Also returns V_z = 1/2 e^T P e + 1/2 x-bar^T P0 x-bar when asked.
double LyapunovRate(const LyapunovRateData& data, const LoopSnapshot& snap, double* v_z = nullptr);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
