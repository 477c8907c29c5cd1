#pragma once
/// @file
/// The SPEC families sf / ob57 / obd (../shared/bench/SPEC.md) as LMI problems in the
/// exchange form of the LMI core (fzlmi/lmi/sdp_problem.hpp):
///
///   maximise t  s.t.  P - tI >= 0, [P0 - tI >= 0,] I - P >= 0, [I - P0 >= 0,]
///                     M_k(P, P0) - t J >= 0 for every point k of the set,
///
/// with the variables in SPEC's order: the upper-triangle entries of P (row-major),
/// then those of P0 (observer conditions), then t; c = (0, ..., 0, -1). Blocks appear
/// in exactly this order (normalisation blocks, then the points in the set's order).

#include <Eigen/Core>

#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct MarginProblemOptions {
  /// Factor s on the uncertainty set: Lambda_k = s H_k D_k (and Delta_k scaled alike).
  double scale = 1.0;
  /// Adds one block for the nominal point (Lambda = Delta = 0) after the points; used by
  /// the scale margin so that a certificate at s certifies every factor in [0, s].
  bool nominal_block = false;
};

/// Labels of the normalisation blocks of the margin problem: P - tI >= 0 and I - P >= 0 (and
/// the same for P0). The upper ones only fix the scale of (P, P0): a certificate claims
/// nothing about them, so its verification finds and skips them by these labels.
inline constexpr const char* kLowerNormalisationP = "P - tI";
inline constexpr const char* kLowerNormalisationP0 = "P0 - tI";
inline constexpr const char* kUpperNormalisationP = "I - P";
inline constexpr const char* kUpperNormalisationP0 = "I - P0";
/// True for the blocks labelled kUpperNormalisationP or kUpperNormalisationP0.
bool IsUpperNormalisationBlock(const lmi::SdpBlock& block);

/// The margin problem of `condition` over `set` for `gains`. Throws InputError when the
/// set's n differs from the gains' n or the set is empty.
lmi::SdpProblem BuildMarginProblem(Condition condition, const LambdaSet& set, const Gains& gains,
                                   const MarginProblemOptions& options);

/// SPEC's problem exactly: BuildMarginProblem without the nominal block.
lmi::SdpProblem BuildSpecFamily(Condition condition, const LambdaSet& set, const Gains& gains, double scale = 1.0);

/// Number of decision variables: n(2n+1) + 1 (sf) or 2n(2n+1) + 1.
int SpecNumVars(Condition condition, int n);

/// The Lyapunov matrices and margin read back from a solution vector x (0-based, SPEC order).
struct SpecVariables {
  Eigen::MatrixXd P;
  Eigen::MatrixXd P0;  ///< empty for sf
  double t = 0.0;
};
SpecVariables UnpackSpecVariables(Condition condition, int n, const Eigen::VectorXd& x);
/// The inverse of UnpackSpecVariables.
Eigen::VectorXd PackSpecVariables(Condition condition, const SpecVariables& v);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
