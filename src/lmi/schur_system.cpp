#include "schur_system.hpp"

#include <cholmod.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "fzlmi/core/error.hpp"

namespace fzlmi::lmi::internal {

struct SchurSystem::Cholmod {
  cholmod_common common;
  cholmod_sparse* A = nullptr;
  cholmod_factor* L = nullptr;
  cholmod_dense* B = nullptr;
  cholmod_dense* X = nullptr;
  cholmod_dense* Y = nullptr;
  cholmod_dense* E = nullptr;
  Cholmod() {
    cholmod_start(&common);
    common.print = 0;
    common.error_handler = nullptr;
  }
  ~Cholmod() {
    if (L) cholmod_free_factor(&L, &common);
    if (A) {
      A->x = nullptr;  // our SchurSystem::values_
      cholmod_free_sparse(&A, &common);
    }
    if (B) cholmod_free_dense(&B, &common);
    if (X) cholmod_free_dense(&X, &common);
    if (Y) cholmod_free_dense(&Y, &common);
    if (E) cholmod_free_dense(&E, &common);
    cholmod_finish(&common);
  }
};

SchurSystem::SchurSystem() = default;
SchurSystem::~SchurSystem() = default;

namespace {

// For each column j, the sorted rows i >= j of the pattern (diagonal always present).
std::vector<std::vector<int>> Pattern(const SdpLayout& L) {
  std::vector<std::vector<int>> cols(L.m);
  for (int j = 0; j < L.m; ++j) cols[j].push_back(j);
  for (const LayoutBlock& b : L.blocks) {
    const int* v = &L.vars[b.var_begin];
    for (int p = 0; p < b.num_vars; ++p) {
      for (int q = 0; q < p; ++q) cols[v[q]].push_back(v[p]);
    }
  }
  for (auto& c : cols) {
    std::sort(c.begin(), c.end());
    c.erase(std::unique(c.begin(), c.end()), c.end());
  }
  return cols;
}

}  // namespace

double SchurDensity(const SdpLayout& L) {
  if (L.m == 0) return 1.0;
  std::size_t nnz = 0;
  for (const auto& c : Pattern(L)) nnz += c.size();
  return double(nnz) / (double(L.m) * (L.m + 1) / 2.0);
}

void SchurSystem::Init(const SdpLayout& L, bool sparse) {
  sparse_ = sparse;
  m_ = L.m;
  diag_pos_.assign(m_, 0);
  if (!sparse_) {
    dense_.setZero(m_, m_);
    llt_ = Eigen::LLT<Eigen::MatrixXd>(m_);
    ldlt_ = Eigen::LDLT<Eigen::MatrixXd>(m_);
    num_values_ = std::size_t(m_) * m_;
    values_.clear();
    for (int i = 0; i < m_; ++i) diag_pos_[i] = std::size_t(i) * m_ + i;
    density_ = SchurDensity(L);
    saved_diag_.assign(m_, 0.0);
    return;
  }
  const auto cols = Pattern(L);
  std::vector<std::size_t> colptr(m_ + 1, 0);
  for (int j = 0; j < m_; ++j) colptr[j + 1] = colptr[j] + cols[j].size();
  num_values_ = colptr[m_];
  density_ = m_ > 0 ? double(num_values_) / (double(m_) * (m_ + 1) / 2.0) : 1.0;
  values_.assign(num_values_, 0.0);
  for (int j = 0; j < m_; ++j) diag_pos_[j] = colptr[j];  // rows sorted: diagonal first
  block_pos_.assign(L.blocks.size(), 0);
  std::size_t total = 0;
  for (std::size_t b = 0; b < L.blocks.size(); ++b) {
    block_pos_[b] = total;
    const std::size_t n = L.blocks[b].num_vars;
    total += n * (n + 1) / 2;
  }
  positions_.assign(total, 0);
  for (std::size_t b = 0; b < L.blocks.size(); ++b) {
    const LayoutBlock& blk = L.blocks[b];
    const int* v = &L.vars[blk.var_begin];
    for (int p = 0; p < blk.num_vars; ++p) {
      for (int q = 0; q <= p; ++q) {
        const auto& c = cols[v[q]];
        const auto it = std::lower_bound(c.begin(), c.end(), v[p]);
        positions_[block_pos_[b] + std::size_t(p) * (p + 1) / 2 + q] =
            std::int64_t(colptr[v[q]] + std::size_t(it - c.begin()));
      }
    }
  }
  cm_ = std::make_unique<Cholmod>();
  cholmod_common* c = &cm_->common;
  c->supernodal = CHOLMOD_AUTO;
  cm_->A = cholmod_allocate_sparse(m_, m_, num_values_, 1, 1, -1, CHOLMOD_REAL, c);
  if (!cm_->A) throw NumericalError("CHOLMOD: cannot allocate the Schur matrix");
  int* Ap = static_cast<int*>(cm_->A->p);
  int* Ai = static_cast<int*>(cm_->A->i);
  for (int j = 0; j <= m_; ++j) Ap[j] = int(colptr[j]);
  for (int j = 0; j < m_; ++j) {
    for (std::size_t k = 0; k < cols[j].size(); ++k) Ai[colptr[j] + k] = cols[j][k];
  }
  // CHOLMOD works on our values in place.
  cm_->A->x = cholmod_free(num_values_, sizeof(double), cm_->A->x, c);
  cm_->A->x = values_.data();
  cm_->L = cholmod_analyze(cm_->A, c);
  if (!cm_->L) throw NumericalError("CHOLMOD: symbolic analysis failed");
  cm_->B = cholmod_allocate_dense(m_, 1, m_, CHOLMOD_REAL, c);
  saved_diag_.assign(m_, 0.0);
}

bool SchurSystem::Factor(bool* regularised) {
  *regularised = false;
  if (!sparse_) {
    double maxd = 0.0;
    for (int i = 0; i < m_; ++i) maxd = std::max(maxd, dense_(i, i));
    use_ldlt_ = false;
    kind_ = 0;
    llt_.compute(dense_);
    if (llt_.info() == Eigen::Success) return true;
    *regularised = true;
    // Shift a copy of the diagonal only; dense_ keeps the true M for refinement.
    for (int i = 0; i < m_; ++i) saved_diag_[i] = dense_(i, i);
    bool ok = false;
    for (double shift : {1e-12, 1e-10, 1e-8}) {
      for (int i = 0; i < m_; ++i) dense_(i, i) = saved_diag_[i] + shift * std::max(maxd, 1e-300);
      llt_.compute(dense_);
      if (llt_.info() == Eigen::Success) {
        kind_ = 1;
        ok = true;
        break;
      }
    }
    if (!ok) {
      for (int i = 0; i < m_; ++i) dense_(i, i) = saved_diag_[i];
      ldlt_.compute(dense_);
      use_ldlt_ = true;
      kind_ = 2;
      return ldlt_.info() == Eigen::Success;
    }
    for (int i = 0; i < m_; ++i) dense_(i, i) = saved_diag_[i];
    return true;
  }
  cholmod_common* c = &cm_->common;
  double maxd = 0.0;
  for (int i = 0; i < m_; ++i) maxd = std::max(maxd, values_[diag_pos_[i]]);
  cholmod_factorize(cm_->A, cm_->L, c);
  if (c->status == CHOLMOD_OK && cm_->L->minor == std::size_t(m_)) return true;
  *regularised = true;
  for (double shift : {1e-12, 1e-10, 1e-8, 1e-6}) {
    for (int i = 0; i < m_; ++i) values_[diag_pos_[i]] += shift * std::max(maxd, 1e-300);
    c->status = CHOLMOD_OK;
    cholmod_factorize(cm_->A, cm_->L, c);
    if (c->status == CHOLMOD_OK && cm_->L->minor == std::size_t(m_)) return true;
  }
  return false;
}

double SchurSystem::PivotRatio() const {
  if (!sparse_ && kind_ == 3 && m_ > 0) {
    const auto d = upper_.diagonal().cwiseAbs();
    const double r = d.maxCoeff() / d.minCoeff();
    return r * r;
  }
  if (sparse_ || use_ldlt_ || m_ == 0) return std::numeric_limits<double>::quiet_NaN();
  const auto d = llt_.matrixLLT().diagonal();
  const double r = d.maxCoeff() / d.minCoeff();
  return r * r;
}

bool SchurSystem::SetUpperFactor(const Eigen::Ref<const Eigen::MatrixXd>& r) {
  if (sparse_ || r.rows() != m_ || r.cols() != m_) return false;
  for (int i = 0; i < m_; ++i) {
    if (!std::isfinite(r(i, i)) || r(i, i) == 0.0) return false;
  }
  if (upper_.rows() != m_) upper_.resize(m_, m_);
  upper_ = r;
  if (kind_ != 3) prev_kind_ = kind_;
  kind_ = 3;
  use_ldlt_ = false;
  return true;
}

void SchurSystem::Solve(const Eigen::VectorXd& rhs, Eigen::VectorXd* x) {
  if (!sparse_ && kind_ == 3) {
    *x = rhs;
    upper_.triangularView<Eigen::Upper>().transpose().solveInPlace(*x);
    upper_.triangularView<Eigen::Upper>().solveInPlace(*x);
    return;
  }
  if (!sparse_) {
    auto solve = [&](Eigen::VectorXd* v) {
      if (use_ldlt_) {
        *v = ldlt_.solve(*v);
      } else {
        llt_.solveInPlace(*v);
      }
    };
    *x = rhs;
    solve(x);
    // Two steps of iterative refinement against the unshifted M: near the optimum M is
    // ill-conditioned and the dual residual <F_i, dY> = r_i depends on an accurate dx.
    if (refine_.size() != m_) refine_.resize(m_);
    for (int step = 0; step < 2; ++step) {
      refine_.noalias() = rhs - dense_.selfadjointView<Eigen::Lower>() * (*x);
      solve(&refine_);
      *x += refine_;
    }
    return;
  }
  cholmod_common* c = &cm_->common;
  std::memcpy(cm_->B->x, rhs.data(), sizeof(double) * std::size_t(m_));
  cholmod_solve2(CHOLMOD_A, cm_->L, cm_->B, nullptr, &cm_->X, nullptr, &cm_->Y, &cm_->E, c);
  std::memcpy(x->data(), cm_->X->x, sizeof(double) * std::size_t(m_));
}

}  // namespace fzlmi::lmi::internal
