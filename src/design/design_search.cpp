#include "fzlmi/design/design_search.hpp"

#include <chrono>
#include <cstdio>
#include <cmath>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/spec_family.hpp"

namespace fzlmi::design {

namespace {
std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}
}  // namespace

bool DesignOptions::IsValid(std::string* why) const {
  if (!search.IsValid(why)) return false;
  if (refine_rounds < 0) {
    if (why) *why = "refinement rounds must be >= 0";
    return false;
  }
  return refinement.IsValid(why);
}

double RefinementScale(const GainEvaluation& e, const GainSearchOptions& o) {
  // At s* the best gains' t* is ~0; a positive t there after the refinement certifies a
  // larger factor. (Above s*, t* of SPEC's normalisation tends to 0 from below as P -> 0,
  // which leaves the barrier problem nothing to gain: tried, docs/design.md.)
  if (o.objective == DesignObjective::kScaleMargin) return e.status == EvaluationStatus::kOk ? e.scale_margin : 0.0;
  return o.scale;
}

GainSearchResult DesignGains(const Gains& start, const LambdaSet& set, const BoundInputs& bounds,
                             const MarginSolver& solver, const DesignOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("design: " + why);
  const GainEvaluator ev(set, bounds, solver, o.search);
  GainSearchResult res = SearchGains(start, ev);
  PhaseSummary ph;
  ph.name = SearchPhase::kRefine;
  ph.algorithm = "Ipopt on the log-det barrier of the BMI (gains and P, P0 together)";
  const auto t0 = std::chrono::steady_clock::now();
  ph.best = res.best;
  if (!o.refine || o.refine_rounds == 0) {
    ph.termination = "not run (disabled)";
  } else {
    const Condition c = o.search.condition;
    const LogGainMap map(start, o.search.box, UsesObserver(c));
    ph.termination = "not run";
    for (int round = 0; round < o.refine_rounds; ++round) {
      const GainEvaluation from = res.best;
      const double sigma = RefinementScale(from, o.search);
      if (from.status != EvaluationStatus::kOk || !(sigma > 0.0) || map.size() == 0) {
        ph.termination = map.size() == 0 ? "no free gain" : "no certified start to refine from";
        break;
      }
      // The start certificate: the maximum-margin (P, P0) at sigma (with the nominal block,
      // so that a positive t certifies every factor in [0, sigma]).
      MarginProblemOptions mo;
      mo.scale = sigma;
      mo.nominal_block = true;
      MarginSolution sol;
      try {
        sol = SolveMarginOverSet(c, set, from.gains, mo, solver, o.search.scale_margin.active_set);
      } catch (const std::exception& e) {
        ph.termination = std::string("start certificate failed: ") + e.what();
        break;
      }
      if (sol.status != MarginSolution::Status::kSolved) {
        ph.termination = "start certificate failed: " + sol.message;
        break;
      }
      const SpecVariables v = UnpackSpecVariables(c, set.n, sol.x);
      BmiRefinementResult r;
      try {
        r = RefineGainsBmi(c, set, map, sigma, from.gains, v.P, UsesObserver(c) ? v.P0 : v.P, o.refinement);
      } catch (const std::exception& e) {
        ph.termination = std::string("refinement failed: ") + e.what();
        break;
      }
      if (!r.ran) {
        ph.termination = "round " + std::to_string(round + 1) + ": " + r.message;
        break;
      }
      // Never trust Ipopt's t: the refined gains are evaluated by the LMI core.
      GainEvaluation e = ev.Evaluate(r.gains, SearchPhase::kRefine);
      ++ph.evaluations;
      res.history.push_back(e);
      const bool better = e.score > res.best.score;
      ph.termination = "round " + std::to_string(round + 1) + ": Ipopt " + r.message + " (" +
                       std::to_string(r.iterations) + " iterations, t " + Short(r.start_t) + " -> " + Short(r.final_t) +
                       " at factor " + Short(sigma) + "); " +
                       (better ? "kept" : "not kept (no better certified value)");
      if (!better) break;
      res.best = e;
      ph.best = e;
    }
  }
  ph.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  res.phases.push_back(ph);
  return res;
}

}  // namespace fzlmi::design
