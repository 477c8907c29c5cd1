// Solver-independent verification of SDP answers (see verification.hpp).
#include "fzlmi/lmi/verification.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fzlmi/core/error.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"

namespace fzlmi::lmi {
namespace {

using linalg::internal::AddUp;
using linalg::internal::MulUp;
using linalg::internal::SubDown;

constexpr double kU = 0x1p-53;
constexpr double kEta = 0x1p-1074;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// gamma_k = k u / (1 - k u), rounded up (Higham's notation); +inf when k u >= 1/2.
double GammaUp(double k) {
  const double ku = MulUp(k, kU);
  if (ku >= 0.5) return kInf;
  return std::nextafter(ku / SubDown(1.0, ku), kInf);
}

/// Error bound of a floating-point sum of k terms, each a product of two or three doubles
/// (one of them possibly an exact power of two) or a double: gamma_{k+1} * sum|terms| + (k+1) eta.
double SumErrorUp(double k, double abs_sum) {
  return AddUp(MulUp(GammaUp(k + 1.0), abs_sum), MulUp(k + 1.0, kEta));
}

std::string Fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void CheckProblem(const SdpProblem& p) {
  std::string why;
  if (!IsWellFormed(p, &why)) throw InputError("verification: ill-formed problem: " + why);
}

BlockVerification BoundBlock(const SdpBlock& blk, int b, const Eigen::MatrixXd& value, const Eigen::MatrixXd& radius,
                             const VerificationOptions& opt) {
  BlockVerification bv;
  bv.block = b;
  if (blk.diagonal) {
    // Diagonal block: lambda_min is the smallest diagonal entry; its bound is exact arithmetic
    // on the enclosure [v - r, v + r].
    double lo = kInf;
    double est = kInf;
    for (int i = 0; i < blk.size; ++i) {
      lo = std::min(lo, SubDown(value(i, 0), radius(i, 0)));
      est = std::min(est, value(i, 0));
    }
    bv.has_bound = std::isfinite(lo);
    bv.bound = lo;
    bv.estimate = est;
  } else {
    linalg::VerifiedPdResult r = linalg::VerifiedLambdaMin(value, radius, opt.pd);
    bv.has_bound = r.has_bound;
    bv.bound = r.has_bound ? r.bound : -kInf;
    bv.estimate = r.estimate;
    bv.message = r.message;
  }
  bv.proved_pd = bv.has_bound && bv.bound > 0.0;
  if (!bv.has_bound && bv.message.empty()) bv.message = "no bound";
  if (bv.has_bound && !bv.proved_pd && bv.message.empty()) bv.message = "lambda_min >= " + Fmt(bv.bound) + " only";
  return bv;
}

/// Index of the smallest bound (blocks without a bound first).
int Binding(const std::vector<BlockVerification>& bs, double* min_bound) {
  int arg = -1;
  double best = kInf;
  for (const BlockVerification& b : bs) {
    const double v = b.has_bound ? b.bound : -kInf;
    if (arg < 0 || v < best) {
      best = v;
      arg = b.block;
    }
  }
  *min_bound = arg < 0 ? 0.0 : best;
  return arg;
}

}  // namespace

namespace internal {

void AssembleBlock(const SdpProblem& p, int b, const Eigen::VectorXd& x, bool with_f0, Eigen::MatrixXd* value,
                   Eigen::MatrixXd* radius) {
  const SdpBlock& blk = p.blocks[static_cast<size_t>(b)];
  const int n = blk.size;
  const int cols = blk.diagonal ? 1 : n;
  Eigen::MatrixXd& v = *value;
  Eigen::MatrixXd abs = Eigen::MatrixXd::Zero(n, cols);
  v.setZero(n, cols);
  double terms = 0.0;
  // Entry (i, j) of the block in the storage used here: diagonal blocks as a column.
  auto at = [&](Eigen::MatrixXd& m, int i, int j) -> double& { return blk.diagonal ? m(i, 0) : m(i, j); };
  for (const BlockCoefficient& c : blk.coefficients) {
    if (c.var == 0 && !with_f0) continue;
    const double xi = c.var == 0 ? -1.0 : x(c.var - 1);
    const double axi = std::fabs(xi);
    terms += 1.0;
    auto add = [&](int i, int j, double f) {
      // i <= j: the upper triangle only (mirrored at the end).
      at(v, i, j) += xi * f;
      at(abs, i, j) = AddUp(at(abs, i, j), MulUp(axi, std::fabs(f)));
    };
    if (c.IsDense()) {
      if (c.dense.cols() == 1 && n > 1) {
        for (int i = 0; i < n; ++i) add(i, i, c.dense(i, 0));
      } else if (blk.diagonal) {
        for (int i = 0; i < n; ++i) add(i, i, c.dense(i, i));
      } else {
        for (int j = 0; j < n; ++j) {
          for (int i = 0; i <= j; ++i) add(i, j, c.dense(i, j));
        }
      }
    } else {
      for (const SymEntry& e : c.entries) add(e.row, e.col, e.value);
    }
  }
  Eigen::MatrixXd& r = *radius;
  r.resize(n, cols);
  for (int j = 0; j < cols; ++j) {
    // An entry whose terms are all exactly zero is computed exactly.
    for (int i = 0; i < n; ++i) r(i, j) = abs(i, j) == 0.0 ? 0.0 : SumErrorUp(terms, abs(i, j));
  }
  if (!blk.diagonal) {
    v.triangularView<Eigen::StrictlyLower>() = v.transpose().triangularView<Eigen::StrictlyLower>();
    r.triangularView<Eigen::StrictlyLower>() = r.transpose().triangularView<Eigen::StrictlyLower>();
  }
}

}  // namespace internal

bool VerificationOptions::IsValid(std::string* why) const {
  if (!(min_infeasibility_radius > 0.0) || std::isinf(min_infeasibility_radius)) {
    if (why) *why = "min_infeasibility_radius must be finite and > 0";
    return false;
  }
  return pd.IsValid(why);
}

PrimalVerification VerifyPrimal(const SdpProblem& p, const Eigen::VectorXd& x, const VerificationOptions& opt) {
  CheckProblem(p);
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("verification options: " + why);
  if (x.size() != p.num_vars) {
    throw InputError("verification: x has " + std::to_string(x.size()) + " entries, the problem " +
                     std::to_string(p.num_vars) + " variables");
  }
  PrimalVerification out;
  if (!x.allFinite()) {
    out.min_bound = -kInf;
    out.objective_lower = -kInf;
    out.objective_upper = kInf;
    for (size_t b = 0; b < p.blocks.size(); ++b) {
      BlockVerification bv;
      bv.block = static_cast<int>(b);
      bv.bound = -kInf;
      bv.message = "x is not finite";
      out.blocks.push_back(bv);
    }
    out.binding_block = 0;
    return out;
  }
  Eigen::MatrixXd v, r;
  for (size_t b = 0; b < p.blocks.size(); ++b) {
    internal::AssembleBlock(p, static_cast<int>(b), x, true, &v, &r);
    out.blocks.push_back(BoundBlock(p.blocks[b], static_cast<int>(b), v, r, opt));
  }
  out.binding_block = Binding(out.blocks, &out.min_bound);
  out.strictly_feasible = std::all_of(out.blocks.begin(), out.blocks.end(), [](const auto& b) { return b.proved_pd; });
  out.feasible = out.min_bound >= 0.0;
  double s = 0.0, a = 0.0;
  for (int i = 0; i < p.num_vars; ++i) {
    s += p.c(i) * x(i);
    a = AddUp(a, MulUp(std::fabs(p.c(i)), std::fabs(x(i))));
  }
  const double e = SumErrorUp(p.num_vars, a);
  out.objective_lower = SubDown(s, e);
  out.objective_upper = AddUp(s, e);
  return out;
}

namespace {

/// Y >= 0 block by block and rigorous enclosures of F_0 . Y and max_i |F_i . Y - (subtract_c ? c_i : 0)|.
/// `*y_finite` says whether Y was finite (when not, nothing else is computed).
DualVerification DualCore(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& y, const VerificationOptions& opt,
                          bool subtract_c, bool* y_finite) {
  CheckProblem(p);
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("verification options: " + why);
  if (y.size() != p.blocks.size()) {
    throw InputError("verification: Y has " + std::to_string(y.size()) + " blocks, the problem " +
                     std::to_string(p.blocks.size()));
  }
  DualVerification out;
  const int m = p.num_vars;
  std::vector<double> sum(static_cast<size_t>(m) + 1, 0.0), abs(static_cast<size_t>(m) + 1, 0.0),
      cnt(static_cast<size_t>(m) + 1, 0.0);
  bool finite = true;
  for (size_t b = 0; b < p.blocks.size(); ++b) {
    const SdpBlock& blk = p.blocks[b];
    const Eigen::MatrixXd& yb = y[b];
    const bool col = blk.diagonal && yb.cols() == 1;
    if (yb.rows() != blk.size || (yb.cols() != blk.size && !col)) {
      throw InputError("verification: Y block " + std::to_string(b + 1) + " has the wrong size");
    }
    if (!yb.allFinite()) finite = false;
    auto yat = [&](int i, int j) { return col ? yb(i, 0) : yb(i, j); };
    // Y_b >= 0?
    Eigen::MatrixXd yv;
    if (blk.diagonal) {
      yv.resize(blk.size, 1);
      for (int i = 0; i < blk.size; ++i) yv(i, 0) = yat(i, i);
      out.blocks.push_back(BoundBlock(blk, static_cast<int>(b), yv, Eigen::MatrixXd::Zero(blk.size, 1), opt));
    } else if (finite && yb.triangularView<Eigen::Upper>().toDenseMatrix().isZero(0.0)) {
      BlockVerification bv;  // the zero block is PSD, exactly
      bv.block = static_cast<int>(b);
      bv.has_bound = true;
      out.blocks.push_back(bv);
    } else {
      out.blocks.push_back(BoundBlock(blk, static_cast<int>(b), yb, Eigen::MatrixXd(), opt));
    }
    // F_i . Y.
    for (const BlockCoefficient& c : blk.coefficients) {
      const size_t i = static_cast<size_t>(c.var);
      auto add = [&](int r, int q, double f) {
        const double mult = r == q ? 1.0 : 2.0;
        const double yv2 = yat(r, q);
        sum[i] += mult * (f * yv2);
        abs[i] = AddUp(abs[i], mult * MulUp(std::fabs(f), std::fabs(yv2)));
        cnt[i] += 1.0;
      };
      if (c.IsDense()) {
        if (c.dense.cols() == 1 && blk.size > 1) {
          for (int r = 0; r < blk.size; ++r) add(r, r, c.dense(r, 0));
        } else if (blk.diagonal) {
          for (int r = 0; r < blk.size; ++r) add(r, r, c.dense(r, r));
        } else {
          for (int q = 0; q < blk.size; ++q) {
            for (int r = 0; r <= q; ++r) {
              if (c.dense(r, q) != 0.0) add(r, q, c.dense(r, q));
            }
          }
        }
      } else {
        for (const SymEntry& e : c.entries) add(e.row, e.col, e.value);
      }
    }
  }
  *y_finite = finite;
  if (!finite) {
    out.message = "Y is not finite";
    return out;
  }
  out.y_psd = std::all_of(out.blocks.begin(), out.blocks.end(),
                          [](const BlockVerification& b) { return b.has_bound && b.bound >= 0.0; });
  out.f0_dot_y_lower = SubDown(sum[0], SumErrorUp(cnt[0], abs[0]));
  out.f0_dot_y_upper = AddUp(sum[0], SumErrorUp(cnt[0], abs[0]));
  if (subtract_c) {
    for (int i = 1; i <= m; ++i) {
      const size_t k = static_cast<size_t>(i);
      sum[k] -= p.c(i - 1);
      abs[k] = AddUp(abs[k], std::fabs(p.c(i - 1)));
      cnt[k] += 1.0;
    }
  }
  out.residual_upper = 0.0;
  for (int i = 1; i <= m; ++i) {
    const double ri = AddUp(std::fabs(sum[static_cast<size_t>(i)]),
                            SumErrorUp(cnt[static_cast<size_t>(i)], abs[static_cast<size_t>(i)]));
    if (out.worst_var < 0 || ri > out.residual_upper) {
      out.residual_upper = ri;
      out.worst_var = i;
    }
  }
  return out;
}

}  // namespace

DualVerification VerifyInfeasibility(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& y,
                                     const VerificationOptions& opt) {
  bool y_finite = false;
  DualVerification out = DualCore(p, y, opt, false, &y_finite);
  if (!y_finite) return out;
  if (out.f0_dot_y_lower > 0.0) {
    out.radius = out.residual_upper == 0.0 ? kInf : std::nextafter(out.f0_dot_y_lower / out.residual_upper, 0.0);
  }
  out.certified = out.y_psd && out.f0_dot_y_lower > 0.0 && out.radius >= opt.min_infeasibility_radius;
  if (!out.y_psd) {
    out.message = "Y >= 0 not proven";
  } else if (!(out.f0_dot_y_lower > 0.0)) {
    out.message = "F_0 . Y > 0 not proven (lower bound " + Fmt(out.f0_dot_y_lower) + ")";
  } else if (!out.certified) {
    out.message = "proves only that no x with ||x||_1 < " + Fmt(out.radius) + " is feasible (asked: " +
                  Fmt(opt.min_infeasibility_radius) + ")";
  }
  return out;
}

DualVerification VerifyDual(const SdpProblem& p, const std::vector<Eigen::MatrixXd>& y,
                            const VerificationOptions& opt) {
  bool y_finite = false;
  DualVerification out = DualCore(p, y, opt, true, &y_finite);
  if (!y_finite) return out;
  out.certified = out.y_psd;
  if (!out.y_psd) out.message = "Y >= 0 not proven";
  return out;
}

RayVerification VerifyDualInfeasibility(const SdpProblem& p, const Eigen::VectorXd& d, const VerificationOptions& opt) {
  CheckProblem(p);
  std::string why;
  if (!opt.IsValid(&why)) throw InputError("verification options: " + why);
  if (d.size() != p.num_vars) throw InputError("verification: the ray has the wrong size");
  RayVerification out;
  if (!d.allFinite()) {
    out.message = "the ray is not finite";
    out.min_bound = -kInf;
    out.cost_upper = kInf;
    return out;
  }
  Eigen::MatrixXd v, r;
  for (size_t b = 0; b < p.blocks.size(); ++b) {
    internal::AssembleBlock(p, static_cast<int>(b), d, false, &v, &r);
    bool zero = v.isZero(0.0);
    if (zero) {
      BlockVerification bv;  // an exactly zero block with zero radius... radius may be eta-sized
      bv.block = static_cast<int>(b);
      bv.has_bound = true;
      bv.bound = r.isZero(0.0) ? 0.0 : -kInf;
      bv.has_bound = r.isZero(0.0);
      out.blocks.push_back(bv);
    } else {
      out.blocks.push_back(BoundBlock(p.blocks[b], static_cast<int>(b), v, r, opt));
    }
  }
  Binding(out.blocks, &out.min_bound);
  double s = 0.0, a = 0.0;
  for (int i = 0; i < p.num_vars; ++i) {
    s += p.c(i) * d(i);
    a = AddUp(a, MulUp(std::fabs(p.c(i)), std::fabs(d(i))));
  }
  out.cost_upper = AddUp(s, SumErrorUp(p.num_vars, a));
  out.certified = out.min_bound >= 0.0 && out.cost_upper < 0.0;
  if (!out.certified) {
    out.message = "sum d_i F_i >= " + Fmt(out.min_bound) + " I and c^T d <= " + Fmt(out.cost_upper) +
                  " proven; a certificate needs >= 0 and < 0";
  }
  return out;
}

std::string PrimalVerification::BriefReport() const {
  std::string s = strictly_feasible ? "x strictly feasible (verified)" : (feasible ? "x feasible (verified)" : "x not verified feasible");
  s += ": min verified lambda_min bound " + Fmt(min_bound);
  if (binding_block >= 0) s += " at block " + std::to_string(binding_block + 1);
  s += "; c^T x in [" + Fmt(objective_lower) + ", " + Fmt(objective_upper) + "]";
  return s;
}

std::string DualVerification::BriefReport() const {
  if (certified) {
    return "infeasibility certified: Y >= 0 verified, F_0 . Y >= " + Fmt(f0_dot_y_lower) + ", max |F_i . Y| <= " +
           Fmt(residual_upper) + ": no x with ||x||_1 < " + Fmt(radius) + " is feasible";
  }
  return "infeasibility NOT certified: " + message;
}

std::string RayVerification::BriefReport() const {
  if (certified) return "dual infeasibility certified: sum d_i F_i >= 0 verified, c^T d <= " + Fmt(cost_upper) + " < 0";
  return "dual infeasibility NOT certified: " + message;
}

}  // namespace fzlmi::lmi
