#include "pd_engine.hpp"

#include "dense_kernels.hpp"
#include "sparse_schur.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <thread>

namespace fzlmi::lmi::internal {

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kScalars = 8;

double Dot(const double* a, const double* b, std::size_t n) {
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

Chunks MakeChunks(const SdpLayout& L, std::size_t values_per_partial) {
  const int nb = static_cast<int>(L.blocks.size());
  // At most 64 chunks, and at most ~32 MB of Schur partials.
  std::size_t cap = 64;
  if (values_per_partial > 0) cap = std::min<std::size_t>(cap, std::max<std::size_t>(1, (std::size_t(4) << 20) / values_per_partial));
  const int K = std::max(1, std::min<int>(nb, int(cap)));
  std::vector<double> work(nb);
  double total = 0.0;
  for (int b = 0; b < nb; ++b) {
    const double n = L.blocks[b].size, k = L.blocks[b].num_vars;
    if (L.blocks[b].sparse) {
      const LayoutBlock& blk = L.blocks[b];
      const double e = double(L.sp_ptr[blk.coef + blk.num_vars] - L.sp_ptr[blk.coef]);
      work[b] = 8 * n * n * n + e * (n + k);
    } else {
      work[b] = L.blocks[b].diagonal ? n * (k + 1) * (k + 1) : n * n * n * (k + 4) + k * k * n * n;
    }
    total += work[b];
  }
  Chunks c;
  c.begin.push_back(0);
  double acc = 0.0;
  for (int b = 0; b < nb; ++b) {
    acc += work[b];
    const int next = static_cast<int>(c.begin.size());
    if (next < K && acc >= total * next / K && b + 1 < nb) c.begin.push_back(b + 1);
  }
  c.begin.push_back(nb);
  if (nb == 0) c.begin = {0, 0};
  return c;
}

PdEngine::PdEngine(const SdpLayout& layout, const BarrierSolverOptions& options) : L(layout), opt(options) {
  threads_ = opt.num_threads > 0 ? opt.num_threads : int(std::max(1u, std::thread::hardware_concurrency()));
  bool sparse = false;
  if (opt.schur == SchurMethod::kSparse) {
    sparse = true;
  } else if (opt.schur == SchurMethod::kAuto && L.m >= opt.sparse_min_vars) {
    sparse = SchurDensity(L) <= opt.sparse_max_density;
  }
  schur_.Init(L, sparse);
  chunks_ = MakeChunks(L, schur_.num_values());
  threads_ = std::max(1, std::min(threads_, chunks_.count()));
  std::vector<int> sizes;
  for (const LayoutBlock& b : L.blocks) {
    if (!b.diagonal) sizes.push_back(b.size);
  }
  std::sort(sizes.begin(), sizes.end());
  sizes.erase(std::unique(sizes.begin(), sizes.end()), sizes.end());
  ws_.resize(threads_);
  // H_j of the dense blocks only (a sparse block's Schur part needs no H).
  std::size_t h_size = 1, max_stride = 1;
  for (const LayoutBlock& b : L.blocks) {
    if (!b.sparse) h_size = std::max(h_size, b.Stride() * std::size_t(b.num_vars));
    max_stride = std::max(max_stride, b.Stride());
  }
  for (auto& w : ws_) w.Init(L.max_size, max_stride, L.max_vars, sizes, h_size);
  const int K = chunks_.count();
  schur_partial_.assign(std::size_t(K) * schur_.num_values(), 0.0);
  vec_partial_.assign(std::size_t(K) * std::max(L.m, 1), 0.0);
  scal_partial_.assign(std::size_t(K) * kScalars, 0.0);
  ok_.assign(K, 1);
  mp_.assign(K, kInf);
  md_.assign(K, kInf);
  for (auto* v : {&Z, &Y, &R_, &LZ_, &LY_, &Zi_, &LI_, &dZ_, &dY_, &C_}) v->assign(L.total_mat, 0.0);
  x = Eigen::VectorXd::Zero(L.m);
  AY_ = rhs_ = dx_ = r_ = gw_ = ge_ = Eigen::VectorXd::Zero(L.m);
  // The Gram matrix <F_i, F_j> serves project_dual_direction only (an m x m factorisation:
  // seconds for the thousands of variables of a theta problem).
  if (opt.project_dual_direction) {
    gram_.Init(L, schur_.sparse());
    AssembleGram();
  }
}

// G_ij = sum_b <F_i^b, F_j^b> (a diagonal block's entries count once), in chunk order.
void PdEngine::AssembleGram() {
  const std::size_t nv = gram_.num_values();
  double* val = gram_.values();
  std::fill(val, val + nv, 0.0);
  for (std::size_t b = 0; b < L.blocks.size(); ++b) {
    const LayoutBlock& blk = L.blocks[b];
    const std::size_t st = blk.Stride();
    if (blk.sparse) {
      for (int q = 0; q < blk.num_vars; ++q) {
        for (int p = q; p < blk.num_vars; ++p) val[gram_.Position(L, int(b), p, q)] += SparseCoefDot(L, blk, p, q);
      }
      continue;
    }
    for (int q = 0; q < blk.num_vars; ++q) {
      const double* fq = &L.coef[blk.coef + std::size_t(q) * st];
      for (int p = q; p < blk.num_vars; ++p) {
        val[gram_.Position(L, int(b), p, q)] += Dot(&L.coef[blk.coef + std::size_t(p) * st], fq, st);
      }
    }
  }
  for (int i : L.unused_vars) val[gram_.DiagonalPosition(i)] = 1.0;
  bool reg = false;
  gram_ok_ = gram_.Factor(&reg);
}

// dY += sum_i w_i F_i with G w = r - A(dY): the least change that makes <F_i, dY> = r_i
// hold in floating point. Near the optimum Z^-1 is ill-conditioned and dY computed from
// it carries errors that would otherwise become a dual residual no step removes.
void PdEngine::ProjectDualDirection() {
  if (!gram_ok_) return;
  const int K = chunks_.count();
  DirectionDualError();  // ge_ = r - A(dY)
  gram_.Solve(ge_, &gw_);
  ParallelFor(K, threads_, [&](int k, int) {
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int* v = &L.vars[blk.var_begin];
      double* dy = &dY_[blk.mat];
      for (int j = 0; j < blk.num_vars; ++j) CoefAxpy(L, blk, j, gw_[v[j]], dy);
    }
  });
}

// ge_ = r - A(dY): how far the computed direction is from the dual Newton equation
// <F_i, dY> = r_i. Returns ||ge_||.
double PdEngine::DirectionDualError() {
  const int K = chunks_.count();
  const int m = L.m;
  std::fill(vec_partial_.begin(), vec_partial_.end(), 0.0);
  ParallelFor(K, threads_, [&](int k, int) {
    double* out = &vec_partial_[std::size_t(k) * m];
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int* v = &L.vars[blk.var_begin];
      for (int j = 0; j < blk.num_vars; ++j) out[v[j]] += CoefDot(L, blk, j, &dY_[blk.mat]);
    }
  });
  ge_ = r_;
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < m; ++i) ge_[i] -= vec_partial_[std::size_t(k) * m + i];
  }
  for (int i : L.unused_vars) ge_[i] = 0.0;
  return ge_.norm();
}

// Iterative refinement of the Newton direction against the operator itself, not against
// the assembled Schur matrix: dY(dx) is affine in dx with A(dY(dx)) = A(W) - M_true dx, so
// e = r - A(dY) = M_true dx - rhs is the residual of the true Newton system, evaluated
// from the very products that make the direction. dx -= M^-1 e (the same factor) and the
// directions are rebuilt; a step that does not reduce ||e|| is undone.
int PdEngine::RefineDirection(double sigma_mu, bool corrector, double* err_before, double* err_after) {
  double err = DirectionDualError();
  *err_before = err;
  int steps = 0;
  const double floor = 1e-3 * opt.feasibility_tolerance * (1.0 + L.c_norm);
  while (steps < opt.direction_refinement_steps && err > floor) {
    dx_save_ = dx_;
    schur_.Solve(ge_, &gw_);
    dx_ -= gw_;
    for (int i : L.unused_vars) dx_[i] = 0.0;
    Directions(sigma_mu, corrector);
    const double e2 = DirectionDualError();
    if (!(e2 < err)) {  // no gain: undo and stop
      dx_ = dx_save_;
      Directions(sigma_mu, corrector);
      DirectionDualError();
      break;
    }
    ++steps;
    const bool slow = !(e2 < 0.9 * err);
    err = e2;
    if (slow) break;
  }
  *err_after = err;
  return steps;
}

// The Schur factor without forming M: M = H^T H with H the stack of every block's
// vec(H_j) = vec(LZ^-1 F_j LY) (column j of H belongs to variable j), so the upper factor R
// of a Householder QR of H is a Cholesky factor of M computed from H, whose condition is
// the square root of M's (Golub, Van Loan, "Matrix Computations", 4th ed., sec. 5.3:
// QR versus the normal equations). Near the optimum of a degenerate problem cond(M)
// exceeds 1/eps, the assembled M is no longer numerically positive definite and its
// Cholesky fails; R from H still is a factor of a matrix within eps ||H||^2 of M in the
// backward sense, and the refinement against the operator (RefineDirection) converges at
// the rate eps cond(H) instead of eps cond(M). Rows are accumulated in a buffer and folded
// into R by QR of [R; rows] (a sequential, deterministic order). Used only when the
// Cholesky of the assembled M fails (dense path); costs about twice the assembly.
bool PdEngine::FactorSchurByQr() {
  const int m = L.m;
  if (m == 0) return false;
  std::size_t rows = L.unused_vars.size(), max_stride = 1;
  for (const LayoutBlock& blk : L.blocks) {
    if (blk.num_vars > 0) rows += blk.Stride();
    max_stride = std::max(max_stride, blk.Stride());
  }
  // The buffer holds the largest block's rows (n^2 for a dense block, n for an LP block: not
  // max_size^2, which for an LP block of 10^4 rows would be gigabytes).
  const std::size_t cap = std::max<std::size_t>(
      max_stride,
      std::min<std::size_t>(rows, std::max<std::size_t>(std::size_t(m), (std::size_t(8) << 20) / std::size_t(m))));
  if (qr_buf_.rows() != Eigen::Index(m + cap) || qr_buf_.cols() != m) qr_buf_.resize(Eigen::Index(m + cap), m);
  qr_buf_.setZero();
  Eigen::Index fill = 0;
  auto flush = [&]() {
    if (fill == 0) return;
    qr_.compute(qr_buf_.topRows(m + fill));
    const Eigen::MatrixXd& f = qr_.matrixQR();
    qr_buf_.topRows(m).setZero();
    const Eigen::Index k = std::min<Eigen::Index>(m, m + fill);
    qr_buf_.topRows(k).triangularView<Eigen::Upper>() = f.topRows(k).triangularView<Eigen::Upper>();
    qr_buf_.middleRows(m, fill).setZero();
    fill = 0;
  };
  Workspace& w = ws_[0];
  for (std::size_t bi = 0; bi < L.blocks.size(); ++bi) {
    const LayoutBlock& blk = L.blocks[bi];
    const int n = blk.size;
    const std::size_t st = blk.Stride();
    const int nvars = blk.num_vars;
    if (nvars == 0) continue;
    const double* z = &Z[blk.mat];
    const double* y = &Y[blk.mat];
    // Own buffers: the shared workspace's H is sized by the dense-storage blocks only, and
    // a block stored as entry lists (sparse coefficients) is expanded here, F_j by F_j.
    if (qr_h_.size() < st * std::size_t(nvars)) qr_h_.resize(st * std::size_t(nvars));
    if (qr_g_.size() < std::size_t(nvars) * std::size_t(nvars)) qr_g_.resize(std::size_t(nvars) * std::size_t(nvars));
    const double* coef = nullptr;
    if (blk.sparse) {
      if (qr_f_.size() < st * std::size_t(nvars)) qr_f_.resize(st * std::size_t(nvars));
      std::fill(qr_f_.begin(), qr_f_.begin() + std::ptrdiff_t(st * std::size_t(nvars)), 0.0);
      for (int j = 0; j < nvars; ++j) CoefAxpy(L, blk, j, 1.0, &qr_f_[std::size_t(j) * st]);
      coef = qr_f_.data();
    } else {
      coef = &L.coef[blk.coef];
    }
    MatMap H(qr_h_.data(), Eigen::Index(st), nvars);
    if (blk.diagonal) {
      for (int j = 0; j < nvars; ++j) {
        const double* f = coef + std::size_t(j) * st;
        for (int i = 0; i < n; ++i) H(i, j) = f[i] * std::sqrt(y[i] / z[i]);
      }
    } else {
      const bool good = DispatchSize(n, [&](auto tag) {
        using Kn = DenseKernels<decltype(tag)::value>;
        return Kn::Factor(z, y, &LZ_[blk.mat], &LY_[blk.mat], &Zi_[blk.mat], &LI_[blk.mat], coef, nvars, qr_h_.data(),
                          qr_g_.data(), w.t1.data(), w.t2.data(), n, false, 1.0);
      });
      if (!good) return false;
    }
    if (fill + Eigen::Index(st) > Eigen::Index(cap)) flush();
    const int* v = &L.vars[blk.var_begin];
    for (int j = 0; j < nvars; ++j) {
      for (std::size_t e = 0; e < st; ++e) qr_buf_(m + fill + Eigen::Index(e), v[j]) = H(Eigen::Index(e), j);
    }
    fill += Eigen::Index(st);
  }
  for (int i : L.unused_vars) {
    if (fill + 1 > Eigen::Index(cap)) flush();
    qr_buf_(m + fill, i) = 1.0;
    ++fill;
  }
  flush();
  return schur_.SetUpperFactor(qr_buf_.topRows(m));
}

// R = F(x) - Z, A(Y), and the scalar measures of the iterate.
void PdEngine::Measure() {
  const int K = chunks_.count();
  const int m = L.m;
  std::fill(vec_partial_.begin(), vec_partial_.end(), 0.0);
  ParallelFor(K, threads_, [&](int k, int t) {
    double* s = &scal_partial_[std::size_t(k) * kScalars];
    for (int i = 0; i < kScalars; ++i) s[i] = 0.0;
    double* ay = &vec_partial_[std::size_t(k) * m];
    double* fx = ws_[t].t1.data();
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const std::size_t st = blk.Stride();
      const double* f0 = &L.f0[blk.mat];
      const int* v = &L.vars[blk.var_begin];
      for (std::size_t e = 0; e < st; ++e) fx[e] = -f0[e];
      for (int j = 0; j < blk.num_vars; ++j) {
        const double xj = x[v[j]];
        if (xj != 0.0) CoefAxpy(L, blk, j, xj, fx);
        ay[v[j]] += CoefDot(L, blk, j, &Y[blk.mat]);
      }
      double rr = 0.0, rf = 0.0;
      for (std::size_t e = 0; e < st; ++e) {
        const double r = fx[e] - Z[blk.mat + e];
        R_[blk.mat + e] = r;
        rr += r * r;
        rf += (r + f0[e]) * (r + f0[e]);
      }
      s[0] += rr;
      s[1] += Dot(f0, &Y[blk.mat], st);
      s[2] += Dot(&Z[blk.mat], &Y[blk.mat], st);
      s[3] += rf;
    }
  });
  double tot[kScalars] = {0};
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < kScalars; ++i) tot[i] += scal_partial_[std::size_t(k) * kScalars + i];
  }
  AY_.setZero();
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < m; ++i) AY_[i] += vec_partial_[std::size_t(k) * m + i];
  }
  r_ = L.c - AY_;
  meas_.pres = std::sqrt(tot[0]) / (1.0 + L.f0_norm);
  meas_.dres = r_.norm() / (1.0 + L.c_norm);
  meas_.pobj = L.c.dot(x);
  meas_.dobj = tot[1];
  meas_.zy = tot[2];
  meas_.ray_res = std::sqrt(tot[3]);
  meas_.ay_norm = AY_.norm();
}

// Cholesky factors of Z (and Y), Z^-1, and the Schur complement into schur_.
// barrier: Y is not used; H_j = sqrt(w_b) LZ^-1 F_j LZ^-T (the log-det Hessian).
bool PdEngine::FactorBlocks(bool barrier) {
  const int K = chunks_.count();
  const std::size_t nv = schur_.num_values();
  std::vector<char>& ok = ok_;
  std::fill(ok.begin(), ok.end(), 1);
  const std::vector<double>* weights = barrier_weights_;
  ParallelFor(K, threads_, [&](int k, int t) {
    Workspace& w = ws_[t];
    double* part = &schur_partial_[std::size_t(k) * nv];
    std::fill(part, part + nv, 0.0);
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int n = blk.size;
      const std::size_t st = blk.Stride();
      const int nvars = blk.num_vars;
      const double wb = barrier ? (*weights)[b] : 1.0;
      double* lz = &LZ_[blk.mat];
      double* ly = &LY_[blk.mat];
      double* zi = &Zi_[blk.mat];
      const double* z = &Z[blk.mat];
      const double* y = &Y[blk.mat];
      MatMap H(w.h.data(), Eigen::Index(st), std::max(nvars, 1));
      if (blk.diagonal) {
        for (int i = 0; i < n; ++i) {
          if (!(z[i] > 0.0) || (!barrier && !(y[i] > 0.0))) {
            ok[k] = 0;
            return;
          }
          zi[i] = 1.0 / z[i];
          lz[i] = std::sqrt(z[i]);
          ly[i] = barrier ? 0.0 : std::sqrt(y[i]);
        }
        for (int j = 0; j < nvars; ++j) {
          const double* f = &L.coef[blk.coef + std::size_t(j) * st];
          for (int i = 0; i < n; ++i) {
            const double s = barrier ? std::sqrt(wb) * zi[i] : std::sqrt(y[i] * zi[i]);
            H(i, j) = f[i] * s;
          }
        }
      } else {
        // A sparse block: the factors here (no H), its Schur part by SparseSchurPart.
        const int dense_vars = blk.sparse ? 0 : nvars;
        const double* coef = blk.sparse ? nullptr : &L.coef[blk.coef];
        const bool good = DispatchSize(n, [&](auto tag) {
          using Kn = DenseKernels<decltype(tag)::value>;
          return Kn::Factor(z, y, lz, ly, zi, &LI_[blk.mat], coef, dense_vars, w.h.data(), w.g.data(), w.t1.data(),
                            w.t2.data(), n, barrier, wb);
        });
        if (!good) {
          ok[k] = 0;
          return;
        }
        if (blk.sparse) SparseSchurPart(L, blk, zi, barrier ? zi : y, barrier ? wb : 1.0, w.g.data(), w.t1.data(), w.t3.data(),
                                        &w.sparse);
      }
      if (nvars == 0) continue;
      MatMap G(w.g.data(), nvars, nvars);
      if (blk.diagonal) {
        G.noalias() = H.leftCols(nvars).transpose() * H.leftCols(nvars);
      }
      for (int q = 0; q < nvars; ++q) {
        for (int p = q; p < nvars; ++p) part[schur_.Position(L, b, p, q)] += G(p, q);
      }
    }
  });
  for (int k = 0; k < K; ++k) {
    if (!ok[k]) return false;
  }
  double* val = schur_.values();
  std::fill(val, val + nv, 0.0);
  for (int k = 0; k < K; ++k) {
    const double* part = &schur_partial_[std::size_t(k) * nv];
    for (std::size_t e = 0; e < nv; ++e) val[e] += part[e];
  }
  for (int i : L.unused_vars) val[schur_.DiagonalPosition(i)] = 1.0;
  return true;
}

// rhs_i = <F_i, W> - r_i with W = sigma_mu Z^-1 - Y - sym(Z^-1 (C + R Y)).
void PdEngine::Rhs(double sigma_mu, bool corrector, const Eigen::VectorXd& r) {
  const int K = chunks_.count();
  const int m = L.m;
  std::fill(vec_partial_.begin(), vec_partial_.end(), 0.0);
  ParallelFor(K, threads_, [&](int k, int t) {
    Workspace& w = ws_[t];
    double* out = &vec_partial_[std::size_t(k) * m];
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int n = blk.size;
      const double* zi = &Zi_[blk.mat];
      const double* y = &Y[blk.mat];
      const double* rr = &R_[blk.mat];
      const double* cc = &C_[blk.mat];
      double* W = w.t2.data();
      if (blk.diagonal) {
        for (int i = 0; i < n; ++i) {
          W[i] = sigma_mu * zi[i] - y[i] - zi[i] * ((corrector ? cc[i] : 0.0) + rr[i] * y[i]);
        }
      } else {
        DispatchSize(n, [&](auto tag) {
          DenseKernels<decltype(tag)::value>::RhsMatrix(sigma_mu, corrector, &LI_[blk.mat], &LY_[blk.mat], zi, y, rr, cc, W,
                                                        w.t1.data(), w.t3.data(), n);
        });
      }
      const int* v = &L.vars[blk.var_begin];
      for (int j = 0; j < blk.num_vars; ++j) out[v[j]] += CoefDot(L, blk, j, W);
    }
  });
  rhs_ = -r;
  for (int k = 0; k < K; ++k) {
    for (int i = 0; i < m; ++i) rhs_[i] += vec_partial_[std::size_t(k) * m + i];
  }
}

// dZ = sum dx_i F_i + R, dY = sigma_mu Z^-1 - Y - sym(Z^-1 (C + dZ Y)).
void PdEngine::Directions(double sigma_mu, bool corrector) {
  const int K = chunks_.count();
  ParallelFor(K, threads_, [&](int k, int t) {
    Workspace& w = ws_[t];
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int n = blk.size;
      const std::size_t st = blk.Stride();
      double* dz = &dZ_[blk.mat];
      double* dy = &dY_[blk.mat];
      const double* zi = &Zi_[blk.mat];
      const double* y = &Y[blk.mat];
      const double* cc = &C_[blk.mat];
      std::copy(&R_[blk.mat], &R_[blk.mat] + st, dz);
      const int* v = &L.vars[blk.var_begin];
      for (int j = 0; j < blk.num_vars; ++j) {
        const double d = dx_[v[j]];
        if (d == 0.0) continue;
        CoefAxpy(L, blk, j, d, dz);
      }
      if (blk.diagonal) {
        for (int i = 0; i < n; ++i) {
          dy[i] = sigma_mu * zi[i] - y[i] - zi[i] * ((corrector ? cc[i] : 0.0) + dz[i] * y[i]);
        }
      } else {
        DispatchSize(n, [&](auto tag) {
          DenseKernels<decltype(tag)::value>::DualDirection(sigma_mu, corrector, &LI_[blk.mat], &LY_[blk.mat], zi, y, dz, cc,
                                                            dy, w.t1.data(), w.t3.data(), n);
        });
      }
    }
  });
}

// Largest steps (up to the caps) keeping Z + a dZ and Y + a dY positive definite. Within
// a chunk, a block that stays definite at the chunk's running minimum (one Cholesky test)
// cannot lower it; only the others need an eigenvalue. Chunks are fixed, so the result
// does not depend on the thread count.
void PdEngine::StepMaxima(double cap_p, double cap_d, double* ap, double* ad) {
  const int K = chunks_.count();
  std::vector<double>& mp = mp_;
  std::vector<double>& md = md_;
  ParallelFor(K, threads_, [&](int k, int t) {
    Workspace& w = ws_[t];
    double run[2] = {cap_p, cap_d};
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int n = blk.size;
      for (int side = 0; side < 2; ++side) {
        const double* base = side == 0 ? &Z[blk.mat] : &Y[blk.mat];
        const double* dir = side == 0 ? &dZ_[blk.mat] : &dY_[blk.mat];
        const double* fac = side == 0 ? &LZ_[blk.mat] : &LY_[blk.mat];
        double& best = run[side];
        if (blk.diagonal) {
          for (int i = 0; i < n; ++i) {
            if (dir[i] < 0.0) best = std::min(best, -base[i] / dir[i]);
          }
          continue;
        }
        const bool definite = DispatchSize(n, [&](auto tag) {
          using Kn = DenseKernels<decltype(tag)::value>;
          if (Kn::DefiniteAt(base, dir, best, w.t3.data(), n)) return true;
          Kn::Congruence(fac, dir, w.t3.data(), w.t4.data(), n);
          return false;
        });
        if (definite) continue;
        MatMap S(w.t3.data(), n, n);
        const double lmin = w.MinEigenvalue(S.data(), n);
        if (lmin < 0.0) best = std::min(best, -1.0 / lmin);
      }
    }
    mp[k] = run[0];
    md[k] = run[1];
  });
  *ap = kInf;
  *ad = kInf;
  for (int k = 0; k < K; ++k) {
    *ap = std::min(*ap, mp[k]);
    *ad = std::min(*ad, md[k]);
  }
}

// Whether every block of Z + a dZ (side 0) or Y + a dY (side 1) passes the same Cholesky
// that the next iteration's factorisation runs on the same floating-point sums. The step
// maxima come from eigenvalues of L^-1 dZ L^-T, which for ill-conditioned iterates near the
// optimum can be a few ulps optimistic; this check makes "lost positive definiteness"
// impossible after a step (CSDP's linesearch backs off the same way).
bool PdEngine::DefiniteAfterStep(int side, double a) {
  const int K = chunks_.count();
  std::vector<char>& ok = ok_;
  ParallelFor(K, threads_, [&](int k, int t) {
    Workspace& w = ws_[t];
    ok[k] = 1;
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1] && ok[k]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const double* base = side == 0 ? &Z[blk.mat] : &Y[blk.mat];
      const double* dir = side == 0 ? &dZ_[blk.mat] : &dY_[blk.mat];
      if (blk.diagonal) {
        for (int i = 0; i < blk.size; ++i) {
          if (!(base[i] + a * dir[i] > 0.0)) ok[k] = 0;
        }
        continue;
      }
      const bool good = DispatchSize(blk.size, [&](auto tag) {
        return DenseKernels<decltype(tag)::value>::DefiniteAt(base, dir, a, w.t3.data(), blk.size);
      });
      if (!good) ok[k] = 0;
    }
  });
  for (int k = 0; k < K; ++k) {
    if (!ok[k]) return false;
  }
  return true;
}

void PdEngine::DirectionDots(double* dzy, double* zdy, double* dzdy) {
  const int K = chunks_.count();
  ParallelFor(K, threads_, [&](int k, int) {
    double* s = &scal_partial_[std::size_t(k) * kScalars];
    s[0] = s[1] = s[2] = 0.0;
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const std::size_t st = blk.Stride(), o = blk.mat;
      s[0] += Dot(&dZ_[o], &Y[o], st);
      s[1] += Dot(&Z[o], &dY_[o], st);
      s[2] += Dot(&dZ_[o], &dY_[o], st);
    }
  });
  *dzy = *zdy = *dzdy = 0.0;
  for (int k = 0; k < K; ++k) {
    *dzy += scal_partial_[std::size_t(k) * kScalars + 0];
    *zdy += scal_partial_[std::size_t(k) * kScalars + 1];
    *dzdy += scal_partial_[std::size_t(k) * kScalars + 2];
  }
}

// ---- The termination test, the centring and step rules (free: they read no block state) ----

SolverStatus StatusOf(PdStop stop) {
  switch (stop) {
    case PdStop::kConverged: return SolverStatus::kOptimal;
    case PdStop::kFarkasCertificate: return SolverStatus::kInfeasible;
    case PdStop::kPrimalRay: return SolverStatus::kUnbounded;
    case PdStop::kIterationLimit: return SolverStatus::kIterationLimit;
    case PdStop::kLostDefiniteness:
    case PdStop::kSchurFailure:
    case PdStop::kStalled: return SolverStatus::kNumericalFailure;
  }
  return SolverStatus::kNumericalFailure;
}

const char* MessageOf(PdStop stop) {
  switch (stop) {
    case PdStop::kConverged: return "converged: relative gap and residuals within tolerance";
    case PdStop::kFarkasCertificate:
      return "primal infeasible: a dual certificate Y with <F0,Y> = 1, A(Y) ~ 0 was found";
    case PdStop::kPrimalRay: return "dual infeasible: a primal ray x with c^T x = -1, sum x_i F_i >= 0 was found";
    case PdStop::kIterationLimit: return "iteration limit reached";
    case PdStop::kLostDefiniteness: return "an iterate lost positive definiteness (Cholesky of Z or Y failed)";
    case PdStop::kSchurFailure: return "the Schur complement could not be factorised";
    case PdStop::kStalled:
      return "stalled: no progress in gap or residuals (ill-posed or ill-conditioned near the optimum)";
  }
  return "?";
}

std::optional<PdStop> TestTermination(const PdMeasures& m, int it, const BarrierSolverOptions& opt) {
  if (m.pres <= opt.feasibility_tolerance && m.dres <= opt.feasibility_tolerance &&
      m.RelativeGap() <= opt.gap_tolerance && m.RelativeComplementarity() <= 10 * opt.gap_tolerance) {
    return PdStop::kConverged;
  }
  // Farkas certificate: Y with <F_0, Y> > 0 and A(Y) ~ 0 (primal infeasible).
  if (m.dobj > 0.0 && m.ay_norm / m.dobj <= opt.infeasibility_tolerance) return PdStop::kFarkasCertificate;
  // Primal ray: c^T x < 0 with sum x_i F_i = Z + (R + F_0), Z >= 0.
  if (m.pobj < 0.0 && m.ray_res / (-m.pobj) <= opt.infeasibility_tolerance) return PdStop::kPrimalRay;
  if (it >= opt.max_iterations) return PdStop::kIterationLimit;
  return std::nullopt;
}

bool WithinReducedTolerances(const PdMeasures& m, const BarrierSolverOptions& opt) {
  const double gap_tol = std::max(opt.inaccurate_gap_tolerance, opt.gap_tolerance);
  const double feas_tol = std::max(opt.inaccurate_feasibility_tolerance, opt.feasibility_tolerance);
  return m.RelativeGap() <= gap_tol && m.pres <= feas_tol && m.dres <= feas_tol &&
         m.RelativeComplementarity() <= 10 * gap_tol;
}

InitialPoint InfeasibleStart(const SdpLayout& L) {
  double gmax = 0.0;
  Eigen::VectorXd fsum = Eigen::VectorXd::Zero(L.m);
  for (const LayoutBlock& blk : L.blocks) {
    const std::size_t st = blk.Stride();
    const double sq = std::sqrt(double(blk.size));
    for (int j = 0; j < blk.num_vars; ++j) {
      const double fn = std::sqrt(CoefNorm2(L, blk, j));
      gmax = std::max(gmax, fn);
      fsum[L.vars[blk.var_begin + j]] += fn * sq;
    }
    gmax = std::max(gmax, std::sqrt(Dot(&L.f0[blk.mat], &L.f0[blk.mat], st)));
  }
  double yscale = 0.0;
  for (int i = 0; i < L.m; ++i) {
    if (fsum[i] > 0.0) yscale = std::max(yscale, (1.0 + std::abs(L.c[i])) / fsum[i]);
  }
  return {10.0 * (gmax > 0.0 ? gmax : 1.0), 10.0 * (yscale > 0.0 ? yscale : 1.0)};
}

double CentringParameter(double mu, double mu_aff, double ap, double ad) {
  const double expon = std::max(1.0, 3.0 * std::min(ap, ad) * std::min(ap, ad));
  const double sigma = mu > 0.0 ? std::pow(std::max(mu_aff, 0.0) / mu, expon) : 0.0;
  return std::clamp(sigma, 0.0, 1.0);
}

double StepFraction(double step_fraction, double ap, double ad) {
  return std::min(step_fraction + 0.5 * (1.0 - step_fraction), 0.9 + 0.09 * std::min(ap, ad));
}

bool StallMonitor::Stalled(double merit, double ap, double ad) {
  if (merit < best_merit * 0.999) {
    best_merit = merit;
    plateau = 0;
  } else {
    ++plateau;
  }
  tiny = std::max(ap, ad) < 1e-7 ? tiny + 1 : 0;
  return tiny >= kTiny || plateau >= kPlateau;
}

// ---- The steps of the primal-dual iteration ----

void PdEngine::SetInitialPoint(const InitialPoint& p) {
  std::fill(Z.begin(), Z.end(), 0.0);
  std::fill(Y.begin(), Y.end(), 0.0);
  for (const LayoutBlock& blk : L.blocks) {
    const int n = blk.size;
    for (int i = 0; i < n; ++i) {
      const std::size_t d = blk.diagonal ? std::size_t(i) : std::size_t(i) * n + i;
      Z[blk.mat + d] = p.eta;
      Y[blk.mat + d] = p.xi;
    }
  }
  x.setZero();
}

double PdEngine::Mu() const { return meas_.zy / double(std::max(1, L.total_dim)); }

void PdEngine::CopyMeasures(int iterations, PdOutcome* out) const {
  out->pobj = meas_.pobj;
  out->dobj = meas_.dobj;
  out->relgap = meas_.RelativeGap();
  out->pres = meas_.pres;
  out->dres = meas_.dres;
  out->iterations = iterations;
}

void PdEngine::KeepBest(int iteration, double merit) {
  if (!(merit < best_.merit)) return;
  best_.merit = merit;
  best_.x = x;
  best_.Z = Z;
  best_.Y = Y;
  best_.iteration = iteration;
}

void PdEngine::SolveDirection(double sigma_mu, bool corrector, double* err_before, double* err_after) {
  schur_.Solve(rhs_, &dx_);
  for (int i : L.unused_vars) dx_[i] = 0.0;
  Directions(sigma_mu, corrector);
  RefineDirection(sigma_mu, corrector, err_before, err_after);
}

PredictorStep PdEngine::ComputePredictor(PdOutcome* out) {
  PredictorStep p;
  auto t0 = Clock::now();
  if (!FactorBlocks(false)) {
    out->schur_s += Since(t0);
    p.failure = PdStop::kLostDefiniteness;
    return p;
  }
  out->schur_s += Since(t0);
  t0 = Clock::now();
  bool reg = false;
  const bool factored = schur_.Factor(&reg);
  out->factor_s += Since(t0);
  t0 = Clock::now();
  Rhs(0.0, false, r_);
  out->schur_s += Since(t0);
  t0 = Clock::now();
  if (factored) SolveDirection(0.0, false, &p.err_before, &p.err_after);
  // M not numerically positive definite (its Cholesky failed and a shifted M or an LDLT
  // stood in): try the factor from the QR of the stacked H, and keep the direction whose
  // error against the operator, ||r - A(dY)||, is smaller (docs/lmi-solver.md). Also
  // triggering on a large error of an unshifted LLT's direction was measured: no better
  // on SDPLIB (control5 then stalls at relative gap 1.0e-8).
  if (!schur_.sparse() && opt.schur_qr_fallback && (!factored || reg)) {
    dx_alt_ = dx_;
    if (FactorSchurByQr()) {
      double q0 = 0.0, q1 = 0.0;
      SolveDirection(0.0, false, &q0, &q1);
      if (q1 < p.err_after) {
        p.err_before = q0;
        p.err_after = q1;
        p.qr = true;
      } else {
        schur_.RestorePreviousFactor();
        dx_ = dx_alt_;
        Directions(0.0, false);
      }
    }
  }
  out->factor_s += Since(t0);
  if (!(p.err_after < kInf)) {
    p.failure = PdStop::kSchurFailure;
    return p;
  }
  t0 = Clock::now();
  if (opt.project_dual_direction && meas_.dres <= 1e-6) ProjectDualDirection();
  double apm, adm;
  StepMaxima(1.0, 1.0, &apm, &adm);
  p.ap = std::min(1.0, apm);
  p.ad = std::min(1.0, adm);
  out->line_s += Since(t0);
  return p;
}

double PdEngine::PredictedMu(const PredictorStep& p) {
  double dzy, zdy, dzdy;
  DirectionDots(&dzy, &zdy, &dzdy);
  const double n_dim = std::max(1, L.total_dim);
  return (meas_.zy + p.ap * dzy + p.ad * zdy + p.ap * p.ad * dzdy) / n_dim;
}

void PdEngine::SecondOrderTerm() {
  ParallelFor(chunks_.count(), threads_, [&](int k, int) {
    for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
      const LayoutBlock& blk = L.blocks[b];
      const int n = blk.size;
      if (blk.diagonal) {
        for (int i = 0; i < n; ++i) C_[blk.mat + i] = dZ_[blk.mat + i] * dY_[blk.mat + i];
      } else {
        DispatchSize(n, [&](auto tag) {
          DenseKernels<decltype(tag)::value>::Prod(&dZ_[blk.mat], &dY_[blk.mat], &C_[blk.mat], n, false);
        });
      }
    }
  });
}

CorrectorStep PdEngine::ComputeCorrector(double sigma_mu, PdOutcome* out) {
  CorrectorStep c;
  auto t0 = Clock::now();
  Rhs(sigma_mu, true, r_);
  out->schur_s += Since(t0);
  t0 = Clock::now();
  schur_.Solve(rhs_, &dx_);
  for (int i : L.unused_vars) dx_[i] = 0.0;
  out->factor_s += Since(t0);
  t0 = Clock::now();
  Directions(sigma_mu, true);
  c.refinement_steps = RefineDirection(sigma_mu, true, &c.err_before, &c.err_after);
  if (opt.project_dual_direction && meas_.dres <= 1e-6) ProjectDualDirection();
  out->line_s += Since(t0);
  return c;
}

StepPair PdEngine::StepLengths(double gamma) {
  double apm, adm;
  StepMaxima(1.0 / gamma, 1.0 / gamma, &apm, &adm);
  StepPair s{std::min(1.0, gamma * apm), std::min(1.0, gamma * adm)};
  for (int bt = 0; s.ap > 0.0 && !DefiniteAfterStep(0, s.ap); ++bt) s.ap = bt < 40 ? 0.8 * s.ap : 0.0;
  for (int bt = 0; s.ad > 0.0 && !DefiniteAfterStep(1, s.ad); ++bt) s.ad = bt < 40 ? 0.8 * s.ad : 0.0;
  return s;
}

void PdEngine::TakeStep(const StepPair& s) {
  x += s.ap * dx_;
  for (std::size_t e = 0; e < L.total_mat; ++e) {
    Z[e] += s.ap * dZ_[e];
    Y[e] += s.ad * dY_[e];
  }
}

PdOutcome PdEngine::EndUnconverged(PdStop stop, int iterations, PdOutcome* out) {
  Measure();
  if (best_.iteration >= 0 && meas_.Merit() > best_.merit) {
    x = best_.x;
    Z = best_.Z;
    Y = best_.Y;
    Measure();
  }
  CopyMeasures(iterations, out);
  out->status = StatusOf(stop);
  out->message = MessageOf(stop);
  // A stall or breakdown whose best iterate is within the reduced tolerances is an answer
  // to that accuracy.
  if (out->status == SolverStatus::kNumericalFailure && WithinReducedTolerances(meas_, opt)) {
    out->status = SolverStatus::kOptimalInaccurate;
    out->message += "; the best iterate meets the reduced tolerances (inaccurate_gap_tolerance, "
                    "inaccurate_feasibility_tolerance)";
  }
  return *out;
}

PdOutcome PdEngine::RunPrimalDual() {
  PdOutcome out;
  out.sparse = schur_.sparse();
  SetInitialPoint(InfeasibleStart(L));
  best_ = BestIterate();
  StallMonitor stall;
  StepPair last;
  double last_sigma = 0.0;
  for (int it = 0;; ++it) {
    auto t0 = Clock::now();
    Measure();
    out.line_s += Since(t0);
    CopyMeasures(it, &out);
    const double mu = Mu();
    const double merit = meas_.Merit();
    KeepBest(it, merit);
    if (opt.verbose) {
      std::fprintf(stderr,
                   "it %3d  pobj %+.10e  dobj %+.10e  relgap %.2e  pres %.2e  dres %.2e  mu %.2e  ap %.3f  ad %.3f  "
                   "sigma %.2e\n",
                   it, meas_.pobj, meas_.dobj, out.relgap, meas_.pres, meas_.dres, mu, last.ap, last.ad, last_sigma);
    }
    if (const std::optional<PdStop> stop = TestTermination(meas_, it, opt)) {
      if (*stop == PdStop::kIterationLimit) return EndUnconverged(*stop, it, &out);
      if (*stop == PdStop::kPrimalRay) ray = x / (-meas_.pobj);
      out.status = StatusOf(*stop);
      out.message = MessageOf(*stop);
      return out;
    }
    const PredictorStep pred = ComputePredictor(&out);
    if (pred.failure) return EndUnconverged(*pred.failure, it, &out);
    out.qr_factorisations += pred.qr;
    t0 = Clock::now();
    const double sigma = CentringParameter(mu, PredictedMu(pred), pred.ap, pred.ad);
    SecondOrderTerm();
    out.line_s += Since(t0);
    const CorrectorStep corr = ComputeCorrector(sigma * mu, &out);
    t0 = Clock::now();
    last = StepLengths(StepFraction(opt.step_fraction, pred.ap, pred.ad));
    last_sigma = sigma;
    if (opt.verbose) {
      const double sc = 1.0 + L.c_norm;
      std::fprintf(stderr, "        schur %d pivot ratio %.2e  dir err pred %.2e -> %.2e  corr %.2e -> %.2e (%d)\n",
                   schur_.FactorKind(), schur_.PivotRatio(), pred.err_before / sc, pred.err_after / sc,
                   corr.err_before / sc, corr.err_after / sc, corr.refinement_steps);
    }
    TakeStep(last);
    out.line_s += Since(t0);
    if (stall.Stalled(merit, last.ap, last.ad)) return EndUnconverged(PdStop::kStalled, it + 1, &out);
  }
}

bool PdEngine::SetSlackFromX() {
  bool all = true;
  for (std::size_t bi = 0; bi < L.blocks.size(); ++bi) {
    const LayoutBlock& blk = L.blocks[bi];
    const std::size_t st = blk.Stride();
    double* z = &Z[blk.mat];
    const double* f0 = &L.f0[blk.mat];
    for (std::size_t e = 0; e < st; ++e) z[e] = -f0[e];
    const int* v = &L.vars[blk.var_begin];
    for (int j = 0; j < blk.num_vars; ++j) CoefAxpy(L, blk, j, x[v[j]], z);
    double* lz = &LZ_[blk.mat];
    std::copy(z, z + st, lz);
    if (blk.diagonal) {
      for (int i = 0; i < blk.size; ++i) all = all && z[i] > 0.0;
    } else {
      all = all && CholeskyInPlace(lz, blk.size);
    }
  }
  return all;
}

double PdEngine::BlockLogDet(int b) {
  const LayoutBlock& blk = L.blocks[b];
  const double* z = &Z[blk.mat];
  double s = 0.0;
  if (blk.diagonal) {
    for (int i = 0; i < blk.size; ++i) s += std::log(z[i]);
    return s;
  }
  double* lz = &LZ_[blk.mat];
  std::copy(z, z + blk.Stride(), lz);
  if (!CholeskyInPlace(lz, blk.size)) return -kInf;
  for (int i = 0; i < blk.size; ++i) s += 2.0 * std::log(lz[std::size_t(i) * blk.size + i]);
  return s;
}

CentreOutcome PdEngine::Centre(const Eigen::VectorXd& lin, const std::vector<double>& weights, int max_steps,
                               int* iterations) {
  barrier_weights_ = &weights;
  const int nb = static_cast<int>(L.blocks.size());
  auto phi = [&](bool* feasible) {
    double s = lin.dot(x);
    *feasible = true;
    for (int b = 0; b < nb; ++b) {
      if (weights[b] == 0.0) continue;
      const double ld = BlockLogDet(b);
      if (!std::isfinite(ld)) {
        *feasible = false;
        return kInf;
      }
      s -= weights[b] * ld;
    }
    return s;
  };
  bool feas = false;
  if (!SetSlackFromX()) return CentreOutcome{SolverStatus::kNumericalFailure, "the starting point is not strictly feasible"};
  double f = phi(&feas);
  Eigen::VectorXd x0(L.m), g(L.m);
  for (int step = 0; step < max_steps; ++step) {
    ++*iterations;
    if (!FactorBlocks(true)) return CentreOutcome{SolverStatus::kNumericalFailure, "lost strict feasibility"};
    // Gradient: lin_i - sum_b w_b <F_i, Z_b^-1>.
    const int K = chunks_.count();
    const int m = L.m;
    std::fill(vec_partial_.begin(), vec_partial_.end(), 0.0);
    ParallelFor(K, threads_, [&](int k, int) {
      double* out = &vec_partial_[std::size_t(k) * m];
      for (int b = chunks_.begin[k]; b < chunks_.begin[k + 1]; ++b) {
        const LayoutBlock& blk = L.blocks[b];
        const int* v = &L.vars[blk.var_begin];
        for (int j = 0; j < blk.num_vars; ++j) out[v[j]] -= weights[b] * CoefDot(L, blk, j, &Zi_[blk.mat]);
      }
    });
    g = lin;
    for (int k = 0; k < K; ++k) {
      for (int i = 0; i < m; ++i) g[i] += vec_partial_[std::size_t(k) * m + i];
    }
    for (int i : L.unused_vars) g[i] = 0.0;
    bool reg = false;
    if (!schur_.Factor(&reg)) return CentreOutcome{SolverStatus::kNumericalFailure, "the barrier Hessian could not be factorised"};
    rhs_ = -g;
    schur_.Solve(rhs_, &dx_);
    const double dec2 = -g.dot(dx_);
    if (dec2 / 2.0 <= 1e-14 * std::max(1.0, std::abs(f))) {
      Measure();
      return {SolverStatus::kOptimal, "the Newton decrement is below tolerance"};
    }
    // Backtracking line search (Armijo), damped Newton.
    x0 = x;
    double s = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 60; ++ls) {
      x = x0 + s * dx_;
      if (SetSlackFromX()) {
        const double fn = phi(&feas);
        if (feas && fn <= f - 0.25 * s * dec2) {
          f = fn;
          accepted = true;
          break;
        }
      }
      s *= 0.5;
    }
    if (!accepted) {
      x = x0;
      SetSlackFromX();
      // No decrease at machine precision: x is the centre to working accuracy.
      Measure();
      if (dec2 / 2.0 <= 1e-8 * std::max(1.0, std::abs(f)))
        return {SolverStatus::kOptimal, "no decrease at machine precision: the centre to working accuracy"};
      return CentreOutcome{SolverStatus::kNumericalFailure, "the line search found no decrease"};
    }
    if (!x.allFinite() || x.lpNorm<Eigen::Infinity>() > 1e15)
      return CentreOutcome{SolverStatus::kUnbounded,
                          "the iterates diverge: the barrier has no minimiser (unbounded set or objective)"};
  }
  Measure();
  return CentreOutcome{SolverStatus::kIterationLimit, "Newton step limit reached"};
}

}  // namespace fzlmi::lmi::internal
