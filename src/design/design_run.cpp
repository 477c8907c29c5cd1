#include "fzlmi/design/design_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <nlohmann/json.hpp>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/certificate_report.hpp"
#include "fzlmi/design/certificate_status.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "core/json_eigen.hpp"

namespace fzlmi::design {

namespace {

using json = nlohmann::json;
using fzlmi::internal::Matrix;
using fzlmi::internal::Number;

std::string N(double v) { return ReportNumber(v); }

json EvaluationJson(const GainEvaluation& e) {
  return {{"phase", ToString(e.phase)},
          {"status", ToString(e.status)},
          {"score", Number(e.score)},
          {"scale_margin", Number(e.scale_margin)},
          {"margin", Number(e.margin)},
          {"bound_e", Number(e.bound)},
          {"K", Matrix(e.gains.pd)},
          {"L", Matrix(e.gains.observer)}};
}

}  // namespace

double RoundedGain(double v) {
  if (!std::isfinite(v)) return v;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}

Gains RoundedGains(const Gains& g) {
  Gains r = g;
  r.pd = g.pd.unaryExpr(&RoundedGain);
  r.observer = g.observer.unaryExpr(&RoundedGain);
  return r;
}

bool DesignRun::UsesObserver() const { return design::UsesObserver(certificate.condition); }

bool DesignRun::ConditionHolds() const { return ConditionHoldsOnItsSet(certificate.status); }

int DesignRun::Evaluations() const {
  int n = 0;
  for (const auto& ph : search.phases) n += ph.evaluations;
  return n;
}

std::string DesignRun::BriefReport() const {
  return std::string(ToString(certificate.status)) + " (condition " + ConditionName(certificate.condition) +
         ", objective " + ToString(options.search.objective) + ", " + std::to_string(Evaluations()) +
         " evaluations): s* = " + N(certificate.scale_margin) + " (start " +
         EvaluationValueText(search.phases.front().best, options.search.objective) + ")";
}

std::string EvaluationValueText(const GainEvaluation& e, DesignObjective objective) {
  if (e.status != EvaluationStatus::kOk) return std::string(ToString(e.status)) + " (" + e.message + ")";
  switch (objective) {
    case DesignObjective::kScaleMargin: return "s* = " + N(e.scale_margin);
    case DesignObjective::kMargin: return "t* = " + N(e.margin);
    case DesignObjective::kBound: return "|e| bound = " + N(e.bound) + " (t* = " + N(e.margin) + ")";
  }
  return "";
}

DesignRun RunDesign(const CertifySetup& setup, DesignOptions options) {
  const CertifyOptions& co = setup.options;
  if (!(co.scale > 0.0)) throw InputError("--scale / certify.scale: design needs a factor > 0, got " + N(co.scale));
  options.search.condition = co.condition;
  options.search.scale = co.scale;
  options.search.scale_margin.method = co.scale_margin.method;
  options.search.scale_margin.s_max = co.scale_margin.s_max;
  options.search.margin_tolerance = co.margin_tolerance;
  std::string why;
  if (!options.IsValid(&why)) throw InputError("design: " + why);
  const MarginSolver solver = MakeMarginSolver(setup.solver, setup.barrier);

  DesignRun run;
  run.options = options;
  run.certify = co;
  run.start = setup.gains;
  run.search = DesignGains(setup.gains, setup.set, setup.bounds, solver, options);
  // The chosen gains, rounded, certified by the LMI core exactly as `fzlmi certify` would.
  const auto t0 = std::chrono::steady_clock::now();
  run.chosen = RoundedGains(run.search.best.gains);
  if (!design::UsesObserver(co.condition)) run.chosen.observer = setup.gains.observer;  // sf: L is not searched
  run.certificate = Certify(setup.set, run.chosen, setup.bounds, co, solver, setup.rechecks, setup.violations);
  run.certificate.approximation_error = setup.approximation;
  run.certify_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return run;
}

std::string DesignRunToJson(const DesignRun& run) {
  const DesignOptions& o = run.options;
  const Certificate& cert = run.certificate;
  json j = json::parse(CertificateToJson(cert));
  json d;
  d["objective"] = ToString(o.search.objective);
  d["condition"] = ConditionName(cert.condition);
  d["scale"] = o.search.scale;
  d["certified"] = run.ConditionHolds();
  d["start"] = {{"K", Matrix(run.start.pd)},
                {"L", Matrix(run.start.observer)},
                {"evaluation", EvaluationJson(run.search.phases.front().best)}};
  d["chosen"] = {{"K", Matrix(run.chosen.pd)},
                 {"L", Matrix(run.chosen.observer)},
                 {"evaluation", EvaluationJson(run.search.best)}};
  d["search_box"] = {{"K_min", Matrix(o.search.box.pd_min)},
                     {"K_max", Matrix(o.search.box.pd_max)},
                     {"L_min", Matrix(o.search.box.observer_min)},
                     {"L_max", Matrix(o.search.box.observer_max)}};
  d["budget"] = o.search.budget;
  d["seed"] = o.search.seed;
  d["inner_tolerance"] = o.search.scale_margin.tolerance;
  json phases = json::array();
  for (const auto& ph : run.search.phases)
    phases.push_back({{"name", ToString(ph.name)},
                      {"algorithm", ph.algorithm},
                      {"evaluations", ph.evaluations},
                      {"termination", ph.termination},
                      {"best", EvaluationJson(ph.best)},
                      {"seconds", ph.seconds}});
  phases.push_back({{"name", "certify"},
                    {"algorithm", "design::Certify (LMI core) on the rounded chosen gains"},
                    {"evaluations", 1},
                    {"termination", ToString(cert.status)},
                    {"seconds", run.certify_seconds}});
  d["phases"] = phases;
  d["evaluations"] = run.Evaluations();
  json hist = json::array();
  for (const auto& e : run.search.history) hist.push_back({Number(e.score), ToString(e.phase), ToString(e.status)});
  d["history"] = hist;
  d["history_columns"] = {"score", "phase", "status"};
  j["design"] = d;
  return j.dump(2) + "\n";
}

}  // namespace fzlmi::design
