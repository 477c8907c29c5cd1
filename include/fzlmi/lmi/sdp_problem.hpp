#pragma once
/// @file
/// A block-diagonal LMI problem in SDPA's primal form (the exchange format of the LMI
/// core, ../shared/bench/SPEC.md):
///
///   minimise c^T x  subject to  F(x) = sum_{i=1..m} x_i F_i - F_0 >= 0,
///
/// with F_i = blkdiag(F_i^1, ..., F_i^nb). Each block stores only the coefficient
/// matrices that are nonzero on it, densely when the block is small or the
/// coefficient dense, as upper-triangle triplets otherwise (the big sparse blocks of
/// SDPLIB's truss and control problems). Diagonal (LP) blocks are SDPA's negative
/// block sizes: only their diagonal is stored.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::lmi {

/// One entry (row <= col, 0-based) of a symmetric coefficient matrix.
struct SymEntry {
  int row = 0;
  int col = 0;
  double value = 0.0;
};

/// The coefficient of variable `var` (0 stands for F_0) on one block.
struct BlockCoefficient {
  int var = 0;
  /// Full symmetric size x size matrix when non-empty; otherwise `entries` holds it.
  Eigen::MatrixXd dense;
  /// Upper-triangle entries (used when `dense` is empty). No duplicates.
  std::vector<SymEntry> entries;

  bool IsDense() const { return dense.size() > 0; }
};

/// One diagonal block of the LMI.
struct SdpBlock {
  int size = 0;
  /// An LP block: the constraint is diag(F(x)) >= 0 elementwise (SDPA negative size).
  bool diagonal = false;
  /// Coefficients sorted by `var`, each var at most once; var 0 is F_0 (may be absent = 0).
  std::vector<BlockCoefficient> coefficients;
  /// Optional label for reports ("grid point 17", "P - tI").
  std::string label;
};

/// minimise c^T x s.t. sum_i x_i F_i - F_0 >= 0 (SDPA primal form).
struct SdpProblem {
  /// Number of scalar decision variables m (x_1..x_m; stored 0-based as x[0..m-1]).
  int num_vars = 0;
  /// Cost vector, size num_vars.
  Eigen::VectorXd c;
  std::vector<SdpBlock> blocks;
};

}  // namespace fzlmi::lmi

FZLMI_PUBLIC_END
