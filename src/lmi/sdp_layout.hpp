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

#include "fzlmi/lmi/sdp_problem.hpp"

namespace fzlmi::lmi::internal {

struct LayoutBlock {
  int size = 0;
  bool diagonal = false;
  int num_vars = 0;        ///< coefficient matrices stored (F_0 not counted)
  int var_begin = 0;       ///< into SdpLayout::vars
  std::size_t coef = 0;    ///< into SdpLayout::coef: num_vars * Stride()
  std::size_t mat = 0;     ///< into per-block matrix arrays (Stride() doubles); F_0 too
  /// Doubles per matrix of this block: size^2, or size for a diagonal block.
  std::size_t Stride() const { return diagonal ? std::size_t(size) : std::size_t(size) * size; }
};

struct SdpLayout {
  int m = 0;  ///< variables
  std::vector<LayoutBlock> blocks;
  std::vector<int> vars;      ///< 0-based variable indices, per block, ascending
  std::vector<double> coef;   ///< scaled coefficient matrices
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
SdpLayout BuildLayout(const SdpProblem& p, bool scale = true, const LayoutScaling* fixed = nullptr);

}  // namespace fzlmi::lmi::internal
