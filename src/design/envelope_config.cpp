#include "fzlmi/design/envelope_config.hpp"

#include <cmath>
#include <sstream>
#include <string>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design {

namespace {

/// `{lower: [...], upper: [...]}` with `size` values each, lower <= upper.
void ReadBox(const io::ConfigNode& node, int size, Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
  if (!node.IsMap()) node.Fail("expected {lower: [...], upper: [...]}");
  *lo = node.Vector("lower", size);
  *hi = node.Vector("upper", size);
  for (int i = 0; i < size; ++i)
    if (!((*lo)(i) <= (*hi)(i))) {
      std::ostringstream os;
      os << "lower[" << i << "] = " << (*lo)(i) << " > upper[" << i << "] = " << (*hi)(i) << ": an inverted box";
      node.Fail(os.str());
    }
}

robot::Interval ReadInterval(const io::ConfigNode& node) {
  const Eigen::VectorXd v = node.AsVector(2);
  if (!(v(0) <= v(1))) node.Fail("expected [lower, upper] with lower <= upper");
  return {v(0), v(1)};
}

/// A per-joint parameter interval pair {lower: [..], upper: [..]} into two Intervals.
void ReadPair(const io::ConfigNode& parent, const std::string& key, robot::Interval out[2]) {
  const auto node = parent.Find(key);
  if (!node) return;
  Eigen::VectorXd lo, hi;
  ReadBox(*node, 2, &lo, &hi);
  for (int i = 0; i < 2; ++i) out[i] = {lo(i), hi(i)};
}

Eigen::VectorXd NonNegativeVector(const io::ConfigNode& parent, const std::string& key, int size, bool strict) {
  const io::ConfigNode node = parent[key];
  const Eigen::VectorXd v = node.AsVector(size);
  for (int i = 0; i < size; ++i)
    if (strict ? !(v(i) > 0) : !(v(i) >= 0)) {
      std::ostringstream os;
      os << "element " << i << " = " << v(i) << ": must be " << (strict ? "> 0" : ">= 0");
      node.Fail(os.str());
    }
  return v;
}

}  // namespace

OperatingEnvelope ReadOperatingEnvelope(const io::ConfigNode& node, const robot::TwoLinkArmOptions& robot) {
  if (!node.IsMap()) node.Fail("expected a map (docs/config.md, envelope)");
  OperatingEnvelope e;
  const int n = 2;
  e.n = n;
  ReadBox(node["position"], n, &e.q_min, &e.q_max);
  e.qd_max = NonNegativeVector(node, "velocity", n, true);

  const io::ConfigNode ref = node["reference"];
  e.reference = ref.Choice("class", {"set_point", "bounded"}) == "set_point" ? ReferenceClass::kSetPoint
                                                                              : ReferenceClass::kBounded;
  if (e.reference == ReferenceClass::kSetPoint) {
    for (const char* k : {"position", "velocity", "acceleration"})
      if (ref.Has(k)) ref[k].Fail("not a key of the set_point class (its velocity and acceleration are zero)");
    ReadBox(ref["set_point"], n, &e.r_min, &e.r_max);
    e.rd_max = Eigen::VectorXd::Zero(n);
    e.rdd_max = Eigen::VectorXd::Zero(n);
  } else {
    if (ref.Has("set_point")) ref["set_point"].Fail("not a key of the bounded class (use position)");
    ReadBox(ref["position"], n, &e.r_min, &e.r_max);
    e.rd_max = NonNegativeVector(ref, "velocity", n, false);
    e.rdd_max = NonNegativeVector(ref, "acceleration", n, false);
  }
  for (int i = 0; i < n; ++i) {
    if (e.r_min(i) < e.q_min(i) || e.r_max(i) > e.q_max(i)) {
      std::ostringstream os;
      os << "the reference positions of joint " << i + 1 << ", [" << e.r_min(i) << ", " << e.r_max(i)
         << "], are not inside envelope.position [" << e.q_min(i) << ", " << e.q_max(i) << "]";
      ref.Fail(os.str());
    }
    if (!(e.rd_max(i) < e.qd_max(i))) {
      std::ostringstream os;
      os << "the reference velocity bound of joint " << i + 1 << " (" << e.rd_max(i)
         << ") must be below envelope.velocity (" << e.qd_max(i) << ")";
      ref.Fail(os.str());
    }
  }

  const io::ConfigNode init = node["initial"];
  ReadBox(init["tracking_error"], 2 * n, &e.e0_min, &e.e0_max);
  ReadBox(init["estimation_error"], 2 * n, &e.xbar0_min, &e.xbar0_max);

  robot::TwoLinkParameterBox& p = e.parameters;
  p = robot::TwoLinkParameterBox::Point(robot);
  if (const auto pn = node.Find("parameters")) {
    robot::Interval m[2] = {p.m1, p.m2}, l[2] = {p.l1, p.l2};
    ReadPair(*pn, "masses", m);
    ReadPair(*pn, "lengths", l);
    p.m1 = m[0];
    p.m2 = m[1];
    p.l1 = l[0];
    p.l2 = l[1];
    if (const auto pl = pn->Find("payload")) p.payload = ReadInterval(*pl);
    for (const auto& iv : {p.m1, p.m2, p.l1, p.l2})
      if (!(iv.lo > 0)) pn->Fail("masses and lengths must be > 0");
    if (!(p.payload.lo >= 0)) (*pn)["payload"].Fail("a payload must be >= 0 kg");
  }
  p.uncertainty = robot::UncertaintySelection::kBoth;
  if (const auto dn = node.Find("disturbances")) {
    const std::string terms = dn->Choice("terms", {"none", "tau_c", "tau_d", "both"}, "both");
    robot::ParseUncertainty(terms, &p.uncertainty);
    if (const auto tc = dn->Find("tau_c")) {
      ReadPair(*tc, "viscous", p.viscous);
      ReadPair(*tc, "amplitude", p.amplitude);
      ReadPair(*tc, "frequency", p.frequency);
    }
    if (const auto td = dn->Find("tau_d")) ReadPair(*td, "coulomb", p.coulomb);
  }
  std::string why;
  if (!e.IsValid(&why)) node.Fail(why);
  return e;
}

}  // namespace fzlmi::design
