#pragma once
/// @file
/// Local refinement of gains and Lyapunov matrices together (issue 4, item 5): the
/// bilinear matrix inequality problem
///
///   maximise t  over (log K, log L, P, P0, t)
///   s.t.  M_k(K, L, P, P0; sigma) - t J > 0 at every kept point k and at the nominal
///         point, P - t I > 0, I - P > 0 (and P0 - t I > 0, I - P0 > 0 for observer
///         conditions),
///
/// with M_k the condition of fzlmi/design/condition.hpp at the factor sigma and J its
/// margin matrix (SPEC's normalisation, fzlmi/design/spec_family.hpp). It is solved by
/// Ipopt on the log-det barrier function
///
///   phi_mu(z) = -t - (mu / m) sum_blocks log det(block(z)),  m = total order of the blocks,
///
/// for a decreasing sequence of mu (warm-started), with the exact gradient
/// d log det B = tr(B^-1 dB): for a term U X V of a condition, dB/dX contributes
/// 2 U^T B^-1 V^T; every condition is affine in the gains (K, L enter Ac, A0 and
/// Lambda K linearly), so dB/dg_q = B(g + h e_q) - B(g) divided by h exactly, and
/// dB/d log g_q = g_q dB/dg_q. The Hessian is exact too (Value with `hess`).
///
/// Nothing Ipopt reports is trusted: the caller re-evaluates the refined gains with the
/// LMI core (GainEvaluator) and keeps them only where the certified value improves.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/gain_search.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The barrier function of the bilinear problem and its gradient (exposed for tests).
/// Variables z = (log gains of `map`, upper triangle of P row-major, [of P0,] t).
class BmiBarrierProblem {
 public:
  /// `set` holds the points kept (the nominal point is added); factor `scale` = sigma.
  BmiBarrierProblem(Condition c, const LambdaSet& set, const LogGainMap& map, double scale);

  int num_vars() const { return num_gains_ + (obs_ ? 2 : 1) * tri_ + 1; }
  int num_gains() const { return num_gains_; }
  Eigen::VectorXd Pack(const Gains& g, const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0, double t) const;
  void Unpack(const Eigen::VectorXd& z, Gains* g, Eigen::MatrixXd* P, Eigen::MatrixXd* P0, double* t) const;

  /// phi_mu(z) and (when grad is not null) its gradient. False when a block is not
  /// positive definite (phi = +inf there).
  bool Value(const Eigen::VectorXd& z, double mu, double* f, Eigen::VectorXd* grad) const;
  /// The same with the exact Hessian (dense, symmetric) when `hess` is not null:
  /// d2 log det B = -tr(B^-1 dB_a B^-1 dB_b) + tr(B^-1 d2B_ab), the second derivatives of
  /// B being those of log g_q alone and of (log g_q, P_ij) (B is affine in g and in P, P0).
  bool Value(const Eigen::VectorXd& z, double mu, double* f, Eigen::VectorXd* grad, Eigen::MatrixXd* hess) const;
  /// The smallest eigenvalue over every block at z (> 0: strictly feasible).
  double MinBlockEigenvalue(const Eigen::VectorXd& z) const;

 private:
  void Blocks(const Gains& g, const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0, double t,
              std::vector<Eigen::MatrixXd>* out) const;
  Condition c_;
  const LambdaSet& set_;
  const LogGainMap& map_;
  double scale_;
  bool obs_;
  int n_, num_gains_, tri_;
  Eigen::MatrixXd J_;
};

struct BmiRefinementOptions {
  /// Barrier weights of the successive Ipopt solves (each warm-started from the last),
  /// relative to the start's slack scale (the median smallest eigenvalue of the kept
  /// condition blocks): mu = weight * slack.
  std::vector<double> barrier_weights = {1e-1, 1e-2, 1e-3};
  int max_iterations = 60;  ///< Ipopt iterations per solve
  /// Points of the set kept in the problem: the ones with the smallest eigenvalue at the
  /// start certificate (0: all). The refined gains are re-certified on the whole set.
  int max_points = 48;
  bool IsValid(std::string* why) const;
};

struct BmiRefinementResult {
  bool ran = false;            ///< false when no strictly feasible start could be built
  std::string message;         ///< Ipopt's status of the last solve, or why not ran
  Gains gains;                 ///< refined gains (the start's when not ran)
  double start_t = 0.0;        ///< t of the strictly feasible start
  double final_t = 0.0;        ///< t at the end (Ipopt's value, not a certificate)
  int iterations = 0;          ///< Ipopt iterations over all solves
  int solves = 0;
};

/// Refines `gains` from the certificate (P, P0) (SPEC normalisation; P0 ignored for sf)
/// at factor `scale`. Never throws for a failed Ipopt solve (the result says so).
BmiRefinementResult RefineGainsBmi(Condition c, const LambdaSet& set, const LogGainMap& map, double scale,
                                   const Gains& gains, const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0,
                                   const BmiRefinementOptions& options);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
