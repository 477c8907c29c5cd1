#include "fzlmi/certify/verify_config.hpp"

#include <set>

#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {
namespace {

void OnlyKeys(const io::ConfigNode& node, const std::set<std::string>& allowed) {
  if (!node.IsMap()) node.Fail("expected a map");
  for (const auto& k : node.Keys()) {
    if (allowed.count(k) == 0) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      node[k].Fail("unknown key (known here: " + list + ")");
    }
  }
}

void ReadBox(const io::ConfigNode& parent, const std::string& key, int size, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  auto node = parent.Find(key);
  if (!node) return;
  OnlyKeys(*node, {"lower", "upper"});
  *lo = node->Vector("lower", size);
  *hi = node->Vector("upper", size);
  if ((*hi - *lo).minCoeff() < 0.0) node->Fail("an upper end is below its lower end");
}

void ReadRange(const io::ConfigNode& parent, const std::string& key, double* lo, double* hi) {
  auto node = parent.Find(key);
  if (!node) return;
  const Eigen::VectorXd v = node->AsVector(2);
  if (v(0) > v(1)) node->Fail("expected [min, max] with min <= max");
  *lo = v(0);
  *hi = v(1);
}

}  // namespace

VerifySettings DefaultVerifySettings(const sim::Scenario& sc) {
  VerifySettings s;
  const int n = sc.controller.n;
  auto& o = s.sampling;
  o.joints = n;
  const Eigen::VectorXd x0 = sc.simulation.initial.x, xbar0 = sc.simulation.initial.x - sc.simulation.initial.x_hat;
  Eigen::VectorXd half(2 * n), half_bar(2 * n);
  for (int i = 0; i < n; ++i) {
    half(2 * i) = 0.2;
    half(2 * i + 1) = 0.5;
    half_bar(2 * i) = 0.05;
    half_bar(2 * i + 1) = 0.5;
  }
  o.state_lower = x0 - half;
  o.state_upper = x0 + half;
  o.estimation_error_lower = xbar0 - half_bar;
  o.estimation_error_upper = xbar0 + half_bar;
  o.setpoint_lower = Eigen::VectorXd::Constant(n, -1.5);
  o.setpoint_upper = Eigen::VectorXd::Constant(n, 1.5);
  o.mass_tolerance = 0.05;
  o.length_tolerance = 0.05;
  o.masses = Eigen::Vector2d(sc.robot.m1, sc.robot.m2);
  o.lengths = Eigen::Vector2d(sc.robot.l1, sc.robot.l2);
  return s;
}

VerifySettings ReadVerifySettings(const io::Config& config, const sim::Scenario& sc) {
  VerifySettings s = DefaultVerifySettings(sc);
  const io::ConfigNode root = config.Root();
  auto section = root.Find("verify");
  if (!section) return s;
  const io::ConfigNode& v = *section;
  OnlyKeys(v, {"runs", "seed", "t_end", "dt", "bounds", "diagnostic_stride", "initial_state", "estimation_error",
               "set_point", "reference", "uncertainty_cases", "perturbation"});
  const int n = sc.controller.n;
  if (auto r = v.Find("runs")) {
    const long long runs = r->AsInteger();
    if (runs < 1 || runs > 100000000) r->Fail("must be in [1, 1e8]");
    s.runs = static_cast<int>(runs);
  }
  if (auto r = v.Find("seed")) {
    const long long seed = r->AsInteger();
    if (seed < 0) r->Fail("must be >= 0");
    s.seed = static_cast<std::uint64_t>(seed);
  }
  s.t_end = v.Positive("t_end", 0.0, /*strict=*/false);
  s.dt = v.Positive("dt", 0.0, /*strict=*/false);
  s.bounds = v.Choice("bounds", {"corrected", "printed"}, "corrected") == "printed" ? BoundForms::kPrinted
                                                                                   : BoundForms::kCorrected;
  if (auto d = v.Find("diagnostic_stride")) {
    const long long k = d->AsInteger();
    if (k < 1 || k > 1000000000) d->Fail("must be an integer in [1, 1000000000]");
    s.diagnostic_stride = static_cast<int>(k);
  }
  auto& o = s.sampling;
  ReadBox(v, "initial_state", 2 * n, &o.state_lower, &o.state_upper);
  ReadBox(v, "estimation_error", 2 * n, &o.estimation_error_lower, &o.estimation_error_upper);
  ReadBox(v, "set_point", n, &o.setpoint_lower, &o.setpoint_upper);
  if (auto ref = v.Find("reference")) {
    OnlyKeys(*ref, {"sinusoids", "acceleration_fraction", "frequency", "setpoint_probability"});
    if (auto k = ref->Find("sinusoids")) {
      const long long m = k->AsInteger();
      if (m < 0 || m > 1) k->Fail("must be 0 or 1 (the simulator's tracking reference has one sinusoid per joint)");
      o.sinusoids = static_cast<int>(m);
    }
    ReadRange(*ref, "acceleration_fraction", &o.acceleration_fraction_min, &o.acceleration_fraction_max);
    if (o.acceleration_fraction_min < 0 || o.acceleration_fraction_max > 1)
      (*ref)["acceleration_fraction"].Fail("must lie in [0, 1]");
    ReadRange(*ref, "frequency", &o.frequency_min, &o.frequency_max);
    if (!(o.frequency_min > 0)) (*ref)["frequency"].Fail("frequencies must be > 0");
    o.setpoint_probability = ref->Number("setpoint_probability", o.setpoint_probability);
    if (o.setpoint_probability < 0 || o.setpoint_probability > 1) (*ref)["setpoint_probability"].Fail("must be in [0, 1]");
  }
  if (auto cases = v.Find("uncertainty_cases")) {
    o.uncertainty_cases.clear();
    for (const auto& e : cases->Elements()) {
      robot::UncertaintySelection u;
      if (!robot::ParseUncertainty(e.AsString(), &u)) e.Fail("expected none, tau_d, tau_c or both");
      o.uncertainty_cases.push_back(u);
    }
    if (o.uncertainty_cases.empty()) cases->Fail("needs at least one case");
  }
  if (auto p = v.Find("perturbation")) {
    OnlyKeys(*p, {"masses", "lengths", "coupling_extremes"});
    o.mass_tolerance = p->Positive("masses", o.mass_tolerance, /*strict=*/false);
    o.length_tolerance = p->Positive("lengths", o.length_tolerance, /*strict=*/false);
    if (o.mass_tolerance >= 1) (*p)["masses"].Fail("a relative tolerance must be < 1");
    if (o.length_tolerance >= 1) (*p)["lengths"].Fail("a relative tolerance must be < 1");
    o.coupling_extremes = p->Bool("coupling_extremes", o.coupling_extremes);
  }
  return s;
}

}  // namespace fzlmi::certify
