#pragma once
/// @file
/// Margins of a stability condition over an uncertainty set:
/// - the LMI margin t* of the SPEC problem (maximise t; fzlmi/design/spec_family.hpp),
/// - the scale margin s*: the largest factor s on the set such that one (P, P0)
///   certifies every factor in [0, s] (the nominal loop included), to a tolerance.
///
/// For fixed (P, P0) every block is affine in s, C_k(s) = C0 + s C1_k, so the largest s
/// is a generalized eigenvalue: s(P, P0) = min_k 1 / lambda_max(C0^-1/2 (-C1_k) C0^-1/2)
/// (`FixedScaleMargin`). The synthesis s* over (P, P0) is quasi-convex and found either by
/// bisection on the feasibility of the margin problem or by the generalized-eigenvalue
/// (Dinkelbach) iteration s_{j+1} = s(argmax_t at s_j), Boyd-El Ghaoui-Feron-Balakrishnan
/// (1994) section 5.3; both to the tolerance asked, and they agree (tests/design).

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/sdp_problem.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The answer of an SDP solver to a margin problem (maximise t).
struct MarginSolution {
  enum class Status {
    kSolved,  ///< t* and x are the solver's optimum (t* may be <= 0: not strictly feasible)
    kFailed,  ///< the solver failed numerically (the caller maps this to NumericalError)
  };
  Status status = Status::kFailed;
  double t = 0.0;
  Eigen::VectorXd x;
  std::string solver;   ///< which solver answered
  std::string message;  ///< the solver's own report
};

/// Any SDP solver for margin problems (the LMI core's BarrierSolver in the product).
using MarginSolver = std::function<MarginSolution(const lmi::SdpProblem&)>;

/// Cutting-plane active set for margin problems over many points: solve on a subset,
/// check every point of the set exactly at the answer (eigenvalues of M_k(P, P0) - t J),
/// add the most violated points, repeat. The answer is the full problem's up to
/// `tolerance`: the returned t is the margin the returned (P, P0) has on every point.
struct ActiveSetOptions {
  bool enabled = true;
  int initial_points = 16;  ///< evenly spaced points of the set to start from
  int add_per_round = 8;    ///< most violated points added per round
  int max_rounds = 40;      ///< then the full problem is solved
  double tolerance = 1e-9;  ///< a point is satisfied when lambda_min(M_k - t J) >= -tolerance
};

/// The margin problem of BuildMarginProblem over the whole set, by the active set (or
/// directly when disabled or the set is small). `rounds` (optional) receives the number
/// of solves.
MarginSolution SolveMarginOverSet(Condition c, const LambdaSet& set, const Gains& gains,
                                  const MarginProblemOptions& problem, const MarginSolver& solver,
                                  const ActiveSetOptions& options, int* rounds = nullptr);

/// Smallest eigenvalue of each point's condition block at (P, P0) and scale s (no margin
/// term). P0 is ignored for sf.
std::vector<double> PointMinEigenvalues(Condition c, const LambdaSet& set, const LoopMatrices& m,
                                        const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0, double scale);

struct FixedScaleMargin {
  double s = 0.0;            ///< largest certified factor (0: the nominal block is not PD)
  int binding_point = -1;    ///< the point that limits it (-1: none, s = cap)
  bool nominal_pd = false;   ///< C0 > 0
  bool capped = false;       ///< s reached the cap
};
/// s(P, P0): the largest s with C0 + sigma C1_k > 0 for all sigma in [0, s] and every k,
/// capped at `cap`. Exact up to the eigenvalue computation.
FixedScaleMargin ComputeFixedScaleMargin(Condition c, const LambdaSet& set, const LoopMatrices& m,
                                         const Eigen::MatrixXd& P, const Eigen::MatrixXd& P0, double cap);

enum class ScaleMethod { kBisection, kGeneralizedEigenvalue };
const char* ToString(ScaleMethod m);

struct ScaleMarginOptions {
  ScaleMethod method = ScaleMethod::kGeneralizedEigenvalue;
  /// Width of the final bracket [s_lower, s_upper] asked for (absolute).
  double tolerance = 1e-4;
  /// A margin problem with t* <= this counts as infeasible (SPEC's accuracy).
  double margin_tolerance = 1e-7;
  /// Largest factor searched; s* >= s_max is reported as s_max with `capped`.
  double s_max = 1e3;
  /// Bisection: also raise the lower end to the exact s(P, P0) of each feasible solve.
  bool use_exact_lower = true;
  int max_solves = 200;
  ActiveSetOptions active_set;
  bool IsValid(std::string* why) const;
};

struct ScaleMarginResult {
  double s_star = 0.0;   ///< certified: (P, P0) below certifies every factor in [0, s_star]
  double s_upper = 0.0;  ///< no certificate found at s_upper (a bound up to the solver's accuracy)
  bool capped = false;
  SpecVariables certificate;  ///< (P, P0) certifying s_star (empty P when s_star = 0)
  int solves = 0;        ///< margin problems solved (each may be several active-set rounds)
  int sdp_solves = 0;    ///< SDP solves in all
  ScaleMethod method = ScaleMethod::kGeneralizedEigenvalue;
  /// (s tried, t* there) in order: the search history.
  std::vector<std::pair<double, double>> history;
};

/// The synthesis scale margin. Throws NumericalError when the solver fails, InputError
/// for invalid options.
ScaleMarginResult ComputeScaleMargin(Condition c, const LambdaSet& set, const Gains& gains,
                                     const MarginSolver& solver, const ScaleMarginOptions& options);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
