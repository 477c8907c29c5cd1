#pragma once
/// @file
/// The terms of eq. (1) and (2) of a manipulator at one state, as JSON (what `fzlmi robot`
/// prints): M(q), c(q, qd) = C qd, g(q), G = M^-1 and its off-diagonal entries (the coupling
/// g_ij(q) the paper's condition bounds, section 3), and C(q, qd) for models that give it
/// (robot::SerialArm).

#include <Eigen/Core>
#include <string>

#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

/// JSON object: model, dof, q, qd, M, C (null when the model has no Coriolis matrix), c, g,
/// M_inverse, coupling (a list of {i, j, value} for i != j, 0-based), M_eigenvalues
/// (ascending). InputError when q or qd has the wrong size or is not finite; NumericalError
/// when M(q) is not positive definite.
std::string ManipulatorTermsJson(const Manipulator& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
