#pragma once
/// @file
/// internal: the Schur-complement part of a block whose coefficients are stored sparsely
/// (LayoutBlock::sparse), G_pq = s tr(F_p Zi F_q Y), computed from the entries of the F's
/// without forming H_j = LZ^-1 F_j LY (which costs b^3 per coefficient whatever its
/// sparsity). Per column q the cheaper of two exact formulas is taken, chosen from the
/// sparsity pattern alone (so the result does not depend on timing or threads):
///   - dense product: U = Zi F_q Y over the columns F_q touches, then G_pq = tr(F_p U)
///     from F_p's entries (b e_q + b^2 |cols(F_q)| + sum_p e_p operations);
///   - entry pairs: G_pq = sum F_p(a,b) F_q(c,d) Zi(b,c) Y(d,a) over the entries of both
///     (e_q sum_p e_p operations: rank-one max-cut or theta coefficients).
/// These are formulas F2 and F3 of Fujisawa, Kojima and Nakata, "Exploiting sparsity in
/// primal-dual interior-point methods for semidefinite programming", Math. Programming 79
/// (1997), the ones SDPA uses; CSDP uses the same idea.

#include <algorithm>
#include <cstddef>
#include <vector>

#include "sdp_layout.hpp"

namespace fzlmi::lmi::internal {

/// Scratch of SparseSchurPart, sized once (Init) so that the iteration allocates nothing.
struct SparseSchurScratch {
  std::vector<double> e, suffix;
  std::vector<int> cols;
  std::vector<char> touched;
  long long pair_columns = 0;     ///< columns q done by entry pairs (for tests)
  long long product_columns = 0;  ///< columns q done by the dense product
  void Init(int max_vars, int max_size) {
    e.assign(std::size_t(std::max(max_vars, 1)), 0.0);
    suffix.assign(std::size_t(std::max(max_vars, 1)) + 1, 0.0);
    cols.clear();
    cols.reserve(std::size_t(std::max(max_size, 1)));
    touched.assign(std::size_t(std::max(max_size, 1)), 0);
  }
};

/// <F_p, F_q> of two coefficients of a sparse block (sorted entry lists merged).
inline double SparseCoefDot(const SdpLayout& L, const LayoutBlock& blk, int p, int q) {
  std::size_t a = L.sp_ptr[blk.coef + p], ae = L.sp_ptr[blk.coef + p + 1];
  std::size_t b = L.sp_ptr[blk.coef + q], be = L.sp_ptr[blk.coef + q + 1];
  double s = 0.0;
  while (a < ae && b < be) {
    const int ca = L.sp_col[a], cb = L.sp_col[b], ra = L.sp_row[a], rb = L.sp_row[b];
    if (ca < cb || (ca == cb && ra < rb)) {
      ++a;
    } else if (cb < ca || (ca == cb && rb < ra)) {
      ++b;
    } else {
      const double v = L.sp_val[a] * L.sp_val[b];
      s += ra == ca ? v : 2.0 * v;
      ++a;
      ++b;
    }
  }
  return s;
}

/// Entries of coefficient j counted in both triangles (what the formulas' sums run over).
inline std::size_t SymmetricEntries(const SdpLayout& L, const LayoutBlock& blk, int j) {
  std::size_t e = 0;
  for (std::size_t k = L.sp_ptr[blk.coef + j]; k < L.sp_ptr[blk.coef + j + 1]; ++k) e += L.sp_row[k] == L.sp_col[k] ? 1 : 2;
  return e;
}

/// g[q * nvars + p] = s tr(F_p Zi F_q Y) for p >= q (column-major lower triangle). zi and y
/// are the block's b x b matrices (symmetric); t1 and t3 hold b^2 doubles each.
inline void SparseSchurPart(const SdpLayout& L, const LayoutBlock& blk, const double* zi, const double* y, double s,
                            double* g, double* t1, double* t3, SparseSchurScratch* scratch) {
  const int nv = blk.num_vars;
  const std::size_t n = std::size_t(blk.size);
  // Suffix sums of the entry counts: sum_{p >= q} e_p.
  std::vector<double>& suffix = scratch->suffix;
  std::vector<double>& e = scratch->e;
  suffix[nv] = 0.0;
  for (int j = nv - 1; j >= 0; --j) {
    e[j] = double(SymmetricEntries(L, blk, j));
    suffix[j] = suffix[j + 1] + e[j];
  }
  std::vector<int>& cols = scratch->cols;
  std::vector<char>& touched = scratch->touched;
  auto sym_entries = [&](int j, auto&& fn) {  // fn(row, col, value) over both triangles
    for (std::size_t k = L.sp_ptr[blk.coef + j]; k < L.sp_ptr[blk.coef + j + 1]; ++k) {
      const int r = L.sp_row[k], c = L.sp_col[k];
      fn(r, c, L.sp_val[k]);
      if (r != c) fn(c, r, L.sp_val[k]);
    }
  };
  for (int q = 0; q < nv; ++q) {
    cols.clear();
    sym_entries(q, [&](int, int c, double) {
      if (!touched[c]) {
        touched[c] = 1;
        cols.push_back(c);
      }
    });
    for (int c : cols) touched[c] = 0;
    const double dn = double(n);
    const double cost_product = dn * e[q] + dn * dn * double(cols.size()) + suffix[q];
    const double cost_pairs = e[q] * suffix[q];
    double* gq = g + std::size_t(q) * nv;
    if (cost_pairs <= cost_product) {
      ++scratch->pair_columns;
      for (int p = q; p < nv; ++p) {
        double acc = 0.0;
        sym_entries(p, [&](int a, int b, double v) {
          sym_entries(q, [&](int c, int d, double w) { acc += v * w * zi[std::size_t(c) * n + b] * y[std::size_t(a) * n + d]; });
        });
        gq[p] = s * acc;
      }
      continue;
    }
    ++scratch->product_columns;
    // T = Zi F_q on the touched columns d: T(:, d) = sum_c Zi(:, c) F_q(c, d).
    for (int d : cols) std::fill(t1 + std::size_t(d) * n, t1 + std::size_t(d + 1) * n, 0.0);
    sym_entries(q, [&](int c, int d, double w) {
      const double* zc = zi + std::size_t(c) * n;
      double* td = t1 + std::size_t(d) * n;
      for (std::size_t i = 0; i < n; ++i) td[i] += w * zc[i];
    });
    // U = T Y = sum_d T(:, d) Y(d, :), column by column (Y symmetric: Y(d, col) = Y(col, d)).
    std::fill(t3, t3 + n * n, 0.0);
    for (std::size_t col = 0; col < n; ++col) {
      double* u = t3 + col * n;
      for (int d : cols) {
        const double ydc = y[col * n + std::size_t(d)];
        if (ydc == 0.0) continue;
        const double* td = t1 + std::size_t(d) * n;
        for (std::size_t i = 0; i < n; ++i) u[i] += td[i] * ydc;
      }
    }
    for (int p = q; p < nv; ++p) {
      double acc = 0.0;
      sym_entries(p, [&](int a, int b, double v) { acc += v * t3[std::size_t(a) * n + b]; });  // F_p(a,b) U(b,a)
      gq[p] = s * acc;
    }
  }
}

}  // namespace fzlmi::lmi::internal
