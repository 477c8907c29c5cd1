#pragma once
/// @file
/// Certification of a stability condition over an uncertainty set, and the certificate
/// it produces (what `fzlmi certify` writes as certificate.json).
///
/// Two routes: `synthesis` finds (P, P0) with the largest SPEC margin t* by the LMI core;
/// `lyapunov` is the paper's route: P, P0 from (13)/(44) for the given Q, Q0, then the
/// condition is checked over the set. Either way the certificate is checked again by
/// re-assembling every block from the problem data at (P, P0), on finer sets and random
/// samples, and the scale margin s* says which factor on the set is certified.

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

#include "fzlmi/design/approximation_error.hpp"
#include "fzlmi/design/certificate_status.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/margins.hpp"
#include "fzlmi/design/ultimate_bounds.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

enum class Route { kSynthesis, kLyapunov };
const char* ToString(Route r);
/// "synthesis" | "lyapunov"; otherwise InputError "WHAT: expected synthesis or lyapunov, got 'TEXT'".
Route ParseRoute(const std::string& text, const std::string& what = "route");

struct CertifyOptions {
  Condition condition = Condition::kObd;
  Route route = Route::kSynthesis;
  /// Factor on the set that is asked to be certified.
  double scale = 1.0;
  /// Q, Q0 of (13)/(44) for the lyapunov route (2n x 2n SPD).
  Eigen::MatrixXd Q, Q0;
  ScaleMarginOptions scale_margin;  ///< its active_set also serves the margin solve
  /// A margin t* <= this is "not strictly feasible".
  double margin_tolerance = 1e-7;
  bool IsValid(std::string* why) const;
};

/// One point of a set, for reports.
struct PointReport {
  int index = -1;  ///< 0-based in its set
  std::string set;
  std::vector<std::string> names;
  std::vector<double> coords;
  double min_eigenvalue = 0.0;  ///< of the condition at the certificate
};

/// A re-check of the certificate on another set.
struct RecheckReport {
  std::string set;
  int points = 0;
  double min_eigenvalue = 0.0;
  PointReport worst;
  bool passed = false;
};

struct Certificate {
  /// Decided by DecideCertificateStatus. A scaled-set condition rests on premises the config
  /// asserts (eps0, omega0, q0): it is never "certified"; only the envelope conditions
  /// (envelope_certificate.hpp) certify the real loop.
  CertificateStatus status = CertificateStatus::kNotCertified;
  std::vector<std::string> reasons;  ///< why not (empty when the condition holds)
  Condition condition = Condition::kObd;
  std::string condition_form;  ///< which form ran (printed or derived), in words
  Route route = Route::kSynthesis;
  UncertaintyMode mode = UncertaintyMode::kGrid;
  std::string set;             ///< the set's description
  int points = 0;
  double scale = 1.0;
  double margin = 0.0;         ///< t*: SPEC margin (synthesis) or min eigenvalue / max(|P|, |P0|) (lyapunov)
  double min_eigenvalue = 0.0; ///< smallest eigenvalue of the condition over the set at (P, P0)
  double scale_margin = 0.0;   ///< s*
  double scale_margin_upper = 0.0;
  std::string scale_method;
  int solves = 0;      ///< margin problems solved
  int sdp_solves = 0;  ///< SDP solves (active-set rounds included)
  std::string solver;
  Eigen::MatrixXd P, P0;
  Eigen::MatrixXd K, L;        ///< n x 2 gains (rows [kp kd], [l1 l2])
  PointReport worst_point;
  struct Verification {
    std::string method;
    double min_eigenvalue = 0.0;  ///< verified lower bound, smallest over P, P0 and every condition block
    double estimate = 0.0;        ///< floating-point smallest eigenvalue of the same blocks
    int blocks = 0;
    bool passed = false;
  } verification;
  std::vector<RecheckReport> rechecks;
  UltimateBounds bounds;
  BoundInputs bound_inputs;
  std::vector<std::string> assumptions;
  /// Where eps0 came from (certify attaches it; Certify() leaves source "given").
  ApproximationErrorReport approximation_error;
  std::vector<std::pair<double, double>> scale_history;  ///< (s, t*) per solve
  std::vector<double> point_eigenvalues;                 ///< per point of the set (for plots)
  std::vector<double> point_coupling;                    ///< H_12 per point (for plots; n >= 2)
};

/// The verdict rule, the one `fzlmi certify` and `fzlmi design` both apply (Certify calls it):
/// appends to `c->reasons` every check that fails (t* not above the tolerance on the synthesis
/// route, the verification, a re-check, s* below the asked factor) and sets `c->status`:
/// kNotCertified with any reason, else kScaledDiagnostic when the factor is not 1, else
/// kConditionHolds. Reasons already in `c` (e.g. the model's violations) count too.
void DecideCertificateStatus(const CertifyOptions& options, Certificate* c);

/// Certifies `set` for `gains`. `rechecks` are further sets (finer grid, random samples)
/// the certificate is checked on; `extra_reasons` (e.g. violated assumptions) make the
/// result not certified and are listed. Throws NumericalError when the solver or a
/// Lyapunov solve fails, InputError on inconsistent input.
Certificate Certify(const LambdaSet& set, const Gains& gains, const BoundInputs& bounds, const CertifyOptions& options,
                    const MarginSolver& solver, const std::vector<LambdaSet>& rechecks,
                    const std::vector<std::string>& extra_reasons);

/// certificate.json text (stable key names, docs/config.md "certificate.json").
std::string CertificateToJson(const Certificate& c);
/// Reads certificate.json text back; InputError naming the key on malformed input.
Certificate CertificateFromJson(const std::string& text);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
