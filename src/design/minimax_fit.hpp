#pragma once
/// @file
/// Minimax fits of fuzzy systems to a model term on samples, as LPs / SOCPs for the LMI core
/// (lmi::BarrierSolver): y_ik ~ theta_i^T b_ik for joints i and samples k, with theta inside
/// a projection set (the ball |Theta| <= R of (11), or per-joint element boxes [lo_i, hi_i]
/// of paper-notes 8). Used by the fits over the operating envelope (design/envelope_fits.hpp).
///
/// Internal: the LP rows are written in SDPA form, sum_j x_j F_j - F_0 >= 0, variables 1-based.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"

namespace fzlmi::design::internal {

/// One joint's samples: target y_k and basis values b_k (row k of `basis`).
struct FitSamples {
  Eigen::VectorXd y;
  Eigen::MatrixXd basis;  ///< samples x rules
};

/// The set theta is constrained to.
enum class FitSet {
  kFree,  ///< no projection set (bounded by |theta_j| <= free_bound so the LP has an optimum)
  kBall,  ///< |Theta|_F <= radius over all joints together (projection (11))
  kBox,   ///< every element of theta_i in [lo_i, hi_i] (element-wise projection, per joint)
};

struct FitSetSpec {
  FitSet set = FitSet::kFree;
  double radius = 0.0;
  Eigen::VectorXd lo, hi;  ///< kBox: per joint
  double free_bound = 0.0; ///< kFree: the bound on every element
};

struct FitSolution {
  std::vector<Eigen::VectorXd> theta;  ///< per joint, exactly inside the set (clamped / scaled)
  lmi::SolverStatus status = lmi::SolverStatus::kOptimal;
  int iterations = 0;
  /// kSmallestSet only: the set that admits the errors (kBall: radius; kBox: lo, hi).
  double radius = 0.0;
  Eigen::VectorXd lo, hi;
};

/// minimise t s.t. |y_ik - theta_i^T b_ik| <= w_i t for every joint and sample, theta in
/// `set` (w = `weight`, one per joint, > 0; empty: all 1). With w_i the joints' own minimax
/// errors, t* <= 1 says the set holds a theta that reaches every joint's minimax at once.
/// NumericalError when the LMI core ends without a usable point or the set is empty.
FitSolution SolveMinimaxFit(const std::vector<FitSamples>& samples, const FitSetSpec& set,
                            const lmi::BarrierSolverOptions& solver, const Eigen::VectorXd& weight = {});

/// The smallest set of `set`'s kind that admits |y_ik - theta_i^T b_ik| <= cap_i for every
/// sample: kBall the smallest radius; kBox the smallest enlargement [lo', hi'] of the given
/// boxes (lo' <= lo, hi' >= hi, minimising the sum of widths; lo' is not kept > 0). kFree: InputError.
FitSolution SolveSmallestSet(const std::vector<FitSamples>& samples, const Eigen::VectorXd& cap, const FitSetSpec& set,
                             const lmi::BarrierSolverOptions& solver);

/// max_k |y_k - theta^T b_k| and its sample index.
double MaxSampleError(const FitSamples& s, const Eigen::VectorXd& theta, int* where = nullptr);

/// Adds v at (row, row) of variable `var`'s coefficient of an LP block.
void AddDiagonalEntry(lmi::SdpBlock* b, int var, int row, double v);
/// Sorts a block's coefficients by variable (what SdpBlock requires).
void SortCoefficients(lmi::SdpBlock* b);
/// The second-order cone |theta| <= s as the LMI [[s I, theta], [theta^T, s]] >= 0 over the
/// variables 1..thetas: s is variable s_var, or the constant `radius` when s_var == 0.
lmi::SdpBlock BallBlock(int thetas, int s_var, double radius, const std::string& label);

}  // namespace fzlmi::design::internal
