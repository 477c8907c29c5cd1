#include "fzlmi/design/gain_search.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "design/nlopt_termination_map.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/word_list.hpp"
#include "fzlmi/design/spec_family.hpp"

namespace fzlmi::design {

const char* ToString(EvaluationStatus s) {
  switch (s) {
    case EvaluationStatus::kOk: return "ok";
    case EvaluationStatus::kNotHurwitz: return "not_hurwitz";
    case EvaluationStatus::kSolverFailed: return "solver_failed";
  }
  return "?";
}

const char* ToString(SearchPhase p) {
  switch (p) {
    case SearchPhase::kStart: return "start";
    case SearchPhase::kGlobal: return "global";
    case SearchPhase::kLocal: return "local";
    case SearchPhase::kRefine: return "refine";
  }
  return "?";
}

SearchPhase ParseSearchPhase(const std::string& text, const std::string& what) {
  for (const SearchPhase p : {SearchPhase::kStart, SearchPhase::kGlobal, SearchPhase::kLocal, SearchPhase::kRefine})
    if (text == ToString(p)) return p;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"start", "global", "local", "refine"}, text));
}

const char* ToString(DesignObjective o) {
  switch (o) {
    case DesignObjective::kScaleMargin: return "scale_margin";
    case DesignObjective::kMargin: return "margin";
    case DesignObjective::kBound: return "bound";
  }
  return "?";
}

DesignObjective ParseDesignObjective(const std::string& text) {
  if (text == "scale_margin") return DesignObjective::kScaleMargin;
  if (text == "margin") return DesignObjective::kMargin;
  if (text == "bound") return DesignObjective::kBound;
  throw InputError("objective '" + text + "': expected scale_margin, margin or bound");
}

namespace {

const char* GainName(int matrix, int col) {
  static const char* names[2][2] = {{"kp", "kd"}, {"l1", "l2"}};
  return names[matrix][col];
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

bool GainBox::IsValid(int n, std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const Eigen::MatrixXd* lo[2] = {&pd_min, &observer_min};
  const Eigen::MatrixXd* hi[2] = {&pd_max, &observer_max};
  for (int m = 0; m < 2; ++m) {
    if (lo[m]->rows() != n || lo[m]->cols() != 2 || hi[m]->rows() != n || hi[m]->cols() != 2)
      return fail(std::string("the search box of ") + (m ? "L" : "K") + " must be " + std::to_string(n) + " x 2");
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 2; ++j) {
        const double a = (*lo[m])(i, j), b = (*hi[m])(i, j);
        const std::string name = std::string(GainName(m, j)) + " of joint " + std::to_string(i + 1);
        if (!std::isfinite(a) || !std::isfinite(b) || !(a > 0.0) || !(b > 0.0))
          return fail("the search box of " + name + " must be finite and > 0");
        if (a > b) return fail("the search box of " + name + " is inverted (min > max)");
      }
  }
  return true;
}

bool GainBox::Contains(const Gains& g, bool observer) const {
  const auto in = [](const Eigen::MatrixXd& x, const Eigen::MatrixXd& lo, const Eigen::MatrixXd& hi) {
    return x.rows() == lo.rows() && x.cols() == lo.cols() && (x.array() >= lo.array()).all() &&
           (x.array() <= hi.array()).all();
  };
  return in(g.pd, pd_min, pd_max) && (!observer || in(g.observer, observer_min, observer_max));
}

bool GainSearchOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(scale) || !(scale > 0.0)) return fail("scale must be finite and > 0");
  if (budget < 1) return fail("budget must be >= 1");
  if (!(global_fraction >= 0.0 && global_fraction <= 1.0)) return fail("global_fraction must be in [0, 1]");
  if (global_algorithm != "GN_DIRECT_L" && global_algorithm != "GN_CRS2_LM")
    return fail("global algorithm '" + global_algorithm + "': expected GN_DIRECT_L or GN_CRS2_LM");
  if (local_algorithm != "LN_BOBYQA" && local_algorithm != "LN_SBPLX")
    return fail("local algorithm '" + local_algorithm + "': expected LN_BOBYQA or LN_SBPLX");
  if (!(x_tolerance > 0.0) || !std::isfinite(x_tolerance)) return fail("x_tolerance must be > 0");
  if (!(margin_tolerance >= 0.0) || !std::isfinite(margin_tolerance)) return fail("margin tolerance must be >= 0");
  return scale_margin.IsValid(why);
}

double SpectralAbscissa(const LoopMatrices& m, bool observer) {
  double a = Eigen::EigenSolver<Eigen::MatrixXd>(m.Ac, false).eigenvalues().real().maxCoeff();
  if (observer) a = std::max(a, Eigen::EigenSolver<Eigen::MatrixXd>(m.A0, false).eigenvalues().real().maxCoeff());
  return a;
}

GainEvaluator::GainEvaluator(const LambdaSet& set, const BoundInputs& bounds, const MarginSolver& solver,
                             const GainSearchOptions& options)
    : set_(set), bounds_(bounds), solver_(solver), o_(options) {
  std::string why;
  if (!o_.IsValid(&why)) throw InputError("design: " + why);
  if (set_.points.empty()) throw InputError("design: the uncertainty set is empty");
  if (!o_.box.IsValid(set_.n, &why)) throw InputError("design: " + why);
  if (!solver_) throw InputError("design: no margin solver");
}

GainEvaluation GainEvaluator::Evaluate(const Gains& gains, SearchPhase phase) const {
  const auto t0 = std::chrono::steady_clock::now();
  GainEvaluation e;
  e.gains = gains;
  e.phase = phase;
  e.status = EvaluationStatus::kOk;
  e.bound = std::numeric_limits<double>::infinity();
  const Condition c = o_.condition;
  const bool obs = UsesObserver(c);
  try {
    const LoopMatrices lm = LoopMatrices::From(gains);
    e.abscissa = SpectralAbscissa(lm, obs);
    if (!(e.abscissa < 0.0)) {
      // Graded, so that a local method is pushed back towards stable loops.
      e.status = EvaluationStatus::kNotHurwitz;
      e.message = std::string(obs ? "Ac or A0" : "Ac") + " is not Hurwitz (spectral abscissa " +
                  std::to_string(e.abscissa) + ")";
      e.score = kPenaltyScore * (1.0 + std::min(e.abscissa, 1e6));
      e.seconds = Seconds(t0);
      return e;
    }
    switch (o_.objective) {
      case DesignObjective::kScaleMargin: {
        const ScaleMarginResult s = ComputeScaleMargin(c, set_, gains, solver_, o_.scale_margin);
        e.scale_margin = s.s_star;
        e.margin = s.history.empty() ? 0.0 : s.history.front().second;
        // s* = 0: the nominal loop's margin t*(0) <= 0 still ranks the gains.
        e.score = s.s_star > 0.0 ? s.s_star : std::max(e.margin, -1e6);
        break;
      }
      case DesignObjective::kMargin:
      case DesignObjective::kBound: {
        MarginProblemOptions mo;
        mo.scale = o_.scale;
        const MarginSolution sol = SolveMarginOverSet(c, set_, gains, mo, solver_, o_.scale_margin.active_set);
        if (sol.status != MarginSolution::Status::kSolved || !std::isfinite(sol.t))
          throw NumericalError("the SDP solver failed: " + sol.message);
        e.margin = sol.t;
        if (o_.objective == DesignObjective::kMargin) {
          e.score = std::max(sol.t, -1e6);
        } else if (sol.t > o_.margin_tolerance) {
          const SpecVariables v = UnpackSpecVariables(c, lm.n, sol.x);
          const UltimateBounds b = ComputeUltimateBounds(c, set_, lm, v.P, obs ? v.P0 : v.P, o_.scale, bounds_);
          if (b.available && std::isfinite(b.error) && b.error > 0.0) {
            e.bound = b.error;
            e.score = -std::log10(b.error);
          } else {
            e.score = -1e3;
          }
        } else {
          e.score = -1e3 + std::max(sol.t, -1e6);
        }
        break;
      }
    }
  } catch (const std::exception& ex) {
    e.status = EvaluationStatus::kSolverFailed;
    e.message = ex.what();
    e.score = kPenaltyScore;
  }
  if (!std::isfinite(e.score)) {
    e.status = EvaluationStatus::kSolverFailed;
    e.message = "the inner problem gave a non-finite value";
    e.score = kPenaltyScore;
  }
  e.seconds = Seconds(t0);
  return e;
}

LogGainMap::LogGainMap(const Gains& start, const GainBox& box, bool observer) : base(start) {
  const int n = start.joints();
  for (int i = 0; i < n; ++i)
    for (int m = 0; m < (observer ? 2 : 1); ++m)
      for (int j = 0; j < 2; ++j) {
        const double lo = (m ? box.observer_min : box.pd_min)(i, j);
        const double hi = (m ? box.observer_max : box.pd_max)(i, j);
        if (lo == hi) {
          (m ? base.observer : base.pd)(i, j) = lo;
          continue;
        }
        entries.emplace_back(m, i * 2 + j);
        lower.push_back(std::log(lo));
        upper.push_back(std::log(hi));
      }
}

Gains LogGainMap::ToGains(const std::vector<double>& x) const {
  Gains g = base;
  for (size_t k = 0; k < entries.size(); ++k) {
    const auto [m, f] = entries[k];
    (m ? g.observer : g.pd)(f / 2, f % 2) = std::exp(std::clamp(x[k], lower[k], upper[k]));
  }
  return g;
}

std::vector<double> LogGainMap::FromGains(const Gains& g) const {
  std::vector<double> x(entries.size());
  for (size_t k = 0; k < entries.size(); ++k) {
    const auto [m, f] = entries[k];
    const double v = (m ? g.observer : g.pd)(f / 2, f % 2);
    x[k] = std::clamp(v > 0.0 ? std::log(v) : lower[k], lower[k], upper[k]);
  }
  return x;
}

namespace {

struct PhaseContext {
  const GainEvaluator* evaluator;
  const LogGainMap* map;
  GainSearchResult* result;
  PhaseSummary* phase;
  int limit;
};

double NloptObjective(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* ctx = static_cast<PhaseContext*>(data);
  if (!grad.empty()) std::fill(grad.begin(), grad.end(), 0.0);  // derivative-free methods only
  if (ctx->phase->evaluations >= ctx->limit) throw nlopt::forced_stop();
  GainEvaluation e = ctx->evaluator->Evaluate(ctx->map->ToGains(x), ctx->phase->name);
  ++ctx->phase->evaluations;
  ctx->result->history.push_back(e);
  if (ctx->phase->evaluations == 1 || e.score > ctx->phase->best.score) ctx->phase->best = e;
  if (e.score > ctx->result->best.score) ctx->result->best = e;
  return e.score;
}

void RunPhase(SearchPhase name, const std::string& algorithm, int limit, const std::vector<double>& x0,
              const GainEvaluator& ev, const LogGainMap& map, GainSearchResult& res) {
  PhaseSummary ph;
  ph.name = name;
  ph.algorithm = algorithm;
  const auto t0 = std::chrono::steady_clock::now();
  if (limit <= 0 || map.size() == 0) {
    ph.termination = map.size() == 0 ? "no free gain" : "no budget";
    res.phases.push_back(ph);
    return;
  }
  const nlopt::algorithm alg = algorithm == "GN_DIRECT_L"  ? nlopt::GN_DIRECT_L
                               : algorithm == "GN_CRS2_LM" ? nlopt::GN_CRS2_LM
                               : algorithm == "LN_BOBYQA"  ? nlopt::LN_BOBYQA
                                                           : nlopt::LN_SBPLX;
  nlopt::srand(ev.options().seed);
  nlopt::opt opt(alg, static_cast<unsigned>(map.size()));
  opt.set_lower_bounds(map.lower);
  opt.set_upper_bounds(map.upper);
  opt.set_maxeval(limit);
  if (name == SearchPhase::kLocal) {
    opt.set_xtol_rel(ev.options().x_tolerance);
    // Initial step: a tenth of each log range (at least a factor 1.05).
    std::vector<double> dx(map.size());
    for (int k = 0; k < map.size(); ++k) dx[k] = std::max(0.1 * (map.upper[k] - map.lower[k]), std::log(1.05));
    opt.set_initial_step(dx);
  }
  PhaseContext ctx{&ev, &map, &res, &ph, limit};
  opt.set_max_objective(NloptObjective, &ctx);
  std::vector<double> x = x0;
  double f = 0.0;
  try {
    const nlopt::result r = opt.optimize(x, f);
    ph.nlopt = internal::ToNloptTermination(r);
    ph.termination = ToString(*ph.nlopt);
    if (*ph.nlopt == NloptTermination::kFailed) ph.termination += " (" + std::to_string(static_cast<int>(r)) + ")";
  } catch (const nlopt::forced_stop&) {
    ph.nlopt = NloptTermination::kBudgetReached;
    ph.termination = ToString(*ph.nlopt);
  } catch (const nlopt::roundoff_limited&) {
    ph.nlopt = NloptTermination::kRoundoffLimited;
    ph.termination = ToString(*ph.nlopt);
  } catch (const std::exception& e) {
    ph.nlopt = NloptTermination::kFailed;
    ph.termination = std::string("stopped: ") + e.what();
  }
  ph.seconds = Seconds(t0);
  res.phases.push_back(ph);
}

}  // namespace

GainSearchResult SearchGains(const Gains& start, const GainEvaluator& ev) {
  const GainSearchOptions& o = ev.options();
  std::string why;
  if (!start.IsValid(&why)) throw InputError("design: start gains: " + why);
  const bool obs = UsesObserver(o.condition);
  const LogGainMap map(start, o.box, obs);
  GainSearchResult res;
  {
    const auto t0 = std::chrono::steady_clock::now();
    PhaseSummary ph;
    ph.name = SearchPhase::kStart;
    ph.algorithm = "the config's gains";
    ph.best = ev.Evaluate(start, SearchPhase::kStart);
    ph.evaluations = 1;
    ph.seconds = Seconds(t0);
    ph.termination = ToString(ph.best.status);
    res.history.push_back(ph.best);
    res.best = ph.best;
    res.phases.push_back(ph);
  }
  const int global = static_cast<int>(std::lround(o.global_fraction * o.budget));
  const int local = o.budget - global;
  // The global phase from the start clamped into the box (CRS2 uses it as one point).
  RunPhase(SearchPhase::kGlobal, o.global_algorithm, global, map.FromGains(start), ev, map, res);
  // The local phase from the best point so far, clamped into the box.
  RunPhase(SearchPhase::kLocal, o.local_algorithm, local, map.FromGains(res.best.gains), ev, map, res);
  return res;
}

}  // namespace fzlmi::design
