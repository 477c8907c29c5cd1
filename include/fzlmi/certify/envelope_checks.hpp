#pragma once
/// @file
/// The checks an envelope campaign makes at every sample of a run against what an envelope
/// certificate claims (docs/verification.md, "Envelope certificates"). Each has a ratio
/// observed / certified (> 1 + tolerance: violated), and the worst ratio of a run is kept with
/// its time:
///  - the invariant ellipsoid, for every t: `invariant_set` V1(z) <= 1, `invariant_e`
///    |e| <= e_bound, `invariant_z` |z| <= z_bound (observer loop), `invariant_reach`
///    |e_q,i| <= e_q_reach_i and |e_qd,i| <= e_qd_reach_i, `invariant_u` |u| <= u_bound;
///  - the ultimate ellipsoid at the level it guarantees at t,
///    c(t) = 1 + max(V2(z(0)) - 1, 0) exp(-alpha2 t): `ultimate_set` V2(z(t)) <= c(t) (not at
///    t = 0 when V2(z(0)) > 1, where it holds with equality by definition),
///    `ultimate_e` |e| <= e_bound sqrt(c(t)), `ultimate_u` |u| <= d_max (q0 + f_M + k_reach sqrt(c(t)));
///  - the envelope: `position` q(t) in the position box (|q_i - centre_i| / half-width_i),
///    `velocity` |qd_i| / qd_max_i;
///  - every premise of the argument, from the run's actual values: `premise_G11`,
///    `premise_G12`, `premise_G22` (G_ij(q) in the hull of the cells' enclosures, as
///    |G_ij - mid| / radius), `premise_G_cell` (G(q) inside the enclosure of the cell holding
///    q, the best of the cells holding it when q lies on a cell face; +inf when no cell holds
///    q), `premise_drift` |F + d| / sup |F + d|, `premise_input_gain_norm` |G D|_2 / its bound,
///    `premise_reference_acceleration` |qdd_r| / q0, `premise_fuzzy_estimate` |f-hat| / f_M,
///    `premise_g_hat` max_i max(g-hat_i / g_M,i, g_m,i / g-hat_i) (the raw theta_g,i^T psi_i,
///    before the control law's clamp), `premise_disturbance` |a| / a0 with
///    a = F + d + G D (qdd_r - f-hat), D = diag(1/g-hat_i) (the clamped g-hat the law divides by);
///    when the certificate states its approximation fits (informational, design/envelope_fits.hpp):
///    `premise_fit_f` max_i |F_i - theta_f,i*^T phi_i(x)| / eps_f,i and `premise_fit_g`
///    max_i |g_ii - theta_g,i*^T psi_i(q)| / eps_g,i at the true state, eps the enclosed sups;
///  - the decrease inequalities, pointwise: `invariant_decrease` and `ultimate_decrease`,
///    (dV/dt + alpha V) / (beta_a |a|^2 / a0^2 + beta_r |r|^2 / q0^2) with dV/dt = 2 z^T P z-dot
///    and z-dot from the loop's own derivatives (x-dot, x-hat-dot and the reference's), never
///    from the certificate's model of them (the r part only when q0 > 0).
/// Besides the checks, a diagnostic: the largest relative residual between that z-dot and the
/// certificate's error dynamics A_cl(E) z + B_a a + B_r r at the run's actual E = G D - I
/// (the derivation's model of the loop, docs/derivation.md; not a claim, so not a check).

#include <Eigen/Core>
#include <array>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "fzlmi/certify/checks.hpp"
#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

enum class EnvelopeCheck {
  kInvariantSet,
  kInvariantError,
  kInvariantState,
  kInvariantReach,
  kInvariantInput,
  kUltimateSet,
  kUltimateError,
  kUltimateInput,
  kPosition,
  kVelocity,
  kPremiseG11,
  kPremiseG12,
  kPremiseG22,
  kPremiseGCell,
  kPremiseDrift,
  kPremiseInputGainNorm,
  kPremiseReferenceAcceleration,
  kPremiseFuzzyEstimate,
  kPremiseGHat,
  kPremiseDisturbance,
  kPremiseFitF,
  kPremiseFitG,
  kInvariantDecrease,
  kUltimateDecrease,
};
inline constexpr int kEnvelopeCheckCount = 24;
/// "invariant_set", ..., "ultimate_decrease" (the names above).
const char* ToString(EnvelopeCheck c);
EnvelopeCheck EnvelopeCheckFromIndex(int i);
/// What the ratio of the check is (for the reports).
const char* Meaning(EnvelopeCheck c);

/// What an envelope certificate claims, in the numbers the checks need: taken from the
/// certificate recomputed from the config (design::CheckEnvelopeCertificate), never from the
/// file's own numbers.
struct EnvelopeClaims {
  design::EnvelopeLoop loop = design::EnvelopeLoop::kStateFeedback;
  int n = 2;
  design::EllipsoidClaim invariant, ultimate;
  design::OperatingEnvelope envelope;
  std::vector<robot::InputMatrixCell> cells;
  robot::Interval hull[2][2];             ///< hull of the cells' G
  Eigen::VectorXd g_m, g_M;               ///< per joint
  double f_M = 0.0;
  double a0 = 0.0, q0 = 0.0;
  double drift = 0.0;                     ///< the `drift` premise: sup |F + d|
  double input_gain_norm = 0.0;           ///< the `input_gain_norm` premise: sup |G D|_2
  Eigen::MatrixXd K, L;                   ///< gains (n x 2): the observer's L for x-hat-dot
  /// The certificate's approximation fits (absent: the fit checks do not apply), and the
  /// rule bases they are about (the config's: set by the caller, e.g. EnvelopeVerifier).
  std::optional<design::EnvelopeFits> fits;
  std::shared_ptr<const fuzzy::FuzzyRuleBases> bases;
  /// The fit checks apply: fits and bases are both there.
  bool HasFits() const { return fits.has_value() && bases != nullptr; }
  /// Relative tolerance of every comparison (rounding of the integrator and of the checks).
  double tolerance = 1e-9;

  /// From a certified certificate. InputError when it is not certified, not for two joints,
  /// or misses a premise the checks need.
  static EnvelopeClaims From(const design::EnvelopeCertificate& c);
  int z_size() const { return loop == design::EnvelopeLoop::kObserver ? 4 * n : 2 * n; }
  /// c(t) = 1 + max(v0 - 1, 0) exp(-alpha2 t) for V2(z(0)) = v0.
  double UltimateLevel(double v0, double t) const;
};

/// One sample of a run, as the checks see it (the two-link arm: n = 2, interleaved states).
struct EnvelopeSample {
  double t = 0.0;
  Eigen::Vector4d x, x_hat, x_r;  ///< states and the reference's (q_r,i, qd_r,i)
  Eigen::Vector2d qdd_r, u, f_hat, g_hat_raw, g_hat;
  Eigen::Matrix2d G;              ///< the plant's M^-1(q)
  Eigen::Vector2d F, d;           ///< the plant's F and d at (q, qd)
};

/// The diagnostic of a run or a campaign: the largest relative residual of the error model.
struct ModelResidual {
  double worst = 0.0;  ///< max |z-dot - A_cl(E) z - B_a a - B_r r| / max(|z-dot|, |A_cl z|, ...)
  double time = 0.0;
  int run = -1;
};

/// Per-run accumulation of every check. Allocation-free per sample.
class EnvelopeRunChecker {
 public:
  /// `z0` is z(0) = (x-bar(0), e(0)) (observer) or e(0).
  EnvelopeRunChecker(const EnvelopeClaims& claims, const Eigen::VectorXd& z0);
  ~EnvelopeRunChecker();
  EnvelopeRunChecker(EnvelopeRunChecker&&) noexcept;

  void Observe(const EnvelopeSample& s);
  /// The run's worst of each check (index = EnvelopeCheck).
  const std::array<CheckWorst, kEnvelopeCheckCount>& worst() const { return worst_; }
  bool violated() const;
  /// The ratio of check `c` at the last sample.
  double last_ratio(EnvelopeCheck c) const { return last_[static_cast<size_t>(c)]; }
  /// V1, V2 and the ultimate level at the last sample (for traces).
  double last_v1() const { return v1_; }
  double last_v2() const { return v2_; }
  double last_level() const { return level_; }
  double v2_initial() const { return v2_0_; }
  const ModelResidual& residual() const { return residual_; }

 private:
  void Record(EnvelopeCheck c, double ratio, double t);
  const EnvelopeClaims& claims_;
  int zn_;
  // The ellipsoids and the error model in fixed-size types of the loop's z (4 or 8 entries),
  // so that a sample allocates nothing and runs no general matrix-vector kernel.
  struct Model;
  std::unique_ptr<const Model> model_;
  double v2_0_ = 0.0, v1_ = 0.0, v2_ = 0.0, level_ = 1.0;
  // The cells as a product grid (joint 1 slowest) when they are one: the distinct q intervals
  // of each joint, sorted, and the cell of each pair.
  std::vector<robot::Interval> grid_[2];
  std::vector<int> cell_of_;
  bool grid_ok_ = false;
  std::array<CheckWorst, kEnvelopeCheckCount> worst_{};
  std::array<double, kEnvelopeCheckCount> last_{};
  ModelResidual residual_;
  fuzzy::FuzzyRuleBases::Values fit_values_;  // the fit checks' basis values (preallocated)
};

/// |x - mid| / radius of [lo, hi] (0 inside at the centre, 1 at an end; a point interval:
/// 0 at the point, +inf elsewhere).
inline double IntervalRatio(double x, const robot::Interval& iv) {
  const double mid = 0.5 * (iv.lo + iv.hi), rad = 0.5 * (iv.hi - iv.lo), d = x > mid ? x - mid : mid - x;
  if (rad > 0.0) return d / rad;
  return d > 0.0 || d != d ? std::numeric_limits<double>::infinity() : 0.0;
}

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
