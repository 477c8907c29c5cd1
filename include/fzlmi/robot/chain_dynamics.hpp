#pragma once
/// @file
/// Rigid-body dynamics of a ChainModel in double, with the joint-space terms of eq. (1),
///   M(q) qdd + C(q, qd) qd + g(q) = tau   (rigid body only: damping and friction are not
///   in these terms; robot::SerialArm adds them as tau_c and tau_d),
/// computed by R. Featherstone's algorithms ("Rigid Body Dynamics Algorithms", Springer 2008):
/// the recursive Newton-Euler algorithm (table 5.1) for tau, c = C qd and g, the
/// composite-rigid-body algorithm (table 6.2) for M, and the Coriolis matrix from the
/// Christoffel symbols of the first kind of M (dM/dq by forward automatic differentiation),
///   C_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qd_k,
/// the one C for which Mdot - 2 C is skew-symmetric and C qd = c (Spong, Hutchinson &
/// Vidyasagar, "Robot Modeling and Control", 2006, sec. 7.3 and property 7.5.1).
/// The algorithms are written once, templated on the scalar (src/robot/chain_dynamics.hxx);
/// the library instantiates them in double, in Eigen's AutoDiffScalar (for dM/dq) and in Arb
/// balls (rigorous enclosures, src/robot/chain_dynamics_ball.hpp).

#include <Eigen/Core>

#include "fzlmi/robot/chain_model.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

/// tau = M(q) qdd + C(q, qd) qd + g(q) (RNEA). Sizes must equal model.dof().
Eigen::VectorXd ChainInverseDynamics(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                     const Eigen::VectorXd& qdd);
/// M(q) (CRBA), symmetric.
Eigen::MatrixXd ChainInertia(const ChainModel& model, const Eigen::VectorXd& q);
/// g(q): the RNEA at qd = qdd = 0; the gradient of ChainPotentialEnergy.
Eigen::VectorXd ChainGravity(const ChainModel& model, const Eigen::VectorXd& q);
/// c(q, qd) = C(q, qd) qd: the RNEA at qdd = 0 less g(q), by one pass with gravity off.
Eigen::VectorXd ChainCoriolis(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
/// C(q, qd) by the Christoffel symbols of M (Mdot - 2 C skew-symmetric).
Eigen::MatrixXd ChainCoriolisMatrix(const ChainModel& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
/// dM/dq_k for k = 0..n-1 (forward-mode automatic differentiation of the CRBA).
std::vector<Eigen::MatrixXd> ChainInertiaDerivatives(const ChainModel& model, const Eigen::VectorXd& q);
/// V(q) = -sum_i m_i gravity . p_i(q), p_i the centre of mass of body i in the base frame.
double ChainPotentialEnergy(const ChainModel& model, const Eigen::VectorXd& q);
/// The pose of each body's (joint) frame in the base frame at q.
std::vector<Eigen::Isometry3d> ChainForwardKinematics(const ChainModel& model, const Eigen::VectorXd& q);

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
