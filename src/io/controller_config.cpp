#include "fzlmi/io/controller_config.hpp"

#include <sstream>
#include <string>
#include <vector>

namespace fzlmi::io {
namespace {

Eigen::MatrixXd ReadWeight(const ConfigNode& node, int size) {
  if (node.IsScalar()) {
    const double v = node.AsNumber();
    if (!(v > 0.0)) node.Fail("must be > 0 (a number means that number times the identity)");
    return v * Eigen::MatrixXd::Identity(size, size);
  }
  const Eigen::MatrixXd M = node.AsMatrix(size, size);
  if (!control::IsSymmetricPositiveDefinite(M)) node.Fail("must be symmetric positive definite");
  return M;
}

Eigen::MatrixXd ReadGainRows(const ConfigNode& node, int n) {
  const Eigen::MatrixXd M = node.AsMatrix(n, 2);
  return M;
}

// g_m or g_M: a number (every joint) or a list of n numbers (one per joint), each > 0.
Eigen::VectorXd ReadJointBounds(const ConfigNode& node, int n) {
  const std::string forms = "expected a number (every joint) or a list of " + std::to_string(n) +
                            " numbers (one per joint)";
  if (node.IsScalar()) {
    const double v = node.AsNumber();
    if (!(v > 0.0)) node.Fail("must be > 0");
    return Eigen::VectorXd::Constant(n, v);
  }
  if (!node.IsList()) node.Fail(forms);
  const std::vector<ConfigNode> el = node.Elements();
  if (static_cast<int>(el.size()) != n) node.Fail(forms + ", got a list of " + std::to_string(el.size()));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    v(i) = el[static_cast<std::size_t>(i)].AsNumber();
    if (!(v(i) > 0.0)) el[static_cast<std::size_t>(i)].Fail("joint " + std::to_string(i + 1) + ": must be > 0");
  }
  return v;
}

// Where joint i's value of a bound key sits: the list element, or the number itself.
ConfigNode JointNode(const ConfigNode& node, int i) {
  return node.IsList() ? node.Elements()[static_cast<std::size_t>(i)] : node;
}

}  // namespace

control::ControllerConfig ReadControllerConfig(const ConfigNode& node, int n) {
  if (!node.IsMap()) node.Fail("expected a map");
  control::ControllerConfig c;
  c.n = n;
  c.K = ReadGainRows(node["K"], n);
  c.L = ReadGainRows(node["L"], n);
  c.Q = ReadWeight(node["Q"], 2 * n);
  c.Q0 = ReadWeight(node["Q0"], 2 * n);
  c.gamma1 = node.Positive("gamma1");
  c.gamma2 = node.Positive("gamma2");
  c.f_M = node.Positive("f_M");
  const ConfigNode gm = node["g_m"], gM = node["g_M"];
  const Eigen::VectorXd lower = ReadJointBounds(gm, n), upper = ReadJointBounds(gM, n);
  c.projection = node.Choice("projection", {"standard", "printed"}, "standard") == "printed"
                     ? control::ProjectionForm::kPrinted
                     : control::ProjectionForm::kStandard;
  c.theta_g_bound = node.Choice("theta_g_bound", {"elementwise", "frobenius"}, "elementwise") == "frobenius"
                        ? control::ThetaGBound::kFrobenius
                        : control::ThetaGBound::kElementwise;
  const bool frobenius = c.theta_g_bound == control::ThetaGBound::kFrobenius;
  for (const ConfigNode* b : {&gm, &gM})
    if (frobenius && b->IsList())
      b->Fail("a per-joint list needs theta_g_bound: elementwise (the Frobenius reading bounds |Theta_g| of all joints "
              "together: give one number)");
  for (int i = 0; i < n; ++i) {
    // Equal bounds fix joint i's estimate (element-wise reading); the Frobenius set
    // {elements >= g_m, |Theta_g| <= g_M} needs g_m < g_M.
    if (frobenius ? lower(i) < upper(i) : lower(i) <= upper(i)) continue;
    std::ostringstream os;
    if (gm.IsScalar() && gM.IsScalar()) {
      os << "must be " << (frobenius ? "> g_m (theta_g_bound: frobenius)" : ">= g_m") << " = " << lower(i);
    } else {
      os << "joint " << i + 1 << ": g_M," << i + 1 << " = " << upper(i) << " must be >= g_m," << i + 1 << " = "
         << lower(i);
    }
    JointNode(gM, i).Fail(os.str());
  }
  c.SetGBounds(lower, upper);
  std::string why;
  if (!c.IsValid(&why)) node.Fail(why);
  // Stability of the PD loop and of the observer, reported at the keys that set them.
  for (int i = 0; i < n; ++i) {
    // Ac_i = [[0, 1], [-k_p, -k_d]] is Hurwitz iff k_p > 0 and k_d > 0 (s^2 + k_d s + k_p).
    if (!(c.K(i, 0) > 0.0 && c.K(i, 1) > 0.0)) {
      std::ostringstream os;
      os << "K_" << i + 1 << " = [" << c.K(i, 0) << " " << c.K(i, 1)
         << "] does not make Ac = A - B K Hurwitz (s^2 + k_d s + k_p needs k_p > 0 and k_d > 0)";
      node["K"].Fail(os.str());
    }
    // A_i - L_i c_i = [[-l_1, 1], [-l_2, 0]] is Hurwitz iff l_1 > 0 and l_2 > 0.
    if (!(c.L(i, 0) > 0.0 && c.L(i, 1) > 0.0)) {
      std::ostringstream os;
      os << "L_" << i + 1 << " = [" << c.L(i, 0) << " " << c.L(i, 1)
         << "] does not make the observer error matrix A - L C Hurwitz (needs l_1 > 0 and l_2 > 0)";
      node["L"].Fail(os.str());
    }
  }
  return c;
}

}  // namespace fzlmi::io
