#include "sdp_layout.hpp"

#include <algorithm>
#include <cmath>

namespace fzlmi::lmi::internal {

namespace {

// Writes coefficient k of block b (full b x b column-major, or the diagonal) to out.
void Densify(const SdpBlock& b, const BlockCoefficient& k, double* out) {
  const int n = b.size;
  if (b.diagonal) {
    for (int i = 0; i < n; ++i) out[i] = 0.0;
    if (k.IsDense()) {
      for (int i = 0; i < n; ++i) out[i] = k.dense(i, i);
    } else {
      for (const SymEntry& e : k.entries) out[e.row] += e.value;  // validated: row == col
    }
    return;
  }
  Eigen::Map<Eigen::MatrixXd> m(out, n, n);
  if (k.IsDense()) {
    m = k.dense;
  } else {
    m.setZero();
    for (const SymEntry& e : k.entries) {
      m(e.row, e.col) = e.value;
      m(e.col, e.row) = e.value;
    }
  }
}

// Coefficient k of block b as lower-triangle entries (row >= col), sorted by column then
// row, zeros dropped; a repeated position keeps its last value, as Densify does.
void LowerEntries(const SdpBlock& b, const BlockCoefficient& k, std::vector<std::pair<std::pair<int, int>, double>>* out) {
  out->clear();
  const int n = b.size;
  if (k.IsDense()) {
    for (int c = 0; c < n; ++c)
      for (int r = c; r < n; ++r)
        if (k.dense(r, c) != 0.0) out->push_back({{c, r}, k.dense(r, c)});
    return;
  }
  for (const SymEntry& e : k.entries) out->push_back({{std::min(e.row, e.col), std::max(e.row, e.col)}, e.value});
  std::stable_sort(out->begin(), out->end(), [](const auto& a, const auto& c) { return a.first < c.first; });
  std::size_t w = 0;
  for (std::size_t i = 0; i < out->size(); ++i) {
    if (w > 0 && (*out)[w - 1].first == (*out)[i].first) {
      (*out)[w - 1].second = (*out)[i].second;
    } else {
      (*out)[w++] = (*out)[i];
    }
  }
  out->resize(w);
  out->erase(std::remove_if(out->begin(), out->end(), [](const auto& a) { return a.second == 0.0; }), out->end());
}

std::size_t LowerNonzeros(const SdpBlock& b, const BlockCoefficient& k) {
  if (!k.IsDense()) return k.entries.size();
  std::size_t nz = 0;
  for (int c = 0; c < b.size; ++c)
    for (int r = c; r < b.size; ++r) nz += k.dense(r, c) != 0.0;
  return nz;
}

}  // namespace

bool PreferSparseCoefficients(int size, int num_vars, std::size_t lower_nonzeros) {
  if (size < 24 || num_vars == 0) return false;
  const double lower = double(size) * (size + 1) / 2.0;
  // 2 %: max-cut and theta coefficients (one entry) on blocks from 10 up; not control-type
  // coefficients that fill whole rows and columns (SDPLIB control5's block of 50: 8.7 %),
  // whose Schur part is kept in the H^T H form for its accuracy near the optimum.
  return double(lower_nonzeros) <= 0.02 * lower * num_vars;
}

LayoutScaling ScalingFromNorms(const Eigen::VectorXd& c, const Eigen::VectorXd& norm2, double f0_norm2) {
  LayoutScaling s;
  s.d = Eigen::VectorXd::Ones(norm2.size());
  for (Eigen::Index i = 0; i < norm2.size(); ++i) s.d[i] = norm2[i] > 0.0 ? 1.0 / std::sqrt(norm2[i]) : 1.0;
  const double f0n = std::sqrt(f0_norm2);
  s.s0 = f0n > 0.0 ? f0n : 1.0;
  const double cn = c.cwiseProduct(s.d).norm();
  s.sc = cn > 0.0 ? cn : 1.0;
  return s;
}

SdpLayout BuildLayout(const SdpProblem& p, bool scale, const LayoutScaling* fixed, CoefficientStorage storage) {
  SdpLayout L;
  L.m = p.num_vars;
  const int nb = static_cast<int>(p.blocks.size());
  L.blocks.resize(nb);
  std::size_t coef_total = 0;
  L.sp_ptr.push_back(0);
  std::vector<std::pair<std::pair<int, int>, double>> entries;
  for (int b = 0; b < nb; ++b) {
    const SdpBlock& sb = p.blocks[b];
    LayoutBlock& lb = L.blocks[b];
    lb.size = sb.size;
    lb.diagonal = sb.diagonal;
    lb.var_begin = static_cast<int>(L.vars.size());
    lb.mat = L.total_mat;
    std::size_t nonzeros = 0;
    for (const BlockCoefficient& k : sb.coefficients) {
      if (k.var > 0) {
        L.vars.push_back(k.var - 1);
        ++lb.num_vars;
        if (!sb.diagonal && storage == CoefficientStorage::kAuto) nonzeros += LowerNonzeros(sb, k);
      }
    }
    lb.sparse = !sb.diagonal && lb.num_vars > 0 &&
                (storage == CoefficientStorage::kSparse ||
                 (storage == CoefficientStorage::kAuto && PreferSparseCoefficients(lb.size, lb.num_vars, nonzeros)));
    if (lb.sparse) {
      // (the column-major (col, row) order of LowerEntries is kept: rows ascending per column)
      lb.coef = L.sp_ptr.size() - 1;
      for (const BlockCoefficient& k : sb.coefficients) {
        if (k.var == 0) continue;
        LowerEntries(sb, k, &entries);
        for (const auto& [pos, v] : entries) {
          L.sp_col.push_back(pos.first);
          L.sp_row.push_back(pos.second);
          L.sp_val.push_back(v);
        }
        L.sp_ptr.push_back(L.sp_val.size());
      }
    } else {
      lb.coef = coef_total;
      coef_total += std::size_t(lb.num_vars) * lb.Stride();
    }
    L.total_mat += lb.Stride();
    L.total_dim += lb.size;
    L.max_size = std::max(L.max_size, lb.size);
    L.max_vars = std::max(L.max_vars, lb.num_vars);
  }
  L.coef.assign(coef_total, 0.0);
  L.f0.assign(L.total_mat, 0.0);
  for (int b = 0; b < nb; ++b) {
    const SdpBlock& sb = p.blocks[b];
    const LayoutBlock& lb = L.blocks[b];
    int j = 0;
    for (const BlockCoefficient& k : sb.coefficients) {
      if (k.var == 0) {
        Densify(sb, k, &L.f0[lb.mat]);
      } else if (!lb.sparse) {
        Densify(sb, k, &L.coef[lb.coef + std::size_t(j) * lb.Stride()]);
        ++j;
      }
    }
  }
  // Scaling.
  L.d = Eigen::VectorXd::Ones(L.m);
  Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(L.m);
  for (int b = 0; b < nb; ++b) {
    const LayoutBlock& lb = L.blocks[b];
    for (int j = 0; j < lb.num_vars; ++j) norm2[L.vars[lb.var_begin + j]] += CoefNorm2(L, lb, j);
  }
  for (int i = 0; i < L.m; ++i) {
    if (norm2[i] == 0.0) L.unused_vars.push_back(i);
  }
  double f0n = 0.0;
  for (int b = 0; b < nb; ++b) {
    const LayoutBlock& lb = L.blocks[b];
    for (std::size_t e = 0; e < lb.Stride(); ++e) f0n += L.f0[lb.mat + e] * L.f0[lb.mat + e];
  }
  f0n = std::sqrt(f0n);
  if (fixed) {
    L.d = fixed->d;
    L.s0 = fixed->s0;
  } else if (scale) {
    for (int i = 0; i < L.m; ++i) L.d[i] = norm2[i] > 0.0 ? 1.0 / std::sqrt(norm2[i]) : 1.0;
    L.s0 = f0n > 0.0 ? f0n : 1.0;
  }
  for (int b = 0; b < nb; ++b) {
    const LayoutBlock& lb = L.blocks[b];
    for (int j = 0; j < lb.num_vars; ++j) {
      const double di = L.d[L.vars[lb.var_begin + j]];
      if (lb.sparse) {
        for (std::size_t e = L.sp_ptr[lb.coef + j]; e < L.sp_ptr[lb.coef + j + 1]; ++e) L.sp_val[e] *= di;
        continue;
      }
      double* f = &L.coef[lb.coef + std::size_t(j) * lb.Stride()];
      for (std::size_t e = 0; e < lb.Stride(); ++e) f[e] *= di;
    }
    for (std::size_t e = 0; e < lb.Stride(); ++e) L.f0[lb.mat + e] /= L.s0;
  }
  L.c = p.c.cwiseProduct(L.d);
  if (fixed) {
    L.sc = fixed->sc;
    L.c /= L.sc;
  } else if (scale) {
    const double cn = L.c.norm();
    L.sc = cn > 0.0 ? cn : 1.0;
    L.c /= L.sc;
  }
  L.f0_norm = f0n / L.s0;
  L.c_norm = L.c.norm();
  return L;
}

}  // namespace fzlmi::lmi::internal
