#include "fzlmi/certify/envelope_verify_report.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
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

json Iv(const robot::Interval& iv) { return json::array({iv.lo, iv.hi}); }

std::string Fmt(double v, const char* f = "%.4g") {
  if (std::isnan(v)) return "NaN";
  if (!std::isfinite(v)) return v > 0 ? "inf" : "n/a";
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

bool Applies(const EnvelopeClaims& c, EnvelopeCheck k) {
  if (k == EnvelopeCheck::kPremiseFitF || k == EnvelopeCheck::kPremiseFitG) return c.HasFits();
  return k != EnvelopeCheck::kInvariantState || c.loop == design::EnvelopeLoop::kObserver;
}

// The certified value a check's ratio is taken against ("" when it varies along the run).
std::string Certified(const EnvelopeClaims& c, EnvelopeCheck k) {
  switch (k) {
    case EnvelopeCheck::kInvariantSet: return "V1 <= 1";
    case EnvelopeCheck::kInvariantError: return "|e| <= " + Fmt(c.invariant.e_bound);
    case EnvelopeCheck::kInvariantState: return "|z| <= " + Fmt(c.invariant.z_bound);
    case EnvelopeCheck::kInvariantReach: return "per-joint reaches";
    case EnvelopeCheck::kInvariantInput: return "|u| <= " + Fmt(c.invariant.u_bound);
    case EnvelopeCheck::kUltimateSet: return "V2 <= c(t)";
    case EnvelopeCheck::kUltimateError: return "|e| <= " + Fmt(c.ultimate.e_bound) + " sqrt(c(t))";
    case EnvelopeCheck::kUltimateInput:
      return "|u| <= " + Fmt(c.ultimate.d_max) + " (" + Fmt(c.q0 + c.f_M) + " + " + Fmt(c.ultimate.k_reach) + " sqrt(c(t)))";
    case EnvelopeCheck::kPosition: return "q in the position box";
    case EnvelopeCheck::kVelocity: return "|qd_i| <= qd_max_i";
    case EnvelopeCheck::kPremiseG11: return "[" + Fmt(c.hull[0][0].lo) + ", " + Fmt(c.hull[0][0].hi) + "]";
    case EnvelopeCheck::kPremiseG12: return "[" + Fmt(c.hull[0][1].lo) + ", " + Fmt(c.hull[0][1].hi) + "]";
    case EnvelopeCheck::kPremiseG22: return "[" + Fmt(c.hull[1][1].lo) + ", " + Fmt(c.hull[1][1].hi) + "]";
    case EnvelopeCheck::kPremiseGCell: return std::to_string(c.cells.size()) + " cells";
    case EnvelopeCheck::kPremiseDrift: return "sup |F + d| <= " + Fmt(c.drift);
    case EnvelopeCheck::kPremiseInputGainNorm: return "|G D|_2 <= " + Fmt(c.input_gain_norm);
    case EnvelopeCheck::kPremiseReferenceAcceleration: return "|qdd_r| <= " + Fmt(c.q0);
    case EnvelopeCheck::kPremiseFuzzyEstimate: return "|f-hat| <= " + Fmt(c.f_M);
    case EnvelopeCheck::kPremiseGHat: return "g-hat_i in [g_m,i, g_M,i]";
    case EnvelopeCheck::kPremiseDisturbance: return "|a| <= " + Fmt(c.a0);
    case EnvelopeCheck::kPremiseFitF:
      return c.HasFits() ? "|F_i - theta_f,i*^T phi_i| <= (" + Fmt(c.fits->f.eps[0].upper) + ", " + Fmt(c.fits->f.eps[1].upper) + ")" : "";
    case EnvelopeCheck::kPremiseFitG:
      return c.HasFits() ? "|g_ii - theta_g,i*^T psi_i| <= (" + Fmt(c.fits->g.eps[0].upper) + ", " + Fmt(c.fits->g.eps[1].upper) + ")" : "";
    case EnvelopeCheck::kInvariantDecrease:
      return "alpha " + Fmt(c.invariant.alpha) + ", beta_a " + Fmt(c.invariant.beta_a) + ", beta_r " + Fmt(c.invariant.beta_r);
    case EnvelopeCheck::kUltimateDecrease:
      return "alpha " + Fmt(c.ultimate.alpha) + ", beta_a " + Fmt(c.ultimate.beta_a) + ", beta_r " + Fmt(c.ultimate.beta_r);
  }
  return "";
}

json EllipsoidJson(const design::EllipsoidClaim& e) {
  return {{"alpha", e.alpha},         {"beta_a", e.beta_a},   {"beta_r", e.beta_r},
          {"e_bound", Num(e.e_bound)}, {"z_bound", Num(e.z_bound)}, {"u_bound", Num(e.u_bound)},
          {"e_q_reach", Vec(e.e_q_reach)}, {"e_qd_reach", Vec(e.e_qd_reach)}, {"k_reach", Num(e.k_reach)},
          {"d_max", Num(e.d_max)},    {"P", Mat(e.P)}};
}

json EnvelopeJson(const design::OperatingEnvelope& e) {
  const auto& p = e.parameters;
  json par = {{"m1", Iv(p.m1)}, {"m2", Iv(p.m2)}, {"l1", Iv(p.l1)}, {"l2", Iv(p.l2)}, {"payload", Iv(p.payload)},
              {"terms", robot::ToString(p.uncertainty)}};
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i + 1);
    par["viscous" + s] = Iv(p.viscous[i]);
    par["amplitude" + s] = Iv(p.amplitude[i]);
    par["frequency" + s] = Iv(p.frequency[i]);
    par["coulomb" + s] = Iv(p.coulomb[i]);
  }
  return {{"q_min", Vec(e.q_min)},         {"q_max", Vec(e.q_max)},     {"qd_max", Vec(e.qd_max)},
          {"reference", design::ToString(e.reference)},
          {"r_min", Vec(e.r_min)},         {"r_max", Vec(e.r_max)},     {"rd_max", Vec(e.rd_max)},
          {"rdd_max", Vec(e.rdd_max)},     {"e0_min", Vec(e.e0_min)},   {"e0_max", Vec(e.e0_max)},
          {"xbar0_min", Vec(e.xbar0_min)}, {"xbar0_max", Vec(e.xbar0_max)}, {"parameters", par}};
}

json ReferenceJson(const ReferenceSignal& r) {
  json j = {{"offset", Vec(r.offset)}};
  if (!r.IsSetPoint()) {
    j["amplitude"] = Vec(r.amplitude.col(0));
    j["frequency"] = Vec(r.frequency.col(0));
    j["phase"] = Vec(r.phase.col(0));
  }
  return j;
}

const CheckWorst& W(const EnvelopeCampaignResult& r, EnvelopeCheck k) { return r.worst[static_cast<size_t>(k)]; }

}  // namespace

int ReportedEnvelopeRun(const EnvelopeCampaignResult& r) {
  if (r.worst_violating_run >= 0) return r.worst_violating_run;
  const CheckWorst& w = W(r, EnvelopeCheck::kInvariantError);
  if (w.checked() && w.run >= 0) return w.run;
  return r.runs > 0 ? 0 : -1;
}

std::string EnvelopeVerifySummary(const EnvelopeVerifier& v, const EnvelopeCampaignResult& r) {
  std::ostringstream os;
  const auto& o = v.scenario().simulation.options;
  if (r.violated()) {
    os << "VIOLATED: a certified envelope certificate failed on the real loop: " << r.violating_runs << " of " << r.runs
       << " runs violated a claim or a premise";
    if (r.incomplete_runs) os << ", " << r.incomplete_runs << " runs did not reach t_end";
    os << ". This is a defect (of the certificate's argument, its premises or the checks): report it.";
  } else {
    os << "passed: " << r.runs << " runs of " << Fmt(o.t_end) << " s drawn from the envelope, every claim and premise "
       << "held at every sample";
  }
  os << " (seed " << r.seed << ", condition " << design::ConditionName(v.certificate().loop) << ", "
     << sim::ToString(v.scenario().simulation.mode) << " mode, dt " << Fmt(o.dt) << " s). Worst |e| / certified: "
     << Fmt(W(r, EnvelopeCheck::kInvariantError).ratio) << " of the invariant bound "
     << Fmt(v.claims().invariant.e_bound) << ", " << Fmt(W(r, EnvelopeCheck::kUltimateError).ratio)
     << " of the ultimate bound; worst |u| / certified: " << Fmt(W(r, EnvelopeCheck::kInvariantInput).ratio)
     << " of the invariant bound " << Fmt(v.claims().invariant.u_bound) << ", "
     << Fmt(W(r, EnvelopeCheck::kUltimateInput).ratio) << " of the ultimate bound.";
  return os.str();
}

std::string EnvelopeVerifyWorstLines(const EnvelopeCampaignResult& r) {
  std::ostringstream os;
  for (int k = 0; k < kEnvelopeCheckCount; ++k) {
    const auto& w = r.worst[static_cast<size_t>(k)];
    if (!w.checked()) continue;
    os << "  " << ToString(EnvelopeCheckFromIndex(k)) << ": worst ratio " << w.ratio << " (run " << w.run
       << ", t = " << w.time << " s)" << (w.violations ? ", VIOLATED" : "") << "\n";
  }
  return os.str();
}

std::string EnvelopeVerifyJson(const EnvelopeVerifier& v, const EnvelopeCampaignResult& r,
                               const EnvelopeReportInputs& in) {
  const EnvelopeClaims& c = v.claims();
  const design::EnvelopeCertificate& cert = v.certificate();
  const auto& o = v.scenario().simulation.options;
  json j;
  j["tool"] = std::string("fzlmi ") + Version();
  j["kind"] = "fzlmi.envelope_verification";
  j["verdict"] = r.violated() ? "violated" : "passed";
  j["runs"] = r.runs;
  j["violations"] = r.violating_runs;
  j["incomplete_runs"] = r.incomplete_runs;
  j["seed"] = r.seed;
  j["jobs"] = r.jobs;
  j["input"] = in.input_file;
  j["config"] = in.config_file;
  j["certified_here"] = in.certified_here;
  j["claims_from"] = in.certified_here
                         ? "the certificate computed from the config by this run (design::CertifyEnvelope)"
                         : "the certificate recomputed from the config (design::CheckEnvelopeCertificate), not the file's numbers";
  j["check_problems"] = in.check_problems;
  json worst;
  for (int k = 0; k < kEnvelopeCheckCount; ++k) {
    const EnvelopeCheck kind = EnvelopeCheckFromIndex(k);
    if (!Applies(c, kind)) continue;
    const CheckWorst& w = r.worst[static_cast<size_t>(k)];
    worst[ToString(kind)] = {{"ratio", w.checked() ? Num(w.ratio) : json(nullptr)},
                             {"run", w.checked() ? json(w.run) : json(nullptr)},
                             {"time", w.checked() ? Num(w.time) : json(nullptr)},
                             {"samples", w.samples},
                             {"violations", w.violations},
                             {"certified", Certified(c, kind)},
                             {"meaning", Meaning(kind)}};
  }
  j["worst"] = worst;
  j["worst_violating_run"] = r.worst_violating_run >= 0 ? json(r.worst_violating_run) : json(nullptr);
  double e_max = 0.0, u_max = 0.0;
  for (const auto& s : r.per_run) {
    e_max = std::max(e_max, s.e_max);
    u_max = std::max(u_max, s.u_max);
  }
  j["observed"] = {{"e_max", e_max},
                   {"u_max", u_max},
                   {"e_ratio_invariant", Num(W(r, EnvelopeCheck::kInvariantError).ratio)},
                   {"e_ratio_ultimate", Num(W(r, EnvelopeCheck::kUltimateError).ratio)},
                   {"u_ratio_invariant", Num(W(r, EnvelopeCheck::kInvariantInput).ratio)},
                   {"u_ratio_ultimate", Num(W(r, EnvelopeCheck::kUltimateInput).ratio)},
                   {"meaning", "largest |e| and |u| over every sample of every run, and the worst ratios observed / "
                               "certified (how tight the certified bounds are on this campaign)"}};
  j["model_residual"] = {
      {"worst", Num(r.residual.worst)},
      {"run", r.residual.run},
      {"time", Num(r.residual.time)},
      {"meaning",
       "largest |z-dot - (A_cl(E) z + B_a a + B_r r)| relative to the size of those terms, z-dot from the loop's own "
       "derivatives and E = G D - I, a from the run's actual values: how exactly the certificate's error model "
       "describes the simulated loop (a diagnostic, not a claim)"}};
  json prem = json::array();
  for (const auto& p : cert.premises)
    prem.push_back({{"name", p.name}, {"value", Num(p.value)}, {"source", design::ToString(p.source)}});
  j["certificate"] = {{"condition", design::ConditionName(cert.loop)},
                      {"verdict", design::ToString(cert.verdict)},
                      {"config_sha256", cert.config_sha256},
                      {"a0", cert.a0},
                      {"q0", cert.q0},
                      {"cells", static_cast<int>(cert.cells.size())},
                      {"premises", prem},
                      {"invariant", EllipsoidJson(cert.invariant)},
                      {"ultimate", EllipsoidJson(cert.ultimate)},
                      {"envelope", EnvelopeJson(cert.envelope)}};
  const auto& so = v.settings().sampling;
  j["checked"] = {{"mode", sim::ToString(v.scenario().simulation.mode)},
                  {"t_end", o.t_end},
                  {"dt", o.dt},
                  {"integrator", sim::ToString(o.integrator)},
                  {"tolerance", v.settings().tolerance},
                  {"sampling",
                   {{"kinds", "run k: interior (k mod 3 = 0), parameter_vertex (1), extreme (2)"},
                    {"reference_frequency", {so.frequency_min, so.frequency_max}},
                    {"amplitude_fraction", {so.amplitude_fraction_min, so.amplitude_fraction_max}},
                    {"source", "the certificate's operating envelope only (no scaled plant, no verify boxes)"}}}};
  json runs = json::array();
  for (const EnvelopeRunSummary& rs : r.per_run) {
    json w;
    for (int k = 0; k < kEnvelopeCheckCount; ++k) {
      const EnvelopeCheck kind = EnvelopeCheckFromIndex(k);
      if (!Applies(c, kind)) continue;
      const CheckWorst& cw = rs.worst[static_cast<size_t>(k)];
      w[ToString(kind)] = {{"ratio", cw.checked() ? Num(cw.ratio) : json(nullptr)},
                           {"time", cw.checked() ? Num(cw.time) : json(nullptr)}};
    }
    const EnvelopeRun& run = rs.run;
    const auto& a = run.arm;
    runs.push_back({{"run", run.index},
                    {"kind", ToString(run.kind)},
                    {"uncertainty", robot::ToString(a.uncertainty)},
                    {"reference", ReferenceJson(run.reference)},
                    {"m1", a.m1},
                    {"m2", run.link_mass2},
                    {"payload", run.payload},
                    {"l1", a.l1},
                    {"l2", a.l2},
                    {"viscous", Vec(a.viscous)},
                    {"amplitude", Vec(a.amplitude)},
                    {"frequency", Vec(a.frequency)},
                    {"coulomb", Vec(a.coulomb)},
                    {"e0", Vec(run.e0)},
                    {"xbar0", Vec(run.xbar0)},
                    {"x0", Vec(run.x0)},
                    {"x_hat0", Vec(run.xhat0)},
                    {"v1_0", rs.v1_initial},
                    {"v2_0", rs.v2_initial},
                    {"termination", sim::ToString(rs.termination)},
                    {"t_final", rs.t_final},
                    {"violated", rs.violated},
                    {"e_max", rs.e_max},
                    {"u_max", rs.u_max},
                    {"model_residual", Num(rs.residual.worst)},
                    {"worst", w}});
  }
  j["per_run"] = runs;
  return j.dump(2) + "\n";
}

std::string EnvelopeReplayConfigYaml(const EnvelopeVerifier& v, int index, const std::string& config_file) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(config_file);
  } catch (const YAML::Exception& e) {
    throw InputError(config_file + ": cannot read it again for the replay config (" + std::string(e.what()) + ")");
  }
  const sim::Scenario sc = v.ReplayScenario(index);
  const EnvelopeRun run = v.Draw(index);
  auto flow = [](const Eigen::VectorXd& x) {
    YAML::Node n(YAML::NodeType::Sequence);
    for (Eigen::Index i = 0; i < x.size(); ++i) n.push_back(x(i));
    n.SetStyle(YAML::EmitterStyle::Flow);
    return n;
  };
  const auto& a = sc.robot;
  YAML::Node robot = root["robot"];
  robot["variant"] = robot::ToString(a.variant);
  robot["masses"] = flow(Eigen::Vector2d(a.m1, a.m2));
  robot["lengths"] = flow(Eigen::Vector2d(a.l1, a.l2));
  robot["gravity"] = a.gravity;
  robot["tau_c"]["viscous"] = flow(a.viscous);
  robot["tau_c"]["amplitude"] = flow(a.amplitude);
  robot["tau_c"]["frequency"] = flow(a.frequency);
  robot["tau_d"]["coulomb"] = flow(a.coulomb);
  robot["tau_d"]["sign_smoothing"] = a.sign_smoothing;
  YAML::Node sim = root["simulation"];
  const auto& ref = sc.simulation.reference;
  const bool tracking = ref.kind == sim::Reference::Kind::kTracking;
  sim["reference"] = tracking ? "tracking" : "regulation";
  sim["set_point"] = flow(ref.set_point);
  YAML::Node tr;
  tr["amplitude"] = flow(ref.amplitude);
  tr["frequency"] = flow(ref.frequency);
  tr["offset"] = flow(ref.offset);
  if (ref.HasPhase()) tr["phase"] = flow(ref.phase);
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
  os << "# Written by fzlmi verify: run " << index << " (" << ToString(run.kind) << ") of the campaign with seed "
     << v.settings().seed << " (envelope certificate, condition " << design::ConditionName(v.certificate().loop)
     << ").\n"
     << "# The robot section holds the run's draw from the envelope: masses [m1, m2 + payload] with m2 = "
     << run.link_mass2 << " kg and payload " << run.payload << " kg.\n"
     << "# Replay it with: fzlmi simulate worst_run.yaml\n"
     << e.c_str() << "\n";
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

io::PlotSeries Histogram(const std::vector<double>& values, int bins, int color) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (double v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  io::PlotSeries s;
  s.style = "steps";
  s.color = color;
  if (!std::isfinite(lo)) return s;
  if (hi <= lo) hi = lo + std::max(1e-12, std::abs(lo) * 1e-3);
  std::vector<int> count(static_cast<size_t>(bins), 0);
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    const int b = std::clamp(static_cast<int>((v - lo) / (hi - lo) * bins), 0, bins - 1);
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

void WriteEnvelopeVerifyOutputs(const EnvelopeVerifier& v, const EnvelopeCampaignResult& r,
                                const EnvelopeReportInputs& in, StagedOutput* out) {
  const EnvelopeClaims& c = v.claims();
  const int shown = ReportedEnvelopeRun(r);
  EnvelopeRunTrace trace;
  std::string csv;
  if (shown >= 0) v.RunOne(shown, &trace, &csv);
  out->WriteText("verify.json", EnvelopeVerifyJson(v, r, in));
  if (shown >= 0) {
    out->WriteText("worst_run.yaml", EnvelopeReplayConfigYaml(v, shown, in.config_file));
    out->WriteText("worst_run.csv", csv);
  }
  std::vector<std::string> images;
  if (in.plots && shown >= 0 && !trace.t.empty()) {
    io::PlotFigure f;
    f.title = "Run " + std::to_string(shown) + " against the envelope certificate";
    f.enhanced = false;
    const std::vector<double> one(trace.t.size(), 1.0), e_inv(trace.t.size(), c.invariant.e_bound),
        u_inv(trace.t.size(), c.invariant.u_bound);
    io::PlotPanel pv;
    pv.title = "V1 (invariant: <= 1) and V2 against its level c(t)";
    pv.xlabel = "time t (s)";
    pv.ylabel = "V";
    pv.log_y = true;
    pv.series.push_back(Line("V1", trace.t, trace.v1, 0));
    pv.series.push_back(Line("1", trace.t, one, 1, true));
    pv.series.push_back(Line("V2", trace.t, trace.v2, 2));
    pv.series.push_back(Line("c(t)", trace.t, trace.level, 3, true));
    f.panels.push_back(pv);
    io::PlotPanel pe;
    pe.title = "|e(t)| and its certified bounds";
    pe.xlabel = "time t (s)";
    pe.ylabel = "|e| (rad, rad/s)";
    pe.log_y = true;
    pe.series.push_back(Line("|e|", trace.t, trace.e_norm, 0));
    pe.series.push_back(Line("invariant bound", trace.t, e_inv, 1, true));
    pe.series.push_back(Line("ultimate bound at c(t)", trace.t, trace.e_ultimate, 2, true));
    f.panels.push_back(pe);
    io::PlotPanel pu;
    pu.title = "|u(t)| and its certified bounds";
    pu.xlabel = "time t (s)";
    pu.ylabel = "|u| (N m)";
    pu.series.push_back(Line("|u|", trace.t, trace.u_norm, 0));
    pu.series.push_back(Line("invariant bound", trace.t, u_inv, 1, true));
    pu.series.push_back(Line("ultimate bound at c(t)", trace.t, trace.u_ultimate, 2, true));
    f.panels.push_back(pu);
    io::WritePng(f, out->Stage("worst_run.png"));
    images.push_back("worst_run.png");

    io::PlotFigure h;
    h.title = "Distribution of each run's worst ratio observed / certified";
    h.columns = 3;
    h.enhanced = false;
    int color = 0;
    for (const EnvelopeCheck k : {EnvelopeCheck::kInvariantSet, EnvelopeCheck::kInvariantError, EnvelopeCheck::kInvariantInput,
                                  EnvelopeCheck::kUltimateSet, EnvelopeCheck::kPremiseDisturbance,
                                  EnvelopeCheck::kInvariantDecrease}) {
      std::vector<double> vals;
      for (const auto& rs : r.per_run)
        if (rs.worst[static_cast<size_t>(k)].checked()) vals.push_back(rs.worst[static_cast<size_t>(k)].ratio);
      io::PlotPanel p;
      p.title = ToString(k);
      p.xlabel = "worst ratio of a run";
      p.ylabel = "runs";
      p.series.push_back(Histogram(vals, 20, color++));
      if (!p.series.back().x.empty()) h.panels.push_back(p);
    }
    if (!h.panels.empty()) {
      io::WritePng(h, out->Stage("ratio_distribution.png"));
      images.push_back("ratio_distribution.png");
    }
  }

  const auto& o = v.scenario().simulation.options;
  const design::EnvelopeCertificate& cert = v.certificate();
  std::ostringstream md;
  md << "# Verification campaign of an envelope certificate\n\n";
  md << "Verdict: " << (r.violated() ? "**" : "") << EnvelopeVerifySummary(v, r) << (r.violated() ? "**" : "") << "\n\n";
  md << "The runs are the real closed loop of `" << in.config_file << "` (" << sim::ToString(v.scenario().simulation.mode)
     << " mode, " << sim::ToString(o.integrator) << " at dt = " << Fmt(o.dt) << " s for " << Fmt(o.t_end)
     << " s), drawn from the certificate's operating envelope only: e(0), x-bar(0), the reference ("
     << design::ToString(cert.envelope.reference) << " class), the robot's parameters (payload in m2) and the "
     << "disturbance coefficients in their intervals, the terms `" << robot::ToString(cert.envelope.parameters.uncertainty)
     << "` in every run; run k is interior (k mod 3 = 0), at a vertex of the parameter box (1) or extreme (2: "
     << "parameters, initial errors and the reference's centre at vertices). No plant is scaled.\n\n";
  md << "Claims checked: " << in.input_file << " "
     << (in.certified_here ? "(certified from the config by this run)"
                           : "recomputed from the config (design::CheckEnvelopeCertificate): the file's own numbers are not used")
     << "; condition `" << design::ConditionName(cert.loop) << "`, config sha256 `" << cert.config_sha256 << "`.\n";
  for (const auto& p : in.check_problems) md << "- check: " << p << "\n";
  md << "Invariant ellipsoid: alpha = " << Fmt(c.invariant.alpha) << ", |e| <= " << Fmt(c.invariant.e_bound)
     << ", |u| <= " << Fmt(c.invariant.u_bound) << "; ultimate ellipsoid: alpha = " << Fmt(c.ultimate.alpha)
     << ", |e| <= " << Fmt(c.ultimate.e_bound) << " sqrt(c(t)), c(t) = 1 + max(V2(z(0)) - 1, 0) exp(-alpha2 t); a0 = "
     << Fmt(c.a0) << ", q0 = " << Fmt(c.q0) << ". Tolerance of every comparison: " << Fmt(v.settings().tolerance)
     << " (relative).\n\n";
  md << "| check | worst ratio | run | time (s) | samples | violating samples | certified | meaning |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (int k = 0; k < kEnvelopeCheckCount; ++k) {
    const EnvelopeCheck kind = EnvelopeCheckFromIndex(k);
    if (!Applies(c, kind)) continue;
    const CheckWorst& w = r.worst[static_cast<size_t>(k)];
    md << "| " << ToString(kind) << " | " << (w.checked() ? Fmt(w.ratio) : "not checked") << " | "
       << (w.checked() ? std::to_string(w.run) : "") << " | " << (w.checked() ? Fmt(w.time) : "") << " | " << w.samples
       << " | " << (w.violations ? "**" + std::to_string(w.violations) + "**" : "0") << " | " << Certified(c, kind) << " | "
       << Meaning(kind) << " |\n";
  }
  md << "\nError model (diagnostic): the certificate's z-dot = A_cl(E) z + B_a a + B_r r reproduces the loop's own "
     << "z-dot to a relative " << Fmt(r.residual.worst) << " at worst (run " << r.residual.run << ", t = "
     << Fmt(r.residual.time) << " s).\n\n";
  if (shown >= 0)
    md << "Run " << shown << (r.worst_violating_run >= 0 ? " (the worst violating run)" : " (the run with the largest |e| ratio)")
       << " is saved as `worst_run.yaml` (replay: `fzlmi simulate worst_run.yaml`) with its trajectory `worst_run.csv`.\n\n";
  for (const auto& img : images) md << "![" << img << "](" << img << ")\n\n";
  if (!in.plots) md << "(plots not written: --no-plots)\n";
  out->WriteText("report.md", md.str());
}

}  // namespace fzlmi::certify
