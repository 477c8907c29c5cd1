#include "fzlmi/design/design_report.hpp"

#include <limits>
#include <sstream>

#include "fzlmi/design/certificate_status.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/io/plot.hpp"

namespace fzlmi::design {

namespace {

std::string N(double v, int p = 6) { return ReportNumber(v, p); }

std::string GainsText(const Gains& g, bool observer) {
  std::ostringstream s;
  s.precision(6);
  for (int i = 0; i < g.joints(); ++i) {
    s << (i ? "; " : "") << "joint " << i + 1 << ": kp = " << g.pd(i, 0) << ", kd = " << g.pd(i, 1);
    if (observer) s << ", l1 = " << g.observer(i, 0) << ", l2 = " << g.observer(i, 1);
  }
  return s.str();
}

void WriteSearchPlot(const GainSearchResult& r, DesignObjective obj, const std::filesystem::path& png) {
  io::PlotFigure f;
  f.title = "fzlmi design: search history";
  io::PlotPanel p;
  p.title = std::string(obj == DesignObjective::kScaleMargin ? "scale margin s*"
                        : obj == DesignObjective::kMargin     ? "LMI margin t*"
                                                              : "-log10 of the |e| bound") +
            " per evaluation (penalties not drawn)";
  p.xlabel = "evaluation";
  p.ylabel = obj == DesignObjective::kScaleMargin ? "s*" : obj == DesignObjective::kMargin ? "t*" : "-log10 |e| bound";
  p.legend = "bottom right";
  // Penalised evaluations (kPenaltyScore) would flatten the axis: only real values are drawn.
  const double drawn = -1e3;
  for (const SearchPhase phase : {SearchPhase::kStart, SearchPhase::kGlobal, SearchPhase::kLocal, SearchPhase::kRefine}) {
    io::PlotSeries s;
    s.label = ToString(phase);
    s.style = "points";
    for (size_t i = 0; i < r.history.size(); ++i)
      if (r.history[i].phase == phase && r.history[i].score > drawn) {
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
    if (b > drawn) {
      best.x.push_back(static_cast<double>(i + 1));
      best.y.push_back(b);
    }
  }
  if (!best.x.empty()) p.series.push_back(best);
  f.panels.push_back(p);
  io::WritePng(f, png);
}

}  // namespace

std::vector<std::string> WriteDesignPlots(const DesignRun& run,
                                          const std::function<std::filesystem::path(const std::string&)>& path_for) {
  std::vector<std::string> names;
  WriteSearchPlot(run.search, run.options.search.objective, path_for("search_history.png"));
  names.push_back("search_history.png");
  for (const auto& p : WriteCertificatePlots(run.certificate, path_for)) names.push_back(p);
  return names;
}

std::string DesignReport(const DesignRun& run, const ReportContext& ctx, const std::string& out_folder,
                         double total_seconds) {
  const Certificate& cert = run.certificate;
  const DesignOptions& o = run.options;
  const GainEvaluation& start = run.search.phases.front().best;
  const bool obs = run.UsesObserver();
  const std::string status = ToString(cert.status);
  const std::string condition = ConditionName(cert.condition);
  std::ostringstream r;
  r << "# fzlmi design (scaled-set condition " << condition << "): " << status << "\n\n";
  r << "Asked: gains K" << (obs ? ", L" : "") << " maximising " << ToString(o.search.objective) << " for condition `"
    << condition << "` over the set " << cert.set << " (mode " << ToString(cert.mode) << "), certified at factor "
    << N(o.search.scale) << ". Command: `" << ctx.command << "`.\n\n";
  r << "Verdict: **" << status
    << "** (a scaled-set condition: a diagnostic, not a certificate of the real loop): the chosen gains give s* = **"
    << N(cert.scale_margin) << "** (the start gave " << EvaluationValueText(start, o.search.objective) << "); t* = "
    << N(cert.margin) << " at factor " << N(o.search.scale) << ".\n\n";
  r << "Start gains: " << GainsText(run.start, obs) << ".\n\n";
  r << "Chosen gains: " << GainsText(run.chosen, obs) << ".\n\n";
  r << "What next: ";
  if (run.ConditionHolds())
    r << "`fzlmi certify " << out_folder << "/design.yaml` reproduces this certificate; `fzlmi simulate " << out_folder
      << "/design.yaml` runs the loop with these gains; `fzlmi verify " << out_folder
      << "/certificate.json` checks the certified bounds on simulated closed loops.\n\n";
  else
    r << "no gains in the search box certify the asked set (best s* = " << N(cert.scale_margin)
      << "). Widen `design.search`, raise `design.budget` or `--budget`, try another `--condition`, or certify a "
         "smaller set (`--scale "
      << N(std::max(cert.scale_margin * 0.99, 0.0), 3) << "` is within reach); the reasons are listed below.\n\n";
  r << "## Search\n\n| phase | algorithm | evaluations | best | time (s) | termination |\n|---|---|---|---|---|---|\n";
  for (const auto& ph : run.search.phases)
    r << "| " << ToString(ph.name) << " | " << ph.algorithm << " | " << ph.evaluations << " | "
      << EvaluationValueText(ph.best, o.search.objective) << " | " << N(ph.seconds, 3) << " | " << ph.termination
      << " |\n";
  r << "| certify | design::Certify on the chosen gains (rounded to 6 digits) | 1 | s* = " << N(cert.scale_margin)
    << " | " << N(run.certify_seconds, 3) << " | " << status << " |\n\n";
  r << "Every value above is the LMI core's (s* by the generalized-eigenvalue iteration, tolerance "
    << N(o.search.scale_margin.tolerance) << " during the search, " << N(run.certify.scale_margin.tolerance)
    << " for the certificate); Ipopt's and NLopt's own numbers are not reported. Total time " << N(total_seconds, 3)
    << " s.\n\n";
  if (!ctx.plots.empty()) r << "![search history](search_history.png)\n\n";
  // The certificate's own report, one heading level down.
  std::istringstream in(CertificateReport(cert, ctx));
  r << "# The certificate of the chosen gains\n\n";
  for (std::string line; std::getline(in, line);) r << (line.rfind("#", 0) == 0 ? "#" + line : line) << "\n";
  return r.str();
}

}  // namespace fzlmi::design
