#pragma once
/// @file
/// Continuous-time Lyapunov equations A^T X + X A = -Q by the Bartels-Stewart method on
/// Eigen's real Schur form (1x1 and 2x2 diagonal blocks), with the diagnostics SLICOT
/// SB03MD reports: the relative residual, an estimate of sep(A^T, -A) and of the forward
/// error. Used for P in (13) (A = Ac) and P0 in (44) (A = A0) of the paper.

#include <Eigen/Core>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::linalg {

/// Outcome of a Lyapunov solve (a status, not an error: OSQP-like).
enum class LyapunovStatus {
  kSuccess,        ///< solved; X is finite
  kSingular,       ///< lambda_i(A) + lambda_j(A) ~ 0 for some i, j: no unique solution
  kNotConverged,   ///< the real Schur decomposition did not converge
};

const char* ToString(LyapunovStatus status);

struct LyapunovResult {
  LyapunovStatus status = LyapunovStatus::kSingular;
  /// The solution X (symmetrised when Q is symmetric). Empty unless kSuccess.
  Eigen::MatrixXd X;
  /// |A^T X + X A + Q|_F / (2 |A|_F |X|_F + |Q|_F), as SB03MD's residual check.
  double relative_residual = 0.0;
  /// Estimate of sep(A^T, -A) = min |A^T Z + Z A|_F / |Z|_F, taken as 1 / |L^-1|_1 of the
  /// Lyapunov operator L(Z) = A^T Z + Z A (Hager-Higham 1-norm estimator, as SB03MD's
  /// SEP). Small values (relative to |A|) mean an ill-conditioned equation.
  double sep_estimate = 0.0;
  /// Estimated relative forward error |X - X_true|_F / |X|_F <= |R|_F / (sep |X|_F) with R the
  /// computed residual (the first-order bound SB03MD's FERR refines).
  double forward_error_estimate = 0.0;
  /// Largest real part of the eigenvalues of A (A is Hurwitz iff this is < 0).
  double max_real_eigenvalue = 0.0;
  /// True when every eigenvalue of A has a negative real part; then X > 0 for Q > 0.
  bool hurwitz = false;
  /// Smallest eigenvalue of the symmetric part of X (positive definiteness check).
  double min_eigenvalue_X = 0.0;
  std::string message;

  bool ok() const { return status == LyapunovStatus::kSuccess; }
};

/// Solves A^T X + X A = -Q (Q need not be symmetric). Throws InputError when A is not
/// square, Q has another size, or an entry is not finite. A (near) singular equation is
/// reported in the status, not thrown.
LyapunovResult SolveLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q);

/// Solves A^T X + X A = -Q and demands the use the paper makes of it (P in (13), P0 in (44)):
/// A Hurwitz, Q symmetric positive definite, hence X symmetric positive definite.
/// `what` names the matrices in messages ("Ac = A - B K"). Throws InputError when A is not
/// Hurwitz or Q is not SPD, NumericalError when the solve fails or X is not SPD.
LyapunovResult SolveStableLyapunov(const Eigen::MatrixXd& A, const Eigen::MatrixXd& Q,
                                   const std::string& what = "A");

namespace internal {
/// Solves T^T Y + Y T = R for Y with T upper quasi-triangular (real Schur form: 2x2 blocks
/// where T(k+1,k) != 0). Returns false when a diagonal block system is singular.
bool SolveQuasiTriangularLyapunov(const Eigen::MatrixXd& T, const Eigen::MatrixXd& R, Eigen::MatrixXd* Y);
}  // namespace internal

}  // namespace fzlmi::linalg

FZLMI_PUBLIC_END
