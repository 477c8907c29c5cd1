#include "fzlmi/design/envelope_certificate_json.hpp"

#include "fzlmi/core/error.hpp"
#include "core/json_eigen.hpp"

namespace fzlmi::design {

using fzlmi::internal::json;

namespace {

json IntervalJson(const robot::Interval& iv) { return json::array({fzlmi::internal::Number(iv.lo), fzlmi::internal::Number(iv.hi)}); }

robot::Interval GetInterval(const json& j, const std::string& key, const std::string& where) {
  const Eigen::VectorXd v = fzlmi::internal::GetVector(j, key, where, 2);
  if (!(v(0) <= v(1))) throw InputError(where + ": key '" + key + "': expected [lower, upper] with lower <= upper");
  return {v(0), v(1)};
}

json EnvelopeJson(const design::OperatingEnvelope& e) {
  using fzlmi::internal::Vector;
  const auto& p = e.parameters;
  json par = {{"variant", robot::ToString(p.variant)},
              {"m1", IntervalJson(p.m1)},
              {"m2", IntervalJson(p.m2)},
              {"l1", IntervalJson(p.l1)},
              {"l2", IntervalJson(p.l2)},
              {"payload", IntervalJson(p.payload)},
              {"gravity", p.gravity},
              {"terms", robot::ToString(p.uncertainty)},
              {"sign_smoothing", p.sign_smoothing}};
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i + 1);
    par["viscous" + s] = IntervalJson(p.viscous[i]);
    par["amplitude" + s] = IntervalJson(p.amplitude[i]);
    par["frequency" + s] = IntervalJson(p.frequency[i]);
    par["coulomb" + s] = IntervalJson(p.coulomb[i]);
  }
  return {{"joints", e.n},
          {"q_min", Vector(e.q_min)},
          {"q_max", Vector(e.q_max)},
          {"qd_max", Vector(e.qd_max)},
          {"reference", design::ToString(e.reference)},
          {"r_min", Vector(e.r_min)},
          {"r_max", Vector(e.r_max)},
          {"rd_max", Vector(e.rd_max)},
          {"rdd_max", Vector(e.rdd_max)},
          {"e0_min", Vector(e.e0_min)},
          {"e0_max", Vector(e.e0_max)},
          {"xbar0_min", Vector(e.xbar0_min)},
          {"xbar0_max", Vector(e.xbar0_max)},
          {"parameters", par}};
}


json FitJson(const design::TermFit& t) {
  using fzlmi::internal::Number;
  using fzlmi::internal::Vector;
  json theta = json::array(), eps = json::array();
  for (const auto& th : t.theta) theta.push_back(Vector(th));
  for (const auto& e : t.eps)
    eps.push_back({{"lower", Number(e.lower)},
                   {"upper", Number(e.upper)},
                   {"witness", Vector(e.witness)},
                   {"boxes", e.boxes},
                   {"converged", e.converged}});
  json j = {{"term", t.term},
            {"projection_set", t.projection_set},
            {"theta", theta},
            {"eps_samples", Vector(t.eps_samples)},
            {"eps", eps},
            {"eps_unconstrained", Vector(t.eps_unconstrained)},
            {"contains_minimax", t.contains_minimax},
            {"samples", t.samples},
            {"solver_status", t.solver_status},
            {"iterations", t.iterations}};
  if (t.term == "f") {
    j["radius_needed"] = Number(t.radius_needed);
  } else {
    j["lower_needed"] = Vector(t.lower_needed);
    j["upper_needed"] = Vector(t.upper_needed);
  }
  return j;
}

design::TermFit FitFromJson(const json& j, const std::string& w, const std::string& term, int n) {
  using namespace fzlmi::internal;
  design::TermFit t;
  t.term = GetString(j, "term", w);
  if (t.term != term) throw InputError(w + ": key 'term': expected '" + term + "'");
  t.projection_set = GetString(j, "projection_set", w);
  const json& theta = GetArray(j, "theta", w);
  if (theta.size() != static_cast<size_t>(n)) throw InputError(w + ": key 'theta': expected one vector per joint");
  for (size_t i = 0; i < theta.size(); ++i) {
    json holder = {{"theta", theta[i]}};
    const Eigen::VectorXd v = GetVector(holder, "theta", w);
    if (v.size() == 0 || v.size() > 100000) throw InputError(w + ": key 'theta': a joint's vector is empty or too long");
    t.theta.push_back(v);
  }
  t.eps_samples = GetVector(j, "eps_samples", w, n);
  const json& eps = GetArray(j, "eps", w);
  if (eps.size() != static_cast<size_t>(n)) throw InputError(w + ": key 'eps': expected one entry per joint");
  for (const auto& e : eps) {
    design::FitErrorBound b;
    b.lower = GetNumber(e, "lower", w + ": eps[]");
    b.upper = GetNumber(e, "upper", w + ": eps[]");
    b.witness = GetVector(e, "witness", w + ": eps[]");
    b.boxes = GetInt(e, "boxes", w + ": eps[]");
    b.converged = GetBool(e, "converged", w + ": eps[]");
    t.eps.push_back(b);
  }
  t.eps_unconstrained = GetVector(j, "eps_unconstrained", w, n);
  t.contains_minimax = GetBool(j, "contains_minimax", w);
  t.samples = GetInt(j, "samples", w);
  t.solver_status = GetString(j, "solver_status", w);
  t.iterations = GetInt(j, "iterations", w);
  if (term == "f") {
    t.radius_needed = GetNumber(j, "radius_needed", w);
  } else {
    t.lower_needed = GetVector(j, "lower_needed", w, n);
    t.upper_needed = GetVector(j, "upper_needed", w, n);
  }
  return t;
}

design::OperatingEnvelope EnvelopeFromJson(const json& j, const std::string& w) {
  using namespace fzlmi::internal;
  design::OperatingEnvelope e;
  e.n = GetInt(j, "joints", w);
  if (e.n != 2) throw InputError(w + ": key 'joints': only 2 is supported");
  const int n = e.n;
  e.q_min = GetVector(j, "q_min", w, n);
  e.q_max = GetVector(j, "q_max", w, n);
  e.qd_max = GetVector(j, "qd_max", w, n);
  e.reference = design::ParseReferenceClass(GetString(j, "reference", w));
  e.r_min = GetVector(j, "r_min", w, n);
  e.r_max = GetVector(j, "r_max", w, n);
  e.rd_max = GetVector(j, "rd_max", w, n);
  e.rdd_max = GetVector(j, "rdd_max", w, n);
  e.e0_min = GetVector(j, "e0_min", w, 2 * n);
  e.e0_max = GetVector(j, "e0_max", w, 2 * n);
  e.xbar0_min = GetVector(j, "xbar0_min", w, 2 * n);
  e.xbar0_max = GetVector(j, "xbar0_max", w, 2 * n);
  const std::string pw = w + ".parameters";
  const json& p = GetObject(j, "parameters", w);
  auto& b = e.parameters;
  const std::string variant = GetString(p, "variant", pw);
  if (variant == "lagrangian") b.variant = robot::TwoLinkVariant::kLagrangian;
  else if (variant == "paper") b.variant = robot::TwoLinkVariant::kPaper;
  else throw InputError(pw + ": key 'variant': expected lagrangian or paper");
  b.m1 = GetInterval(p, "m1", pw);
  b.m2 = GetInterval(p, "m2", pw);
  b.l1 = GetInterval(p, "l1", pw);
  b.l2 = GetInterval(p, "l2", pw);
  b.payload = GetInterval(p, "payload", pw);
  b.gravity = GetNumber(p, "gravity", pw);
  if (!robot::ParseUncertainty(GetString(p, "terms", pw), &b.uncertainty))
    throw InputError(pw + ": key 'terms': expected none, tau_c, tau_d or both");
  b.sign_smoothing = GetNumber(p, "sign_smoothing", pw);
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i + 1);
    b.viscous[i] = GetInterval(p, "viscous" + s, pw);
    b.amplitude[i] = GetInterval(p, "amplitude" + s, pw);
    b.frequency[i] = GetInterval(p, "frequency" + s, pw);
    b.coulomb[i] = GetInterval(p, "coulomb" + s, pw);
  }
  std::string why;
  if (!e.IsValid(&why)) throw InputError(w + ": " + why);
  return e;
}

json ClaimJson(const design::EllipsoidClaim& c) {
  using namespace fzlmi::internal;
  return {{"P", Matrix(c.P)},
          {"alpha", Number(c.alpha)},
          {"beta_a", Number(c.beta_a)},
          {"beta_r", Number(c.beta_r)},
          {"e_bound", Number(c.e_bound)},
          {"z_bound", Number(c.z_bound)},
          {"u_bound", Number(c.u_bound)},
          {"e_q_reach", Vector(c.e_q_reach)},
          {"e_qd_reach", Vector(c.e_qd_reach)},
          {"k_reach", Number(c.k_reach)},
          {"d_max", Number(c.d_max)},
          {"verified_min_eigenvalue", Number(c.verified_min_eigenvalue)},
          {"blocks", c.blocks},
          {"verified", c.verified}};
}

design::EllipsoidClaim ClaimFromJson(const json& j, const std::string& w, int size, int n) {
  using namespace fzlmi::internal;
  design::EllipsoidClaim c;
  c.verified = GetBool(j, "verified", w);
  if (GetArray(j, "P", w).empty()) return c;  // no ellipsoid was found
  c.P = GetMatrix(j, "P", w, size, size);
  c.alpha = GetNumber(j, "alpha", w);
  c.beta_a = GetNumber(j, "beta_a", w);
  c.beta_r = GetNumber(j, "beta_r", w);
  c.e_bound = GetNumberOrInf(j, "e_bound", w);
  c.z_bound = GetNumberOrInf(j, "z_bound", w);
  c.u_bound = GetNumberOrInf(j, "u_bound", w);
  c.e_q_reach = GetVector(j, "e_q_reach", w, n);
  c.e_qd_reach = GetVector(j, "e_qd_reach", w, n);
  c.k_reach = GetNumberOrInf(j, "k_reach", w);
  c.d_max = GetNumber(j, "d_max", w);
  c.verified_min_eigenvalue = GetNumberOrInf(j, "verified_min_eigenvalue", w);
  c.blocks = GetInt(j, "blocks", w);
  return c;
}

}  // namespace

std::string EnvelopeCertificateToJson(const design::EnvelopeCertificate& c) {
  using namespace fzlmi::internal;
  json j;
  j["kind"] = kEnvelopeCertificateKind;
  j["status"] = design::ToString(c.verdict);
  j["reasons"] = c.reasons;
  j["findings"] = c.findings;
  j["condition"] = design::ConditionName(c.loop);
  j["loop"] = design::ToString(c.loop);
  j["scale"] = Number(c.scale);
  j["config_sha256"] = c.config_sha256;
  j["fzlmi_version"] = c.fzlmi_version;
  j["derivation"] = c.derivation;
  j["envelope"] = EnvelopeJson(c.envelope);
  j["controller"] = {{"K", Matrix(c.controller.gains.pd)},
                     {"L", Matrix(c.controller.gains.observer)},
                     {"f_M", Number(c.controller.f_M)},
                     {"g_m", Vector(c.controller.g_m)},
                     {"g_M", Vector(c.controller.g_M)},
                     {"normalized_basis", c.controller.normalized_basis}};
  json prem = json::array();
  for (const auto& p : c.premises)
    prem.push_back({{"name", p.name},
                    {"symbol", p.symbol},
                    {"value", Number(p.value)},
                    {"witness", Number(p.witness)},
                    {"source", design::ToString(p.source)},
                    {"binds", p.binds},
                    {"detail", p.detail}});
  j["premises"] = prem;
  json cells = json::array();
  for (const auto& cell : c.cells)
    cells.push_back({{"q1", IntervalJson(cell.q[0])},
                     {"q2", IntervalJson(cell.q[1])},
                     {"G11", IntervalJson(cell.G[0][0])},
                     {"G12", IntervalJson(cell.G[0][1])},
                     {"G22", IntervalJson(cell.G[1][1])}});
  j["cells"] = cells;
  j["d_min"] = Vector(c.d_min);
  j["d_max"] = Vector(c.d_max);
  j["a0"] = Number(c.a0);
  j["q0"] = Number(c.q0);
  j["invariant"] = ClaimJson(c.invariant);
  j["ultimate"] = ClaimJson(c.ultimate);
  j["invariance_ratio"] = Number(c.invariance_ratio);
  j["invariance_closes"] = c.invariance_closes;
  j["initial_set_contained"] = c.initial_set_contained;
  j["room"] = Vector(c.room);
  json m = json::array();
  for (const auto& pm : c.margins)
    m.push_back({{"quantity", pm.quantity},
                 {"factor", Number(pm.factor)},
                 {"failing", Number(pm.failing)},
                 {"certifications", pm.certifications}});
  j["margins"] = m;
  json ss = json::array();
  for (const auto& u : c.s_star)
    ss.push_back({{"part", u.part}, {"factor", Number(u.factor)}, {"failing", Number(u.failing)}, {"solves", u.solves}});
  j["s_star"] = ss;
  if (c.fits) {
    j["approximation_fits"] = {{"informational", "not used by the verdict: the argument (E2) credits the adaptation with nothing"},
                               {"method", c.fits->method},
                               {"f", FitJson(c.fits->f)},
                               {"g", FitJson(c.fits->g)}};
  }
  j["lmi_solves"] = c.lmi_solves;
  json h = json::array();
  for (const auto& [a, v] : c.alpha_history) h.push_back({Number(a), Number(v)});
  j["alpha_history"] = h;
  return j.dump(2) + "\n";
}

bool IsEnvelopeCertificateJson(const std::string& text) {
  const json j = json::parse(text, nullptr, false);
  return j.is_object() && j.contains("kind") && j["kind"].is_string() &&
         j["kind"].get<std::string>() == kEnvelopeCertificateKind;
}

design::EnvelopeCertificate EnvelopeCertificateFromJson(const std::string& text, const std::string& name) {
  using namespace fzlmi::internal;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(name + ": not valid JSON: " + e.what());
  }
  if (!j.is_object()) throw InputError(name + ": expected a JSON object");
  if (GetString(j, "kind", name) != kEnvelopeCertificateKind)
    throw InputError(name + ": key 'kind': not an envelope certificate");
  design::EnvelopeCertificate c;
  c.verdict = design::ParseVerdict(GetString(j, "status", name), name + ": key 'status'");
  for (const auto& r : GetArray(j, "reasons", name)) {
    if (!r.is_string()) throw InputError(name + ": key 'reasons': expected strings");
    c.reasons.push_back(r.get<std::string>());
  }
  for (const auto& r : GetArray(j, "findings", name)) {
    if (!r.is_string()) throw InputError(name + ": key 'findings': expected strings");
    c.findings.push_back(r.get<std::string>());
  }
  if (!design::ParseEnvelopeCondition(GetString(j, "condition", name), &c.loop))
    throw InputError(name + ": key 'condition': expected ob_envelope or sf_envelope");
  c.scale = GetNumber(j, "scale", name);
  c.config_sha256 = GetString(j, "config_sha256", name);
  c.fzlmi_version = GetString(j, "fzlmi_version", name);
  c.envelope = EnvelopeFromJson(GetObject(j, "envelope", name), name + ": envelope");
  const int n = c.envelope.n;
  const json& ctl = GetObject(j, "controller", name);
  const std::string cw = name + ": controller";
  c.controller.gains.pd = GetMatrix(ctl, "K", cw, n, 2);
  c.controller.gains.observer = GetMatrix(ctl, "L", cw, n, 2);
  c.controller.f_M = GetNumber(ctl, "f_M", cw);
  c.controller.g_m = GetVector(ctl, "g_m", cw, n);
  c.controller.g_M = GetVector(ctl, "g_M", cw, n);
  c.controller.normalized_basis = GetBool(ctl, "normalized_basis", cw);
  for (const auto& p : GetArray(j, "premises", name)) {
    const std::string pw = name + ": premises[]";
    design::Premise pr;
    pr.name = GetString(p, "name", pw);
    pr.symbol = GetString(p, "symbol", pw);
    pr.value = GetNumberOrInf(p, "value", pw);
    pr.witness = GetNumberOrInf(p, "witness", pw);
    pr.source = design::ParsePremiseSource(GetString(p, "source", pw));
    pr.binds = GetString(p, "binds", pw);
    pr.detail = GetString(p, "detail", pw);
    c.premises.push_back(pr);
  }
  const json& cells = GetArray(j, "cells", name);
  if (cells.size() > 1000000) throw InputError(name + ": key 'cells': too many cells");
  for (const auto& cell : cells) {
    const std::string pw = name + ": cells[]";
    robot::InputMatrixCell x;
    x.q[0] = GetInterval(cell, "q1", pw);
    x.q[1] = GetInterval(cell, "q2", pw);
    x.G[0][0] = GetInterval(cell, "G11", pw);
    x.G[0][1] = x.G[1][0] = GetInterval(cell, "G12", pw);
    x.G[1][1] = GetInterval(cell, "G22", pw);
    c.cells.push_back(x);
  }
  c.d_min = GetVector(j, "d_min", name, n);
  c.d_max = GetVector(j, "d_max", name, n);
  c.a0 = GetNumberOrInf(j, "a0", name);
  c.q0 = GetNumber(j, "q0", name);
  const int size = c.loop == design::EnvelopeLoop::kObserver ? 4 * n : 2 * n;
  c.invariant = ClaimFromJson(GetObject(j, "invariant", name), name + ": invariant", size, n);
  c.ultimate = ClaimFromJson(GetObject(j, "ultimate", name), name + ": ultimate", size, n);
  c.invariance_ratio = GetNumberOrInf(j, "invariance_ratio", name);
  c.invariance_closes = GetBool(j, "invariance_closes", name);
  c.initial_set_contained = GetBool(j, "initial_set_contained", name);
  c.room = GetVector(j, "room", name, 2 * n);
  for (const auto& m : GetArray(j, "margins", name)) {
    const std::string mw = name + ": margins[]";
    design::PhysicalMargin pm;
    pm.quantity = GetString(m, "quantity", mw);
    pm.factor = GetNumber(m, "factor", mw);
    pm.failing = GetNumber(m, "failing", mw);
    pm.certifications = GetInt(m, "certifications", mw);
    c.margins.push_back(pm);
  }
  // s* is a diagnostic added after the first certificates: absent means not searched.
  if (j.contains("s_star")) {
    for (const auto& u : GetArray(j, "s_star", name)) {
      const std::string uw = name + ": s_star[]";
      design::UncertaintyScale us;
      us.part = GetString(u, "part", uw);
      if (us.part != "coupling" && us.part != "input_gain")
        throw InputError(uw + ": part '" + us.part + "' is not coupling or input_gain");
      us.factor = GetNumber(u, "factor", uw);
      us.failing = GetNumber(u, "failing", uw);
      us.solves = GetInt(u, "solves", uw);
      c.s_star.push_back(us);
    }
  }
  // The fits were added after the first certificates: absent means not computed.
  if (j.contains("approximation_fits")) {
    const json& af = GetObject(j, "approximation_fits", name);
    const std::string aw = name + ": approximation_fits";
    design::EnvelopeFits fits;
    fits.method = GetString(af, "method", aw);
    fits.f = FitFromJson(GetObject(af, "f", aw), aw + ".f", "f", n);
    fits.g = FitFromJson(GetObject(af, "g", aw), aw + ".g", "g", n);
    c.fits = fits;
  }
  c.lmi_solves = GetInt(j, "lmi_solves", name);
  // (alpha, objective) per solve, as written (null: not finite); the record of the search.
  if (j.contains("alpha_history")) {  // absent in certificates older than the record
    for (const json& h : GetArray(j, "alpha_history", name)) {
      if (!h.is_array() || h.size() != 2)
        throw InputError(name + ": key 'alpha_history': expected a list of [alpha, objective] pairs");
      const json pair = {{"alpha", h[0]}, {"objective", h[1]}};
      c.alpha_history.emplace_back(GetNumberOrInf(pair, "alpha", name + ": alpha_history"),
                                   GetNumberOrInf(pair, "objective", name + ": alpha_history"));
    }
  }
  return c;
}

}  // namespace fzlmi::design
