#include "fzlmi/design/certification.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/linalg/lyapunov.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/lmi/verification.hpp"
#include "fzlmi/core/word_list.hpp"
#include "core/json_eigen.hpp"
#include "core/number_text.hpp"

namespace fzlmi::design {

const char* ToString(Route r) { return r == Route::kSynthesis ? "synthesis" : "lyapunov"; }

Route ParseRoute(const std::string& text, const std::string& what) {
  if (text == "synthesis") return Route::kSynthesis;
  if (text == "lyapunov") return Route::kLyapunov;
  throw InputError(what + ": " + fzlmi::internal::ExpectedWords({"synthesis", "lyapunov"}, text));
}

bool CertifyOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(scale) || scale < 0.0) return fail("scale must be finite and >= 0");
  if (!std::isfinite(margin_tolerance) || margin_tolerance < 0.0) return fail("margin tolerance must be >= 0");
  return scale_margin.IsValid(why);
}

namespace {

double MinEig(const Eigen::MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
}
double MaxEig(const Eigen::MatrixXd& S) {
  const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
  return ev(ev.size() - 1);
}

std::string Num(double v) { return fzlmi::internal::NumberText(v); }

PointReport Report(const LambdaSet& set, int k, double eig) {
  PointReport p;
  p.index = k;
  p.set = set.description;
  p.names = set.coordinate_names;
  p.min_eigenvalue = eig;
  if (k >= 0) {
    const auto& c = set.points[k].coords;
    p.coords.assign(c.data(), c.data() + c.size());
    p.names.resize(p.coords.size());
  }
  return p;
}

std::pair<int, double> ArgMin(const std::vector<double>& v) {
  if (v.empty()) return {-1, std::numeric_limits<double>::infinity()};
  const auto it = std::min_element(v.begin(), v.end());
  return {static_cast<int>(it - v.begin()), *it};
}

// Re-assembles sum_i x_i F_i - F_0 for one block from the problem data.
Eigen::MatrixXd Assemble(const lmi::SdpBlock& b, const Eigen::VectorXd& x) {
  Eigen::MatrixXd F = Eigen::MatrixXd::Zero(b.size, b.size);
  for (const auto& c : b.coefficients) {
    const double w = c.var == 0 ? -1.0 : x(c.var - 1);
    if (c.IsDense()) {
      F += w * c.dense;
    } else {
      for (const auto& e : c.entries) {
        F(e.row, e.col) += w * e.value;
        if (e.row != e.col) F(e.col, e.row) += w * e.value;
      }
    }
  }
  return F;
}

}  // namespace

void DecideCertificateStatus(const CertifyOptions& o, Certificate* c) {
  Certificate& cert = *c;
  if (o.route == Route::kSynthesis && !(cert.margin > o.margin_tolerance))
    cert.reasons.push_back("the LMI margin t* = " + Num(cert.margin) + " is not above " + Num(o.margin_tolerance) +
                           ": no strictly feasible (P, P0) on the set at scale " + Num(o.scale));
  if (!cert.verification.passed)
    cert.reasons.push_back("verification failed: smallest eigenvalue " + Num(cert.verification.min_eigenvalue));
  for (const auto& r : cert.rechecks)
    if (!r.passed) cert.reasons.push_back("re-check on " + r.set + " failed: smallest eigenvalue " + Num(r.min_eigenvalue));
  // s* is the factor the certificate proves; it must reach the asked one on either route
  // (on the synthesis route t* > 0 at the asked factor implies it, up to s*'s tolerance).
  if (cert.reasons.empty() && !(cert.scale_margin >= o.scale * (1.0 - 1e-9)))
    cert.reasons.push_back("the scale margin s* = " + Num(cert.scale_margin) + " is below the asked factor " +
                           Num(o.scale));
  cert.status = !cert.reasons.empty() ? CertificateStatus::kNotCertified
                : o.scale != 1.0      ? CertificateStatus::kScaledDiagnostic
                                      : CertificateStatus::kConditionHolds;
}

Certificate Certify(const LambdaSet& set, const Gains& gains, const BoundInputs& bounds, const CertifyOptions& o,
                    const MarginSolver& solver, const std::vector<LambdaSet>& rechecks,
                    const std::vector<std::string>& extra_reasons) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("certify: " + why);
  if (!bounds.IsValid(&why)) throw InputError("certify: " + why);
  const LoopMatrices lm = LoopMatrices::From(gains);
  const int n = lm.n;
  if (set.n != n) throw InputError("certify: the set has " + std::to_string(set.n) + " joints, the gains " + std::to_string(n));
  if (set.points.empty()) throw InputError("certify: the uncertainty set is empty");
  const Condition c = o.condition;
  const bool obs = UsesObserver(c);
  Certificate cert;
  cert.condition = c;
  cert.condition_form = c == Condition::kSf    ? "(53)-(54) by Schur complement (paper-notes 5)"
                        : c == Condition::kOb57 ? "(55)-(57) exactly as printed, symmetrised (not a valid dV/dt form)"
                                                : "re-derived observer condition (D8) of docs/derivation.md";
  cert.route = o.route;
  cert.mode = set.mode;
  cert.set = set.description;
  cert.points = static_cast<int>(set.points.size());
  cert.scale = o.scale;
  cert.K = gains.pd;
  cert.L = gains.observer;
  cert.bound_inputs = bounds;

  MarginProblemOptions mo;
  mo.scale = o.scale;
  const lmi::SdpProblem problem = BuildMarginProblem(c, set, gains, mo);
  SpecVariables v;
  if (o.route == Route::kSynthesis) {
    int rounds = 0;
    const MarginSolution sol = SolveMarginOverSet(c, set, gains, mo, solver, o.scale_margin.active_set, &rounds);
    cert.sdp_solves += rounds;
    if (sol.status != MarginSolution::Status::kSolved || !std::isfinite(sol.t))
      throw NumericalError("certify: the SDP solver failed: " + sol.message);
    cert.solver = sol.solver;
    v = UnpackSpecVariables(c, n, sol.x);
    cert.margin = v.t;
  } else {
    if (o.Q.rows() != 2 * n || o.Q.cols() != 2 * n || (obs && (o.Q0.rows() != 2 * n || o.Q0.cols() != 2 * n)))
      throw InputError("certify: the lyapunov route needs Q (and Q0) of size 2n x 2n");
    v.P = linalg::SolveStableLyapunov(lm.Ac, o.Q, "Ac = A - B K").X;
    if (obs) v.P0 = linalg::SolveStableLyapunov(lm.A0, o.Q0, "A0 = A + B K - L C").X;
    cert.solver = "Lyapunov equations (13)/(44), Bartels-Stewart";
  }
  cert.P = v.P;
  cert.P0 = obs ? v.P0 : Eigen::MatrixXd();
  const Eigen::MatrixXd& P0u = obs ? v.P0 : v.P;

  // The condition at every point.
  cert.point_eigenvalues = PointMinEigenvalues(c, set, lm, v.P, P0u, o.scale);
  for (const auto& pt : set.points) cert.point_coupling.push_back(n >= 2 ? pt.H(0, 1) : 0.0);
  const auto [kw, ew] = ArgMin(cert.point_eigenvalues);
  cert.min_eigenvalue = ew;
  cert.worst_point = Report(set, kw, ew);
  if (o.route == Route::kLyapunov)
    cert.margin = std::min(ew, std::min(MinEig(v.P), obs ? MinEig(v.P0) : MinEig(v.P))) /
                  std::max(MaxEig(v.P), obs ? MaxEig(v.P0) : 0.0);

  // Verification: P, P0 and every condition block re-assembled from the problem data at
  // (P, P0) with t = 0 (the normalisation blocks I - P, I - P0 are not part of the claim).
  {
    SpecVariables v0 = v;
    v0.t = 0.0;
    if (!obs) v0.P0 = Eigen::MatrixXd();
    const Eigen::VectorXd x = PackSpecVariables(c, v0);
    // Rigorous: every block re-assembled with a bound on the rounding of the assembly and
    // its smallest eigenvalue bounded from below by Rump's shifted Cholesky.
    const lmi::PrimalVerification pv = lmi::VerifyPrimal(problem, x);
    double lo = std::numeric_limits<double>::infinity();
    double est = std::numeric_limits<double>::infinity();
    int blocks = 0;
    bool all_bounded = true;
    for (size_t b = 0; b < problem.blocks.size(); ++b) {
      if (IsUpperNormalisationBlock(problem.blocks[b])) continue;
      const lmi::BlockVerification& bv = pv.blocks[b];
      if (!bv.has_bound) all_bounded = false;
      lo = std::min(lo, bv.has_bound ? bv.bound : -std::numeric_limits<double>::infinity());
      est = std::min(est, MinEig(Assemble(problem.blocks[b], x)));
      ++blocks;
    }
    cert.verification.method =
        "rigorous: fzlmi::lmi::VerifyPrimal on P, P0 and every condition block re-assembled from the SDP data at "
        "the certificate (t = 0), lambda_min bounded below by Rump's shifted Cholesky with the rounding of the "
        "assembly bounded; the normalisation blocks I - P, I - P0 are not part of the claim";
    cert.verification.min_eigenvalue = lo;
    cert.verification.estimate = est;
    cert.verification.blocks = blocks;
    cert.verification.passed = all_bounded && lo > 0.0;
  }

  // Scale margin.
  if (o.route == Route::kSynthesis) {
    const ScaleMarginResult s = ComputeScaleMargin(c, set, gains, solver, o.scale_margin);
    cert.scale_margin = s.s_star;
    cert.scale_margin_upper = s.s_upper;
    cert.scale_method = ToString(s.method);
    cert.solves = 1 + s.solves;
    cert.sdp_solves += s.sdp_solves;
    cert.scale_history = s.history;
  } else {
    const FixedScaleMargin f = ComputeFixedScaleMargin(c, set, lm, v.P, P0u, o.scale_margin.s_max);
    cert.scale_margin = f.s;
    cert.scale_margin_upper = f.s;
    cert.scale_method = "generalized eigenvalue at the fixed (P, P0) (exact)";
  }

  // Re-checks on further sets.
  for (const LambdaSet& r : rechecks) {
    RecheckReport rr;
    rr.set = r.description;
    rr.points = static_cast<int>(r.points.size());
    const auto e = PointMinEigenvalues(c, r, lm, v.P, P0u, o.scale);
    const auto [k, m] = ArgMin(e);
    rr.min_eigenvalue = m;
    rr.worst = Report(r, k, m);
    rr.passed = m > 0.0;
    cert.rechecks.push_back(rr);
    if (m < cert.worst_point.min_eigenvalue) cert.worst_point = rr.worst;
  }

  // The bound inputs (mu, Lambda0, Delta0) over every point the certificate looked at: the
  // primary set and each re-check set, not the primary points alone.
  LambdaSet all = set;
  for (const LambdaSet& r : rechecks) all.points.insert(all.points.end(), r.points.begin(), r.points.end());
  cert.bounds = ComputeUltimateBounds(c, all, lm, v.P, P0u, o.scale, bounds);
  cert.assumptions = BoundAssumptions(c, bounds);
  cert.assumptions.insert(cert.assumptions.begin(),
                          set.mode == UncertaintyMode::kVertex
                              ? "the condition is multi-affine in the box entries, so the vertices cover the box"
                              : "grid mode: the condition is imposed at the grid points and re-checked on finer sets, "
                                "not proved between them");

  // Verdict.
  for (const auto& r : extra_reasons) cert.reasons.push_back(r);
  DecideCertificateStatus(o, &cert);
  cert.assumptions.push_back(
      "a scaled-set condition: the set, eps0, omega0 and q0 are the config's, not enclosed over an operating envelope, "
      "and nothing shows that the loop stays where they hold; it is a diagnostic of the paper's LMI, not a certificate "
      "of the real loop (conditions ob_envelope, sf_envelope: docs/derivation.md, \"The envelope certificate\")");
  return cert;
}

// ---------------------------------------------------------------- JSON
namespace {

using nlohmann::json;

// One JSON form of numbers and matrices for every document (core/json_eigen.hpp); the
// reads name the key, and a bound written as null (not proved) reads back as +inf.
constexpr const char* kDocument = "certificate";
json JNum(double v) { return fzlmi::internal::Number(v); }
json Mat(const Eigen::MatrixXd& M) { return fzlmi::internal::Matrix(M); }
json Vec(const Eigen::VectorXd& v) { return fzlmi::internal::Vector(v); }
double GetNum(const json& j, const char* key) { return fzlmi::internal::GetNumberOrInf(j, key, kDocument); }
std::string GetStr(const json& j, const char* key) { return fzlmi::internal::GetString(j, key, kDocument); }
Eigen::MatrixXd GetMat(const json& j, const char* key) { return fzlmi::internal::GetMatrix(j, key, kDocument); }
Eigen::VectorXd GetVec(const json& j, const char* key) { return fzlmi::internal::GetVector(j, key, kDocument); }

json PointJson(const PointReport& p) {
  json j;
  j["index"] = p.index;
  j["set"] = p.set;
  json c = json::object();
  for (size_t i = 0; i < p.coords.size(); ++i) {
    std::string name = "c";
    name += std::to_string(i);
    c[i < p.names.size() ? p.names[i] : name] = p.coords[i];
  }
  j["coordinates"] = c;
  j["coordinate_order"] = p.names;
  j["min_eigenvalue"] = JNum(p.min_eigenvalue);
  return j;
}

PointReport PointFromJson(const json& j) {
  PointReport p;
  p.index = j.at("index").get<int>();
  p.set = GetStr(j, "set");
  p.names = j.at("coordinate_order").get<std::vector<std::string>>();
  for (const auto& name : p.names) p.coords.push_back(j.at("coordinates").at(name).get<double>());
  p.min_eigenvalue = GetNum(j, "min_eigenvalue");
  return p;
}

json ApproximationJson(const ApproximationErrorReport& a) {
  json j = {{"source", ToString(a.source)}, {"eps0", Vec(a.eps0)}};
  if (a.source != ApproximationSource::kFitted) return j;
  j["method"] = a.method;
  j["theta_g_bound"] = a.theta_g_bound;
  j["region"] = {{"q_min", Vec(a.q_min)}, {"q_max", Vec(a.q_max)}};
  j["fit_points"] = a.fit_points;
  j["recheck_points"] = a.recheck_points;
  j["eps_fit"] = Vec(a.eps_fit);
  j["eps_recheck"] = Vec(a.eps_recheck);
  j["eps_unconstrained"] = Vec(a.eps_unconstrained);
  json th = json::array(), wq = json::array();
  for (const auto& t : a.theta) th.push_back(Vec(t));
  for (const auto& q : a.worst_q) wq.push_back(Vec(q));
  j["theta"] = th;
  j["worst_q"] = wq;
  j["solver_status"] = a.solver_status;
  j["iterations"] = a.iterations;
  return j;
}

ApproximationErrorReport ApproximationFromJson(const json& j) {
  ApproximationErrorReport a;
  a.source = ParseApproximationSource(GetStr(j, "source"), "certificate: key 'approximation_error.source'");
  a.eps0 = GetVec(j, "eps0");
  if (a.source != ApproximationSource::kFitted) return a;
  a.method = GetStr(j, "method");
  a.theta_g_bound = GetStr(j, "theta_g_bound");
  a.q_min = GetVec(j.at("region"), "q_min");
  a.q_max = GetVec(j.at("region"), "q_max");
  a.fit_points = j.at("fit_points").get<int>();
  a.recheck_points = j.at("recheck_points").get<int>();
  a.eps_fit = GetVec(j, "eps_fit");
  a.eps_recheck = GetVec(j, "eps_recheck");
  a.eps_unconstrained = GetVec(j, "eps_unconstrained");
  for (const auto& t : j.at("theta")) a.theta.push_back(GetVec(json{{"v", t}}, "v"));
  for (const auto& q : j.at("worst_q")) a.worst_q.push_back(GetVec(json{{"v", q}}, "v"));
  a.solver_status = GetStr(j, "solver_status");
  a.iterations = j.at("iterations").get<int>();
  return a;
}

}  // namespace

std::string CertificateToJson(const Certificate& c) {
  json j;
  j["status"] = ToString(c.status);
  j["reasons"] = c.reasons;
  j["condition"] = ConditionName(c.condition);
  j["condition_form"] = c.condition_form;
  j["route"] = ToString(c.route);
  j["mode"] = ToString(c.mode);
  j["set"] = c.set;
  j["points"] = c.points;
  j["scale"] = c.scale;
  j["margin"] = JNum(c.margin);
  j["min_eigenvalue"] = JNum(c.min_eigenvalue);
  j["scale_margin"] = JNum(c.scale_margin);
  j["scale_margin_upper"] = JNum(c.scale_margin_upper);
  j["scale_method"] = c.scale_method;
  j["solves"] = c.solves;
  j["sdp_solves"] = c.sdp_solves;
  j["solver"] = c.solver;
  j["P"] = Mat(c.P);
  j["P0"] = Mat(c.P0);
  j["K"] = Mat(c.K);
  j["L"] = Mat(c.L);
  j["worst_point"] = PointJson(c.worst_point);
  j["verification"] = {{"method", c.verification.method},
                       {"min_eigenvalue", JNum(c.verification.min_eigenvalue)},
                       {"min_eigenvalue_estimate", JNum(c.verification.estimate)},
                       {"blocks", c.verification.blocks},
                       {"passed", c.verification.passed}};
  json rc = json::array();
  for (const auto& r : c.rechecks)
    rc.push_back({{"set", r.set}, {"points", r.points}, {"min_eigenvalue", JNum(r.min_eigenvalue)},
                  {"passed", r.passed}, {"worst_point", PointJson(r.worst)}});
  j["rechecks"] = rc;
  const UltimateBounds& b = c.bounds;
  const bool obs = UsesObserver(c.condition);
  json bj = {{"available", b.available},
             {"note", b.note},
             {"e", b.available ? JNum(b.error) : json(nullptr)},
             {"u", b.available ? JNum(b.torque) : json(nullptr)},
             {"z", obs && b.available ? JNum(b.state) : json(nullptr)},
             {"region_radius", JNum(b.region_radius)},
             {"printed", {{"e", JNum(b.printed_error)}, {"u", JNum(b.printed_torque)},
                          {"forms", obs ? "(51), (52)" : "(30), (32)"}}},
             {"lambda", JNum(b.lambda)},
             {"lambda_norm", JNum(b.lambda0)},
             {"delta_norm", JNum(b.delta0)},
             {"forcing", JNum(b.forcing)},
             {"v_theta_max", JNum(b.v_theta_max)}};
  // The decrease inequality dV/dt <= -a |z|^2 + b |z| + c that the bounds rest on.
  if (b.available)
    bj["decrease"] = obs ? json{{"a", b.lambda / 2}, {"b", b.forcing}, {"c", 0.0}}
                         : json{{"a", b.lambda / 2}, {"b", 0.0}, {"c", b.forcing * b.forcing / 2}};
  j["bounds"] = bj;
  const BoundInputs& in = c.bound_inputs;
  j["bound_inputs"] = {{"g_m", in.g_m}, {"g_M", in.g_M}, {"f_M", in.f_M}, {"q0", in.q0}, {"omega0", in.omega0},
                       {"gamma1", in.gamma1}, {"gamma2", in.gamma2}, {"theta_g_elements", in.theta_g_elements},
                       {"theta_g_bound", in.elementwise ? "elementwise" : "frobenius"}};
  // Per-joint boxes of theta_g,i (paper-notes 8), when the bounds came per joint.
  if (in.g_m_joint.size() != 0) {
    j["bound_inputs"]["g_m_joint"] = Vec(in.g_m_joint);
    j["bound_inputs"]["g_M_joint"] = Vec(in.g_M_joint);
  }
  if (!in.theta_g_joint_elements.empty()) j["bound_inputs"]["theta_g_joint_elements"] = in.theta_g_joint_elements;
  j["assumptions"] = c.assumptions;
  j["approximation_error"] = ApproximationJson(c.approximation_error);
  json h = json::array();
  for (const auto& [s, t] : c.scale_history) h.push_back({JNum(s), JNum(t)});
  j["scale_history"] = h;
  return j.dump(2) + "\n";
}

Certificate CertificateFromJson(const std::string& text) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(std::string("certificate: not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError("certificate: expected a JSON object");
  try {
    Certificate c;
    c.status = ParseCertificateStatus(GetStr(j, "status"), "certificate: key 'status'");
    c.reasons = j.at("reasons").get<std::vector<std::string>>();
    c.condition = ParseCondition(GetStr(j, "condition"), "certificate: key 'condition'");
    c.condition_form = GetStr(j, "condition_form");
    c.route = ParseRoute(GetStr(j, "route"), "certificate: key 'route'");
    c.mode = ParseUncertaintyMode(GetStr(j, "mode"), "certificate: key 'mode'");
    c.set = GetStr(j, "set");
    c.points = j.at("points").get<int>();
    c.scale = GetNum(j, "scale");
    c.margin = GetNum(j, "margin");
    c.min_eigenvalue = GetNum(j, "min_eigenvalue");
    c.scale_margin = GetNum(j, "scale_margin");
    c.scale_margin_upper = GetNum(j, "scale_margin_upper");
    c.scale_method = GetStr(j, "scale_method");
    c.solves = j.at("solves").get<int>();
    c.sdp_solves = j.at("sdp_solves").get<int>();
    c.solver = GetStr(j, "solver");
    c.P = GetMat(j, "P");
    c.P0 = GetMat(j, "P0");
    c.K = GetMat(j, "K");
    c.L = GetMat(j, "L");
    c.worst_point = PointFromJson(j.at("worst_point"));
    const json& v = j.at("verification");
    c.verification.method = GetStr(v, "method");
    c.verification.min_eigenvalue = GetNum(v, "min_eigenvalue");
    c.verification.estimate = GetNum(v, "min_eigenvalue_estimate");
    c.verification.blocks = v.at("blocks").get<int>();
    c.verification.passed = v.at("passed").get<bool>();
    for (const auto& r : j.at("rechecks")) {
      RecheckReport rr;
      rr.set = GetStr(r, "set");
      rr.points = r.at("points").get<int>();
      rr.min_eigenvalue = GetNum(r, "min_eigenvalue");
      rr.passed = r.at("passed").get<bool>();
      rr.worst = PointFromJson(r.at("worst_point"));
      c.rechecks.push_back(rr);
    }
    const json& b = j.at("bounds");
    c.bounds.available = b.at("available").get<bool>();
    c.bounds.note = GetStr(b, "note");
    c.bounds.error = GetNum(b, "e");
    c.bounds.torque = GetNum(b, "u");
    c.bounds.state = !UsesObserver(c.condition) ? c.bounds.error : GetNum(b, "z");
    c.bounds.region_radius = GetNum(b, "region_radius");
    c.bounds.printed_error = GetNum(b.at("printed"), "e");
    c.bounds.printed_torque = GetNum(b.at("printed"), "u");
    c.bounds.lambda = GetNum(b, "lambda");
    c.bounds.lambda0 = GetNum(b, "lambda_norm");
    c.bounds.delta0 = GetNum(b, "delta_norm");
    c.bounds.forcing = GetNum(b, "forcing");
    c.bounds.v_theta_max = GetNum(b, "v_theta_max");
    const json& in = j.at("bound_inputs");
    c.bound_inputs.g_m = GetNum(in, "g_m");
    c.bound_inputs.g_M = GetNum(in, "g_M");
    c.bound_inputs.f_M = GetNum(in, "f_M");
    c.bound_inputs.q0 = GetNum(in, "q0");
    c.bound_inputs.omega0 = GetNum(in, "omega0");
    c.bound_inputs.gamma1 = GetNum(in, "gamma1");
    c.bound_inputs.gamma2 = GetNum(in, "gamma2");
    c.bound_inputs.theta_g_elements = in.at("theta_g_elements").get<int>();
    c.bound_inputs.elementwise = GetStr(in, "theta_g_bound") == "elementwise";
    // Certificates written before per-joint bounds existed have the scalar pair only.
    if (in.contains("g_m_joint") || in.contains("g_M_joint")) {
      c.bound_inputs.g_m_joint = GetVec(in, "g_m_joint");
      c.bound_inputs.g_M_joint = GetVec(in, "g_M_joint");
    }
    if (in.contains("theta_g_joint_elements"))
      c.bound_inputs.theta_g_joint_elements = in.at("theta_g_joint_elements").get<std::vector<int>>();
    c.assumptions = j.at("assumptions").get<std::vector<std::string>>();
    // Certificates written before the record existed have no such key.
    if (j.contains("approximation_error")) c.approximation_error = ApproximationFromJson(j.at("approximation_error"));
    else c.approximation_error.source = ApproximationSource::kNotRecorded;
    for (const auto& h : j.at("scale_history")) {
      if (!h.is_array() || h.size() != 2) throw InputError("certificate: key 'scale_history' holds a non-pair");
      c.scale_history.emplace_back(h[0].is_null() ? INFINITY : h[0].get<double>(),
                                   h[1].is_null() ? INFINITY : h[1].get<double>());
    }
    return c;
  } catch (const json::exception& e) {
    throw InputError(std::string("certificate: ") + e.what());
  }
}

}  // namespace fzlmi::design
