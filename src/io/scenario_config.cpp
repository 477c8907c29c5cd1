#include "fzlmi/io/scenario_config.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/controller_config.hpp"
#include "fzlmi/io/fuzzy_config.hpp"
#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::io {
namespace {

Eigen::VectorXd ReadVectorOr(const ConfigNode& node, const std::string& key, const Eigen::VectorXd& fallback,
                             int size) {
  if (auto c = node.Find(key)) return c->AsVector(size);
  if (fallback.size() != size) node.Fail("missing required key '" + key + "' (no default for " + std::to_string(size) + " entries)");
  return fallback;
}

}  // namespace

sim::SimulationConfig ReadSimulationConfig(const std::optional<ConfigNode>& section, int n) {
  sim::SimulationConfig c;
  c.reference = sim::Reference::Paper(n, sim::Reference::Kind::kRegulation);
  Eigen::VectorXd x0_default, xh0_default;
  if (n == 2) {
    x0_default = Eigen::Vector4d(0.5, 2.0, -0.5, 1.0);
    xh0_default = Eigen::Vector4d(0.5, 0.0, -0.5, 0.0);
  }
  c.initial.x = x0_default;
  c.initial.x_hat = xh0_default;
  if (!section) {
    if (n != 2) throw InputError("missing required section 'simulation' (initial states have no default for n != 2)");
    return c;
  }
  const ConfigNode& s = *section;
  if (!s.IsMap()) s.Fail("expected a map");
  c.reference.kind = s.Choice("reference", {"regulation", "tracking"}, "regulation") == "tracking"
                         ? sim::Reference::Kind::kTracking
                         : sim::Reference::Kind::kRegulation;
  c.reference.set_point = ReadVectorOr(s, "set_point", c.reference.set_point, n);
  if (auto tr = s.Find("tracking")) {
    if (!tr->IsMap()) tr->Fail("expected a map with amplitude, frequency, offset, phase");
    c.reference.amplitude = ReadVectorOr(*tr, "amplitude", c.reference.amplitude, n);
    c.reference.frequency = ReadVectorOr(*tr, "frequency", c.reference.frequency, n);
    c.reference.offset = ReadVectorOr(*tr, "offset", c.reference.offset, n);
    if (auto ph = tr->Find("phase")) c.reference.phase = ph->AsVector(n);
  }
  const std::string unc = s.Choice("uncertainty", {"none", "tau_d", "tau_c", "both"}, "none");
  robot::ParseUncertainty(unc, &c.uncertainty);
  c.mode = s.Choice("mode", {"observer", "state"}, "observer") == "state" ? sim::ControlMode::kState
                                                                         : sim::ControlMode::kObserver;
  auto& o = c.options;
  o.t_end = s.Positive("t_end", o.t_end);
  o.dt = s.Positive("dt", o.dt);
  o.integrator = s.Choice("integrator", {"rk4", "dopri5"}, "rk4") == "dopri5" ? sim::IntegratorKind::kDopri5
                                                                              : sim::IntegratorKind::kRk4;
  o.rtol = s.Positive("rtol", o.rtol);
  o.atol = s.Positive("atol", o.atol);
  o.dt_min = s.Positive("dt_min", o.dt_min);
  o.dt_max = s.Positive("dt_max", o.dt_max);
  o.output_dt = s.Positive("output_dt", o.output_dt, /*strict=*/false);
  o.divergence_limit = s.Positive("divergence_limit", o.divergence_limit);
  o.max_steps = s.Integer("max_steps", o.max_steps);
  std::string why, field;
  if (!o.IsValid(&why, &field) || !o.FitsStepBudget(&why, &field)) {
    // At the key at fault when the config writes it, else at the section naming the key
    // whose default is at fault.
    std::vector<std::string> keys = {field};
    // A step count too large for the budget: t_end, else the step that divides it.
    if (field == "t_end") keys.insert(keys.end(), {"dt", "dt_max", "output_dt", "max_steps"});
    for (const std::string& k : keys)
      if (auto at = s.Find(k)) at->Fail(why);
    throw InputError(s.Where() + ": key '" + s.path() + "." + field + "' (its default): " + why);
  }
  if (auto init = s.Find("initial")) {
    if (!init->IsMap()) init->Fail("expected a map with x, x_hat, theta_f, theta_g");
    c.initial.x = ReadVectorOr(*init, "x", x0_default, 2 * n);
    c.initial.x_hat = ReadVectorOr(*init, "x_hat", xh0_default, 2 * n);
    c.initial.theta_f = init->Number("theta_f", c.initial.theta_f);
    if (auto tg = init->Find("theta_g")) {
      if (tg->IsList()) {
        const std::vector<ConfigNode> el = tg->Elements();
        if (static_cast<int>(el.size()) != n)
          tg->Fail("expected a number (every joint) or a list of " + std::to_string(n) +
                   " numbers (one per joint), got a list of " + std::to_string(el.size()));
        c.initial.theta_g_joint.resize(n);
        for (int i = 0; i < n; ++i) c.initial.theta_g_joint(i) = el[static_cast<std::size_t>(i)].AsNumber();
      } else if (tg->IsScalar()) {
        c.initial.theta_g = tg->AsNumber();
      } else {
        tg->Fail("expected a number (every joint) or a list of " + std::to_string(n) + " numbers (one per joint)");
      }
    }
  } else if (n != 2) {
    s.Fail("missing required key 'initial' (no default initial state for n != 2)");
  }
  return c;
}

namespace {

/// theta(0) must lie in the set the projection keeps (paper-notes 3b): reported at the key.
void CheckInitialParameters(const sim::Scenario& sc, const ConfigNode& root) {
  const fuzzy::FuzzyRuleBases rb(sc.fuzzy);
  const auto& c = sc.controller;
  const auto& init = sc.simulation.initial;
  const double gr = rb.total_g_rules(), fr = rb.total_f_rules();
  std::optional<ConfigNode> sim = root.Find("simulation");
  std::optional<ConfigNode> in = sim ? sim->Find("initial") : std::nullopt;
  auto fail_at = [&](const char* key, const std::string& msg) {
    if (in && in->Find(key)) (*in)[key].Fail(msg);
    root["controller"].Fail(msg);
  };
  // Joint i's theta_g value: the list element when theta_g is a list, else the key.
  auto fail_theta_g = [&](int i, const std::string& msg) {
    if (in && in->Find("theta_g") && (*in)["theta_g"].IsList())
      (*in)["theta_g"].Elements()[static_cast<std::size_t>(i)].Fail(msg);
    fail_at("theta_g", msg);
  };
  const int n = c.n;
  std::ostringstream os;
  if (std::abs(init.theta_f) * std::sqrt(fr) > c.f_M) {
    os << "theta_f(0) = " << init.theta_f << " in every element gives |Theta_f(0)| = " << std::abs(init.theta_f) * std::sqrt(fr)
       << " > f_M = " << c.f_M;
    fail_at("theta_f", os.str());
  }
  if (init.theta_g_joint.size() != 0 && init.theta_g_joint.size() != n)
    fail_at("theta_g", "theta_g(0) needs one entry per joint (" + std::to_string(n) + ")");
  if (c.theta_g_bound == control::ThetaGBound::kElementwise) {
    for (int i = 0; i < n; ++i) {
      const double t = init.ThetaG(i), lo = c.GLower(i), hi = c.GUpper(i);
      if (t >= lo && t <= hi) continue;
      os << "joint " << i + 1 << ": theta_g(0) = " << t << " is outside joint " << i + 1 << "'s [g_m," << i + 1
         << ", g_M," << i + 1 << "] = [" << lo << ", " << hi << "]";
      fail_theta_g(i, os.str());
    }
    return;
  }
  if (!(c.g_m * c.g_m * gr < c.g_M * c.g_M)) {
    os << "theta_g_bound = frobenius: the set {every element >= g_m, |Theta_g| <= g_M} is empty or a point (g_m sqrt("
       << gr << ") = " << c.g_m * std::sqrt(gr) << " >= g_M = " << c.g_M << "; paper-notes 3b)";
    root["controller"]["theta_g_bound"].Fail(os.str());
  }
  double sq0 = 0.0, min0 = init.ThetaG(0);
  for (int i = 0; i < n; ++i) {
    sq0 += rb.g_rules(i) * init.ThetaG(i) * init.ThetaG(i);
    min0 = std::min(min0, init.ThetaG(i));
  }
  const bool per_joint = init.theta_g_joint.size() != 0;
  const double norm0 = per_joint ? std::sqrt(sq0) : init.theta_g * std::sqrt(gr);
  if (per_joint && (min0 < c.g_m || norm0 > c.g_M)) {
    os << "theta_g(0) per joint gives |Theta_g(0)| = " << norm0 << " and a smallest element " << min0
       << "; theta_g_bound = frobenius needs every element >= g_m = " << c.g_m << " and |Theta_g| <= g_M = " << c.g_M
       << " (paper-notes 3b)";
    fail_at("theta_g", os.str());
  }
  if (!per_joint && (init.theta_g < c.g_m || norm0 > c.g_M)) {
    os << "theta_g(0) = " << init.theta_g << " in every element gives |Theta_g(0)| = " << norm0
       << "; theta_g_bound = frobenius needs every element >= g_m = " << c.g_m << " and |Theta_g| <= g_M = " << c.g_M
       << ", i.e. theta_g(0) in [" << c.g_m << ", " << c.g_M / std::sqrt(gr)
       << "] (paper-notes 3b: the paper's theta_g(0) = 1 is outside; use theta_g_bound: elementwise)";
    fail_at("theta_g", os.str());
  }
}

}  // namespace

sim::Scenario ReadScenario(const Config& config) {
  const ConfigNode root = config.Root();
  for (const char* other : {"uncertainty_set", "certify", "design", "verify", "envelope"}) root.Skip(other);
  sim::Scenario sc;
  sc.robot = ReadTwoLinkArmOptions(root["robot"]);
  const int n = 2;
  sc.fuzzy = ReadFuzzyRuleBases(root.Find("fuzzy"), n);
  sc.controller = ReadControllerConfig(root["controller"], n);
  sc.simulation = ReadSimulationConfig(root.Find("simulation"), n);
  config.RejectUnknownKeys();
  CheckInitialParameters(sc, root);
  return sc;
}

}  // namespace fzlmi::io
