#pragma once
/// @file
/// The gains of the controller (9)/(37) and the observer (33)-(34), and the constant
/// matrices of the closed loop they give (../shared/bench/SPEC.md, "Data"):
/// A = blkdiag(A_i), B = blkdiag(b_i), C = blkdiag(c_i) with A_i = [[0,1],[0,0]],
/// b_i = [0;1], c_i = [1 0]; K = blkdiag(K_i) (n x 2n), L = blkdiag(L_i) (2n x n);
/// Ac = A - B K (eq. (9)-(10)) and A0 = A + B K - L C (eq. (39), re-derived in
/// docs/derivation.md: the observer (33) ignores the input).

#include <Eigen/Core>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Gains per joint: row i of `pd` is K_i = [kp_i kd_i]; row i of `observer` is
/// L_i^T = [l1_i l2_i]. Both n x 2.
struct Gains {
  Eigen::MatrixXd pd;
  Eigen::MatrixXd observer;

  int joints() const { return static_cast<int>(pd.rows()); }
  /// The paper's section-5 gains for n joints: K_i = [16 8], L_i = [50 2500].
  static Gains Paper(int n);
  /// True when both are n x 2 with n >= 1 and finite; otherwise says why.
  bool IsValid(std::string* why) const;
};

/// The closed-loop matrices built from a `Gains`.
struct LoopMatrices {
  int n = 0;
  Eigen::MatrixXd A, B, C, K, L, Ac, A0;

  /// Throws InputError when `gains` is not valid.
  static LoopMatrices From(const Gains& gains);
};

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
