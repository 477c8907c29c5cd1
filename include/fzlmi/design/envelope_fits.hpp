#pragma once
/// @file
/// The best approximation errors of the controller's fuzzy systems over the operating
/// envelope, with Theta* constrained to the projection sets (Assumption 1 and (7) of the
/// paper, computed instead of assumed):
///
///   f: F_i(x) = [-M^-1 (c + g + tau_c)]_i ~ theta_f,i^T phi_i(x),  |Theta_f|_F <= f_M (11);
///   g: g_ii(q) = [M^-1(q)]_ii     ~ theta_g,i^T psi_i(q),  theta_g,i in [g_m,i, g_M,i] (12), (14),
///
/// over the envelope's position box, velocity box and parameter box (masses, lengths, payload
/// and tau_c's coefficients: one Theta* for every plant of the box, as (7) needs). F is (2)'s:
/// it holds tau_c; d = -M^-1 tau_d is not part of f, it enters omega = eps + d (8).
///
/// Informational: the envelope argument ((E2) of docs/derivation.md) credits the adaptation
/// with nothing, so the verdict does not use these. They say how well the paper's structure
/// can represent this robot over this envelope, and whether the controller's own bounds can
/// contain a minimax Theta* (a named finding with the bound that would).
///
/// How: the constrained minimax fit on samples (a state grid times the parameter box's
/// centre and the ends of its axes; an SOCP for f, an LP per joint for g, solved by the LMI core); the
/// same fit without the projection set; if the constrained one is worse, the smallest
/// projection set that reaches the unconstrained error (the bound that would meet it). The
/// error of the fitted theta is then enclosed over the whole box (states and parameters) by
/// branch and bound in ball arithmetic: eps upper is valid at every point, eps lower is
/// attained (docs/derivation.md, "Approximation errors over the envelope").

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/design/envelope.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct ControllerBounds;

/// sup over the envelope box of |y_i - theta_i^T b_i| at the fitted theta, per joint.
struct FitErrorBound {
  double lower = 0.0;  ///< attained at `witness` (rounded down)
  double upper = 0.0;  ///< valid at every point of the box (ball arithmetic)
  /// The point of `lower`: the state (q_1..q_n, qd_1..qd_n; g: positions only) then the
  /// parameters (m1, m2 + payload, l1, l2, viscous[0..1], amplitude[0..1], frequency[0..1]).
  Eigen::VectorXd witness;
  int boxes = 0;
  bool converged = false;  ///< the relative gap was reached within the budget
};

/// The fit of one fuzzy system (f or g) over the envelope.
struct TermFit {
  std::string term;            ///< "f" | "g"
  std::string projection_set;  ///< the set theta was kept in, in words ("|Theta_f| <= f_M = 2")
  std::vector<Eigen::VectorXd> theta;  ///< the constrained minimax theta_i per joint
  Eigen::VectorXd eps_samples;         ///< max error of theta on the fit samples, per joint
  std::vector<FitErrorBound> eps;      ///< the enclosed sup of theta's error, per joint
  Eigen::VectorXd eps_unconstrained;   ///< the minimax error without the projection set (samples)
  /// The constrained fit reaches the unconstrained error on the samples (within the
  /// tolerance): the projection set contains a minimax Theta*.
  bool contains_minimax = true;
  /// The smallest set of the same kind that reaches it, i.e. the bound that would meet it
  /// (f: the radius; g: per-joint [lower_i, upper_i] around [g_m,i, g_M,i]); the
  /// controller's own bounds when they contain it. For f the joints count together: the
  /// fit inside the ball minimises the larger of the joints' errors relative to their own
  /// minimax errors (eps_unconstrained).
  double radius_needed = 0.0;
  Eigen::VectorXd lower_needed, upper_needed;
  int samples = 0;  ///< per joint
  std::string solver_status;
  int iterations = 0;
};

struct EnvelopeFits {
  TermFit f, g;
  std::string method;  ///< how, in words
};

/// Options of FitOverEnvelope (config `certify.fits`, docs/config.md).
struct EnvelopeFitOptions {
  /// Samples per state variable of the fit grid (positions and velocities, both ends
  /// included), times the parameter box's centre and the two ends of each of its axes.
  int samples = 4;
  /// Branch and bound of each joint's error: stop at (upper - lower) <= relative_gap upper,
  /// or after max_boxes evaluations (the upper bound stays valid; converged says which).
  double relative_gap = 0.05;
  int max_boxes = 10000;
  /// Threads for the enclosures (0: the machine's cores); the results do not depend on it.
  int threads = 0;
  /// "Contains a minimax Theta*": constrained error <= (1 + tolerance) unconstrained + 1e-9.
  double tolerance = 1e-3;
  lmi::BarrierSolverOptions solver;
  bool IsValid(std::string* why) const;
};

/// The fits of f and g over `envelope` for the controller's bounds (f_M, per-joint g_m,i,
/// g_M,i, element-wise). Throws InputError for invalid options or rule bases that are not
/// the robot's; NumericalError when the LMI core fails or an enclosure cannot be completed
/// (naming the box). Deterministic.
EnvelopeFits FitOverEnvelope(const OperatingEnvelope& envelope, const fuzzy::FuzzyRuleBases& bases,
                             const ControllerBounds& controller, const EnvelopeFitOptions& options);

/// What a given theta gives (a certificate's claim, checked without trusting it): its largest
/// error on the fit samples and the enclosure of its error over the box, measured exactly as
/// FitOverEnvelope measures its own theta. InputError for a theta that does not fit the rule
/// bases, invalid options or term ("f" | "g").
struct ThetaErrors {
  Eigen::VectorXd eps_samples;
  std::vector<FitErrorBound> eps;
};
ThetaErrors ErrorsOfTheta(const OperatingEnvelope& envelope, const fuzzy::FuzzyRuleBases& bases, const std::string& term,
                          const std::vector<Eigen::VectorXd>& theta, const EnvelopeFitOptions& options);

/// theta lies in the term's projection set: f, |Theta_f|_F <= f_M; g, every element of
/// theta_g,i in [g_m,i, g_M,i]. False with the reason otherwise.
bool InProjectionSet(const std::string& term, const std::vector<Eigen::VectorXd>& theta,
                     const ControllerBounds& controller, std::string* why);

/// The named findings of the fits (a projection set that cannot contain a minimax Theta*,
/// with the bound that would): what certify appends to EnvelopeCertificate::findings.
std::vector<std::string> FitFindings(const EnvelopeFits& fits, const ControllerBounds& controller);

namespace internal {
/// The fit error y_i - theta_i^T b_i of one joint at one point (the state, q then qd, and the
/// ten parameters of FitErrorBound::witness), evaluated in balls at `bits` of precision: what the
/// enclosure bounds (tests compare it with dense sampling and higher precision).
/// Returns [lower, upper] of the ball.
std::pair<double, double> FitErrorAt(const OperatingEnvelope& envelope, const fuzzy::FuzzyRuleBases& bases,
                                     const std::string& term, int joint, const Eigen::VectorXd& theta,
                                     const Eigen::VectorXd& point, long bits);
}  // namespace internal

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
