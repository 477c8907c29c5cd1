// `fzlmi design CONFIG`: which gains K, L make the stability condition hold over the
// config's uncertainty set with the largest certified value? NLopt (global, then local)
// on the gains, Ipopt on gains and Lyapunov matrices together, every value by the LMI
// core, the chosen gains certified by design::Certify. Writes design.yaml (the config with
// the chosen gains), certificate.json (certify's, plus the gains and the search) and
// report.md with plots. Exit 0 certified, 1 not certified, 2 bad input, 3 numerical failure.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/design/certificate_report.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/design/design_config.hpp"
#include "fzlmi/design/design_search.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/config_writer.hpp"
#include "fzlmi/io/plot.hpp"

namespace fzlmi::app {
namespace {

struct DesignFlags {
  std::string config;
  std::string condition, objective, mode, grid, solver;
  std::optional<double> scale;
  std::optional<long long> budget, seed;
  std::string out = "design-out";
  bool no_refine = false;
  bool no_plots = false;
  std::string command;
};

std::string N(double v, int p = 6) { return design::ReportNumber(v, p); }

// Gains rounded to 6 significant digits: what design.yaml holds is exactly what is certified.
double Round6(double v) {
  if (!std::isfinite(v)) return v;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return std::strtod(buf, nullptr);
}
design::Gains Rounded(const design::Gains& g) {
  design::Gains r = g;
  r.pd = g.pd.unaryExpr(&Round6);
  r.observer = g.observer.unaryExpr(&Round6);
  return r;
}

std::string GainsText(const design::Gains& g, bool observer) {
  std::ostringstream s;
  s.precision(6);
  for (int i = 0; i < g.joints(); ++i) {
    s << (i ? "; " : "") << "joint " << i + 1 << ": kp = " << g.pd(i, 0) << ", kd = " << g.pd(i, 1);
    if (observer) s << ", l1 = " << g.observer(i, 0) << ", l2 = " << g.observer(i, 1);
  }
  return s.str();
}

nlohmann::json MatJson(const Eigen::MatrixXd& M) {
  nlohmann::json rows = nlohmann::json::array();
  for (int i = 0; i < M.rows(); ++i) {
    nlohmann::json r = nlohmann::json::array();
    for (int j = 0; j < M.cols(); ++j) r.push_back(M(i, j));
    rows.push_back(r);
  }
  return rows;
}

nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json EvalJson(const design::GainEvaluation& e) {
  return {{"phase", e.phase},       {"status", design::ToString(e.status)},           {"score", Num(e.score)},
          {"scale_margin", Num(e.scale_margin)}, {"margin", Num(e.margin)}, {"bound_e", Num(e.bound)},
          {"K", MatJson(e.gains.pd)}, {"L", MatJson(e.gains.observer)}};
}

// What the objective's value is, in words, for an evaluation.
std::string ValueText(const design::GainEvaluation& e, design::DesignObjective o) {
  if (e.status != design::EvaluationStatus::kOk) return std::string(design::ToString(e.status)) + " (" + e.message + ")";
  switch (o) {
    case design::DesignObjective::kScaleMargin: return "s* = " + N(e.scale_margin);
    case design::DesignObjective::kMargin: return "t* = " + N(e.margin);
    case design::DesignObjective::kBound: return "|e| bound = " + N(e.bound) + " (t* = " + N(e.margin) + ")";
  }
  return "";
}

void WriteSearchPlot(const design::GainSearchResult& r, design::DesignObjective obj, const std::filesystem::path& png) {
  io::PlotFigure f;
  f.title = "fzlmi design: search history";
  io::PlotPanel p;
  p.title = std::string(obj == design::DesignObjective::kScaleMargin ? "scale margin s*"
                        : obj == design::DesignObjective::kMargin     ? "LMI margin t*"
                                                                      : "-log10 of the |e| bound") +
            " per evaluation (penalties not drawn)";
  p.xlabel = "evaluation";
  p.ylabel = obj == design::DesignObjective::kScaleMargin ? "s*"
             : obj == design::DesignObjective::kMargin     ? "t*"
                                                           : "-log10 |e| bound";
  p.legend = "bottom right";
  const char* phases[] = {"start", "global", "local", "refine"};
  for (int k = 0; k < 4; ++k) {
    io::PlotSeries s;
    s.label = phases[k];
    s.style = "points";
    for (size_t i = 0; i < r.history.size(); ++i)
      if (r.history[i].phase == phases[k] && r.history[i].score > -1e3) {
        s.x.push_back(static_cast<double>(i + 1));
        s.y.push_back(r.history[i].score);
      }
    if (!s.x.empty()) p.series.push_back(s);
  }
  io::PlotSeries best;
  best.label = "best so far";
  best.style = "steps";
  double b = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < r.history.size(); ++i) {
    b = std::max(b, r.history[i].score);
    if (b > -1e3) {
      best.x.push_back(static_cast<double>(i + 1));
      best.y.push_back(b);
    }
  }
  if (!best.x.empty()) p.series.push_back(best);
  f.panels.push_back(p);
  io::WritePng(f, png);
}

int RunDesign(const DesignFlags& flags) {
  const auto t_start = std::chrono::steady_clock::now();
  const io::Config config = io::Config::Load(flags.config);
  const io::ConfigNode root = config.Root();
  design::CertifyOverrides ov{flags.condition, flags.mode, flags.grid, "synthesis", flags.solver, flags.scale};
  const design::CertifySetup setup = design::ReadCertifySetup(root, ov);
  design::DesignOptions o;
  design::ReadDesignSection(root["design"], setup.n, &o);
  root.Skip("simulation");
  root.Skip("verify");
  root.Skip("envelope");
  config.RejectUnknownKeys();
  if (!flags.objective.empty()) o.search.objective = design::ParseDesignObjective(flags.objective);
  if (flags.budget) {
    if (*flags.budget < 1 || *flags.budget > 100000) throw InputError("--budget: must be in [1, 100000]");
    o.search.budget = static_cast<int>(*flags.budget);
  }
  if (flags.seed) {
    if (*flags.seed < 0 || *flags.seed > 4294967295LL) throw InputError("--seed: must be in [0, 2^32 - 1]");
    o.search.seed = static_cast<unsigned>(*flags.seed);
  }
  if (flags.no_refine) o.refine = false;
  const design::CertifyOptions& co = setup.options;
  if (!(co.scale > 0.0)) throw InputError("--scale: design needs a factor > 0");
  o.search.condition = co.condition;
  o.search.scale = co.scale;
  o.search.scale_margin.method = co.scale_margin.method;
  o.search.scale_margin.s_max = co.scale_margin.s_max;
  o.search.margin_tolerance = co.margin_tolerance;
  const bool obs = design::UsesObserver(co.condition);
  std::string why;
  if (!o.IsValid(&why)) throw InputError("design: " + why);
  const design::MarginSolver solver = design::MakeMarginSolver(setup.solver_name, setup.barrier);
  StagedOutput out(flags.out);

  // The search.
  const design::GainSearchResult res = design::DesignGains(setup.gains, setup.set, setup.bounds, solver, o);
  const design::GainEvaluation& start = res.phases.front().best;
  // The chosen gains, rounded, certified by the LMI core exactly as `fzlmi certify` would.
  const auto t_cert = std::chrono::steady_clock::now();
  design::Gains chosen = Rounded(res.best.gains);
  if (!obs) chosen.observer = setup.gains.observer;  // sf: L is not searched; keep the config's
  design::Certificate cert = design::Certify(setup.set, chosen, setup.bounds, co, solver, setup.rechecks, setup.violations);
  cert.approximation_error = setup.approximation;
  const double cert_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_cert).count();
  // certify's verdict rule (design::DecideCertificateStatus, inside Certify), not one of design's own.
  const bool certified = design::ConditionHoldsOnItsSet(cert.status);
  const std::string status = design::ToString(cert.status);
  const std::string condition = design::ConditionName(cert.condition);

  // design.yaml: the input config with the chosen gains.
  std::ostringstream header;
  header << "Written by `" << flags.command << "` from " << flags.config << ".\n"
         << "controller.K" << (obs ? " and controller.L are" : " is") << " the chosen gains (" << status
         << ": s* = " << N(cert.scale_margin) << " for condition " << condition << "); every other value is the input's.\n"
         << "Comments of the input are not kept: docs/config.md explains every key.";
  std::vector<io::ConfigMatrixValue> values = {{{"controller", "K"}, chosen.pd}};
  if (obs) values.push_back({{"controller", "L"}, chosen.observer});
  out.WriteText("design.yaml", io::ConfigWithValues(flags.config, values, header.str()));

  // certificate.json: certify's, plus the design.
  nlohmann::json j = nlohmann::json::parse(design::CertificateToJson(cert));
  nlohmann::json d;
  d["objective"] = design::ToString(o.search.objective);
  d["condition"] = condition;
  d["scale"] = co.scale;
  d["certified"] = certified;
  d["start"] = {{"K", MatJson(setup.gains.pd)}, {"L", MatJson(setup.gains.observer)}, {"evaluation", EvalJson(start)}};
  d["chosen"] = {{"K", MatJson(chosen.pd)}, {"L", MatJson(chosen.observer)}, {"evaluation", EvalJson(res.best)}};
  d["search_box"] = {{"K_min", MatJson(o.search.box.pd_min)}, {"K_max", MatJson(o.search.box.pd_max)},
                     {"L_min", MatJson(o.search.box.observer_min)}, {"L_max", MatJson(o.search.box.observer_max)}};
  d["budget"] = o.search.budget;
  d["seed"] = o.search.seed;
  d["inner_tolerance"] = o.search.scale_margin.tolerance;
  nlohmann::json phases = nlohmann::json::array();
  int evaluations = 0;
  for (const auto& ph : res.phases) {
    evaluations += ph.evaluations;
    phases.push_back({{"name", ph.name}, {"algorithm", ph.algorithm}, {"evaluations", ph.evaluations},
                      {"termination", ph.termination}, {"best", EvalJson(ph.best)}, {"seconds", ph.seconds}});
  }
  phases.push_back({{"name", "certify"}, {"algorithm", "design::Certify (LMI core) on the rounded chosen gains"},
                    {"evaluations", 1}, {"termination", status}, {"seconds", cert_seconds}});
  d["phases"] = phases;
  d["evaluations"] = evaluations;
  nlohmann::json hist = nlohmann::json::array();
  for (const auto& e : res.history) hist.push_back({Num(e.score), e.phase, design::ToString(e.status)});
  d["history"] = hist;
  d["history_columns"] = {"score", "phase", "status"};
  j["design"] = d;
  out.WriteText("certificate.json", j.dump(2) + "\n");

  // report.md
  design::ReportContext ctx;
  ctx.command = flags.command;
  ctx.config = flags.config;
  ctx.notes = setup.notes;
  if (flags.no_plots) {
    ctx.plots_missing = "--no-plots";
  } else if (!io::GnuplotAvailable()) {
    ctx.plots_missing = "gnuplot (pngcairo) is not installed";
  } else {
    WriteSearchPlot(res, o.search.objective, out.Stage("search_history.png"));
    ctx.plots.push_back("search_history.png");
    for (const auto& p : design::WriteCertificatePlots(cert, [&](const std::string& name) { return out.Stage(name); }))
      ctx.plots.push_back(p);
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  std::ostringstream r;
  r << "# fzlmi design (scaled-set condition " << condition << "): " << status << "\n\n";
  r << "Asked: gains K" << (obs ? ", L" : "") << " maximising " << design::ToString(o.search.objective)
    << " for condition `" << condition << "` over the set " << cert.set << " (mode " << design::ToString(cert.mode)
    << "), certified at factor " << N(co.scale) << ". Command: `" << flags.command << "`.\n\n";
  r << "Verdict: **" << status << "** (a scaled-set condition: a diagnostic, not a certificate of the real loop): the chosen gains give s* = **"
    << N(cert.scale_margin) << "** (the start gave " << ValueText(start, o.search.objective) << "); t* = "
    << N(cert.margin) << " at factor " << N(co.scale) << ".\n\n";
  r << "Start gains: " << GainsText(setup.gains, obs) << ".\n\n";
  r << "Chosen gains: " << GainsText(chosen, obs) << ".\n\n";
  r << "What next: ";
  if (certified)
    r << "`fzlmi certify " << flags.out << "/design.yaml` reproduces this certificate; `fzlmi simulate "
      << flags.out << "/design.yaml` runs the loop with these gains; `fzlmi verify " << flags.out
      << "/certificate.json` checks the certified bounds on simulated closed loops.\n\n";
  else
    r << "no gains in the search box certify the asked set (best s* = " << N(cert.scale_margin)
      << "). Widen `design.search`, raise `design.budget` or `--budget`, try another `--condition`, or certify a "
         "smaller set (`--scale " << N(std::max(cert.scale_margin * 0.99, 0.0), 3)
      << "` is within reach); the reasons are listed below.\n\n";
  r << "## Search\n\n| phase | algorithm | evaluations | best | time (s) | termination |\n|---|---|---|---|---|---|\n";
  for (const auto& ph : res.phases)
    r << "| " << ph.name << " | " << ph.algorithm << " | " << ph.evaluations << " | "
      << ValueText(ph.best, o.search.objective) << " | " << N(ph.seconds, 3) << " | " << ph.termination << " |\n";
  r << "| certify | design::Certify on the chosen gains (rounded to 6 digits) | 1 | s* = " << N(cert.scale_margin)
    << " | " << N(cert_seconds, 3) << " | " << status << " |\n\n";
  r << "Every value above is the LMI core's (s* by the generalized-eigenvalue iteration, tolerance "
    << N(o.search.scale_margin.tolerance) << " during the search, " << N(co.scale_margin.tolerance)
    << " for the certificate); Ipopt's and NLopt's own numbers are not reported. Total time " << N(total, 3)
    << " s.\n\n";
  if (!ctx.plots.empty()) r << "![search history](search_history.png)\n\n";
  // The certificate's own report, one heading level down.
  std::string cr = design::CertificateReport(cert, ctx);
  std::string shifted;
  std::istringstream in(cr);
  for (std::string line; std::getline(in, line);) shifted += (line.rfind("#", 0) == 0 ? "#" + line : line) + "\n";
  r << "# The certificate of the chosen gains\n\n" << shifted;
  out.WriteText("report.md", r.str());
  out.Commit();

  std::cout << "design: " << status << " (condition " << condition
            << ", objective " << design::ToString(o.search.objective) << ", " << evaluations
            << " evaluations): s* = " << N(cert.scale_margin) << " (start " << ValueText(start, o.search.objective)
            << "); " << flags.out << "/design.yaml\n";
  for (const auto& reason : cert.reasons) std::cout << "  reason: " << reason << "\n";
  // The same rule as certify's: exit 0 only when the condition holds on the configured set itself.
  return cert.status == design::CertificateStatus::kConditionHolds ? kExitOk : kExitNegative;
}

std::function<int()> SetupDesign(CLI::App& parent) {
  auto flags = std::make_shared<DesignFlags>();
  CLI::App* c = parent.add_subcommand("design", "Search the gains K, L that certify the condition with the largest margin");
  c->add_option("config", flags->config, "Configuration file (YAML)")->required();
  c->add_option("--condition", flags->condition, "sf | ob57 | obd (default: certify.condition, else obd)");
  c->add_option("--objective", flags->objective, "scale_margin | margin | bound (default: design.objective)");
  c->add_option("--mode", flags->mode, "grid | vertex (default: uncertainty_set.mode)");
  c->add_option("--grid", flags->grid, "A SPEC grid instead of the config's set: paper:ND,NE,NDD, halton:n,N, S, M, L, XL");
  c->add_option("--scale", flags->scale, "Factor on the set to certify (default: certify.scale, else 1)")->check(Number(0.0));
  c->add_option("--budget", flags->budget, "Inner evaluations of the NLopt phases (default: design.budget)")->check(Integer(1, 100000));
  c->add_option("--seed", flags->seed, "Seed of the global phase (default: design.seed)")->check(Integer(0, 4294967295LL));
  c->add_option("--solver", flags->solver, "SDP solver of the inner problems: barrier | csdp (default: certify.solver)");
  c->add_flag("--no-refine", flags->no_refine, "Skip the Ipopt refinement of gains and Lyapunov matrices");
  c->add_option("--out", flags->out, "Output folder (design.yaml, certificate.json, report.md, plots)");
  c->add_flag("--no-plots", flags->no_plots, "Do not write the PNG plots");
  return [flags, c] {
    flags->command = RecordedCommand("design", flags->config, *c);
    return RunDesign(*flags);
  };
}

RegisterCommand reg("design", SetupDesign);

}  // namespace
}  // namespace fzlmi::app
