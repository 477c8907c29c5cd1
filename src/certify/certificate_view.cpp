#include "fzlmi/certify/certificate_view.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {
namespace {

using json = nlohmann::json;

struct Reader {
  std::string name;
  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw InputError(name + ": key '" + key + "': " + what);
  }
  const json& At(const json& j, const std::string& key, const std::string& path) const {
    if (!j.is_object() || !j.contains(key)) Fail(path, "missing");
    return j.at(key);
  }
  std::string Str(const json& j, const std::string& key, const std::string& path) const {
    const json& v = At(j, key, path);
    if (!v.is_string()) Fail(path, "expected a string");
    return v.get<std::string>();
  }
  // null stands for a non-finite number (the writer's convention).
  double Num(const json& j, const std::string& key, const std::string& path, bool null_ok = false) const {
    const json& v = At(j, key, path);
    if (v.is_null() && null_ok) return std::nan("");
    if (!v.is_number()) Fail(path, "expected a number");
    const double d = v.get<double>();
    if (!std::isfinite(d)) Fail(path, "not finite");
    return d;
  }
  Eigen::VectorXd Vec(const json& j, const std::string& key, const std::string& path) const {
    const json& v = At(j, key, path);
    if (!v.is_array() || v.empty()) Fail(path, "expected a non-empty list of numbers");
    Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
    for (size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) Fail(path, "expected numbers");
      const double d = v[i].get<double>();
      if (!std::isfinite(d)) Fail(path, "not finite");
      out(static_cast<Eigen::Index>(i)) = d;
    }
    return out;
  }
  Eigen::MatrixXd Mat(const json& j, const std::string& key, const std::string& path, bool empty_ok) const {
    const json& v = At(j, key, path);
    if (!v.is_array()) Fail(path, "expected a list of rows");
    if (v.empty()) {
      if (!empty_ok) Fail(path, "empty matrix");
      return Eigen::MatrixXd();
    }
    const size_t rows = v.size();
    if (!v[0].is_array() || v[0].empty()) Fail(path, "expected a list of rows");
    const size_t cols = v[0].size();
    Eigen::MatrixXd m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
    for (size_t i = 0; i < rows; ++i) {
      if (!v[i].is_array() || v[i].size() != cols) Fail(path, "rows of different lengths");
      for (size_t k = 0; k < cols; ++k) {
        if (!v[i][k].is_number()) Fail(path, "expected numbers");
        const double d = v[i][k].get<double>();
        if (!std::isfinite(d)) Fail(path, "not finite");
        m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = d;
      }
    }
    return m;
  }
};

}  // namespace

CertificateView ReadCertificateJson(const std::string& text, const std::string& name) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(name + ": not valid JSON (" + std::string(e.what()) + ")");
  }
  if (!j.is_object()) throw InputError(name + ": expected a JSON object (a certificate.json)");
  const Reader r{name};
  CertificateView c;
  const std::string status = r.Str(j, "status", "status");
  c.status = design::ParseCertificateStatus(status, r.name + ": key 'status'");
  const json& reasons = r.At(j, "reasons", "reasons");
  if (!reasons.is_array()) r.Fail("reasons", "expected a list");
  for (const auto& s : reasons) {
    if (!s.is_string()) r.Fail("reasons", "expected strings");
    c.reasons.push_back(s.get<std::string>());
  }
  const std::string condition = r.Str(j, "condition", "condition");
  c.condition = design::ParseCondition(condition, r.name + ": key 'condition'");
  c.condition_form = j.contains("condition_form") && j["condition_form"].is_string() ? j["condition_form"].get<std::string>() : "";
  for (auto [key, out] : {std::pair<const char*, std::string*>{"route", &c.route}, {"mode", &c.mode}, {"set", &c.set}})
    *out = j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
  c.scale = r.Num(j, "scale", "scale");
  if (c.scale < 0) r.Fail("scale", "must be >= 0");
  c.margin = r.Num(j, "margin", "margin", true);
  const bool obs = c.observer();
  const bool holds = design::ConditionHoldsOnItsSet(c.status);
  c.P = r.Mat(j, "P", "P", !holds);
  c.P0 = r.Mat(j, "P0", "P0", !obs || !holds);
  c.K = r.Mat(j, "K", "K", false);
  c.L = r.Mat(j, "L", "L", false);
  const json& b = r.At(j, "bounds", "bounds");
  const json& av = r.At(b, "available", "bounds.available");
  if (!av.is_boolean()) r.Fail("bounds.available", "expected true or false");
  c.bounds.available = av.get<bool>();
  c.bounds.note = b.contains("note") && b["note"].is_string() ? b["note"].get<std::string>() : "";
  if (c.bounds.available) {
    c.bounds.e = r.Num(b, "e", "bounds.e");
    c.bounds.u = r.Num(b, "u", "bounds.u");
    c.bounds.z = obs ? r.Num(b, "z", "bounds.z") : c.bounds.e;
    const json& p = r.At(b, "printed", "bounds.printed");
    c.bounds.printed_e = r.Num(p, "e", "bounds.printed.e");
    c.bounds.printed_u = r.Num(p, "u", "bounds.printed.u");
    c.bounds.lambda = r.Num(b, "lambda", "bounds.lambda");
    c.bounds.forcing = r.Num(b, "forcing", "bounds.forcing");
    c.bounds.v_theta_max = r.Num(b, "v_theta_max", "bounds.v_theta_max");
    c.bounds.region_radius = r.Num(b, "region_radius", "bounds.region_radius", true);
  }
  const json& in = r.At(j, "bound_inputs", "bound_inputs");
  auto& bi = c.bound_inputs;
  bi.g_m = r.Num(in, "g_m", "bound_inputs.g_m");
  bi.g_M = r.Num(in, "g_M", "bound_inputs.g_M");
  bi.f_M = r.Num(in, "f_M", "bound_inputs.f_M");
  bi.q0 = r.Num(in, "q0", "bound_inputs.q0");
  bi.omega0 = r.Num(in, "omega0", "bound_inputs.omega0");
  bi.gamma1 = r.Num(in, "gamma1", "bound_inputs.gamma1");
  bi.gamma2 = r.Num(in, "gamma2", "bound_inputs.gamma2");
  bi.theta_g_elements = static_cast<int>(r.Num(in, "theta_g_elements", "bound_inputs.theta_g_elements"));
  // Per-joint boxes (paper-notes 8): both or neither; a certificate without them has the
  // scalar pair for every joint.
  if (in.is_object() && (in.contains("g_m_joint") || in.contains("g_M_joint"))) {
    bi.g_m_joint = r.Vec(in, "g_m_joint", "bound_inputs.g_m_joint");
    bi.g_M_joint = r.Vec(in, "g_M_joint", "bound_inputs.g_M_joint");
    if (bi.g_m_joint.size() != bi.g_M_joint.size())
      r.Fail("bound_inputs.g_M_joint", "needs as many entries as bound_inputs.g_m_joint");
    for (Eigen::Index i = 0; i < bi.g_m_joint.size(); ++i)
      if (!(0.0 < bi.g_m_joint(i) && bi.g_m_joint(i) <= bi.g_M_joint(i)))
        r.Fail("bound_inputs.g_M_joint", "joint " + std::to_string(i + 1) + ": needs 0 < g_m,i <= g_M,i");
    if (bi.g_m_joint.minCoeff() != bi.g_m || bi.g_M_joint.maxCoeff() != bi.g_M)
      r.Fail("bound_inputs.g_m_joint", "g_m and g_M must be the smallest and largest per-joint bounds");
  }
  const std::string reading = r.Str(in, "theta_g_bound", "bound_inputs.theta_g_bound");
  if (reading != "elementwise" && reading != "frobenius") r.Fail("bound_inputs.theta_g_bound", "must be elementwise or frobenius");
  bi.elementwise = reading == "elementwise";
  if (j.contains("assumptions") && j["assumptions"].is_array())
    for (const auto& s : j["assumptions"])
      if (s.is_string()) c.assumptions.push_back(s.get<std::string>());
  return c;
}

}  // namespace fzlmi::certify
