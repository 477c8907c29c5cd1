#include "fzlmi/certify/verify_report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "core/json_eigen.hpp"
#include "fzlmi/core/version.hpp"
#include "fzlmi/io/plot.hpp"

namespace fzlmi::certify {
namespace {

using json = nlohmann::ordered_json;

// (core/json_eigen.hpp: one JSON form of numbers and matrices; ordered, as reports are)
json Num(double v) { return fzlmi::internal::Number<json>(v); }
json Vec(const Eigen::VectorXd& v) { return fzlmi::internal::Vector<json>(v); }
json Mat(const Eigen::MatrixXd& m) { return fzlmi::internal::Matrix<json>(m); }

json WorstJson(const CheckWorst& w, bool with_run) {
  json j;
  j["ratio"] = w.checked() ? Num(w.ratio) : json(nullptr);
  if (with_run) j["run"] = w.checked() ? json(w.run) : json(nullptr);
  j["time"] = w.checked() ? Num(w.time) : json(nullptr);
  j["samples"] = w.samples;
  j["violations"] = w.violations;
  return j;
}

std::string Fmt(double v, const char* f = "%.4g") {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "n/a";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

const char* CheckMeaning(CheckKind k) {
  switch (k) {
    case CheckKind::kErrorUltimate: return "|e(t)| / certified ultimate bound on |e|, t >= T";
    case CheckKind::kStateUltimate: return "|z(t)| / certified ultimate bound on |z|, z = (x-bar, e), t >= T";
    case CheckKind::kInputBound: return "|u(t)| / certified torque bound, t >= T";
    case CheckKind::kThetaF: return "|Theta_f(t)| / f_M, every t";
    case CheckKind::kThetaG:
      return "Theta_g(t) against its set: element-wise, each joint's theta_g,i against its [g_m,i, g_M,i] (largest "
             "of max/g_M,i and g_m,i/min over the joints); Frobenius, |Theta_g|/g_M and g_m/min; every t";
    case CheckKind::kLyapunovRate: return "(dV/dt + a|z|^2) / (b|z| + c), every t";
  }
  return "";
}

double CheckBound(const CertifiedClaims& c, CheckKind k) {
  switch (k) {
    case CheckKind::kErrorUltimate: return c.e_bound;
    case CheckKind::kStateUltimate: return c.z_bound;
    case CheckKind::kInputBound: return c.u_bound;
    case CheckKind::kThetaF: return c.f_M;
    case CheckKind::kThetaG: return c.g_M;
    case CheckKind::kLyapunovRate: return std::numeric_limits<double>::quiet_NaN();
  }
  return 0.0;
}

// Each joint's bound of the claims (the certificate's per-joint bounds, or [g_m, g_M] for
// every joint of the certificate's P).
json JointBounds(const CertifiedClaims& c, bool lower) {
  json a = json::array();
  const Eigen::Index n = c.g_m_joint.size() != 0 ? c.g_m_joint.size() : c.P_z.rows() / (c.observer ? 4 : 2);
  for (Eigen::Index i = 0; i < n; ++i) a.push_back(lower ? c.GLower(static_cast<int>(i)) : c.GUpper(static_cast<int>(i)));
  return a;
}

}  // namespace

int ReportedRun(const CampaignResult& r) {
  if (r.worst_violating_run >= 0) return r.worst_violating_run;
  const auto& w = r.worst[static_cast<size_t>(CheckKind::kErrorUltimate)];
  if (w.checked()) return w.run;
  return r.runs > 0 ? 0 : -1;
}

std::string VerifyBriefReport(const Verifier& v, const CampaignResult& r) {
  std::ostringstream os;
  os << (r.violated() ? "VIOLATED" : "passed") << ": " << r.violating_runs << " of " << r.runs
     << " runs violated a certified bound";
  if (r.incomplete_runs) os << ", " << r.incomplete_runs << " did not reach t_end";
  if (r.runs_outside_set)
    os << "; " << r.runs_outside_set << " runs left the certified set (" << r.violating_runs_outside_set
       << " of them violating)";
  os << " (seed " << r.seed << ", " << ToString(v.settings().bounds) << " bounds)\n";
  for (int k = 0; k < kCheckCount; ++k) {
    const auto& w = r.worst[static_cast<size_t>(k)];
    if (!w.checked()) continue;
    os << "  " << ToString(CheckFromIndex(k)) << ": worst ratio " << w.ratio << " (run " << w.run << ", t = " << w.time
       << " s)\n";
  }
  return os.str();
}

std::string VerifyJson(const Verifier& v, const CampaignResult& r, const ReportInputs& in) {
  const CertifiedClaims& c = v.claims();
  const CertificateView& cert = v.certificate();
  json j;
  j["tool"] = std::string("fzlmi ") + Version();
  j["diagnostic"] = "a scaled-set certificate checked on the plant it describes, not the real robot";
  j["verdict"] = r.violated() ? "violated" : "passed";
  j["runs"] = r.runs;
  j["violations"] = r.violating_runs;
  j["incomplete_runs"] = r.incomplete_runs;
  j["runs_outside_certified_set"] = r.runs_outside_set;
  j["violating_runs_outside_certified_set"] = r.violating_runs_outside_set;
  j["seed"] = r.seed;
  j["jobs"] = r.jobs;
  j["input"] = in.input_file;
  j["config"] = in.config_file;
  j["certified_here"] = in.certified_here;
  json worst;
  for (int k = 0; k < kCheckCount; ++k) {
    const CheckKind kind = CheckFromIndex(k);
    if (kind == CheckKind::kStateUltimate && !c.observer) continue;
    json w = WorstJson(r.worst[static_cast<size_t>(k)], true);
    w["certified"] = Num(CheckBound(c, kind));
    w["meaning"] = CheckMeaning(kind);
    worst[ToString(kind)] = w;
  }
  j["worst"] = worst;
  j["worst_violating_run"] = r.worst_violating_run >= 0 ? json(r.worst_violating_run) : json(nullptr);
  j["diagnostics"] = {
      {"condition_ratio", Num(r.worst_diagnostics.condition_ratio)},
      {"condition_run", r.condition_run},
      {"condition_time", Num(r.worst_diagnostics.condition_time)},
      {"forcing_ratio", Num(r.worst_diagnostics.gamma_ratio)},
      {"forcing_run", r.gamma_run},
      {"forcing_time", Num(r.worst_diagnostics.gamma_time)},
      {"samples", r.worst_diagnostics.samples},
      {"meaning",
       "condition_ratio: certified lambda / lambda_min of the derived condition at the run's actual (Lambda, Delta) "
       "(> 1: the run left what the certificate covers); forcing_ratio: |Gamma(t)| (|zeta2(t)| for sf) / its "
       "certified bound (> 1: an assumption behind the bound fails)"}};
  const auto& s = v.settings();
  j["checked"] = {{"bound_forms", ToString(s.bounds)},
                  {"mode", c.observer ? "observer (37)" : "state feedback (9)"},
                  {"e_bound", Num(c.e_bound)},
                  {"z_bound", c.observer ? Num(c.z_bound) : json(nullptr)},
                  {"u_bound", Num(c.u_bound)},
                  {"f_M", c.f_M},
                  {"g_m", c.g_m},
                  {"g_M", c.g_M},
                  {"g_m_joint", JointBounds(c, true)},
                  {"g_M_joint", JointBounds(c, false)},
                  {"theta_g_bound", c.theta_g_elementwise ? "elementwise" : "frobenius"},
                  {"decrease", {{"a", c.rate_a}, {"b", c.rate_b}, {"c", c.rate_c}}},
                  {"decrease_radius", Num(c.DecreaseRadius())},
                  {"v_theta_max", c.v_theta_max},
                  {"kappa", c.kappa},
                  {"transient_rule",
                   "T = max(0, V_z(0) - 1/2 lambda_max(P_z) rho^2) / (a rho^2 - b rho - c), rho = (1 + kappa) r"},
                  {"coupling_scale", v.coupling_scale()},
                  {"t_end", v.scenario().simulation.options.t_end},
                  {"dt", v.scenario().simulation.options.dt},
                  {"integrator", sim::ToString(v.scenario().simulation.options.integrator)},
                  {"diagnostic_stride", s.diagnostic_stride}};
  const auto& so = s.sampling;
  j["sampling"] = {{"state_lower", Vec(so.state_lower)},
                   {"state_upper", Vec(so.state_upper)},
                   {"estimation_error_lower", Vec(so.estimation_error_lower)},
                   {"estimation_error_upper", Vec(so.estimation_error_upper)},
                   {"setpoint_lower", Vec(so.setpoint_lower)},
                   {"setpoint_upper", Vec(so.setpoint_upper)},
                   {"q0", so.q0},
                   {"acceleration_fraction", {so.acceleration_fraction_min, so.acceleration_fraction_max}},
                   {"frequency", {so.frequency_min, so.frequency_max}},
                   {"setpoint_probability", so.setpoint_probability},
                   {"mass_tolerance", so.mass_tolerance},
                   {"length_tolerance", so.length_tolerance},
                   {"coupling_extremes", so.coupling_extremes}};
  {
    const ModelEnvelope& e = so.envelope;
    json env;
    env["available"] = e.available;
    if (e.available) {
      env["source"] = e.source;
      env["coupling"] = {e.coupling_lower, e.coupling_upper};
      env["input_gain"] = e.input_gain ? json{{"lower", Vec(e.g_lower)}, {"upper", Vec(e.g_upper)}} : json(nullptr);
    } else {
      env["note"] = v.envelope_note();
    }
    env["rejected_draws"] = r.rejected_draws;
    env["rejected_by_reason"] = {{"coupling", r.rejected_coupling}, {"input_gain", r.rejected_input_gain}};
    env["runs_redrawn"] = r.runs_redrawn;
    env["nominal_fallbacks"] = r.nominal_fallbacks;
    env["runs_placed_on_envelope"] = r.runs_placed_on_envelope;
    env["runs_outside_envelope"] = r.runs_outside_envelope;
    env["max_model_draws"] = so.max_model_draws;
    env["meaning"] =
        "masses and lengths are drawn until the arm's coupling g12(q) (and, for obd, its g_ii(q)) over every pose lies "
        "in the range the certificate's set covers; each rejected draw is drawn again from the run's own stream "
        "(coupling: |g12| = 1/(m1 l1 l2) beyond the set's coupling; input_gain: g_ii beyond the set's g*); the "
        "strongest-coupling runs whose tolerance corner lies beyond the set's coupling are moved onto its extreme "
        "(runs_placed_on_envelope)";
    j["sampling"]["model_envelope"] = env;
  }
  j["certificate"] = {{"status", design::ToString(cert.status)},     {"condition", design::ConditionName(cert.condition)}, {"condition_form", cert.condition_form},
                      {"route", cert.route},       {"mode", cert.mode},           {"set", cert.set},
                      {"scale", cert.scale},       {"margin", Num(cert.margin)},  {"P", Mat(cert.P)},
                      {"P0", Mat(cert.P0)},        {"K", Mat(cert.K)},            {"L", Mat(cert.L)},
                      {"assumptions", cert.assumptions}};
  json runs = json::array();
  for (const RunSummary& rs : r.per_run) {
    json w;
    for (int k = 0; k < kCheckCount; ++k) {
      const CheckKind kind = CheckFromIndex(k);
      if (kind == CheckKind::kStateUltimate && !c.observer) continue;
      const CheckWorst& cw = rs.worst[static_cast<size_t>(k)];
      w[ToString(kind)] = {{"ratio", cw.checked() ? Num(cw.ratio) : json(nullptr)},
                           {"time", cw.checked() ? Num(cw.time) : json(nullptr)}};
    }
    const RunScenario& sc = rs.scenario;
    runs.push_back({{"run", sc.index},
                    {"uncertainty", robot::ToString(sc.uncertainty)},
                    {"perturbation", ToString(sc.perturbation)},
                    {"reference", sc.reference.IsSetPoint() ? "setpoint" : "tracking"},
                    {"qdd_r_bound", sc.reference.AccelerationBound()},
                    {"masses", Vec(sc.masses)},
                    {"lengths", Vec(sc.lengths)},
                    {"rejected_draws", sc.rejected_draws},
                    {"nominal_fallback", sc.nominal_fallback},
                    {"outside_envelope", sc.outside_envelope},
                    {"placed_on_envelope", sc.placed_on_envelope},
                    {"x0", Vec(sc.x0)},
                    {"x_hat0", Vec(sc.xhat0)},
                    {"termination", sim::ToString(rs.termination)},
                    {"t_final", rs.t_final},
                    {"transient", Num(rs.transient)},
                    {"violated", rs.violated},
                    {"worst", w},
                    {"left_certified_set", rs.left_certified_set()},
                    {"condition_ratio", Num(rs.diagnostics.condition_ratio)},
                    {"forcing_ratio", Num(rs.diagnostics.gamma_ratio)}});
  }
  j["per_run"] = runs;
  return j.dump(2) + "\n";
}

std::string ReplayConfigYaml(const Verifier& v, int index, const std::string& config_file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(config_file);
  } catch (const YAML::Exception& e) {
    throw InputError(config_file + ": cannot read it again for the replay config (" + std::string(e.what()) + ")");
  }
  const sim::Scenario sc = v.ReplayScenario(index);
  auto flow = [](const Eigen::VectorXd& x) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (Eigen::Index i = 0; i < x.size(); ++i) n.push_back(x(i));
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
  };
  auto rows = [&](const Eigen::MatrixXd& m) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (Eigen::Index i = 0; i < m.rows(); ++i) n.push_back(flow(m.row(i).transpose()));
    return n;
  };
  root["robot"]["masses"] = flow(Eigen::Vector2d(sc.robot.m1, sc.robot.m2));
  root["robot"]["lengths"] = flow(Eigen::Vector2d(sc.robot.l1, sc.robot.l2));
  root["controller"]["K"] = rows(sc.controller.K);
  root["controller"]["L"] = rows(sc.controller.L);
  root["controller"]["Q"] = rows(sc.controller.Q);
  YAML::Node sim = root["simulation"];
  const auto& ref = sc.simulation.reference;
  const bool tracking = ref.kind == sim::Reference::Kind::kTracking;
  sim["reference"] = tracking ? "tracking" : "regulation";
  sim["set_point"] = flow(ref.set_point);
  YAML::Node tr;
  tr["amplitude"] = flow(ref.amplitude);
  tr["frequency"] = flow(ref.frequency);
  tr["offset"] = flow(ref.offset);
  sim["tracking"] = tr;
  sim["uncertainty"] = robot::ToString(sc.simulation.uncertainty);
  sim["mode"] = sim::ToString(sc.simulation.mode);
  sim["t_end"] = sc.simulation.options.t_end;
  sim["dt"] = sc.simulation.options.dt;
  sim["initial"]["x"] = flow(sc.simulation.initial.x);
  sim["initial"]["x_hat"] = flow(sc.simulation.initial.x_hat);
  YAML::Emitter e;
  e.SetDoublePrecision(17);
  e << root;
  std::ostringstream os;
  os << "# Written by fzlmi verify: run " << index << " of the campaign with seed " << v.settings().seed
     << " (certificate condition " << design::ConditionName(v.certificate().condition) << ", scale " << v.certificate().scale << ").\n"
     << "# Replay it with: fzlmi simulate worst_run.yaml\n";
  if (v.coupling_scale() < 1.0) {
    os << "# NOTE: the campaign ran this loop with the arm's input coupling scaled by " << v.coupling_scale()
       << " (what a certificate at that scale covers);\n# `fzlmi simulate` has no such plant and replays the unscaled "
          "arm. worst_run.csv is the scaled run.\n";
  }
  os << e.c_str() << "\n";
  return os.str();
}

namespace {

io::PlotSeries Line(const std::string& label, std::vector<double> x, std::vector<double> y, int color, bool dashed = false) {
  io::PlotSeries s;
  s.label = label;
  s.x = std::move(x);
  s.y = std::move(y);
  s.color = color;
  s.dashed = dashed;
  return s;
}

// Histogram of the finite values, `bins` bins over [lo, hi], as a step series.
io::PlotSeries Histogram(const std::string& label, const std::vector<double>& values, int bins, int color) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  io::PlotSeries s;
  s.label = label;
  s.style = "steps";
  s.color = color;
  if (!std::isfinite(lo)) return s;
  if (hi <= lo) hi = lo + std::max(1e-12, std::abs(lo) * 1e-3);
  std::vector<int> count(static_cast<size_t>(bins), 0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    int b = static_cast<int>((v - lo) / (hi - lo) * bins);
    b = std::clamp(b, 0, bins - 1);
    ++count[static_cast<size_t>(b)];
  }
  const double w = (hi - lo) / bins;
  for (int b = 0; b < bins; ++b) {
    s.x.push_back(lo + b * w);
    s.y.push_back(count[static_cast<size_t>(b)]);
  }
  s.x.push_back(hi);
  s.y.push_back(count.back());
  return s;
}

}  // namespace

void WriteVerifyOutputs(const Verifier& v, const CampaignResult& r, const ReportInputs& in, StagedOutput* out) {
  const CertifiedClaims& c = v.claims();
  const int shown = ReportedRun(r);
  const int rate_run = r.worst[static_cast<size_t>(CheckKind::kLyapunovRate)].checked()
                           ? r.worst[static_cast<size_t>(CheckKind::kLyapunovRate)].run
                           : shown;
  RunTrace trace, rate_trace;
  std::string csv;
  if (shown >= 0) {
    v.RunOne(shown, &trace, &csv);
    if (rate_run == shown) {
      rate_trace = trace;
    } else if (rate_run >= 0) {
      v.RunOne(rate_run, &rate_trace, nullptr);
    }
  }
  out->WriteText("verify.json", VerifyJson(v, r, in));
  if (shown >= 0) {
    out->WriteText("worst_run.yaml", ReplayConfigYaml(v, shown, in.config_file));
    out->WriteText("worst_run.csv", csv);
  }

  std::vector<std::string> images;
  if (in.plots && shown >= 0) {
    {
      io::PlotFigure f;
      f.title = "Run " + std::to_string(shown) + ": errors against their certified bounds (" + ToString(v.settings().bounds) + " forms)";
      const double T = r.per_run[static_cast<size_t>(shown)].transient;
      auto bound_line = [&](double b) {
        std::vector<double> x, y;
        const double t_end = trace.t.empty() ? 0.0 : trace.t.back();
        if (std::isfinite(T) && T <= t_end) {
          x = {T, t_end};
          y = {b, b};
        }
        return std::make_pair(x, y);
      };
      io::PlotPanel p;
      p.title = "|e(t)| and its ultimate bound (checked from T = " + Fmt(T) + " s)";
      p.xlabel = "time t (s)";
      p.ylabel = "|e| (rad, rad/s)";
      p.log_y = true;
      p.series.push_back(Line("|e|", trace.t, trace.e_norm, 0));
      auto [bx, by] = bound_line(c.e_bound);
      p.series.push_back(Line("certified bound", bx, by, 1, true));
      f.panels.push_back(p);
      if (c.observer) {
        io::PlotPanel q = p;
        q.title = "|z(t)|, z = (x-bar, e), and its ultimate bound";
        q.ylabel = "|z|";
        q.series.clear();
        q.series.push_back(Line("|z|", trace.t, trace.z_norm, 2));
        auto [zx, zy] = bound_line(c.z_bound);
        q.series.push_back(Line("certified bound", zx, zy, 1, true));
        f.panels.push_back(q);
      }
      f.enhanced = false;
      io::WritePng(f, out->Stage("worst_error.png"));
      images.push_back("worst_error.png");
    }
    {
      io::PlotFigure f;
      f.title = "Distribution of each run's worst ratio observed / certified";
      f.columns = 2;
      f.enhanced = false;
      int color = 0;
      for (int k = 0; k < kCheckCount; ++k) {
        const CheckKind kind = CheckFromIndex(k);
        if (kind == CheckKind::kStateUltimate && !c.observer) continue;
        std::vector<double> vals;
        for (const auto& rs : r.per_run)
          if (rs.worst[static_cast<size_t>(k)].checked()) vals.push_back(rs.worst[static_cast<size_t>(k)].ratio);
        io::PlotPanel p;
        p.title = ToString(kind);
        p.xlabel = "worst ratio of a run";
        p.ylabel = "runs";
        p.series.push_back(Histogram("", vals, 20, color++));
        if (p.series.back().x.empty()) continue;
        f.panels.push_back(p);
      }
      if (!f.panels.empty()) {
        io::WritePng(f, out->Stage("ratio_distribution.png"));
        images.push_back("ratio_distribution.png");
      }
    }
    if (!rate_trace.t.empty()) {
      io::PlotFigure f;
      f.title = "Run " + std::to_string(rate_run) + ": dV/dt against the certified decrease";
      f.enhanced = false;
      io::PlotPanel p;
      p.title = "margin = (-a|z|^2 + b|z| + c) - dV/dt (must stay >= 0)";
      p.xlabel = "time t (s)";
      p.ylabel = "margin (1/s in units of V)";
      p.series.push_back(Line("margin", rate_trace.t, rate_trace.rate_margin, 0));
      std::vector<double> zero(rate_trace.t.size(), 0.0);
      p.series.push_back(Line("0", rate_trace.t, zero, 1, true));
      f.panels.push_back(p);
      io::PlotPanel q;
      q.title = "dV/dt and the certified right-hand side";
      q.xlabel = "time t (s)";
      q.ylabel = "dV/dt";
      q.series.push_back(Line("dV/dt", rate_trace.t, rate_trace.dvdt, 2));
      q.series.push_back(Line("-a|z|^2 + b|z| + c", rate_trace.t, rate_trace.rate_bound, 1, true));
      f.panels.push_back(q);
      io::WritePng(f, out->Stage("dvdt_margin.png"));
      images.push_back("dvdt_margin.png");
    }
  }

  // report.md
  std::ostringstream md;
  md << "**Diagnostic of a scaled plant, not the real robot**: this campaign checks a scaled-set certificate (condition "
     << design::ConditionName(v.certificate().condition) << ") on the plant that certificate describes; it says nothing about the real loop "
     << "(certify with an envelope condition, ob_envelope or sf_envelope, for a claim about the real robot).\n\n";
  md << "# Verification campaign (diagnostic)\n\n";
  md << "Verdict: **" << (r.violated() ? "VIOLATED" : "passed") << "** (" << r.violating_runs << " of " << r.runs
     << " runs violated a certified bound";
  if (r.incomplete_runs) md << ", " << r.incomplete_runs << " runs did not reach t_end";
  md << "). Seed " << r.seed << ", " << r.runs << " runs of " << Fmt(v.scenario().simulation.options.t_end)
     << " s at dt = " << Fmt(v.scenario().simulation.options.dt) << " s ("
     << sim::ToString(v.scenario().simulation.options.integrator) << ").\n\n";
  md << "Certificate: condition `" << design::ConditionName(v.certificate().condition) << "` (" << v.certificate().condition_form
     << "), route " << v.certificate().route << ", set " << v.certificate().set << ", scale " << v.certificate().scale
     << ", margin " << Fmt(v.certificate().margin) << ". Input: `" << in.input_file << "`"
     << (in.certified_here ? " (certified by this run from the config)" : "") << "; loop from `" << in.config_file
     << "`.\n\n";
  md << "Bounds checked: the **" << ToString(v.settings().bounds) << "** forms; |e| <= " << Fmt(c.e_bound);
  if (c.observer) md << ", |z| <= " << Fmt(c.z_bound);
  md << ", |u| <= " << Fmt(c.u_bound) << " after each run's transient T; |Theta_f| <= " << Fmt(c.f_M);
  bool per_joint = false;
  for (Eigen::Index i = 0; i < c.g_m_joint.size(); ++i)
    per_joint |= c.g_m_joint(i) != c.g_m || c.g_M_joint(i) != c.g_M;
  if (per_joint) {
    for (Eigen::Index i = 0; i < c.g_m_joint.size(); ++i)
      md << ", theta_g," << i + 1 << " in [" << Fmt(c.g_m_joint(i)) << ", " << Fmt(c.g_M_joint(i)) << "]";
    md << " (element-wise reading, per joint)";
  } else {
    md << ", Theta_g in [" << Fmt(c.g_m) << ", " << Fmt(c.g_M) << "] ("
       << (c.theta_g_elementwise ? "element-wise" : "Frobenius") << " reading)";
  }
  md << " and dV/dt <= -" << Fmt(c.rate_a) << " |z|^2 + " << Fmt(c.rate_b) << " |z| + " << Fmt(c.rate_c)
     << " at every sample.\n\n";
  if (v.coupling_scale() < 1.0)
    md << "The certificate covers the set scaled by " << v.coupling_scale()
       << ": the runs use the arm with its input coupling scaled by that factor (docs/verification.md).\n\n";
  md << "| check | worst ratio | run | time (s) | violating samples | meaning |\n|---|---|---|---|---|---|\n";
  for (int k = 0; k < kCheckCount; ++k) {
    const CheckKind kind = CheckFromIndex(k);
    if (kind == CheckKind::kStateUltimate && !c.observer) continue;
    const CheckWorst& w = r.worst[static_cast<size_t>(k)];
    md << "| " << ToString(kind) << " | " << (w.checked() ? Fmt(w.ratio) : "not checked") << " | "
       << (w.checked() ? std::to_string(w.run) : "") << " | " << (w.checked() ? Fmt(w.time) : "") << " | "
       << w.violations << " | " << CheckMeaning(kind) << " |\n";
  }
  {
    const ModelEnvelope& e = v.settings().sampling.envelope;
    md << "\nModel draws: ";
    if (e.available) {
      md << "masses and lengths kept inside the certificate's set " << e.source << " (coupling g12 in ["
         << Fmt(e.coupling_lower) << ", " << Fmt(e.coupling_upper) << "]";
      if (e.input_gain)
        md << ", g_11 in [" << Fmt(e.g_lower(0)) << ", " << Fmt(e.g_upper(0)) << "], g_22 in [" << Fmt(e.g_lower(1))
           << ", " << Fmt(e.g_upper(1)) << "]";
      md << " over every pose): " << r.rejected_draws << " draws rejected (" << r.rejected_coupling << " for the coupling, "
         << r.rejected_input_gain << " for the input gains) in " << r.runs_redrawn << " runs, redrawn from each run's own stream";
      if (r.runs_placed_on_envelope)
        md << "; " << r.runs_placed_on_envelope << " strongest-coupling runs placed on the set's extreme coupling (their "
           << "tolerance corner lies beyond it)";
      if (r.nominal_fallbacks) md << "; " << r.nominal_fallbacks << " runs found no draw inside and use the nominal arm";
      if (r.runs_outside_envelope) md << "; **" << r.runs_outside_envelope << " runs use a model outside the set** (not even the nominal arm is inside)";
      md << ".\n";
    } else {
      md << "not restricted (" << v.envelope_note() << ").\n";
    }
  }
  if (r.runs_outside_set > 0)
    md << "\n**" << r.runs_outside_set << " of " << r.runs << " runs left the certified set** (the derived condition "
       << "failed at their actual (Lambda, Delta)); " << r.violating_runs_outside_set << " of the " << r.violating_runs
       << " violating runs are among them. A violation there says the certificate does not cover the loop, "
       << "not that its algebra is wrong.\n";
  md << "\nDiagnostics (every " << v.settings().diagnostic_stride << " samples): the derived condition at the runs' "
     << "actual (Lambda, Delta) reached " << Fmt(r.worst_diagnostics.condition_ratio)
     << " x the certified eigenvalue ratio (run " << r.condition_run << ", > 1 means outside what the certificate "
     << "covers); the forcing term reached " << Fmt(r.worst_diagnostics.gamma_ratio) << " of its certified bound (run "
     << r.gamma_run << ").\n\n";
  if (shown >= 0)
    md << "Run " << shown << (r.worst_violating_run >= 0 ? " (the worst violating run)" : " (the run with the worst |e| ratio)")
       << " is saved as `worst_run.yaml` (replay: `fzlmi simulate worst_run.yaml`) with its trajectory `worst_run.csv`.\n\n";
  for (const auto& img : images) md << "![" << img << "](" << img << ")\n\n";
  if (!in.plots) md << "(plots not written: --no-plots)\n";
  out->WriteText("report.md", md.str());
}

}  // namespace fzlmi::certify
