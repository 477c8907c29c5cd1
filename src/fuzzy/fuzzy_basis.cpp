#include "fzlmi/fuzzy/fuzzy_basis.hpp"

#include <algorithm>

#include "core/simd_pair.hpp"
#include "core/vector_math.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::fuzzy {

namespace {
// (operator+ on a literal trips a false -Wrestrict in GCC 12.)
std::string Indexed(const char* prefix, int k) {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}
}  // namespace

bool FuzzyRuleBases::Options::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const int n = static_cast<int>(f_inputs.size());
  if (n == 0) return fail("at least one joint is needed");
  if (static_cast<int>(g_inputs.size()) != n) return fail("f_inputs and g_inputs must list the same number of joints");
  if (static_cast<int>(partitions.size()) != 2 * n) return fail("one partition per variable (2n) is needed");
  for (const auto& p : partitions)
    if (p.size() == 0) return fail("every variable needs at least one fuzzy set");
  auto check = [&](const std::vector<int>& in, bool positions_only, const std::string& what) {
    if (in.empty()) return fail(what + " has no inputs");
    double rules = 1;
    for (std::size_t a = 0; a < in.size(); ++a) {
      if (in[a] < 0 || in[a] >= (positions_only ? n : 2 * n))
        return fail(what + ": input " + std::to_string(in[a]) + (positions_only ? " is not a position" : " is out of range"));
      for (std::size_t b = 0; b < a; ++b)
        if (in[a] == in[b]) return fail(what + ": an input is listed twice");
      rules *= partitions[in[a]].size();
    }
    if (rules > 1e6) return fail(what + ": more than 10^6 rules");
    return true;
  };
  for (int i = 0; i < n; ++i) {
    if (!check(f_inputs[i], false, "f_" + std::to_string(i + 1))) return false;
    if (!check(g_inputs[i], true, "g_" + std::to_string(i + 1) + std::to_string(i + 1))) return false;
  }
  return true;
}

FuzzyRuleBases::FuzzyRuleBases(Options options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("fuzzy rule bases: " + why);
  mu_offset_.assign(1, 0);
  for (const auto& p : options_.partitions) mu_offset_.push_back(mu_offset_.back() + p.size());
  auto offsets = [&](const std::vector<std::vector<int>>& inputs) {
    std::vector<int> off(1, 0);
    for (const auto& in : inputs) {
      int r = 1;
      for (int v : in) r *= options_.partitions[v].size();
      off.push_back(off.back() + r);
    }
    return off;
  };
  f_offset_ = offsets(options_.f_inputs);
  g_offset_ = offsets(options_.g_inputs);
  // Evaluation plans: g systems first (shortest input lists), each reusing the longest earlier
  // input list that is a prefix of its own.
  std::vector<const std::vector<int>*> lists;
  for (int pass = 0; pass < 2; ++pass) {
    const auto& inputs = pass == 0 ? options_.g_inputs : options_.f_inputs;
    for (int i = 0; i < static_cast<int>(inputs.size()); ++i) {
      Plan p;
      p.is_f = pass == 1;
      p.index = i;
      const auto& in = inputs[static_cast<std::size_t>(i)];
      std::size_t best = 0;
      for (std::size_t t = 0; t < lists.size(); ++t) {
        const auto& prev = *lists[t];
        if (prev.size() > in.size() || prev.size() <= best) continue;
        if (std::equal(prev.begin(), prev.end(), in.begin())) {
          best = prev.size();
          p.source = static_cast<int>(t);
        }
      }
      for (std::size_t a = best; a < in.size(); ++a)
        p.expand.emplace_back(mu_offset_[in[a]], options_.partitions[in[a]].size());
      plans_.push_back(p);
      lists.push_back(&in);
    }
  }
  // The two-joint layout of section 5 (three sets per variable).
  const auto& o = options_;
  bool two = o.f_inputs.size() == 2;
  for (std::size_t v = 0; two && v < o.partitions.size(); ++v) two = o.partitions[v].size() == 3;
  for (std::size_t i = 0; two && i < 2; ++i) {
    two = o.g_inputs[i] == std::vector<int>{0, 1} && o.f_inputs[i].size() == 3 && o.f_inputs[i][0] == 0 &&
          o.f_inputs[i][1] == 1;
    if (two) f_extra_[i] = o.f_inputs[i][2];  // 2 or 3 (IsValid: a velocity, not listed twice)
  }
  two_joint_layout_ = two;
}

FuzzyRuleBases::Values FuzzyRuleBases::MakeValues() const {
  Values v;
  v.mu = Eigen::VectorXd::Zero(mu_offset_.back());
  v.phi = Eigen::VectorXd::Zero(total_f_rules());
  v.psi = Eigen::VectorXd::Zero(total_g_rules());
  return v;
}

double* FuzzyRuleBases::Output(const Plan& p, Values* v) const {
  return p.is_f ? v->phi.data() + f_offset_[p.index] : v->psi.data() + g_offset_[p.index];
}

namespace {

/// out[0..len) (x) mu[0..m) -> out[0..len*m), in place, walking backwards so that nothing is
/// overwritten before it is read; `mu` never aliases `out`.
inline int Expand(double* __restrict out, int len, const double* __restrict mu, int m) {
  if (m == 3) {  // the paper's three sets per input
    const double m0 = mu[0], m1 = mu[1], m2 = mu[2];
    for (int a = len - 1; a >= 0; --a) {
      const double b = out[a];
      out[3 * a + 2] = b * m2;
      out[3 * a + 1] = b * m1;
      out[3 * a] = b * m0;
    }
    return len * 3;
  }
  for (int a = len - 1; a >= 0; --a) {
    const double b = out[a];
    for (int k = m - 1; k >= 0; --k) out[a * m + k] = b * mu[k];
  }
  return len * m;
}

}  // namespace

void FuzzyRuleBases::Evaluate(const double* z, Values* values) const {
  if (two_joint_layout_)
    EvaluateTwoJoint(z, values);
  else
    EvaluateGeneral(z, values);
}

void FuzzyRuleBases::EvaluateTwoJoint(const double* z, Values* values) const {
  // The plans of EvaluateGeneral for this layout, unrolled: g_11 = mu_q1 (x) mu_q2 (1 * mu is
  // exact, so the leading product by 1 is dropped), g_22 its copy, f_i = g_11 (x) mu_{v_i};
  // every product is the one the plans form, so the values are the same bit for bit.
  const auto& parts = options_.partitions;
  double* __restrict mu = values->mu.data();
  if (options_.normalized) {
    // The one-exp path of each variable, its four exponentials in one four-argument call (the
    // same values as one call per variable: vector_math.hpp).
    int ks[4] = {0, 0, 0, 0};
    double b[4] = {0.0, 0.0, 0.0, 0.0}, r[4];
    bool regular[4];
    for (int v = 0; v < 4; ++v) regular[v] = parts[static_cast<std::size_t>(v)].RegularExponent<3>(z[v], &ks[v], &b[v]);
    internal::Exp4(b, r);
    for (int v = 0; v < 4; ++v) {
      const auto& p = parts[static_cast<std::size_t>(v)];
      if (regular[v])
        p.RegularMemberships<3>(ks[v], r[v], mu + 3 * v);
      else
        p.EvaluateNormalized(z[v], mu + 3 * v);
    }
  } else {
    for (int v = 0; v < 4; ++v) parts[static_cast<std::size_t>(v)].Evaluate(z[v], mu + 3 * v);
  }
  // The products, two per vector multiply (the same IEEE products as the scalar loops, so the
  // same values), stored in pairs that start at each system's first rule: the closed-loop
  // kernel reads phi_i and psi_i in pairs from there (redux_order.hpp), and a load that matches
  // one earlier store is forwarded from it (a 16-byte load over two 8-byte stores stalls).
  const double a0 = mu[0], a1 = mu[1], a2 = mu[2], b0 = mu[3], b1 = mu[4], b2 = mu[5];
  const internal::V2 p01 = internal::V2{a0, a0} * internal::V2{b0, b1};
  const internal::V2 p23 = internal::V2{a0, a1} * internal::V2{b2, b0};
  const internal::V2 p45 = internal::V2{a1, a1} * internal::V2{b1, b2};
  const internal::V2 p67 = internal::V2{a2, a2} * internal::V2{b0, b1};
  const double p8 = a2 * b2;
  double* __restrict psi = values->psi.data();
  for (int i = 0; i < 2; ++i) {  // g_22 = g_11: the same registers, stored twice
    internal::Store2(psi + 9 * i, p01);
    internal::Store2(psi + 9 * i + 2, p23);
    internal::Store2(psi + 9 * i + 4, p45);
    internal::Store2(psi + 9 * i + 6, p67);
    psi[9 * i + 8] = p8;
  }
  const double ps[9] = {p01[0], p01[1], p23[0], p23[1], p45[0], p45[1], p67[0], p67[1], p8};
  double* __restrict phi = values->phi.data();
  for (int i = 0; i < 2; ++i) {
    const double* mv = mu + 3 * f_extra_[i];
    const double m[3] = {mv[0], mv[1], mv[2]};
    double* out = phi + 27 * i;  // rule 3 a + c = psi_a mu_c
#pragma GCC unroll 13
    for (int k = 0; k < 26; k += 2)
      internal::Store2(out + k, internal::V2{ps[k / 3], ps[(k + 1) / 3]} * internal::V2{m[k % 3], m[(k + 1) % 3]});
    out[26] = ps[8] * m[2];
  }
}

void FuzzyRuleBases::EvaluateGeneral(const double* z, Values* values) const {
  const int nv = static_cast<int>(options_.partitions.size());
  double* mu = values->mu.data();
  for (int v = 0; v < nv; ++v) {
    if (options_.normalized)
      options_.partitions[v].EvaluateNormalized(z[v], mu + mu_offset_[v]);
    else
      options_.partitions[v].Evaluate(z[v], mu + mu_offset_[v]);
  }
  for (const Plan& p : plans_) {
    double* __restrict out = Output(p, values);
    int len = 1;
    std::size_t next = 0;
    if (p.source >= 0) {
      const Plan& src = plans_[static_cast<std::size_t>(p.source)];
      const double* __restrict from = Output(src, values);
      len = src.is_f ? f_rules(src.index) : g_rules(src.index);
      if (p.expand.empty()) {
        for (int k = 0; k < len; ++k) out[k] = from[k];
      } else {  // the first expansion reads the source directly (no copy)
        const auto [off, m] = p.expand[0];
        const double* __restrict mv = mu + off;
        if (m == 3) {
          const double m0 = mv[0], m1 = mv[1], m2 = mv[2];
          for (int a = 0; a < len; ++a) {
            const double b = from[a];
            out[3 * a] = b * m0;
            out[3 * a + 1] = b * m1;
            out[3 * a + 2] = b * m2;
          }
        } else {
          for (int a = 0; a < len; ++a)
            for (int k = 0; k < m; ++k) out[a * m + k] = from[a] * mv[k];
        }
        len *= m;
        next = 1;
      }
    } else {
      out[0] = 1.0;
    }
    for (; next < p.expand.size(); ++next) len = Expand(out, len, mu + p.expand[next].first, p.expand[next].second);
  }
}

Eigen::MatrixXd FuzzyRuleBases::PhiMatrix(const Values& v) const {
  const int n = joints();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(total_f_rules(), n);
  for (int i = 0; i < n; ++i) P.col(i).segment(f_offset_[i], f_rules(i)) = v.phi.segment(f_offset_[i], f_rules(i));
  return P;
}

Eigen::MatrixXd FuzzyRuleBases::PsiMatrix(const Values& v) const {
  const int n = joints();
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(total_g_rules(), n);
  for (int i = 0; i < n; ++i) P.col(i).segment(g_offset_[i], g_rules(i)) = v.psi.segment(g_offset_[i], g_rules(i));
  return P;
}

FuzzyRuleBases::Options DefaultRuleBases(int n) {
  if (n < 1) throw InputError("DefaultRuleBases: n must be >= 1");
  FuzzyRuleBases::Options o;
  for (int i = 0; i < n; ++i)
    o.partitions.emplace_back(Eigen::Vector3d(-2, 0, 2), Eigen::Vector3d(1, 1, 1), Indexed("q", i + 1));
  for (int i = 0; i < n; ++i)
    o.partitions.emplace_back(Eigen::Vector3d(-6, 0, 6), Eigen::Vector3d(3, 3, 3), Indexed("qd", i + 1));
  std::vector<int> positions;
  for (int i = 0; i < n; ++i) positions.push_back(i);
  for (int i = 0; i < n; ++i) {
    std::vector<int> f = positions;
    // Section 5: f_1 uses qd_2 and f_2 uses qd_1 (the other joint's velocity, (60)-(61)).
    f.push_back(n == 2 ? n + (1 - i) : n + i);
    o.f_inputs.push_back(f);
    o.g_inputs.push_back(positions);
  }
  return o;
}

}  // namespace fzlmi::fuzzy
