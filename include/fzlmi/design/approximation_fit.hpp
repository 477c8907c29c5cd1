#pragma once
/// @file
/// The approximation errors eps_i of the fuzzy estimates of g_ii (Assumption 1 of the
/// paper, the diagonal of H in paper-notes item 6), computed instead of assumed: the
/// minimax fit of g-hat_i(q | theta_i) = theta_i^T psi_i(q) to the model's
/// g_ii(q) = [M^-1(q)]_ii over a sampled operating region,
///
///   eps_i = min_{theta_i in Omega_g} max_k |g_ii(q_k) - theta_i^T psi_i(q_k)|,
///
/// a linear program (an SOCP under the Frobenius reading) solved by the LMI core
/// (lmi::BarrierSolver, diagonal blocks). The paper's theta*_g of section 3 is the
/// unconstrained argmin of the sup; the Lyapunov argument with projection needs theta*
/// inside the projection set Omega_g (the projection terms are <= 0 only then), so the
/// constrained fit is the one used and the unconstrained one is reported beside it
/// (docs/derivation.md, "The approximation errors"). eps0_i is then re-measured with the
/// fitted theta on a finer grid of the region: the value used is that re-measured maximum,
/// computed from theta directly, never the solver's objective.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/control/projection.hpp"
#include "fzlmi/design/approximation_error.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct ApproximationFitOptions {
  /// The region Omega_g of q (one entry per joint; q_min = q_max holds the joint there).
  Eigen::VectorXd q_min, q_max;
  /// Samples per joint of the fit grid (uniform, both ends included).
  int samples = 9;
  /// The re-measure grid has recheck_refine (samples - 1) + 1 points per joint and
  /// contains the fit grid.
  int recheck_refine = 4;
  /// Omega_g: elements of theta in [g_m, g_M] (elementwise) or |Theta_g| <= g_M with
  /// elements >= g_m (Frobenius, all joints together, (12) and (14) as printed).
  double g_m = 0.0, g_M = 0.0;
  /// Element-wise reading, per joint (paper-notes 8): elements of theta_i in
  /// [g_m_joint(i), g_M_joint(i)]; both empty: [g_m, g_M] for every joint. A joint with
  /// g_m_joint(i) == g_M_joint(i) has the one theta_i = g_m_joint(i) 1 (no LP is solved).
  Eigen::VectorXd g_m_joint, g_M_joint;
  control::ThetaGBound theta_g_bound = control::ThetaGBound::kElementwise;
  lmi::BarrierSolverOptions solver;

  double GLower(int i) const { return control::JointBound(g_m_joint, g_m, i); }
  double GUpper(int i) const { return control::JointBound(g_M_joint, g_M, i); }
  bool IsValid(std::string* why) const;
};

/// Fits every joint's g-hat_i to the model (InputError for invalid options or a robot /
/// rule base mismatch; NumericalError when the LMI core fails on the fit, or when
/// Omega_g is empty). Deterministic.
ApproximationErrorReport FitApproximationError(const robot::Manipulator& model, const fuzzy::FuzzyRuleBases& bases,
                                               const ApproximationFitOptions& options);

/// The error g_ii(q) - theta_i^T psi_i(q) of one joint at q (what the fit minimises).
double ApproximationError(const robot::Manipulator& model, const fuzzy::FuzzyRuleBases& bases, int joint,
                          const Eigen::VectorXd& theta, const Eigen::VectorXd& q);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
