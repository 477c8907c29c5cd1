#pragma once
/// @file
/// internal: the per-block dense kernels of the interior-point method (column-major
/// b x b matrices in caller-owned storage, so the iteration allocates nothing).

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <map>
#include <memory>

#include "sparse_schur.hpp"

namespace fzlmi::lmi::internal {

using MatMap = Eigen::Map<Eigen::MatrixXd>;
using CMatMap = Eigen::Map<const Eigen::MatrixXd>;

/// In-place Cholesky A = L L^T of a column-major n x n matrix (lower triangle written,
/// upper zeroed). Returns false if A is not numerically positive definite.
inline bool CholeskyInPlace(double* a, int n) {
  for (int j = 0; j < n; ++j) {
    double* cj = a + std::size_t(j) * n;
    double d = cj[j];
    for (int k = 0; k < j; ++k) {
      const double v = a[std::size_t(k) * n + j];
      d -= v * v;
    }
    if (!(d > 0.0)) return false;
    d = std::sqrt(d);
    cj[j] = d;
    for (int i = j + 1; i < n; ++i) {
      double s = cj[i];
      for (int k = 0; k < j; ++k) s -= a[std::size_t(k) * n + i] * a[std::size_t(k) * n + j];
      cj[i] = s / d;
    }
    for (int i = 0; i < j; ++i) cj[i] = 0.0;
  }
  return true;
}

/// Per-thread scratch: buffers sized for the largest block, and eigen-solvers per size.
struct Workspace {
  std::vector<double> h;  ///< the largest Stride() * num_vars of a dense block (Schur factors H_j)
  std::vector<double> t1, t2, t3, t4;
  std::vector<double> g;  ///< max_vars^2 (local Gram)
  std::map<int, std::unique_ptr<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>>> eig;
  SparseSchurScratch sparse;  ///< for blocks with sparse coefficients

  /// max_stride: the largest block's storage (n^2 dense, n for an LP block), what the
  /// scratch matrices must hold (not max_size^2: an LP block of 10^4 rows would need gigabytes).
  void Init(int max_size, std::size_t max_stride, int max_vars, const std::vector<int>& sizes, std::size_t h_size) {
    const std::size_t b2 = std::max<std::size_t>(max_stride, 1);
    h.assign(std::max<std::size_t>(h_size, 1), 0.0);
    sparse.Init(max_vars, max_size);
    t1.assign(b2, 0.0);
    t2.assign(b2, 0.0);
    t3.assign(b2, 0.0);
    t4.assign(b2, 0.0);
    g.assign(std::size_t(std::max(max_vars, 1)) * std::max(max_vars, 1), 0.0);
    for (int s : sizes) {
      if (!eig.count(s)) eig[s] = std::make_unique<Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>>(s);
    }
  }
  /// Smallest eigenvalue of the symmetric n x n matrix at s.
  double MinEigenvalue(const double* s, int n) {
    auto& es = *eig.at(n);
    es.compute(CMatMap(s, n, n), Eigen::EigenvaluesOnly);
    return es.eigenvalues()[0];
  }
};

}  // namespace fzlmi::lmi::internal
