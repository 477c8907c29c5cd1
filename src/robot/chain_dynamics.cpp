#include "fzlmi/robot/chain_dynamics.hpp"

#include <unsupported/Eigen/AutoDiff>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fzlmi/core/error.hpp"
#include "robot/chain_dynamics.hxx"

namespace fzlmi::robot {
namespace {

using AutoDiff = Eigen::AutoDiffScalar<Eigen::VectorXd>;

void CheckSize(const ChainModel& model, const Eigen::VectorXd& x, const char* what) {
  if (x.size() != model.dof()) {
    std::ostringstream s;
    s << "chain '" << model.name << "': " << what << " has " << x.size() << " entries, the chain has " << model.dof()
      << " joints";
    throw InputError(s.str());
  }
}

bool Finite(const Eigen::MatrixXd& m) { return m.allFinite(); }

}  // namespace

const char* ToString(ChainJointType t) { return t == ChainJointType::kRevolute ? "revolute" : "prismatic"; }

bool ChainModel::IsValid(std::string* why) const {
  auto fail = [&](const std::string& joint, const std::string& text) {
    if (why) *why = joint.empty() ? text : "joint '" + joint + "': " + text;
    return false;
  };
  if (joints.empty()) return fail("", "the chain has no moving joint");
  if (!gravity.allFinite()) return fail("", "gravity is not finite");
  for (const ChainJoint& j : joints) {
    if (!Finite(j.origin.matrix()) || !j.axis.allFinite() || !std::isfinite(j.damping) || !std::isfinite(j.friction) ||
        !std::isfinite(j.mass) || !j.com.allFinite() || !Finite(j.inertia))
      return fail(j.name, "a value is not finite");
    if (std::abs(j.axis.norm() - 1.0) > 1e-12) return fail(j.name, "the axis is not a unit vector");
    const Eigen::Matrix3d R = j.origin.linear();
    if (!(R.transpose() * R).isApprox(Eigen::Matrix3d::Identity(), 1e-12) || R.determinant() < 0)
      return fail(j.name, "the origin rotation is not a rotation");
    if (j.damping < 0 || j.friction < 0) return fail(j.name, "damping and friction must be >= 0");
    if (j.mass < 0) return fail(j.name, "the mass is negative");
    if (!(j.inertia - j.inertia.transpose()).isZero(1e-12 * (1.0 + j.inertia.norm())))
      return fail(j.name, "the inertia is not symmetric");
    const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(j.inertia, Eigen::EigenvaluesOnly).eigenvalues();
    const double tol = 1e-9 * (1.0 + e.cwiseAbs().maxCoeff());
    if (e(0) < -tol) return fail(j.name, "the inertia is not positive semidefinite");
    if (j.mass == 0.0 && e(2) <= tol) return fail(j.name, "the body has neither mass nor inertia");
  }
  return true;
}

Eigen::VectorXd ChainInverseDynamics(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     const Eigen::VectorXd& qdd) {
  CheckSize(model, q, "q");
  CheckSize(model, qd, "qd");
  CheckSize(model, qdd, "qdd");
  Eigen::VectorXd tau(model.dof());
  internal::Rnea<double>(model, q.data(), qd.data(), qdd.data(), true, tau.data());
  return tau;
}

Eigen::MatrixXd ChainInertia(const ChainModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "q");
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(model.dof(), model.dof());
  internal::Crba<double>(model, q.data(), M.data());
  return M;
}

Eigen::VectorXd ChainGravity(const ChainModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "q");
  Eigen::VectorXd g(model.dof());
  internal::Rnea<double>(model, q.data(), nullptr, nullptr, true, g.data());
  return g;
}

Eigen::VectorXd ChainCoriolis(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  CheckSize(model, q, "q");
  CheckSize(model, qd, "qd");
  Eigen::VectorXd c(model.dof());
  internal::Rnea<double>(model, q.data(), qd.data(), nullptr, false, c.data());
  return c;
}

std::vector<Eigen::MatrixXd> ChainInertiaDerivatives(const ChainModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "q");
  const int n = model.dof();
  std::vector<AutoDiff> qa(n);
  for (int i = 0; i < n; ++i) qa[i] = AutoDiff(q(i), n, i);
  std::vector<AutoDiff> M(n * n);
  internal::Crba<AutoDiff>(model, qa.data(), M.data());
  std::vector<Eigen::MatrixXd> dM(n, Eigen::MatrixXd::Zero(n, n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd& d = M[i * n + j].derivatives();
      // An entry that does not depend on q at all carries no derivative vector.
      for (int k = 0; k < d.size(); ++k) dM[k](i, j) = d(k);
    }
  return dM;
}

Eigen::MatrixXd ChainCoriolisMatrix(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  CheckSize(model, qd, "qd");
  const int n = model.dof();
  const std::vector<Eigen::MatrixXd> dM = ChainInertiaDerivatives(model, q);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) C(i, j) += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd(k);
  return C;
}

double ChainPotentialEnergy(const ChainModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "q");
  return internal::PotentialEnergy<double>(model, q.data());
}

std::vector<Eigen::Isometry3d> ChainForwardKinematics(const ChainModel& model, const Eigen::VectorXd& q) {
  CheckSize(model, q, "q");
  const std::vector<internal::ChainBody<double>> bodies = internal::ChainBodies<double>(model);
  std::vector<Eigen::Isometry3d> poses(model.dof());
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int i = 0; i < model.dof(); ++i) {
    internal::M3<double> R;
    internal::V3<double> r;
    internal::JointTransform(bodies[i], q(i), &R, &r);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
    X.translation() = Eigen::Vector3d(r[0], r[1], r[2]);
    T = T * X;
    poses[i] = T;
  }
  return poses;
}

}  // namespace fzlmi::robot
