#pragma once
/// @file
/// internal: the Schur complement (Newton) system M dx = rhs of the interior-point
/// method, M_ij = sum_blocks tr(F_i Z^-1 F_j Y). Dense (Eigen LLT, LDLT fallback) or
/// sparse (SuiteSparse CHOLMOD, symbolic analysis once, numeric factorisation per
/// iteration). Values are the lower triangle; blocks add into it through positions
/// computed once from the structure.

#include <Eigen/Core>
#include <Eigen/Cholesky>
#include <cstdint>
#include <memory>
#include <vector>

#include "sdp_layout.hpp"

namespace fzlmi::lmi::internal {

class SchurSystem {
 public:
  SchurSystem();
  ~SchurSystem();
  SchurSystem(const SchurSystem&) = delete;
  SchurSystem& operator=(const SchurSystem&) = delete;

  /// Sets up the pattern. `sparse` selects CHOLMOD.
  void Init(const SdpLayout& layout, bool sparse);
  bool sparse() const { return sparse_; }
  /// Number of stored values (lower triangle, dense: m*m column-major).
  std::size_t num_values() const { return num_values_; }
  /// Density of the lower-triangle pattern (nnz / (m(m+1)/2)).
  double density() const { return density_; }
  /// Offset into the values of local pair (p >= q) of block b: dense m*vars[q]+vars[p];
  /// sparse from a table.
  std::size_t Position(const SdpLayout& L, int b, int p, int q) const {
    if (!sparse_) {
      const int* v = &L.vars[L.blocks[b].var_begin];
      return std::size_t(v[q]) * std::size_t(m_) + std::size_t(v[p]);
    }
    return std::size_t(positions_[block_pos_[b] + std::size_t(p) * (p + 1) / 2 + q]);
  }
  std::size_t DiagonalPosition(int i) const { return diag_pos_[i]; }
  /// The values to assemble into (zeroed by the caller).
  double* values() { return sparse_ ? values_.data() : dense_.data(); }
  /// Factorises M (+ a small multiple of its diagonal's max if not positive definite).
  /// Returns false when even the regularised matrix does not factor. `regularised`
  /// tells whether a shift was used.
  bool Factor(bool* regularised);
  /// Solves with the last factorisation.
  void Solve(const Eigen::VectorXd& rhs, Eigen::VectorXd* x);
  /// (max / min pivot of the last Cholesky factor)^2, a cheap lower bound on cond(M)
  /// (dense LLT only; NaN otherwise).
  double PivotRatio() const;
  /// Dense only: use R^T R as the factor of M (R upper triangular, m x m, e.g. from a QR
  /// of a matrix H with M = H^T H). Solve() then refines against nothing (the caller
  /// refines against the operator). False if R has a zero or non-finite pivot.
  bool SetUpperFactor(const Eigen::Ref<const Eigen::MatrixXd>& r);
  /// Back to the factorisation Factor() computed (after SetUpperFactor).
  void RestorePreviousFactor() { kind_ = prev_kind_; use_ldlt_ = kind_ == 2; }
  /// How the last dense factorisation was obtained: 0 LLT, 1 LLT of a shifted M, 2 LDLT,
  /// 3 SetUpperFactor.
  int FactorKind() const { return kind_; }

 private:
  struct Cholmod;
  bool sparse_ = false;
  int m_ = 0;
  std::size_t num_values_ = 0;
  double density_ = 1.0;
  std::vector<double> values_;
  std::vector<std::size_t> diag_pos_;
  // sparse
  std::vector<std::size_t> block_pos_;
  std::vector<std::int64_t> positions_;
  std::unique_ptr<Cholmod> cm_;
  // dense
  Eigen::MatrixXd dense_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::LDLT<Eigen::MatrixXd> ldlt_;
  bool use_ldlt_ = false;
  int kind_ = 0, prev_kind_ = 0;
  std::vector<double> saved_diag_;
  Eigen::VectorXd refine_;
  Eigen::MatrixXd upper_;
};

/// The lower-triangle density of the Schur pattern, without building it.
double SchurDensity(const SdpLayout& layout);

}  // namespace fzlmi::lmi::internal
