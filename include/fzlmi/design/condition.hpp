#pragma once
/// @file
/// The stability conditions as symmetric matrices affine in the Lyapunov matrices
/// (P, P0), one per point of the uncertainty set:
///
/// - `sf`: (53)-(54) by Schur complement (paper-notes item 5):
///   [[-Ac^T P - P Ac + P B Z + Z^T B^T P, P B], [B^T P, I_n]] with Z = Lambda K; it is
///   positive definite iff Q1 = -Ac^T P - P Ac + 2 sym(P B Z) - P B B^T P is (eq. (27)).
/// - `ob57`: (57) exactly as printed, symmetrised: (M57 + M57^T)/2.
/// - `obd`: the observer condition re-derived in docs/derivation.md, eq. (D9):
///   dV/dt = -1/2 z^T M z + z^T Gamma (+ projection terms <= 0), z = (x-bar, e), with
///   M11 = -A0^T P0 - P0 A0 - 2 sym(P0 B Lambda K) - 2 sym((P + P0) B Delta K),
///   M12 = -P0 B (I + Lambda + Delta) K - P B Delta K + K^T (I + Lambda)^T B^T P,
///   M22 = -Ac^T P - P Ac + 2 sym(P B Lambda K).
///
/// Every condition is stored as M(P, P0) = T + T^T + constant with T a sum of terms
/// U X V (X = P or P0), which gives the coefficient of each entry of P, P0 cheaply and
/// exactly (rank-two updates).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

enum class Condition { kSf, kOb57, kObd };

/// "sf", "ob57", "obd".
std::string ConditionName(Condition c);
/// Parses "sf", "ob57", "obd"; InputError otherwise.
Condition ParseCondition(const std::string& text, const std::string& what = "condition");
/// True for the observer-based conditions (variables P and P0).
bool UsesObserver(Condition c);
/// Size of one point's block: 3n (sf) or 4n.
int ConditionBlockSize(Condition c, int n);
/// J such that the margin t enters a point's block as M - t J (SPEC): blkdiag(I_2n, 0_n)
/// for sf, I_4n otherwise.
Eigen::MatrixXd MarginMatrix(Condition c, int n);

/// A symmetric matrix function M(P, P0) = T + T^T + constant, T = sum_a U_a X_a V_a.
struct ConditionForm {
  struct Term {
    Eigen::MatrixXd U;  ///< size x 2n
    int var = 0;        ///< 0: P, 1: P0
    Eigen::MatrixXd V;  ///< 2n x size
  };
  int size = 0;
  std::vector<Term> terms;
  Eigen::MatrixXd constant;  ///< symmetric, size x size

  /// M(P, P0) (P0 ignored when no term uses it).
  Eigen::MatrixXd Evaluate(const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0) const;
  /// The linear part at X_var = E_ij (E_ij = e_i e_j^T + e_j e_i^T, E_ii = e_i e_i^T), others 0.
  Eigen::MatrixXd Coefficient(int var, int i, int j) const;
};

/// The condition's form at one (already scaled) Lambda and Delta (Delta is used by obd only).
ConditionForm MakeConditionForm(Condition c, const LoopMatrices& m, const Eigen::MatrixXd& Lambda,
                                const Eigen::MatrixXd& Delta);

/// Q1 = -Ac^T P - P Ac + P B Z + Z^T B^T P - P B B^T P (eq. (27)/(54)), Z = Lambda K.
Eigen::MatrixXd StateFeedbackQ1(const LoopMatrices& m, const Eigen::MatrixXd& P, const Eigen::MatrixXd& Lambda);

/// The linear term Gamma of the obd decomposition (docs/derivation.md, eq. (D9)), with
/// w = -Theta_f Phi-hat + qdd_r, zeta = Theta_f^* S + omega and r_f = Theta_f-bar Phi-hat:
/// Gamma = [P0 B (qdd_r + Lambda w + zeta) + (P + P0) B (r_f + Delta w); -P B (Lambda w + zeta)].
Eigen::VectorXd ObserverLinearTerm(const LoopMatrices& m, const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0,
                                   const Eigen::MatrixXd& Lambda, const Eigen::MatrixXd& Delta,
                                   const Eigen::VectorXd& qdd_r, const Eigen::VectorXd& w,
                                   const Eigen::VectorXd& zeta, const Eigen::VectorXd& r_f);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
