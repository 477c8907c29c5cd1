#pragma once
/// @file
/// Verified lower bounds on the smallest eigenvalue of a symmetric matrix, by Rump's shifted
/// floating-point Cholesky: S. M. Rump, "Verification of positive definiteness", BIT Numerical
/// Mathematics 46:433-452, 2006.
///
/// The result is a *proof*: when `bound` is returned, lambda_min(A_exact) >= bound holds for the
/// exact symmetric matrix A_exact with |A_exact - A|_ij <= radius_ij (A the double matrix given),
/// whatever the rounding errors of the computation. Nothing is taken from an eigensolver except
/// where to try the shift.
///
/// Derivation (IEEE 754 binary64, round to nearest, u = 2^-53, eta = 2^-1074 the smallest
/// subnormal, gamma_k = k u / (1 - k u)).
///  1. Shift. The matrix factorised is A~ = fl(A - s I): off-diagonal entries are A's, diagonal
///     a~_ii = fl(a_ii - s) = (a_ii - s) + e_i with |e_i| <= u |a_ii - s| (one correctly rounded
///     subtraction; no underflow error in a subtraction). So A = A~ + s I - E, E = diag(e_i),
///     ||E||_2 <= u max_i |a_ii - s|.
///  2. Cholesky. If the plain (unblocked, inner products in any order, no fast matrix products)
///     floating-point Cholesky of A~ runs to completion with positive pivots, its factor R
///     satisfies R^T R = A~ + D with |D| <= gamma_{n+1} |R^T| |R| + underflow terms (Higham,
///     "Accuracy and Stability of Numerical Algorithms", 2nd ed., Thm 10.3; Demmel 1989).
///     By Cauchy-Schwarz (|R^T||R|)_ij <= ||r_i|| ||r_j|| (r_i the columns of R), and
///     ||r_i||^2 = a~_ii + d_ii <= a~_ii + gamma_{n+1} ||r_i||^2, so
///     ||r_i||^2 <= a~_ii / (1 - gamma_{n+1}). Hence |d_ij| <= alpha sqrt(a~_ii a~_jj) with
///     alpha = gamma_{n+1} / (1 - gamma_{n+1}), and ||D||_2 <= || alpha d d^T ||_2 = alpha tr(A~)
///     (d_i = sqrt(a~_ii)): Rump's constant for the trace term. Underflow: with gradual underflow a
///     product or quotient carries an extra absolute error of at most eta/2 (additions and square
///     roots none), so r_ij = (a~_ij - sum_{k<i} r_ki r_kj) / r_ii adds at most (i-1) eta/2 (1+gamma)
///     from the products and r_ii eta/2 from the quotient to |d_ij|; with r_ii <= 1 + a~_ii this is
///     below 2 (n + 1 + max a~_ii) eta per entry, and below 2 n (n + 1 + max a~_ii) eta in 2-norm
///     (n times the largest entry). The term used, 4 n (n+1) (2(n+2) + max a~_ii) eta (of the form of
///     Rump's underflow term, multiplied by n), is larger than that. It only matters for matrices
///     near the underflow range.
///  3. Since R^T R >= 0, lambda_min(A~) >= -||D||_2, and lambda_min(A) >= s - c(s) with
///        c(s) = alpha tr(A~) + 4 n (n+1)(2(n+2) + max a~_ii) eta + u max_i |a_ii - s|.
///  4. Data error. lambda_min(A_exact) >= lambda_min(A) - ||A_exact - A||_2 and
///     ||A_exact - A||_2 <= max_i sum_j radius_ij (the 2-norm of a symmetric matrix is at most
///     its infinity norm, and |.| is monotone). So bound = s - c(s) - ||radius||_inf.
///  5. Scaling. With D = diag(2^-k_i) (exact in binary64 away from under/overflow),
///     A = D^-1 (D A D) D^-1, so x^T A x = y^T (D A D) y with y = D^-1 x and
///     ||y|| >= min_i 2^{k_i} ||x||: when lambda_min(D A D) >= b > 0, lambda_min(A) >= b min_i 4^{k_i}.
///     The radius scales the same way (D radius D, exactly). Scaling to a unit
///     diagonal can prove positive definiteness of badly scaled matrices that the unscaled test
///     cannot (Rump, section 3); the larger of the two bounds is returned.
/// Every scalar of c(s) and of the radius norm is computed with each operation rounded up
/// (std::nextafter after round-to-nearest, which bounds the exact result from above), and the
/// bound with the last operation rounded down, so the constants themselves hold rigorously.

#include <Eigen/Core>
#include <limits>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::linalg {

/// Options of VerifiedLambdaMin.
struct VerifiedPdOptions {
  /// Also try the exact power-of-two diagonal scaling to a unit diagonal (step 5) when the
  /// diagonal of A is positive.
  bool try_diagonal_scaling = true;
  /// Shifted factorisations tried per matrix: attempt k uses s = est - 8^k (2 c + 2^-50 |est|),
  /// est an (untrusted) eigenvalue estimate and c the rounding threshold; the first success is
  /// kept. Must be in [1, 20].
  int max_attempts = 4;

  bool IsValid(std::string* why) const;
};

/// Outcome of a verified eigenvalue bound.
struct VerifiedPdResult {
  /// True when a rigorous lower bound was obtained (some shifted Cholesky succeeded).
  bool has_bound = false;
  /// lambda_min(A_exact) >= bound (valid only when has_bound); -inf otherwise.
  double bound = -std::numeric_limits<double>::infinity();
  /// True when bound > 0: A_exact is proven positive definite.
  bool proved_pd = false;
  /// The eigenvalue estimate (from an eigensolver, not trusted) that guided the shifts.
  double estimate = 0.0;
  /// The threshold c(s) + radius norm of the successful attempt (how much was lost to rounding).
  double loss = 0.0;
  /// Number of Cholesky factorisations tried.
  int attempts = 0;
  /// True when the reported bound came from the scaled matrix D A D.
  bool scaled = false;
  /// Why no positive bound was proved (empty when proved_pd).
  std::string message;
};

/// A rigorous lower bound on lambda_min of the symmetric matrix A (only its upper triangle is
/// read). `radius`, when not empty, is an elementwise bound on |A_exact - A| (same size, upper
/// triangle read, nonnegative), e.g. the rounding error of assembling A. Never throws on the
/// values of A: non-finite or non-square input gives has_bound = false with a message.
VerifiedPdResult VerifiedLambdaMin(const Eigen::MatrixXd& a, const Eigen::MatrixXd& radius = Eigen::MatrixXd(),
                                   const VerifiedPdOptions& options = VerifiedPdOptions());

/// True only when A_exact is proven positive definite (VerifiedLambdaMin(...).proved_pd).
bool IsVerifiedPositiveDefinite(const Eigen::MatrixXd& a, const Eigen::MatrixXd& radius = Eigen::MatrixXd());

namespace internal {
/// Upper bounds of a + b, a * b (rounded to nearest, then one ulp up): >= the exact result.
double AddUp(double a, double b);
double MulUp(double a, double b);
/// Lower bound of a - b.
double SubDown(double a, double b);
/// Plain floating-point Cholesky of the upper triangle of `a` (unblocked, as the bound of the
/// derivation assumes). Returns false when a pivot is not positive or a value is not finite.
bool PlainCholesky(Eigen::MatrixXd* a);
}  // namespace internal

}  // namespace fzlmi::linalg

FZLMI_PUBLIC_END
