#include "fzlmi/design/ultimate_bounds.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "fzlmi/control/projection.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::design {

bool BoundInputs::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  for (double v : {g_m, g_M, f_M, q0, omega0, gamma1, gamma2})
    if (!std::isfinite(v)) return fail("bounds must be finite");
  if (!(g_m > 0.0) || !(g_M >= g_m)) return fail("need 0 < g_m <= g_M");
  if (!elementwise && !(g_M > g_m)) return fail("the Frobenius reading needs g_m < g_M");
  if (g_m_joint.size() != g_M_joint.size()) return fail("g_m_joint and g_M_joint need the same size");
  for (Eigen::Index i = 0; i < g_m_joint.size(); ++i)
    if (!std::isfinite(g_m_joint(i)) || !std::isfinite(g_M_joint(i)) ||
        !(g_m <= g_m_joint(i) && g_m_joint(i) <= g_M_joint(i) && g_M_joint(i) <= g_M))
      return fail("per-joint bounds need g_m <= g_m,i <= g_M,i <= g_M for every joint");
  if (g_m_joint.size() != 0 && (g_m_joint.minCoeff() != g_m || g_M_joint.maxCoeff() != g_M))
    return fail("g_m and g_M must be the smallest and largest of the per-joint bounds");
  if (!elementwise && PerJoint()) return fail("the Frobenius reading has one set for every joint");
  if (!theta_g_joint_elements.empty()) {
    if (g_m_joint.size() != 0 && static_cast<Eigen::Index>(theta_g_joint_elements.size()) != g_m_joint.size())
      return fail("theta_g_joint_elements needs one entry per joint");
    long long sum = 0;
    for (int r : theta_g_joint_elements) {
      if (r < 1) return fail("every joint's theta_g needs >= 1 element");
      sum += r;
    }
    if (sum != theta_g_elements) return fail("theta_g_joint_elements must sum to theta_g_elements");
  }
  if (f_M < 0.0 || q0 < 0.0 || omega0 < 0.0) return fail("f_M, q0 and omega0 must be >= 0");
  if (!(gamma1 > 0.0) || !(gamma2 > 0.0)) return fail("gamma1 and gamma2 must be > 0");
  if (theta_g_elements < 1) return fail("the number of Theta_g elements must be >= 1");
  return true;
}

double BoundInputs::GLower(int i) const { return control::JointBound(g_m_joint, g_m, i); }
double BoundInputs::GUpper(int i) const { return control::JointBound(g_M_joint, g_M, i); }

bool BoundInputs::PerJoint() const {
  for (Eigen::Index i = 0; i < g_m_joint.size(); ++i)
    if (g_m_joint(i) != g_m || g_M_joint(i) != g_M) return true;
  return false;
}

double BoundInputs::ThetaGErrorBound2() const {
  if (!elementwise) return 4.0 * g_M * g_M;
  if (!PerJoint()) return theta_g_elements * (g_M - g_m) * (g_M - g_m);
  if (theta_g_joint_elements.empty()) {  // rule counts not known: the widest box everywhere
    double w = 0.0;
    for (Eigen::Index i = 0; i < g_m_joint.size(); ++i) w = std::max(w, g_M_joint(i) - g_m_joint(i));
    return theta_g_elements * w * w;
  }
  double s = 0.0;
  for (Eigen::Index i = 0; i < g_m_joint.size(); ++i) {
    const double w = g_M_joint(i) - g_m_joint(i);
    s += theta_g_joint_elements[static_cast<std::size_t>(i)] * w * w;
  }
  return s;
}

namespace {

double Norm2(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0.0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  return svd.singularValues()(0);
}

double MinEig(const Eigen::MatrixXd& S) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

double MaxEig(const Eigen::MatrixXd& S) {
  const auto ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S, Eigen::EigenvaluesOnly).eigenvalues();
  return ev(ev.size() - 1);
}

}  // namespace

UltimateBounds ComputeUltimateBounds(Condition c, const LambdaSet& set, const LoopMatrices& m,
                                     const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0, double scale,
                                     const BoundInputs& in) {
  std::string why;
  if (!in.IsValid(&why)) throw InputError("ultimate bounds: " + why);
  UltimateBounds b;
  if (c == Condition::kOb57) {
    b.note = "no bounds: (57) is not the dV/dt form of V (43) (docs/derivation.md); use obd";
    return b;
  }
  for (const auto& pt : set.points) {
    b.lambda0 = std::max(b.lambda0, Norm2(ScaledLambda(pt, scale)));
    if (c == Condition::kObd) b.delta0 = std::max(b.delta0, Norm2(ScaledDelta(pt, scale)));
  }
  const double gbar2 = in.ThetaGErrorBound2();
  b.v_theta_max = 4.0 * in.f_M * in.f_M / (2.0 * in.gamma1) + gbar2 / (2.0 * in.gamma2);
  const double Knorm = Norm2(m.K);
  const double w0 = in.f_M + in.q0;  // |w| = |-Theta_f Phi + qdd_r|
  b.lambda = std::numeric_limits<double>::infinity();
  if (c == Condition::kSf) {
    for (const auto& pt : set.points) b.lambda = std::min(b.lambda, MinEig(StateFeedbackQ1(m, P, ScaledLambda(pt, scale))));
    if (!(b.lambda > 0.0)) {
      b.note = "no bounds: Q1 is not positive definite over the set";
      return b;
    }
    b.forcing = b.lambda0 * w0 + in.omega0;  // zeta2_0
    b.printed_error = b.forcing / std::sqrt(b.lambda);
    b.printed_torque = (in.f_M + in.q0 + Knorm * b.printed_error) / in.g_m;
    b.region_radius = b.printed_error;
    b.error = std::sqrt((MaxEig(P) * b.region_radius * b.region_radius + 2.0 * b.v_theta_max) / MinEig(P));
    b.state = b.error;
    b.torque = (in.f_M + in.q0 + Knorm * b.error) / in.g_m;
    b.note = "sf: printed (30)/(32); corrected: ultimate bound with the parameter-error part of V";
  } else {
    for (const auto& pt : set.points)
      b.lambda = std::min(
          b.lambda, MinEig(MakeConditionForm(c, m, ScaledLambda(pt, scale), ScaledDelta(pt, scale)).Evaluate(P, P0)));
    if (!(b.lambda > 0.0)) {
      b.note = "no bounds: the derived matrix M is not positive definite over the set";
      return b;
    }
    const double zeta0 = std::sqrt(2.0) * in.f_M + in.omega0;
    const double gx = Norm2(P0 * m.B) * (in.q0 + b.lambda0 * w0 + zeta0) +
                      Norm2((P + P0) * m.B) * (2.0 * in.f_M + b.delta0 * w0);
    const double ge = Norm2(P * m.B) * (b.lambda0 * w0 + zeta0);
    b.forcing = std::sqrt(gx * gx + ge * ge);
    b.printed_error = b.forcing / b.lambda;  // (51) as printed (lambda_min of its Q)
    b.printed_torque = (in.f_M + in.q0 + Knorm * b.printed_error) / in.g_m;  // (52) as printed
    b.region_radius = 2.0 * b.forcing / b.lambda;  // (D10)
    Eigen::MatrixXd Pz = Eigen::MatrixXd::Zero(P.rows() * 2, P.cols() * 2);
    Pz.topLeftCorner(P0.rows(), P0.cols()) = P0;
    Pz.bottomRightCorner(P.rows(), P.cols()) = P;
    b.state = std::sqrt((MaxEig(Pz) * b.region_radius * b.region_radius + 2.0 * b.v_theta_max) / MinEig(Pz));  // (D11)
    b.error = b.state;
    b.torque = (in.f_M + in.q0 + Knorm * std::sqrt(2.0) * b.state) / in.g_m;  // (D12)
    b.note = "obd: printed (51)/(52) evaluated with the derived M and Gamma; corrected (D10)-(D12)";
  }
  b.available = true;
  return b;
}

std::vector<std::string> BoundAssumptions(Condition c, const BoundInputs& in) {
  std::vector<std::string> a;
  auto num = [](double v) {
    std::ostringstream s;
    s.precision(6);
    s << v;
    return s.str();
  };
  a.push_back("|qdd_r| <= q0 = " + num(in.q0) + " (given)");
  a.push_back("|omega| <= omega0 = " + num(in.omega0) + " (given): approximation error of f plus M^-1 tau_d");
  if (in.PerJoint()) {
    std::string boxes;
    for (Eigen::Index i = 0; i < in.g_m_joint.size(); ++i)
      boxes += (i ? ", " : "") + std::string("theta_g,") + std::to_string(i + 1) + " in [" + num(in.g_m_joint(i)) +
               ", " + num(in.g_M_joint(i)) + "]";
    a.push_back("|Theta_f| <= f_M = " + num(in.f_M) + ", per-joint bounds " + boxes +
                " element-wise (paper-notes 3b, 8), kept by the projection");
    a.push_back("the optimal parameters Theta_f*, Theta_g* lie inside the projection sets (Assumption 3)");
    a.push_back("normalised fuzzy bases (paper-notes 2): |Theta_f Phi| <= f_M, g-hat_i in [g_m,i, g_M,i]; the torque "
                "bounds divide by g_m = min_i g_m,i = " + num(in.g_m));
  } else {
    a.push_back("|Theta_f| <= f_M = " + num(in.f_M) + ", Theta_g in [g_m, g_M] = [" + num(in.g_m) + ", " + num(in.g_M) +
                "] " + (in.elementwise ? "element-wise" : "Frobenius") + " (paper-notes 3b), kept by the projection");
    a.push_back("the optimal parameters Theta_f*, Theta_g* lie inside the projection sets (Assumption 3)");
    a.push_back("normalised fuzzy bases (paper-notes 2): |Theta_f Phi| <= f_M, g-hat_i in [g_m, g_M]");
  }
  a.push_back("the parameter-error part of V is bounded by (2 f_M)^2/(2 gamma1) + |Theta_g-bar|max^2/(2 gamma2) with " +
              std::to_string(in.theta_g_elements) + " Theta_g elements, gamma1 = " + num(in.gamma1) +
              ", gamma2 = " + num(in.gamma2));
  if (c == Condition::kObd) {
    a.push_back("|Theta_f* S| <= sqrt(2) f_M (difference of two normalised bases); phi-hat evaluated at (q, qd-hat)");
    a.push_back("|e-hat| <= sqrt(2) |z| (the paper's |e-hat| <= |z| is false)");
  }
  a.push_back("the spectral norms of Lambda (and Delta) are maximised over the points of the set");
  return a;
}

}  // namespace fzlmi::design
