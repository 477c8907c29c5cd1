#pragma once
/// @file
/// Where the bound eps0 on the approximation errors of the fuzzy estimates of g_ii came
/// from (Assumption 1 of the paper; the diagonal of H, paper-notes item 6), as recorded in
/// certificate.json under "approximation_error" (design/approximation_fit.hpp computes it).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Where eps0 came from: given (eps0 from the config), fitted (FitApproximationError), spec_grid
/// (SPEC's [-0.1, 0.1]), not_recorded (read from a certificate.json older than the record).
enum class ApproximationSource { kGiven, kFitted, kSpecGrid, kNotRecorded };
const char* ToString(ApproximationSource s);  ///< given | fitted | spec_grid | not_recorded
/// InputError "WHAT: expected given, fitted, spec_grid or not_recorded, got 'TEXT'" otherwise.
ApproximationSource ParseApproximationSource(const std::string& text, const std::string& what);

/// Where eps0 came from and, for a fitted one, what the fit found, per joint.
/// Unknown in certificates written before this record existed (source "not_recorded").
struct ApproximationErrorReport {
  ApproximationSource source = ApproximationSource::kGiven;
  Eigen::VectorXd eps0;  ///< the bound the set uses
  // The rest only for source kFitted.
  std::string method;            ///< how it was computed, in words
  std::string theta_g_bound;     ///< elementwise | frobenius
  Eigen::VectorXd q_min, q_max;  ///< the region
  int fit_points = 0, recheck_points = 0;
  Eigen::VectorXd eps_fit;            ///< max error of the fitted theta on the fit grid
  Eigen::VectorXd eps_recheck;        ///< the same on the re-measure grid (= eps0)
  Eigen::VectorXd eps_unconstrained;  ///< the paper's argmin without Omega_g (fit grid)
  std::vector<Eigen::VectorXd> theta; ///< theta*_g,i per joint
  std::vector<Eigen::VectorXd> worst_q;  ///< where joint i's re-measured error is largest
  std::string solver_status;          ///< the LMI core's status of the constrained fit
  int iterations = 0;
};

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
