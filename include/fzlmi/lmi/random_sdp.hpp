#pragma once
/// @file
/// Random many-block SDP problems with a known answer type, for tests against peer solvers
/// (CSDP on the same SDPA file) and for the verification tests. Deterministic for a seed on
/// every platform (a 64-bit Mersenne Twister with its own mapping to doubles, no
/// std::uniform_*_distribution).
///
/// Constructions (SDPA primal form: minimise c^T x s.t. F(x) = sum x_i F_i - F_0 >= 0):
/// - kFeasible: x0 random, S = blkdiag(S_b) positive definite random, F_0 = sum x0_i F_i - S, so
///   F(x0) = S > 0 (primal strictly feasible); Y0 > 0 random and c_i = F_i . Y0 (dual strictly
///   feasible). Both strictly feasible: the optimum is attained with a zero duality gap.
/// - kInfeasible: Y0 > 0 random; each F_i is made orthogonal to Y0 by subtracting a multiple of
///   Y0 on one block ("home" block of i), and F_0 = R + beta Y0 with F_0 . Y0 > 0; then Y0 is a
///   Farkas certificate: no x satisfies F(x) >= 0 (up to the rounding of the data).
/// - kUnbounded: primal strictly feasible as in kFeasible, and a ray d with
///   sum d_i F_i = P >= 0 (P random PSD, F_m solved for) and c^T d = -1: c^T x is unbounded
///   below (the dual is infeasible).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

struct RandomSdpOptions {
  enum class Kind { kFeasible, kInfeasible, kUnbounded };
  Kind kind = Kind::kFeasible;
  int num_vars = 5;
  int num_blocks = 20;
  int min_block_size = 1;
  int max_block_size = 6;
  /// Fraction of the blocks that are diagonal (LP) blocks.
  double diagonal_fraction = 0.1;
  /// Probability that a variable has a coefficient on a block (every variable gets at least one).
  double var_density = 0.5;
  /// Probability that an upper-triangle entry of a coefficient is nonzero.
  double entry_density = 0.7;
  /// All data (F_i, F_0, c) are multiplied by this.
  double scale = 1.0;
  std::uint64_t seed = 1;

  bool IsValid(std::string* why) const;
};

struct RandomSdp {
  SdpProblem problem;
  RandomSdpOptions::Kind kind = RandomSdpOptions::Kind::kFeasible;
  Eigen::VectorXd x0;               ///< strictly feasible point (feasible, unbounded kinds)
  std::vector<Eigen::MatrixXd> y0;  ///< dual strictly feasible point / Farkas certificate
  Eigen::VectorXd ray;              ///< primal ray (unbounded kind)
};

/// Throws InputError when the options are invalid.
RandomSdp GenerateRandomSdp(const RandomSdpOptions& options);

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
