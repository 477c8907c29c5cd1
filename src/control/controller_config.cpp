#include "fzlmi/control/controller_config.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "fzlmi/core/error.hpp"

namespace fzlmi::control {

bool IsSymmetricPositiveDefinite(const Eigen::MatrixXd& M) {
  if ((M - M.transpose()).norm() > 1e-12 * std::max(1.0, M.norm())) return false;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(M, Eigen::EigenvaluesOnly);
  return es.eigenvalues()(0) > 0.0;
}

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
  if (!IsSymmetricPositiveDefinite(Q)) return fail("Q must be symmetric positive definite");
  if (!IsSymmetricPositiveDefinite(Q0)) return fail("Q0 must be symmetric positive definite");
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

}  // namespace fzlmi::control
