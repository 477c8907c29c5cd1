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

}  // namespace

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

SdpLayout BuildLayout(const SdpProblem& p, bool scale, const LayoutScaling* fixed) {
  SdpLayout L;
  L.m = p.num_vars;
  const int nb = static_cast<int>(p.blocks.size());
  L.blocks.resize(nb);
  std::size_t coef_total = 0;
  for (int b = 0; b < nb; ++b) {
    const SdpBlock& sb = p.blocks[b];
    LayoutBlock& lb = L.blocks[b];
    lb.size = sb.size;
    lb.diagonal = sb.diagonal;
    lb.var_begin = static_cast<int>(L.vars.size());
    lb.mat = L.total_mat;
    for (const BlockCoefficient& k : sb.coefficients) {
      if (k.var > 0) {
        L.vars.push_back(k.var - 1);
        ++lb.num_vars;
      }
    }
    lb.coef = coef_total;
    coef_total += std::size_t(lb.num_vars) * lb.Stride();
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
      } else {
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
    for (int j = 0; j < lb.num_vars; ++j) {
      const double* f = &L.coef[lb.coef + std::size_t(j) * lb.Stride()];
      double s = 0.0;
      for (std::size_t e = 0; e < lb.Stride(); ++e) s += f[e] * f[e];
      norm2[L.vars[lb.var_begin + j]] += s;
    }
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
