#include "fzlmi/design/certificate_report.hpp"

#include <cmath>
#include <functional>
#include <sstream>

#include "fzlmi/io/plot.hpp"
#include "core/number_text.hpp"

namespace fzlmi::design {

std::string ReportNumber(double v, int precision) { return fzlmi::internal::NumberText(v, precision); }

namespace {

std::string N(double v, int p = 6) { return ReportNumber(v, p); }

std::string Matrix(const Eigen::MatrixXd& M) {
  std::ostringstream s;
  s.precision(8);
  for (int i = 0; i < M.rows(); ++i) {
    s << "    [";
    for (int j = 0; j < M.cols(); ++j) s << (j ? ", " : "") << M(i, j);
    s << "]\n";
  }
  return s.str();
}

std::string Point(const PointReport& p) {
  std::ostringstream s;
  s << "point " << p.index + 1 << " of " << p.set << ": ";
  for (size_t i = 0; i < p.coords.size(); ++i)
    s << (i ? ", " : "") << (i < p.names.size() ? p.names[i] : "c") << " = " << N(p.coords[i], 5);
  s << " (smallest eigenvalue " << N(p.min_eigenvalue) << ")";
  return s.str();
}

}  // namespace

std::string CertificateReport(const Certificate& c, const ReportContext& ctx) {
  std::ostringstream r;
  const bool ok = ConditionHoldsOnItsSet(c.status);
  const char* verdict = c.status == CertificateStatus::kConditionHolds ? "the condition holds on the configured set"
                        : c.status == CertificateStatus::kScaledDiagnostic
                            ? "the condition holds on the scaled set (a diagnostic: no real plant)"
                            : "the condition does not hold";
  const std::string condition = ConditionName(c.condition);
  r << "# fzlmi certify (scaled-set condition " << condition << "): " << ToString(c.status) << "\n\n";
  r << "This is a diagnostic of the paper's LMI over a set whose premises the config asserts, not a certificate of the "
       "real loop: for that, certify with an envelope condition (ob_envelope, sf_envelope; docs/derivation.md, \"The "
       "envelope certificate\").\n\n";
  r << "Asked: does condition `" << condition << "` (" << c.condition_form << ") hold over the set " << c.set
    << " (mode " << ToString(c.mode) << ", " << c.points << " points) scaled by " << N(c.scale) << ", route "
    << ToString(c.route)
    << "? Command: `" << ctx.command << "`.\n\n";
  r << "Verdict: **" << ToString(c.status) << "** (" << verdict << "). Scale margin s* = **" << N(c.scale_margin) << "**"
    << (c.scale_margin >= 1.0 ? " (>= 1: the condition holds on the whole configured set)"
                              : " (< 1: it holds only on the set shrunk by this factor)")
    << "; LMI margin t* = " << N(c.margin) << ".\n\n";
  r << "What next: ";
  if (ok) {
    r << "run `fzlmi verify` with this certificate to check the bounds along simulated closed loops; "
         "the bounds below are what it checks.\n";
  } else {
    r << "see the reasons below. ";
    if (c.scale_margin > 0)
      r << "The set is certified up to the factor s* = " << N(c.scale_margin)
        << ": shrink the uncertainty (tighter g_m/g_M, eps0, operating region) or run `fzlmi design` to search gains "
           "K, L with a larger s*. ";
    else
      r << "Not even the nominal loop is certified with this Lyapunov structure: change the gains (`fzlmi design`). ";
    if (c.condition == Condition::kOb57) r << "Condition ob57 is the printed (57), kept for comparison; `obd` is the re-derived one.";
    r << "\n";
  }
  if (!c.reasons.empty()) {
    r << "\n## Why not certified\n\n";
    for (const auto& s : c.reasons) r << "- " << s << "\n";
  }
  r << "\n## Margins\n\n";
  r << "| quantity | value |\n|---|---|\n";
  r << "| LMI margin t* (" << (c.route == Route::kSynthesis ? "SPEC normalisation, max t" : "min eigenvalue / max(|P|, |P0|)")
    << ") | " << N(c.margin, 8) << " |\n";
  r << "| smallest eigenvalue of the condition over the set at (P, P0) | " << N(c.min_eigenvalue, 8) << " |\n";
  r << "| scale margin s* (" << c.scale_method << ", to 1e-4) | " << N(c.scale_margin, 8) << " (no certificate found at "
    << N(c.scale_margin_upper, 8) << ") |\n";
  r << "| SDP solves | " << c.solves << " |\n";
  r << "| solver | " << c.solver << " |\n";
  r << "| verification | " << (c.verification.passed ? "passed" : "FAILED") << ", smallest verified eigenvalue bound "
    << N(c.verification.min_eigenvalue, 8) << " over " << c.verification.blocks << " blocks (estimate "
    << N(c.verification.estimate, 8) << ") |\n";
  r << "\nVerification method: " << c.verification.method << ".\n";
  r << "\n## Worst point\n\n" << Point(c.worst_point) << ".\n";
  if (!c.rechecks.empty()) {
    r << "\n## Re-checks of the certificate\n\n| set | points | smallest eigenvalue | result |\n|---|---|---|---|\n";
    for (const auto& x : c.rechecks)
      r << "| " << x.set << " | " << x.points << " | " << N(x.min_eigenvalue, 8) << " | " << (x.passed ? "passed" : "FAILED")
        << " |\n";
  }
  r << "\n## Ultimate bounds\n\n";
  if (!c.bounds.available) {
    r << c.bounds.note << ".\n";
  } else {
    const bool obs = UsesObserver(c.condition);
    r << c.bounds.note << ".\n\n| bound | printed form | corrected (docs/derivation.md) |\n|---|---|---|\n";
    r << "| " << (obs ? "|z| region where dV/dt may be >= 0" : "|e| region where dV/dt may be >= 0") << " | "
      << (obs ? "(51) " : "(30) ") << N(c.bounds.printed_error) << " | " << N(c.bounds.region_radius) << " |\n";
    if (obs) r << "| ultimate |z| | - | " << N(c.bounds.state) << " |\n";
    r << "| ultimate |e| | - | " << N(c.bounds.error) << " |\n";
    r << "| |u| | " << (obs ? "(52) " : "(32) ") << N(c.bounds.printed_torque) << " | " << N(c.bounds.torque) << " |\n";
    r << "\nInputs: lambda = " << N(c.bounds.lambda) << ", |Lambda| <= " << N(c.bounds.lambda0)
      << (obs ? ", |Delta| <= " + N(c.bounds.delta0) : std::string()) << ", forcing " << (obs ? "Gamma_0" : "zeta2_0")
      << " = " << N(c.bounds.forcing) << ", V_theta,max = " << N(c.bounds.v_theta_max) << ".\n";
  }
  r << "\n## Certificate\n\nP =\n\n" << Matrix(c.P);
  if (c.P0.size()) r << "\nP0 =\n\n" << Matrix(c.P0);
  r << "\nK (rows [kp kd]) =\n\n" << Matrix(c.K) << "\nL (rows [l1 l2]) =\n\n" << Matrix(c.L);
  r << "\n## Assumptions\n\n";
  for (const auto& a : c.assumptions) r << "- " << a << "\n";
  for (const auto& a : ctx.notes) r << "- " << a << "\n";
  r << "\n## Plots\n\n";
  if (ctx.plots.empty()) r << "No plots: " << ctx.plots_missing << ".\n";
  for (const auto& p : ctx.plots) r << "![" << p << "](" << p << ")\n\n";
  r << "\nConfig: `" << ctx.config << "`. Everything above is also in certificate.json.\n";
  return r.str();
}

std::vector<std::string> WriteCertificatePlots(const Certificate& c,
                                               const std::function<std::filesystem::path(const std::string&)>& path_for) {
  std::vector<std::string> names;
  {
    io::PlotFigure f;
    f.title = "Smallest eigenvalue of condition " + ConditionName(c.condition) + " at the certificate (scale " + N(c.scale) + ")";
    f.enhanced = false;
    f.columns = 2;
    io::PlotPanel a;
    a.title = "over the coupling entry H_12";
    a.xlabel = "H_12 = g_12 (coupling, 1/(kg m^2))";
    a.ylabel = "lambda_min";
    io::PlotSeries s;
    s.label = "grid points";
    s.style = "points";
    s.x = c.point_coupling;
    s.y = c.point_eigenvalues;
    a.series.push_back(s);
    io::PlotPanel b;
    b.title = "over the points of the set";
    b.xlabel = "point index";
    b.ylabel = "lambda_min";
    io::PlotSeries s2;
    s2.label = "";
    s2.style = "lines";
    for (size_t k = 0; k < c.point_eigenvalues.size(); ++k) s2.x.push_back(static_cast<double>(k + 1));
    s2.y = c.point_eigenvalues;
    b.series.push_back(s2);
    f.panels = {a, b};
    io::WritePng(f, path_for("eigenvalues.png"));
    names.push_back("eigenvalues.png");
  }
  if (!c.scale_history.empty()) {
    io::PlotFigure f;
    f.title = "Search of the scale margin s* (" + c.scale_method + ")";
    f.enhanced = false;
    io::PlotPanel a;
    a.xlabel = "factor s on the set";
    a.ylabel = "LMI margin t*(s)";
    io::PlotSeries s;
    s.label = "solves";
    s.style = "linespoints";
    for (const auto& [x, y] : c.scale_history) {
      s.x.push_back(x);
      s.y.push_back(y);
    }
    a.series.push_back(s);
    f.panels = {a};
    io::WritePng(f, path_for("scale_search.png"));
    names.push_back("scale_search.png");
  }
  return names;
}

}  // namespace fzlmi::design
