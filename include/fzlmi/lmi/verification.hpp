#pragma once
/// @file
/// Verification of an SDP answer that does not trust the solver: every block is re-assembled
/// from the problem data and the returned vector, with a rigorous bound on the rounding error
/// of that assembly, and its smallest eigenvalue is bounded from below by Rump's shifted
/// Cholesky (fzlmi/linalg/verified_pd.hpp).
///
/// Statements proved (problem in SDPA primal form, F(x) = sum_i x_i F_i - F_0):
/// - VerifyPrimal: lambda_min(F^b(x)) >= bound_b for every block b (signed bounds; x is proven
///   strictly feasible when every bound is > 0), and c^T x lies in [objective_lower,
///   objective_upper].
/// - VerifyInfeasibility (dual certificate Y, Farkas): if Y >= 0, then for every x with
///   F(x) >= 0, F(x) . Y >= 0, i.e. sum_i x_i (F_i . Y) >= F_0 . Y. With |F_i . Y| <= r for all i
///   (rigorous), F_0 . Y >= f > 0 (rigorous) and Y proven >= 0, no x with ||x||_1 < f / r is
///   feasible: `radius` = f / r (infinite when every F_i . Y is exactly 0). The certificate is
///   `certified` only when Y >= 0 is proven, f > 0 and radius >= min_infeasibility_radius.
/// - VerifyDualInfeasibility (primal ray d): if sum_i d_i F_i >= 0 and c^T d < 0, no Y >= 0 has
///   F_i . Y = c_i (the dual is infeasible: the primal, when feasible, is unbounded). Certified
///   only when both are proven (the ray's lambda_min bound >= 0 and c^T d < 0 rigorously).
/// A statement that is not proven is never reported as certified; the bounds say how close it
/// came.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/linalg/verified_pd.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

struct VerificationOptions {
  /// A dual (Farkas) certificate proves "no feasible x with ||x||_1 < radius"; it is reported as
  /// certified only when the radius is at least this (dimensionless when the data are O(1)).
  double min_infeasibility_radius = 1e6;
  linalg::VerifiedPdOptions pd;

  bool IsValid(std::string* why) const;
};

/// The verified smallest-eigenvalue bound of one block.
struct BlockVerification {
  int block = 0;              ///< 0-based block index
  bool has_bound = false;     ///< a rigorous bound was obtained
  double bound = 0.0;         ///< lambda_min(block) >= bound (when has_bound)
  double estimate = 0.0;      ///< eigenvalue estimate (not trusted)
  bool proved_pd = false;     ///< bound > 0
  std::string message;        ///< why not proved, when not
};

struct PrimalVerification {
  std::vector<BlockVerification> blocks;
  /// Block with the smallest bound (a block without a bound binds first); -1 when no blocks.
  int binding_block = -1;
  /// Smallest verified bound over all blocks (-inf when some block has none).
  double min_bound = 0.0;
  /// Every block proven positive definite.
  bool strictly_feasible = false;
  /// Every block proven positive semidefinite (min_bound >= 0).
  bool feasible = false;
  /// Rigorous enclosure of c^T x.
  double objective_lower = 0.0;
  double objective_upper = 0.0;
  std::string BriefReport() const;
};

struct DualVerification {
  std::vector<BlockVerification> blocks;  ///< bounds on lambda_min(Y_b)
  bool y_psd = false;                     ///< Y >= 0 proven
  double f0_dot_y_lower = 0.0;            ///< rigorous lower bound on F_0 . Y
  double f0_dot_y_upper = 0.0;            ///< rigorous upper bound on F_0 . Y
  /// Rigorous upper bound on max_i |F_i . Y| (VerifyInfeasibility) or max_i |F_i . Y - c_i|
  /// (VerifyDual).
  double residual_upper = 0.0;
  int worst_var = -1;                     ///< 1-based i of the largest |F_i . Y| (-1: m = 0)
  double radius = 0.0;                    ///< no feasible x with ||x||_1 < radius (0: none proved)
  bool certified = false;
  std::string message;
  std::string BriefReport() const;
};

struct RayVerification {
  std::vector<BlockVerification> blocks;  ///< bounds on lambda_min(sum_i d_i F_i^b)
  double min_bound = 0.0;
  double cost_upper = 0.0;                ///< rigorous upper bound on c^T d
  bool certified = false;
  std::string message;
  std::string BriefReport() const;
};

/// Proves what can be proved about x (size num_vars). Throws InputError on a size mismatch or
/// an ill-formed problem.
PrimalVerification VerifyPrimal(const SdpProblem& problem, const Eigen::VectorXd& x,
                                const VerificationOptions& options = VerificationOptions());

/// Checks a Farkas certificate Y (one matrix per block: size x size, or size x 1 / size x size
/// for diagonal blocks; only the upper triangle is read). Throws InputError on size mismatch.
DualVerification VerifyInfeasibility(const SdpProblem& problem, const std::vector<Eigen::MatrixXd>& y,
                                     const VerificationOptions& options = VerificationOptions());

/// Checks a dual point Y of an optimal answer: Y >= 0 proven block by block, F_0 . Y enclosed and
/// r >= max_i |F_i . Y - c_i| bounded rigorously (`certified` = Y >= 0 proven). Weak duality then
/// gives, for every feasible x, c^T x >= F_0 . Y - ||x||_1 r (so with r = 0, F_0 . Y is a
/// rigorous lower bound on the optimal value). `radius` is not used.
DualVerification VerifyDual(const SdpProblem& problem, const std::vector<Eigen::MatrixXd>& y,
                            const VerificationOptions& options = VerificationOptions());

/// Checks a primal ray d (size num_vars) proving dual infeasibility.
RayVerification VerifyDualInfeasibility(const SdpProblem& problem, const Eigen::VectorXd& d,
                                        const VerificationOptions& options = VerificationOptions());

namespace internal {
/// Assembles block b of sum_{i>=1} x_i F_i - (with_f0 ? F_0 : 0) in floating point as a full
/// symmetric matrix, and `radius` with |exact - computed| <= radius elementwise (rigorous).
void AssembleBlock(const SdpProblem& problem, int b, const Eigen::VectorXd& x, bool with_f0, Eigen::MatrixXd* value,
                   Eigen::MatrixXd* radius);
}  // namespace internal

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
