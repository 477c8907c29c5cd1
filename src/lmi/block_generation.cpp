// Block generation (constraint generation, a cutting-plane method) for LMIs with many blocks.
//
// For the SDPA pair (P) min c^T x s.t. F_b(x) >= 0 for all blocks b, (D) max <F_0, Y> s.t.
// <F_i, Y> = c_i, Y >= 0, a relaxation keeps a subset S of the blocks. Its optimum x_S is a
// lower bound on (P)'s (fewer constraints); if x_S satisfies every left-out block, it is
// feasible for (P), so it is optimal for (P). Its dual Y_S, padded with zero blocks, is
// feasible for (D) (the left-out blocks add nothing to <F_i, Y>) with the same objective,
// so the pair (x_S, Y_S padded) has (P)'s optimal value with the relaxation's gap. A Farkas
// certificate of the relaxation, padded, is one of (P); a ray d of the relaxation is one of
// (P) when sum_i d_i F_i^b >= 0 on the left-out blocks too. References: docs/lmi-solver.md.
#include "block_generation.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <thread>
#include <tuple>
#include <utility>

#include "block_kernels.hpp"
#include "pd_engine.hpp"

namespace fzlmi::lmi::internal {

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kInf = std::numeric_limits<double>::infinity();

/// The Frobenius norm of every coefficient of every block (flattened, in coefficient order).
struct CoefficientNorms {
  std::vector<std::size_t> begin;  ///< per block, into norm
  std::vector<double> norm;
};

CoefficientNorms ComputeNorms(const SdpProblem& p) {
  CoefficientNorms n;
  n.begin.reserve(p.blocks.size() + 1);
  for (const SdpBlock& blk : p.blocks) {
    n.begin.push_back(n.norm.size());
    for (const BlockCoefficient& k : blk.coefficients) {
      double s = 0.0;
      if (k.IsDense()) {
        s = blk.diagonal ? k.dense.diagonal().squaredNorm() : k.dense.squaredNorm();
      } else {
        for (const SymEntry& e : k.entries) s += (e.row == e.col ? 1.0 : 2.0) * e.value * e.value;
      }
      n.norm.push_back(std::sqrt(s));
    }
  }
  n.begin.push_back(n.norm.size());
  return n;
}

/// out = sum_{i >= 1} x_i F_i^b - f0_factor F_0^b (n x n column-major, or the diagonal for a
/// diagonal block); returns s_b = f0_factor ||F_0^b|| + sum_i |x_i| ||F_i^b||.
double AssembleBlock(const SdpBlock& blk, const double* norms, const Eigen::VectorXd& x, double f0_factor,
                     double* out) {
  const int n = blk.size;
  const std::size_t st = blk.diagonal ? std::size_t(n) : std::size_t(n) * n;
  std::fill(out, out + st, 0.0);
  double scale = 0.0;
  for (std::size_t c = 0; c < blk.coefficients.size(); ++c) {
    const BlockCoefficient& k = blk.coefficients[c];
    const double w = k.var == 0 ? -f0_factor : x[k.var - 1];
    if (w == 0.0) continue;
    scale += std::abs(w) * norms[c];
    if (k.IsDense()) {
      if (blk.diagonal) {
        for (int i = 0; i < n; ++i) out[i] += w * k.dense(i, i);
      } else {
        const double* d = k.dense.data();
        for (std::size_t e = 0; e < st; ++e) out[e] += w * d[e];
      }
    } else {
      for (const SymEntry& e : k.entries) {
        if (blk.diagonal) {
          out[e.row] += w * e.value;
        } else {
          out[std::size_t(e.col) * n + e.row] += w * e.value;
          if (e.row != e.col) out[std::size_t(e.row) * n + e.col] += w * e.value;
        }
      }
    }
  }
  return scale;
}

/// The left-out blocks b that fail "A_b - shift s_b I passes a Cholesky test", with
/// A_b = sum_i x_i F_i^b - f0_factor F_0^b, as (lambda_min(A_b) / s_b, b), sorted ascending
/// (ties by block index). Per-block results do not depend on the thread count.
std::vector<std::pair<double, int>> FailingBlocks(const SdpProblem& p, const CoefficientNorms& norms,
                                                  const std::vector<int>& left_out, const Eigen::VectorXd& x,
                                                  double f0_factor, double shift, int threads) {
  const int count = static_cast<int>(left_out.size());
  std::vector<double> value(left_out.size(), kInf);
  // Scratch for the largest block's storage: n for an LP block, n^2 for a dense one.
  std::size_t max_stride = 1;
  for (int b : left_out) {
    const std::size_t n = std::size_t(p.blocks[b].size);
    max_stride = std::max(max_stride, p.blocks[b].diagonal ? n : n * n);
  }
  const int chunks = std::max(1, std::min(64, count));
  threads = std::max(1, std::min(threads, chunks));
  struct Scratch {
    std::vector<double> a, l;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es;
  };
  std::vector<Scratch> scratch(threads);
  for (Scratch& s : scratch) {
    s.a.assign(max_stride, 0.0);
    s.l.assign(max_stride, 0.0);
  }
  ParallelFor(chunks, threads, [&](int k, int t) {
    Scratch& s = scratch[t];
    const int lo = int(std::int64_t(count) * k / chunks), hi = int(std::int64_t(count) * (k + 1) / chunks);
    for (int j = lo; j < hi; ++j) {
      const int b = left_out[j];
      const SdpBlock& blk = p.blocks[b];
      const int n = blk.size;
      const double sb = AssembleBlock(blk, &norms.norm[norms.begin[b]], x, f0_factor, s.a.data());
      if (sb == 0.0) continue;  // exactly zero: positive semidefinite exactly
      const double d = shift * sb;
      if (blk.diagonal) {
        double lmin = kInf;
        for (int i = 0; i < n; ++i) lmin = std::min(lmin, s.a[i]);
        if (!(lmin - d > 0.0)) value[j] = lmin / sb;
        continue;
      }
      const std::size_t st = std::size_t(n) * n;
      std::copy(s.a.begin(), s.a.begin() + st, s.l.begin());
      for (int i = 0; i < n; ++i) s.l[std::size_t(i) * n + i] -= d;
      if (CholeskyInPlace(s.l.data(), n)) continue;
      s.es.compute(CMatMap(s.a.data(), n, n), Eigen::EigenvaluesOnly);
      value[j] = s.es.eigenvalues()[0] / sb;
    }
  });
  std::vector<std::pair<double, int>> out;
  for (int j = 0; j < count; ++j) {
    if (value[j] != kInf) out.emplace_back(std::isnan(value[j]) ? -kInf : value[j], left_out[j]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Eigen::MatrixXd ZeroLike(const SdpBlock& blk) {
  return blk.diagonal ? Eigen::MatrixXd::Zero(blk.size, 1) : Eigen::MatrixXd::Zero(blk.size, blk.size);
}

}  // namespace

bool SolveByBlockGeneration(const SdpProblem& p, SolveMode mode, const BarrierSolverOptions& o, int margin_var,
                            BarrierSolverResult* result) {
  const int N = static_cast<int>(p.blocks.size());
  if (!o.block_generation || N < o.block_generation_min_blocks) return false;
  const auto t_start = Clock::now();
  // Groups of blocks with the same size, kind and variables: a small group (a normalisation
  // such as P - tI) is always kept; the large ones (one block per grid point) are sampled.
  std::map<std::tuple<int, bool, std::vector<int>>, int> group_of;
  std::vector<std::vector<int>> members;
  for (int b = 0; b < N; ++b) {
    const SdpBlock& blk = p.blocks[b];
    std::vector<int> vars;
    vars.reserve(blk.coefficients.size());
    for (const BlockCoefficient& k : blk.coefficients) {
      if (k.var > 0) vars.push_back(k.var);
    }
    auto [it, fresh] = group_of.try_emplace({blk.size, blk.diagonal, std::move(vars)}, int(members.size()));
    if (fresh) members.emplace_back();
    members[it->second].push_back(b);
  }
  std::vector<char> in(N, 0);
  int large_total = 0;
  for (const auto& g : members) {
    if (int(g.size()) <= o.block_generation_keep_group) {
      for (int b : g) in[b] = 1;
    } else {
      large_total += int(g.size());
    }
  }
  if (large_total == 0) return false;
  // Groups in order of their first block, so that the choice depends on the problem only.
  for (const auto& g : members) {
    const int ng = int(g.size());
    if (ng <= o.block_generation_keep_group) continue;
    const int kg = std::clamp(int(std::llround(double(o.block_generation_initial) * ng / large_total)), 1, ng);
    for (int j = 0; j < kg; ++j) in[g[std::size_t((2 * std::int64_t(j) + 1) * ng / (2 * kg))]] = 1;
  }
  for (int b : o.block_generation_seed_blocks) in[std::size_t(b)] = 1;  // checked by BarrierSolver::Solve
  const double max_active = o.block_generation_max_fraction * N;
  if (std::count(in.begin(), in.end(), 1) > max_active) return false;

  auto t0 = Clock::now();
  const CoefficientNorms norms = ComputeNorms(p);
  // The whole problem's scaling, for every relaxation (same tolerances as a whole solve).
  LayoutScaling scaling;
  {
    Eigen::VectorXd norm2 = Eigen::VectorXd::Zero(p.num_vars);
    double f0_norm2 = 0.0;
    for (int b = 0; b < N; ++b) {
      const SdpBlock& blk = p.blocks[b];
      for (std::size_t c = 0; c < blk.coefficients.size(); ++c) {
        const double v = norms.norm[norms.begin[b] + c];
        if (blk.coefficients[c].var == 0) {
          f0_norm2 += v * v;
        } else {
          norm2[blk.coefficients[c].var - 1] += v * v;
        }
      }
    }
    scaling = ScalingFromNorms(p.c, norm2, f0_norm2);
  }
  const int threads = o.num_threads > 0 ? o.num_threads : int(std::max(1u, std::thread::hardware_concurrency()));
  double check_s = Since(t0);

  BarrierSolverOptions sub_o = o;
  sub_o.block_generation = false;
  SdpProblem sub;
  sub.num_vars = p.num_vars;
  sub.c = p.c;
  BarrierSolverSummary acc;  // work summed over the rounds
  auto accumulate = [&](const BarrierSolverSummary& s) {
    acc.iterations += s.iterations;
    acc.schur_qr_iterations += s.schur_qr_iterations;
    acc.setup_s += s.setup_s;
    acc.schur_s += s.schur_s;
    acc.factor_s += s.factor_s;
    acc.line_search_s += s.line_search_s;
  };
  // The whole run's counters and times, over every relaxation solved.
  auto report_totals = [&](BarrierSolverSummary* s) {
    s->iterations = acc.iterations;
    s->schur_qr_iterations = acc.schur_qr_iterations;
    s->setup_s = acc.setup_s;
    s->schur_s = acc.schur_s;
    s->factor_s = acc.factor_s;
    s->line_search_s = acc.line_search_s;
    s->check_s = check_s;
  };
  std::vector<int> active, left_out;
  BarrierSolverResult last;
  std::string why_whole;
  int rounds_done = 0;
  for (int round = 1; round <= o.block_generation_max_rounds; ++round) {
    active.clear();
    left_out.clear();
    for (int b = 0; b < N; ++b) (in[b] ? active : left_out).push_back(b);
    sub.blocks.clear();
    sub.blocks.reserve(active.size());
    for (int b : active) sub.blocks.push_back(p.blocks[b]);
    last = SolveWhole(sub, mode, sub_o, margin_var, &scaling);
    BarrierSolverResult& r = last;
    accumulate(r.summary);
    rounds_done = round;
    const SolverStatus st = r.summary.status;
    t0 = Clock::now();
    std::vector<std::pair<double, int>> failing;
    if (st == SolverStatus::kUnbounded) {
      failing = FailingBlocks(p, norms, left_out, r.x, 0.0, -o.infeasibility_tolerance, threads);
    } else if (st != SolverStatus::kInfeasible) {
      failing = FailingBlocks(p, norms, left_out, r.x, 1.0, o.block_generation_tolerance, threads);
    }
    check_s += Since(t0);
    if (o.verbose) {
      std::fprintf(stderr, "block generation round %d: %zu of %d blocks, %s, %zu left-out blocks fail\n", round,
                   active.size(), N, ToString(st), failing.size());
    }
    const bool answer = st == SolverStatus::kOptimal || st == SolverStatus::kMarginal ||
                        st == SolverStatus::kInfeasible || st == SolverStatus::kUnbounded;
    if (failing.empty() && answer) {
      // The relaxation's answer is the whole problem's.
      BarrierSolverResult& res = *result;
      res.x = std::move(r.x);
      res.slack.assign(N, Eigen::MatrixXd());
      res.dual.assign(N, Eigen::MatrixXd());
      for (std::size_t j = 0; j < active.size(); ++j) {
        res.slack[active[j]] = std::move(r.slack[j]);
        res.dual[active[j]] = std::move(r.dual[j]);
      }
      const double f0_factor = st == SolverStatus::kUnbounded ? 0.0 : 1.0;
      for (int b : left_out) {
        const SdpBlock& blk = p.blocks[b];
        res.slack[b] = ZeroLike(blk);
        AssembleBlock(blk, &norms.norm[norms.begin[b]], res.x, f0_factor, res.slack[b].data());
        res.dual[b] = ZeroLike(blk);
      }
      BarrierSolverSummary& s = res.summary;
      s = std::move(r.summary);
      s.num_blocks = N;
      s.active_blocks = static_cast<int>(active.size());
      res.active_block_indices = active;
      s.block_generation_rounds = round;
      s.block_generation_fallback = false;
      report_totals(&s);
      s.message += " [block generation: " + std::to_string(active.size()) + " of " + std::to_string(N) +
                   " blocks, " + std::to_string(round) + " rounds; every left-out block satisfied]";
      s.total_s = Since(t_start);
      return true;
    }
    if (failing.empty()) {
      why_whole = std::string("a relaxation ended ") + ToString(st) + " with every left-out block satisfied";
      break;
    }
    const std::size_t add = std::min<std::size_t>(failing.size(), std::size_t(o.block_generation_add));
    if (double(active.size() + add) > max_active) {
      why_whole = "the relaxation would hold more than block_generation_max_fraction of the blocks";
      break;
    }
    for (std::size_t a = 0; a < add; ++a) in[failing[a].second] = 1;
    if (round == o.block_generation_max_rounds) why_whole = "block_generation_max_rounds reached";
  }
  if (!o.block_generation_whole_fallback) {
    // No answer: the last relaxation's x, padded, under an honest status.
    BarrierSolverResult& res = *result;
    res.x = std::move(last.x);
    res.slack.assign(N, Eigen::MatrixXd());
    res.dual.assign(N, Eigen::MatrixXd());
    for (std::size_t j = 0; j < active.size() && j < last.slack.size(); ++j) {
      res.slack[active[j]] = std::move(last.slack[j]);
      res.dual[active[j]] = std::move(last.dual[j]);
    }
    for (int b : left_out) {
      const SdpBlock& blk = p.blocks[b];
      res.slack[b] = ZeroLike(blk);
      if (res.x.size() == p.num_vars) AssembleBlock(blk, &norms.norm[norms.begin[b]], res.x, 1.0, res.slack[b].data());
      res.dual[b] = ZeroLike(blk);
    }
    res.active_block_indices = active;
    BarrierSolverSummary& s = res.summary;
    s = std::move(last.summary);
    s.status = SolverStatus::kIterationLimit;
    s.num_blocks = N;
    s.active_blocks = static_cast<int>(active.size());
    s.block_generation_rounds = rounds_done;
    s.block_generation_fallback = false;
    report_totals(&s);
    s.message = "block generation stopped (" + why_whole +
                ") and block_generation_whole_fallback is off: no answer for the whole problem";
    s.total_s = Since(t_start);
    return true;
  }
  // Fallback: the whole problem.
  BarrierSolverResult& res = *result;
  res = SolveWhole(p, mode, sub_o, margin_var);
  res.active_block_indices.resize(std::size_t(N));
  for (int b = 0; b < N; ++b) res.active_block_indices[std::size_t(b)] = b;
  BarrierSolverSummary& s = res.summary;
  accumulate(s);
  s.block_generation_rounds = rounds_done;
  s.block_generation_fallback = true;
  report_totals(&s);
  s.message += " [block generation stopped (" + why_whole + "): the whole problem was solved]";
  s.total_s = Since(t_start);
  return true;
}

}  // namespace fzlmi::lmi::internal
