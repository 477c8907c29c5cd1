#include "fzlmi/control/controller_config.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <vector>

#include "fzlmi/core/error.hpp"

namespace fzlmi::control {
namespace {

bool IsSpd(const Eigen::MatrixXd& M) {
  if ((M - M.transpose()).norm() > 1e-12 * std::max(1.0, M.norm())) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0) > 0.0;
}

}  // namespace

void PlantMatrices(int n, Eigen::MatrixXd* A, Eigen::MatrixXd* B, Eigen::MatrixXd* C) {
  A->setZero(2 * n, 2 * n);
  B->setZero(2 * n, n);
  C->setZero(n, 2 * n);
  for (int i = 0; i < n; ++i) {
    (*A)(2 * i, 2 * i + 1) = 1.0;
    (*B)(2 * i + 1, i) = 1.0;
    (*C)(i, 2 * i) = 1.0;
  }
}

bool ControllerConfig::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (n < 1) return fail("n must be >= 1");
  if (K.rows() != n || K.cols() != 2) return fail("K must have one row [k_p k_d] per joint");
  if (L.rows() != n || L.cols() != 2) return fail("L must have one row [l_1 l_2] per joint");
  if (Q.rows() != 2 * n || Q.cols() != 2 * n) return fail("Q must be 2n x 2n");
  if (Q0.rows() != 2 * n || Q0.cols() != 2 * n) return fail("Q0 must be 2n x 2n");
  if (!K.allFinite() || !L.allFinite() || !Q.allFinite() || !Q0.allFinite()) return fail("entries must be finite");
  for (double v : {gamma1, gamma2, f_M, g_m, g_M})
    if (!std::isfinite(v) || !(v > 0.0)) return fail("gamma1, gamma2, f_M, g_m, g_M must be finite and > 0");
  if (!(g_m <= g_M)) return fail("g_m must be <= g_M");
  if (g_m_joint.size() != g_M_joint.size() || (g_m_joint.size() != 0 && g_m_joint.size() != n))
    return fail("g_m_joint and g_M_joint must both be empty or have one entry per joint");
  for (int i = 0; i < n; ++i) {
    const double lo = GLower(i), hi = GUpper(i);
    std::ostringstream os;
    os << "joint " << i + 1 << ": ";
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo > 0.0)) {
      os << "g_m," << i + 1 << " and g_M," << i + 1 << " must be finite and > 0";
      return fail(os.str());
    }
    if (!(lo <= hi)) {
      os << "g_m," << i + 1 << " = " << lo << " must be <= g_M," << i + 1 << " = " << hi;
      return fail(os.str());
    }
  }
  if (g_m_joint.size() != 0 && (g_m != g_m_joint.minCoeff() || g_M != g_M_joint.maxCoeff()))
    return fail("g_m and g_M must be the smallest and the largest of the per-joint bounds g_m_joint, g_M_joint "
                "(set them together with SetGBounds)");
  if (theta_g_bound == ThetaGBound::kFrobenius) {
    if (PerJointGBounds())
      return fail("theta_g_bound = frobenius bounds |Theta_g| of all joints together: every joint's bounds must be "
                  "[g_m, g_M]");
    if (!(g_m < g_M)) return fail("g_m must be < g_M (theta_g_bound = frobenius)");
  }
  if (!IsSpd(Q)) return fail("Q must be symmetric positive definite");
  if (!IsSpd(Q0)) return fail("Q0 must be symmetric positive definite");
  return true;
}

Eigen::VectorXd ControllerConfig::GLowerJoints() const {
  Eigen::VectorXd v(std::max(n, 0));
  for (int i = 0; i < v.size(); ++i) v(i) = GLower(i);
  return v;
}

Eigen::VectorXd ControllerConfig::GUpperJoints() const {
  Eigen::VectorXd v(std::max(n, 0));
  for (int i = 0; i < v.size(); ++i) v(i) = GUpper(i);
  return v;
}

bool ControllerConfig::PerJointGBounds() const {
  for (int i = 0; i < n; ++i)
    if (GLower(i) != g_m || GUpper(i) != g_M) return true;
  return false;
}

void ControllerConfig::SetGBounds(double lower, double upper) {
  SetGBounds(Eigen::VectorXd::Constant(std::max(n, 1), lower), Eigen::VectorXd::Constant(std::max(n, 1), upper));
}

void ControllerConfig::SetGBounds(const Eigen::VectorXd& lower, const Eigen::VectorXd& upper) {
  if (lower.size() != n || upper.size() != n || n < 1)
    throw InputError("controller: per-joint bounds g_m, g_M need one entry per joint (" + std::to_string(n) + ")");
  g_m_joint = lower;
  g_M_joint = upper;
  g_m = lower.minCoeff();
  g_M = upper.maxCoeff();
}

ControllerMatrices BuildControllerMatrices(const ControllerConfig& c, bool need_observer) {
  std::string why;
  if (!c.IsValid(&why)) throw InputError("controller: " + why);
  const int n = c.n;
  ControllerMatrices m;
  PlantMatrices(n, &m.A, &m.B, &m.C);
  m.Kfull.setZero(n, 2 * n);
  m.Lfull.setZero(2 * n, n);
  for (int i = 0; i < n; ++i) {
    m.Kfull.block(i, 2 * i, 1, 2) = c.K.row(i);
    m.Lfull.block(2 * i, i, 2, 1) = c.L.row(i).transpose();
  }
  m.Ac = m.A - m.B * m.Kfull;
  m.A0 = m.A + m.B * m.Kfull - m.Lfull * m.C;
  m.Aobs = m.A - m.Lfull * m.C;
  m.p_solve = linalg::SolveStableLyapunov(m.Ac, c.Q, "controller.K: Ac = A - B K");
  m.P = m.p_solve.X;
  m.BtP = m.B.transpose() * m.P;
  if (need_observer) {
    Eigen::EigenSolver<Eigen::MatrixXd> es(m.Aobs, false);
    const double re = es.eigenvalues().real().maxCoeff();
    if (!(re < 0.0)) {
      std::ostringstream os;
      os << "controller.L: the observer error matrix A - L C is not Hurwitz (largest real part " << re
         << "); every l_1, l_2 must be > 0";
      throw InputError(os.str());
    }
  }
  m.p0_solve = linalg::SolveLyapunov(m.A0, c.Q0);
  if (m.p0_solve.ok() && m.p0_solve.hurwitz) {
    m.P0 = m.p0_solve.X;
    m.p0_message = "solved";
  } else {
    std::ostringstream os;
    os << "A0 = A + B K - L C (39) is not Hurwitz (largest real part " << m.p0_solve.max_real_eigenvalue
       << "): (44) has no positive definite solution";
    m.p0_message = os.str();
  }
  return m;
}

namespace {

Eigen::MatrixXd ReadWeight(const io::ConfigNode& node, int size) {
  if (node.IsScalar()) {
    const double v = node.AsNumber();
    if (!(v > 0.0)) node.Fail("must be > 0 (a number means that number times the identity)");
    return v * Eigen::MatrixXd::Identity(size, size);
  }
  const Eigen::MatrixXd M = node.AsMatrix(size, size);
  if (!IsSpd(M)) node.Fail("must be symmetric positive definite");
  return M;
}

Eigen::MatrixXd ReadGainRows(const io::ConfigNode& node, int n) {
  const Eigen::MatrixXd M = node.AsMatrix(n, 2);
  return M;
}

// g_m or g_M: a number (every joint) or a list of n numbers (one per joint), each > 0.
Eigen::VectorXd ReadJointBounds(const io::ConfigNode& node, int n) {
  const std::string forms = "expected a number (every joint) or a list of " + std::to_string(n) +
                            " numbers (one per joint)";
  if (node.IsScalar()) {
    const double v = node.AsNumber();
    if (!(v > 0.0)) node.Fail("must be > 0");
    return Eigen::VectorXd::Constant(n, v);
  }
  if (!node.IsList()) node.Fail(forms);
  const std::vector<io::ConfigNode> el = node.Elements();
  if (static_cast<int>(el.size()) != n) node.Fail(forms + ", got a list of " + std::to_string(el.size()));
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) {
    v(i) = el[static_cast<std::size_t>(i)].AsNumber();
    if (!(v(i) > 0.0)) el[static_cast<std::size_t>(i)].Fail("joint " + std::to_string(i + 1) + ": must be > 0");
  }
  return v;
}

// Where joint i's value of a bound key sits: the list element, or the number itself.
io::ConfigNode JointNode(const io::ConfigNode& node, int i) {
  return node.IsList() ? node.Elements()[static_cast<std::size_t>(i)] : node;
}

}  // namespace

ControllerConfig ReadControllerConfig(const io::ConfigNode& node, int n) {
  if (!node.IsMap()) node.Fail("expected a map");
  ControllerConfig c;
  c.n = n;
  c.K = ReadGainRows(node["K"], n);
  c.L = ReadGainRows(node["L"], n);
  c.Q = ReadWeight(node["Q"], 2 * n);
  c.Q0 = ReadWeight(node["Q0"], 2 * n);
  c.gamma1 = node.Positive("gamma1");
  c.gamma2 = node.Positive("gamma2");
  c.f_M = node.Positive("f_M");
  const io::ConfigNode gm = node["g_m"], gM = node["g_M"];
  const Eigen::VectorXd lower = ReadJointBounds(gm, n), upper = ReadJointBounds(gM, n);
  c.projection = node.Choice("projection", {"standard", "printed"}, "standard") == "printed"
                     ? ProjectionForm::kPrinted
                     : ProjectionForm::kStandard;
  c.theta_g_bound = node.Choice("theta_g_bound", {"elementwise", "frobenius"}, "elementwise") == "frobenius"
                        ? ThetaGBound::kFrobenius
                        : ThetaGBound::kElementwise;
  const bool frobenius = c.theta_g_bound == ThetaGBound::kFrobenius;
  for (const io::ConfigNode* b : {&gm, &gM})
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

}  // namespace fzlmi::control
