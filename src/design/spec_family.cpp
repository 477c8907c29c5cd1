#include "fzlmi/design/spec_family.hpp"

#include <cmath>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design {

int SpecNumVars(Condition condition, int n) {
  const int tri = n * (2 * n + 1);
  return (UsesObserver(condition) ? 2 * tri : tri) + 1;
}

namespace {

// 0-based index of P_ij (i <= j) among the upper-triangle entries of an m x m matrix.
int TriIndex(int m, int i, int j) { return i * m - i * (i - 1) / 2 + (j - i); }

lmi::BlockCoefficient Dense(int var, Eigen::MatrixXd M) {
  lmi::BlockCoefficient c;
  c.var = var;
  c.dense = std::move(M);
  return c;
}

// Block "sign * X - t * tcoef * I + constant" over one matrix variable X.
lmi::SdpBlock NormalisationBlock(int m, int first_var, double sign, double tcoef, double constant, int t_var,
                                 const std::string& label) {
  lmi::SdpBlock b;
  b.size = m;
  b.label = label;
  if (constant != 0.0) b.coefficients.push_back(Dense(0, -constant * Eigen::MatrixXd::Identity(m, m)));
  for (int i = 0; i < m; ++i)
    for (int j = i; j < m; ++j) {
      Eigen::MatrixXd E = Eigen::MatrixXd::Zero(m, m);
      E(i, j) = E(j, i) = sign;
      b.coefficients.push_back(Dense(1 + first_var + TriIndex(m, i, j), std::move(E)));
    }
  if (tcoef != 0.0) b.coefficients.push_back(Dense(t_var, -tcoef * Eigen::MatrixXd::Identity(m, m)));
  return b;
}

lmi::SdpBlock PointBlock(Condition condition, const ConditionForm& form, int m, int tri, int t_var,
                         const Eigen::MatrixXd& J, const std::string& label) {
  lmi::SdpBlock b;
  b.size = form.size;
  b.label = label;
  if (!form.constant.isZero(0.0)) b.coefficients.push_back(Dense(0, -form.constant));
  const int nvar_mats = UsesObserver(condition) ? 2 : 1;
  for (int v = 0; v < nvar_mats; ++v)
    for (int i = 0; i < m; ++i)
      for (int j = i; j < m; ++j) {
        Eigen::MatrixXd C = form.Coefficient(v, i, j);
        if (C.isZero(0.0)) continue;
        b.coefficients.push_back(Dense(1 + v * tri + TriIndex(m, i, j), std::move(C)));
      }
  b.coefficients.push_back(Dense(t_var, -J));
  return b;
}

}  // namespace

bool IsUpperNormalisationBlock(const lmi::SdpBlock& block) {
  return block.label == kUpperNormalisationP || block.label == kUpperNormalisationP0;
}

lmi::SdpProblem BuildMarginProblem(Condition condition, const LambdaSet& set, const Gains& gains,
                                   const MarginProblemOptions& options) {
  const LoopMatrices lm = LoopMatrices::From(gains);
  const int n = lm.n;
  if (set.n != n)
    throw InputError("uncertainty set has " + std::to_string(set.n) + " joints but the gains have " +
                     std::to_string(n));
  if (set.points.empty()) throw InputError("uncertainty set has no points");
  if (!std::isfinite(options.scale) || options.scale < 0.0) throw InputError("scale must be finite and >= 0");
  const int m = 2 * n;
  const int tri = m * (m + 1) / 2;
  const bool obs = UsesObserver(condition);
  lmi::SdpProblem p;
  p.num_vars = SpecNumVars(condition, n);
  const int t_var = p.num_vars;  // 1-based
  p.c = Eigen::VectorXd::Zero(p.num_vars);
  p.c(p.num_vars - 1) = -1.0;
  p.blocks.push_back(NormalisationBlock(m, 0, 1.0, 1.0, 0.0, t_var, kLowerNormalisationP));
  if (obs) p.blocks.push_back(NormalisationBlock(m, tri, 1.0, 1.0, 0.0, t_var, kLowerNormalisationP0));
  p.blocks.push_back(NormalisationBlock(m, 0, -1.0, 0.0, 1.0, t_var, kUpperNormalisationP));
  if (obs) p.blocks.push_back(NormalisationBlock(m, tri, -1.0, 0.0, 1.0, t_var, kUpperNormalisationP0));
  const Eigen::MatrixXd J = MarginMatrix(condition, n);
  p.blocks.reserve(p.blocks.size() + set.points.size() + 1);
  for (size_t k = 0; k < set.points.size(); ++k) {
    const UncertaintyPoint& pt = set.points[k];
    const ConditionForm form =
        MakeConditionForm(condition, lm, ScaledLambda(pt, options.scale), ScaledDelta(pt, options.scale));
    p.blocks.push_back(PointBlock(condition, form, m, tri, t_var, J, "point " + std::to_string(k + 1)));
  }
  if (options.nominal_block) {
    const Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(n, n);
    p.blocks.push_back(PointBlock(condition, MakeConditionForm(condition, lm, Z, Z), m, tri, t_var, J, "nominal"));
  }
  return p;
}

lmi::SdpProblem BuildSpecFamily(Condition condition, const LambdaSet& set, const Gains& gains, double scale) {
  MarginProblemOptions o;
  o.scale = scale;
  return BuildMarginProblem(condition, set, gains, o);
}

SpecVariables UnpackSpecVariables(Condition condition, int n, const Eigen::VectorXd& x) {
  if (x.size() != SpecNumVars(condition, n)) throw InputError("solution vector has the wrong size");
  const int m = 2 * n;
  const int tri = m * (m + 1) / 2;
  auto unpack = [&](int offset) {
    Eigen::MatrixXd X(m, m);
    for (int i = 0; i < m; ++i)
      for (int j = i; j < m; ++j) X(i, j) = X(j, i) = x(offset + TriIndex(m, i, j));
    return X;
  };
  SpecVariables v;
  v.P = unpack(0);
  if (UsesObserver(condition)) v.P0 = unpack(tri);
  v.t = x(x.size() - 1);
  return v;
}

Eigen::VectorXd PackSpecVariables(Condition condition, const SpecVariables& v) {
  const int m = static_cast<int>(v.P.rows());
  const int n = m / 2;
  const int tri = m * (m + 1) / 2;
  Eigen::VectorXd x(SpecNumVars(condition, n));
  for (int i = 0; i < m; ++i)
    for (int j = i; j < m; ++j) {
      x(TriIndex(m, i, j)) = v.P(i, j);
      if (UsesObserver(condition)) x(tri + TriIndex(m, i, j)) = v.P0(i, j);
    }
  x(x.size() - 1) = v.t;
  return x;
}

}  // namespace fzlmi::design
