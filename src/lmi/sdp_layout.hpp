#pragma once
/// @file
/// internal: the solver's own storage of an SdpProblem. Every block keeps, contiguously,
/// only the coefficient matrices that are nonzero on it (dense b x b, column-major; a
/// diagonal block keeps b numbers per coefficient), scaled so that the solver's problem
/// does not depend on the units of the data:
///
///   x_i = s0 d_i xbar_i,  Fbar_i = d_i F_i (d_i = 1/||F_i||_F),  Fbar_0 = F_0 / s0,
///   cbar = (d .* c) / sc,  Z = s0 Zbar,  Y = sc Ybar,  c^T x = s0 sc cbar^T xbar.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"

namespace fzlmi::lmi::internal {

struct LayoutBlock {
  int size = 0;
  bool diagonal = false;
  /// The coefficients are kept as lists of lower-triangle entries (SdpLayout::sp_*), not
  /// as dense matrices: large blocks whose F_i have few nonzeros (max-cut, Lovasz theta,
  /// sparse control data), where dense storage costs m b^2 memory and the dense Schur
  /// assembly m b^3 time.
  bool sparse = false;
  int num_vars = 0;        ///< coefficient matrices stored (F_0 not counted)
  int var_begin = 0;       ///< into SdpLayout::vars
  std::size_t coef = 0;    ///< dense: into SdpLayout::coef, num_vars * Stride(); sparse: into sp_ptr
  std::size_t mat = 0;     ///< into per-block matrix arrays (Stride() doubles); F_0 too
  /// Doubles per matrix of this block: size^2, or size for a diagonal block.
  std::size_t Stride() const { return diagonal ? std::size_t(size) : std::size_t(size) * size; }
};

struct SdpLayout {
  int m = 0;  ///< variables
  std::vector<LayoutBlock> blocks;
  std::vector<int> vars;      ///< 0-based variable indices, per block, ascending
  std::vector<double> coef;   ///< scaled coefficient matrices (dense blocks)
  /// Sparse blocks: coefficient j of block b is entries sp_ptr[b.coef + j] .. sp_ptr[b.coef + j + 1]
  /// of (sp_row, sp_col, sp_val), lower triangle (row >= col), sorted by column then row.
  std::vector<std::size_t> sp_ptr;
  std::vector<int> sp_row, sp_col;
  std::vector<double> sp_val;
  std::vector<double> f0;     ///< scaled F_0, total_mat doubles
  Eigen::VectorXd c;          ///< scaled cost
  Eigen::VectorXd d;          ///< variable scaling
  double s0 = 1.0;            ///< F_0 scaling
  double sc = 1.0;            ///< cost scaling
  std::size_t total_mat = 0;  ///< sum of Stride()
  int total_dim = 0;          ///< sum of block sizes (the barrier parameter's n)
  int max_size = 0;
  int max_vars = 0;
  /// Variables that appear on no block.
  std::vector<int> unused_vars;
  double f0_norm = 0.0;  ///< ||Fbar_0||_F
  double c_norm = 0.0;   ///< ||cbar||
};

/// A variable scaling (d, s0, sc as above) fixed from outside: block generation solves its
/// relaxations in the whole problem's scaling, so that the tolerances (relative gap,
/// residuals) mean the same as in a solve of the whole problem.
struct LayoutScaling {
  Eigen::VectorXd d;
  double s0 = 1.0;
  double sc = 1.0;
};

/// The scaling BuildLayout(p) would use, from the Frobenius norms of p's coefficients:
/// norm2[i] = sum_b ||F_i^b||_F^2 (i = 1..m), f0_norm2 = sum_b ||F_0^b||_F^2.
LayoutScaling ScalingFromNorms(const Eigen::VectorXd& c, const Eigen::VectorXd& norm2, double f0_norm2);

/// Builds the layout. With `scale` false, d = 1, s0 = sc = 1 (kept for tests); with `fixed`,
/// that scaling instead of p's own.
SdpLayout BuildLayout(const SdpProblem& p, bool scale = true, const LayoutScaling* fixed = nullptr,
                      CoefficientStorage storage = CoefficientStorage::kAuto);

/// Whether kAuto stores a non-diagonal block of this size with `lower_nonzeros` entries in
/// the lower triangles of its `num_vars` coefficients sparsely.
bool PreferSparseCoefficients(int size, int num_vars, std::size_t lower_nonzeros);

// ---- access to coefficient j of a block, whatever its storage ----
// X is the block's full matrix (b x b column-major, or b numbers for a diagonal block).

/// <F_j, X> (for a sparse block: off-diagonal entries count X(r, c) + X(c, r)).
inline double CoefDot(const SdpLayout& L, const LayoutBlock& blk, int j, const double* X) {
  if (!blk.sparse) {
    const std::size_t st = blk.Stride();
    const double* f = &L.coef[blk.coef + std::size_t(j) * st];
    double s = 0.0;
    for (std::size_t i = 0; i < st; ++i) s += f[i] * X[i];
    return s;
  }
  const std::size_t n = std::size_t(blk.size);
  double s = 0.0;
  for (std::size_t e = L.sp_ptr[blk.coef + j]; e < L.sp_ptr[blk.coef + j + 1]; ++e) {
    const std::size_t r = std::size_t(L.sp_row[e]), c = std::size_t(L.sp_col[e]);
    s += r == c ? L.sp_val[e] * X[c * n + r] : L.sp_val[e] * (X[c * n + r] + X[r * n + c]);
  }
  return s;
}

/// X += a F_j.
inline void CoefAxpy(const SdpLayout& L, const LayoutBlock& blk, int j, double a, double* X) {
  if (!blk.sparse) {
    const std::size_t st = blk.Stride();
    const double* f = &L.coef[blk.coef + std::size_t(j) * st];
    for (std::size_t i = 0; i < st; ++i) X[i] += a * f[i];
    return;
  }
  const std::size_t n = std::size_t(blk.size);
  for (std::size_t e = L.sp_ptr[blk.coef + j]; e < L.sp_ptr[blk.coef + j + 1]; ++e) {
    const std::size_t r = std::size_t(L.sp_row[e]), c = std::size_t(L.sp_col[e]);
    const double v = a * L.sp_val[e];
    X[c * n + r] += v;
    if (r != c) X[r * n + c] += v;
  }
}

/// ||F_j||_F^2.
inline double CoefNorm2(const SdpLayout& L, const LayoutBlock& blk, int j) {
  if (!blk.sparse) {
    const std::size_t st = blk.Stride();
    const double* f = &L.coef[blk.coef + std::size_t(j) * st];
    double s = 0.0;
    for (std::size_t i = 0; i < st; ++i) s += f[i] * f[i];
    return s;
  }
  double s = 0.0;
  for (std::size_t e = L.sp_ptr[blk.coef + j]; e < L.sp_ptr[blk.coef + j + 1]; ++e) {
    const double v = L.sp_val[e];
    s += L.sp_row[e] == L.sp_col[e] ? v * v : 2.0 * v * v;
  }
  return s;
}

}  // namespace fzlmi::lmi::internal
