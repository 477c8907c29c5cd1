#include "minimax_fit.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design::internal {

void AddDiagonalEntry(lmi::SdpBlock* b, int var, int row, double v) {
  if (v == 0.0) return;
  for (auto& c : b->coefficients)
    if (c.var == var) {
      c.entries.push_back({row, row, v});
      return;
    }
  lmi::BlockCoefficient c;
  c.var = var;
  c.entries.push_back({row, row, v});
  b->coefficients.push_back(std::move(c));
}

void SortCoefficients(lmi::SdpBlock* b) {
  std::sort(b->coefficients.begin(), b->coefficients.end(),
            [](const lmi::BlockCoefficient& a, const lmi::BlockCoefficient& c) { return a.var < c.var; });
}

lmi::SdpBlock BallBlock(int thetas, int s_var, double radius, const std::string& label) {
  lmi::SdpBlock soc;
  soc.size = thetas + 1;
  soc.label = label;
  lmi::BlockCoefficient diag;
  diag.var = s_var;
  for (int r = 0; r <= thetas; ++r) diag.entries.push_back({r, r, s_var == 0 ? -radius : 1.0});
  soc.coefficients.push_back(std::move(diag));
  for (int x = 0; x < thetas; ++x) {
    lmi::BlockCoefficient c;
    c.var = x + 1;
    c.entries.push_back({x, thetas, 1.0});
    soc.coefficients.push_back(std::move(c));
  }
  SortCoefficients(&soc);
  return soc;
}

namespace {

// An LP block built row by row, its coefficients held per variable (tens of thousands of
// rows: no search for the variable's coefficient per entry).
class LpRows {
 public:
  explicit LpRows(int num_vars) : per_var_(static_cast<size_t>(num_vars) + 1) {}
  // Row `row_` gets sum_j coef_j x_j - f0 >= 0 (var 0 holds F_0).
  void Add(int var, double v) {
    if (v != 0.0) per_var_[static_cast<size_t>(var)].push_back({row_, row_, v});
  }
  void EndRow() { ++row_; }
  lmi::SdpBlock Finish(const std::string& label) {
    lmi::SdpBlock b;
    b.diagonal = true;
    b.size = row_;
    b.label = label;
    for (size_t v = 0; v < per_var_.size(); ++v) {
      if (per_var_[v].empty()) continue;
      lmi::BlockCoefficient c;
      c.var = static_cast<int>(v);
      c.entries = std::move(per_var_[v]);
      b.coefficients.push_back(std::move(c));
    }
    return b;
  }

 private:
  std::vector<std::vector<lmi::SymEntry>> per_var_;
  int row_ = 0;
};

struct Layout {
  std::vector<int> offset;  // of theta_i in x (0-based)
  int thetas = 0;
};

Layout MakeLayout(const std::vector<FitSamples>& samples) {
  Layout l;
  for (const auto& s : samples) {
    if (s.basis.rows() != s.y.size() || s.y.size() == 0)
      throw InputError("minimax fit: every joint needs samples, one basis row per target");
    l.offset.push_back(l.thetas);
    l.thetas += static_cast<int>(s.basis.cols());
  }
  return l;
}

// Rows sign (theta_i^T b - y) + w_i t >= 0 (t_var >= 1) or, with t_var == 0,
// sign (theta_i^T b - y) + cap_i >= 0.
void AddErrorRows(const std::vector<FitSamples>& samples, const Layout& l, int t_var, const Eigen::VectorXd* cap,
                  const Eigen::VectorXd* weight, LpRows* rows) {
  for (size_t i = 0; i < samples.size(); ++i) {
    const FitSamples& s = samples[i];
    const double w = weight && weight->size() > 0 ? (*weight)(static_cast<Eigen::Index>(i)) : 1.0;
    for (Eigen::Index k = 0; k < s.y.size(); ++k) {
      for (int sign : {+1, -1}) {
        if (t_var > 0) rows->Add(t_var, w);
        for (Eigen::Index r = 0; r < s.basis.cols(); ++r) rows->Add(l.offset[i] + static_cast<int>(r) + 1, sign * s.basis(k, r));
        rows->Add(0, sign * s.y(k) - (cap ? (*cap)(static_cast<Eigen::Index>(i)) : 0.0));
        rows->EndRow();
      }
    }
  }
}

lmi::BarrierSolverResult Solve(const lmi::SdpProblem& p, const lmi::BarrierSolverOptions& o, const char* what) {
  const lmi::BarrierSolver solver(o);
  lmi::BarrierSolverResult r = solver.Solve(p, lmi::SolveMode::kMinimiseObjective);
  const lmi::SolverStatus st = r.summary.status;
  if (st == lmi::SolverStatus::kInfeasible)
    throw NumericalError(std::string("minimax fit (") + what + "): infeasible (the projection set is empty)");
  // A fit that stopped short still gives a usable theta: its errors are measured from theta
  // itself, never taken from the solver's objective.
  if (st != lmi::SolverStatus::kOptimal && st != lmi::SolverStatus::kOptimalInaccurate &&
      st != lmi::SolverStatus::kIterationLimit && st != lmi::SolverStatus::kNumericalFailure)
    throw NumericalError(std::string("minimax fit (") + what + "): the LMI core ended " + lmi::ToString(st));
  if (r.x.size() != p.num_vars || !r.x.allFinite())
    throw NumericalError(std::string("minimax fit (") + what + "): the LMI core returned no solution");
  return r;
}

// theta per joint, brought exactly inside the set (an interior-point answer is inside to
// rounding only).
std::vector<Eigen::VectorXd> Thetas(const Eigen::VectorXd& x, const Layout& l, const std::vector<FitSamples>& samples,
                                    const FitSetSpec& set, const Eigen::VectorXd* lo, const Eigen::VectorXd* hi,
                                    double radius) {
  std::vector<Eigen::VectorXd> out;
  for (size_t i = 0; i < samples.size(); ++i) {
    Eigen::VectorXd t = x.segment(l.offset[i], samples[i].basis.cols());
    if (set.set == FitSet::kBox) t = t.cwiseMax((*lo)(static_cast<Eigen::Index>(i))).cwiseMin((*hi)(static_cast<Eigen::Index>(i)));
    if (set.set == FitSet::kFree) t = t.cwiseMax(-set.free_bound).cwiseMin(set.free_bound);
    out.push_back(std::move(t));
  }
  if (set.set == FitSet::kBall) {
    double sq = 0.0;
    for (const auto& t : out) sq += t.squaredNorm();
    if (std::sqrt(sq) > radius)
      for (auto& t : out) t *= radius / std::sqrt(sq) * (1.0 - 1e-15);
  }
  return out;
}

void ValidateSet(const FitSetSpec& set, size_t joints) {
  if (set.set == FitSet::kBall && !(set.radius > 0.0 && std::isfinite(set.radius)))
    throw InputError("minimax fit: the ball's radius must be > 0");
  if (set.set == FitSet::kBox) {
    if (set.lo.size() != static_cast<Eigen::Index>(joints) || set.hi.size() != set.lo.size())
      throw InputError("minimax fit: the boxes need one [lo, hi] per joint");
    for (Eigen::Index i = 0; i < set.lo.size(); ++i)
      if (!(set.lo(i) <= set.hi(i)) || !std::isfinite(set.lo(i)) || !std::isfinite(set.hi(i)))
        throw InputError("minimax fit: box " + std::to_string(i + 1) + " is empty or not finite");
  }
  if (set.set == FitSet::kFree && !(set.free_bound > 0.0 && std::isfinite(set.free_bound)))
    throw InputError("minimax fit: the free fit needs a bound > 0");
}

}  // namespace

double MaxSampleError(const FitSamples& s, const Eigen::VectorXd& theta, int* where) {
  const Eigen::VectorXd err = (s.y - s.basis * theta).cwiseAbs();
  Eigen::Index k = 0;
  const double m = err.maxCoeff(&k);
  if (where) *where = static_cast<int>(k);
  return m;
}

namespace {

FitSolution SolveMinimaxFitAll(const std::vector<FitSamples>& samples, const FitSetSpec& set,
                               const lmi::BarrierSolverOptions& solver, const Eigen::VectorXd& weight) {
  ValidateSet(set, samples.size());
  if (weight.size() != 0 &&
      (weight.size() != static_cast<Eigen::Index>(samples.size()) || !weight.allFinite() || !(weight.minCoeff() > 0.0)))
    throw InputError("minimax fit: one weight > 0 per joint");
  const Layout l = MakeLayout(samples);
  const int t_var = l.thetas + 1;
  lmi::SdpProblem p;
  p.num_vars = l.thetas + 1;
  p.c = Eigen::VectorXd::Zero(p.num_vars);
  p.c(l.thetas) = 1.0;
  LpRows rows(p.num_vars);
  AddErrorRows(samples, l, t_var, nullptr, &weight, &rows);
  for (size_t i = 0; i < samples.size(); ++i) {
    for (int r = 0; r < samples[i].basis.cols(); ++r) {
      const int var = l.offset[i] + r + 1;
      double lo = 0, hi = 0;
      if (set.set == FitSet::kBall) continue;
      if (set.set == FitSet::kBox) {
        lo = set.lo(static_cast<Eigen::Index>(i));
        hi = set.hi(static_cast<Eigen::Index>(i));
      } else {
        lo = -set.free_bound;
        hi = set.free_bound;
      }
      rows.Add(var, 1.0), rows.Add(0, lo), rows.EndRow();     // theta >= lo
      rows.Add(var, -1.0), rows.Add(0, -hi), rows.EndRow();   // theta <= hi
    }
  }
  p.blocks.push_back(rows.Finish("|y - theta^T b| <= t at every sample; theta's bounds"));
  if (set.set == FitSet::kBall) p.blocks.push_back(BallBlock(l.thetas, 0, set.radius, "|Theta| <= radius"));
  const auto r = Solve(p, solver, "minimax");
  FitSolution out;
  out.theta = Thetas(r.x, l, samples, set, &set.lo, &set.hi, set.radius);
  out.status = r.summary.status;
  out.iterations = r.summary.iterations;
  out.radius = set.radius;
  out.lo = set.lo;
  out.hi = set.hi;
  return out;
}

FitSolution SolveSmallestSetAll(const std::vector<FitSamples>& samples, const Eigen::VectorXd& cap,
                                const FitSetSpec& set, const lmi::BarrierSolverOptions& solver) {
  ValidateSet(set, samples.size());
  if (set.set == FitSet::kFree) throw InputError("minimax fit: the smallest set needs a ball or boxes");
  if (cap.size() != static_cast<Eigen::Index>(samples.size()) || !(cap.minCoeff() >= 0.0) || !cap.allFinite())
    throw InputError("minimax fit: one error cap >= 0 per joint");
  const Layout l = MakeLayout(samples);
  const int n = static_cast<int>(samples.size());
  lmi::SdpProblem p;
  FitSolution out;
  if (set.set == FitSet::kBall) {
    // x = (theta, s): minimise s with |theta| <= s.
    p.num_vars = l.thetas + 1;
    p.c = Eigen::VectorXd::Zero(p.num_vars);
    p.c(l.thetas) = 1.0;
    LpRows rows(p.num_vars);
    AddErrorRows(samples, l, 0, &cap, nullptr, &rows);
    p.blocks.push_back(rows.Finish("|y - theta^T b| <= cap at every sample"));
    p.blocks.push_back(BallBlock(l.thetas, l.thetas + 1, 0.0, "|Theta| <= s"));
    const auto r = Solve(p, solver, "smallest ball");
    double sq = 0.0;
    for (int x = 0; x < l.thetas; ++x) sq += r.x(x) * r.x(x);
    out.radius = std::sqrt(sq);  // the norm of the theta found (what a radius must reach)
    FitSetSpec free = set;
    free.set = FitSet::kBall;
    free.radius = out.radius * (1.0 + 1e-15) + 1e-300;
    out.theta = Thetas(r.x, l, samples, free, nullptr, nullptr, free.radius);
    out.status = r.summary.status;
    out.iterations = r.summary.iterations;
    return out;
  }
  // x = (theta, lo_1..lo_n, hi_1..hi_n): minimise sum (hi_i - lo_i), lo_i <= theta_i <= hi_i,
  // lo_i <= the given lo, hi_i >= the given hi (lo_i may reach 0 or below: the finding says so).
  const int lo0 = l.thetas, hi0 = l.thetas + n;
  p.num_vars = l.thetas + 2 * n;
  p.c = Eigen::VectorXd::Zero(p.num_vars);
  for (int i = 0; i < n; ++i) p.c(lo0 + i) = -1.0, p.c(hi0 + i) = 1.0;
  LpRows rows(p.num_vars);
  AddErrorRows(samples, l, 0, &cap, nullptr, &rows);
  for (int i = 0; i < n; ++i) {
    for (int r = 0; r < samples[static_cast<size_t>(i)].basis.cols(); ++r) {
      const int var = l.offset[static_cast<size_t>(i)] + r + 1;
      rows.Add(var, 1.0), rows.Add(lo0 + i + 1, -1.0), rows.EndRow();  // theta - lo >= 0
      rows.Add(hi0 + i + 1, 1.0), rows.Add(var, -1.0), rows.EndRow();  // hi - theta >= 0
    }
    rows.Add(lo0 + i + 1, -1.0), rows.Add(0, -set.lo(i)), rows.EndRow();  // lo_i <= given lo
    rows.Add(hi0 + i + 1, 1.0), rows.Add(0, set.hi(i)), rows.EndRow();   // hi_i >= given hi
  }
  p.blocks.push_back(rows.Finish("|y - theta^T b| <= cap at every sample; lo <= theta <= hi"));
  const auto r = Solve(p, solver, "smallest boxes");
  out.lo = r.x.segment(lo0, n).cwiseMin(set.lo);
  out.hi = r.x.segment(hi0, n).cwiseMax(set.hi);
  // The boxes reported hold the theta found: widen them to it (rounding of the interior point).
  FitSetSpec box = set;
  box.set = FitSet::kFree;
  box.free_bound = 1e300;
  out.theta = Thetas(r.x, l, samples, box, nullptr, nullptr, 0.0);
  for (int i = 0; i < n; ++i) {
    out.lo(i) = std::min(out.lo(i), out.theta[static_cast<size_t>(i)].minCoeff());
    out.hi(i) = std::max(out.hi(i), out.theta[static_cast<size_t>(i)].maxCoeff());
  }
  out.status = r.summary.status;
  out.iterations = r.summary.iterations;
  return out;
}

// Row generation (cutting planes, as column generation on the dual LP): solve on a subset of
// the samples, add the samples the answer violates, repeat. An answer that violates no sample
// is the answer on all of them: the subset's optimum is <= the whole set's, and the answer is
// feasible for the whole set. `limit(i, sol)` is the error joint i may have at the answer.
constexpr size_t kFirstRows = 512;   // samples per joint in the first subset (spread evenly)
constexpr size_t kAddedRows = 256;   // most violated samples added per joint and round
constexpr int kMaxRounds = 30;       // then the whole set is solved

template <class Solve, class Limit>
FitSolution WithRowGeneration(const std::vector<FitSamples>& samples, const Solve& solve, const Limit& limit) {
  std::vector<std::vector<Eigen::Index>> rows(samples.size());
  std::vector<std::vector<char>> in(samples.size());
  for (size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Index n = samples[i].y.size();
    in[i].assign(static_cast<size_t>(n), 0);
    const Eigen::Index stride = std::max<Eigen::Index>(1, n / static_cast<Eigen::Index>(kFirstRows));
    auto add = [&](Eigen::Index k) {
      if (!in[i][static_cast<size_t>(k)]) in[i][static_cast<size_t>(k)] = 1, rows[i].push_back(k);
    };
    for (Eigen::Index k = 0; k < n; k += stride) add(k);
    Eigen::Index kmax = 0, kmin = 0;
    samples[i].y.maxCoeff(&kmax);
    samples[i].y.minCoeff(&kmin);
    add(kmax);
    add(kmin);
  }
  int iterations = 0;
  for (int round = 0; round < kMaxRounds; ++round) {
    bool all = true;
    std::vector<FitSamples> sub(samples.size());
    for (size_t i = 0; i < samples.size(); ++i) {
      all = all && rows[i].size() == static_cast<size_t>(samples[i].y.size());
      std::sort(rows[i].begin(), rows[i].end());
      sub[i].y.resize(static_cast<Eigen::Index>(rows[i].size()));
      sub[i].basis.resize(static_cast<Eigen::Index>(rows[i].size()), samples[i].basis.cols());
      for (size_t r = 0; r < rows[i].size(); ++r) {
        sub[i].y(static_cast<Eigen::Index>(r)) = samples[i].y(rows[i][r]);
        sub[i].basis.row(static_cast<Eigen::Index>(r)) = samples[i].basis.row(rows[i][r]);
      }
    }
    FitSolution sol = solve(all ? samples : sub);
    iterations += sol.iterations;
    sol.iterations = iterations;
    if (all) return sol;
    bool violated = false;
    for (size_t i = 0; i < samples.size(); ++i) {
      const double bound = limit(i, sub[i], sol);
      const Eigen::VectorXd err = (samples[i].y - samples[i].basis * sol.theta[i]).cwiseAbs();
      std::vector<std::pair<double, Eigen::Index>> over;
      for (Eigen::Index k = 0; k < err.size(); ++k)
        if (!in[i][static_cast<size_t>(k)] && err(k) > bound) over.emplace_back(err(k) - bound, k);
      if (over.empty()) continue;
      violated = true;
      const size_t take = std::min(over.size(), kAddedRows);
      std::partial_sort(over.begin(), over.begin() + static_cast<std::ptrdiff_t>(take), over.end(),
                        [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
      for (size_t j = 0; j < take; ++j) in[i][static_cast<size_t>(over[j].second)] = 1, rows[i].push_back(over[j].second);
    }
    if (!violated) return sol;
  }
  FitSolution sol = solve(samples);
  sol.iterations += iterations;
  return sol;
}

// Slack of the violation test, relative: an interior-point answer meets its rows to rounding.
constexpr double kRowSlack = 1e-9;

}  // namespace

FitSolution SolveMinimaxFit(const std::vector<FitSamples>& samples, const FitSetSpec& set,
                            const lmi::BarrierSolverOptions& solver, const Eigen::VectorXd& weight) {
  ValidateSet(set, samples.size());
  MakeLayout(samples);  // validates the samples
  if (weight.size() != 0 &&
      (weight.size() != static_cast<Eigen::Index>(samples.size()) || !weight.allFinite() || !(weight.minCoeff() > 0.0)))
    throw InputError("minimax fit: one weight > 0 per joint");
  // The answer's t on the subset, from theta itself: max_i max_k |err_ik| / w_i.
  double t = 0.0;
  return WithRowGeneration(
      samples, [&](const std::vector<FitSamples>& s) {
        FitSolution sol = SolveMinimaxFitAll(s, set, solver, weight);
        t = 0.0;
        for (size_t i = 0; i < s.size(); ++i)
          t = std::max(t, MaxSampleError(s[i], sol.theta[i]) / (weight.size() ? weight(static_cast<Eigen::Index>(i)) : 1.0));
        return sol;
      },
      [&](size_t i, const FitSamples&, const FitSolution&) {
        const double w = weight.size() ? weight(static_cast<Eigen::Index>(i)) : 1.0;
        return w * t * (1.0 + kRowSlack);
      });
}

FitSolution SolveSmallestSet(const std::vector<FitSamples>& samples, const Eigen::VectorXd& cap, const FitSetSpec& set,
                             const lmi::BarrierSolverOptions& solver) {
  ValidateSet(set, samples.size());
  if (set.set == FitSet::kFree) throw InputError("minimax fit: the smallest set needs a ball or boxes");
  if (cap.size() != static_cast<Eigen::Index>(samples.size()) || !(cap.minCoeff() >= 0.0) || !cap.allFinite())
    throw InputError("minimax fit: one error cap >= 0 per joint");
  MakeLayout(samples);
  return WithRowGeneration(
      samples, [&](const std::vector<FitSamples>& s) { return SolveSmallestSetAll(s, cap, set, solver); },
      [&](size_t i, const FitSamples& sub, const FitSolution& sol) {
        // The caps as the subset's answer meets them (an interior point meets them to rounding).
        return std::max(cap(static_cast<Eigen::Index>(i)), MaxSampleError(sub, sol.theta[i])) * (1.0 + kRowSlack);
      });
}

}  // namespace fzlmi::design::internal
