#pragma once
/// @file
/// What one campaign run simulates, drawn from what a certificate covers
/// (docs/verification.md, "Sampling"):
///  - the initial state x(0) in a box of the operating region and the initial estimate
///    x-hat(0) = x(0) - x-bar(0) with the estimation error x-bar(0) in its own box;
///  - a reference with |qdd_r(t)| <= q0 for every t: a set point, or a set point plus a sum
///    of sinusoids whose amplitudes are scaled so that the acceleration bound of the signal
///    (ReferenceSignal::AccelerationBound) is a drawn fraction of q0;
///  - each uncertainty case (none, tau_d, tau_c, both) in turn: run k has case k mod 4
///    (of the cases selected), so every case gets a quarter of the runs;
///  - the masses and lengths perturbed within a relative tolerance: inside the box, at one
///    of its vertices, or at the vertex and pose of the strongest coupling (for the two-link
///    arm g12 = -cos(q1 - q2) / (l1 l2 (m1 + m2 sin^2(q1 - q2))): largest at q1 - q2 = 0 or pi
///    with m1, l1, l2 at their lower ends), in turn by (k / 4) mod 3;
///  - kept inside what the certificate's set covers (ModelEnvelope, two-link arm): a draw
///    whose model leaves it is rejected and drawn again from the run's own stream (the
///    strongest-coupling runs are placed at the envelope's extreme, not beyond it); the run
///    records how many draws were rejected and why.
/// Everything is a function of (seed, k) (RunRandom), so a run is replayed from them alone.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "fzlmi/certify/reference_signal.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// How the model parameters of a run were drawn.
enum class PerturbationKind { kInterior, kVertex, kCouplingExtreme };
const char* ToString(PerturbationKind k);

/// What the certificate's set says about the model (two-link arm), against which a drawn
/// arm is checked: the range of the input coupling g12(q) = [M^-1(q)]_12 over the set's points
/// (the off-diagonal of H, times max(1, scale): a set scaled up covers a stronger coupling;
/// below 1 the campaign scales the plant's coupling instead), and, for the obd condition, the
/// range of the optimal input gains g*_i = [M^-1]_ii - eps_i the set's Delta is built from.
/// A drawn arm is inside when its g12 and (obd) g_ii over every pose lie in these ranges
/// (for the two-link arm the extremes over q are at sin^2(q1 - q2) in {0, 1}:
/// |g12| <= 1 / (m1 l1 l2), g11 in [1 / (l1^2 (m1 + m2)), 1 / (l1^2 m1)],
/// g22 in [1 / (l2^2 m2), (m1 + m2) / (l2^2 m1 m2)]).
struct ModelEnvelope {
  bool available = false;
  std::string source;  ///< the set it was read from (e.g. "paper:9,3,3")
  double coupling_lower = 0.0, coupling_upper = 0.0;
  bool input_gain = false;  ///< also check g_ii (the obd condition's Delta)
  Eigen::Vector2d g_lower = Eigen::Vector2d::Zero(), g_upper = Eigen::Vector2d::Zero();
  /// Relative slack of every comparison (the set's values and the closed forms round
  /// differently; the nominal arm of a set built from it must be inside).
  double tolerance = 1e-12;
};

/// Why a drawn model was rejected (a bit per reason).
enum RejectionReason : unsigned { kRejectCoupling = 1u, kRejectInputGain = 2u };

/// The extremes over q of g12, g11, g22 for the two-link arm with these masses and lengths.
struct TwoLinkGainRange {
  double coupling_max = 0.0;  ///< max over q of |g12| (g12 ranges over [-max, max])
  Eigen::Vector2d g_min = Eigen::Vector2d::Zero(), g_max = Eigen::Vector2d::Zero();
};
TwoLinkGainRange TwoLinkGains(const Eigen::VectorXd& masses, const Eigen::VectorXd& lengths);
/// 0 when the arm is inside `envelope` (or the envelope is not available), else the reasons.
unsigned EnvelopeRejection(const ModelEnvelope& envelope, const Eigen::VectorXd& masses, const Eigen::VectorXd& lengths);

struct SamplingOptions {
  int joints = 2;
  /// Box of x(0) = (q1, qd1, ..., qn, qdn): lower and upper corners (2n each).
  Eigen::VectorXd state_lower, state_upper;
  /// Box of the initial estimation error x-bar(0) = x(0) - x-hat(0) (2n each).
  Eigen::VectorXd estimation_error_lower, estimation_error_upper;
  /// Box of the set points c_i (n each), rad.
  Eigen::VectorXd setpoint_lower, setpoint_upper;
  /// q0 of the certificate: the bound on |qdd_r| every reference must respect (rad/s^2).
  double q0 = 0.0;
  /// Fraction of q0 a tracking reference's acceleration bound is drawn from (uniform).
  double acceleration_fraction_min = 0.25;
  double acceleration_fraction_max = 1.0;
  /// Sinusoids per joint in a tracking reference, and the range of their frequencies (rad/s).
  /// One sinusoid (the default) has phase 0: q_r,i = c_i + a_i sin(w_i t), the form of the
  /// simulator's tracking reference, so that any run can be replayed by `fzlmi simulate`.
  int sinusoids = 1;
  double frequency_min = 0.3;
  double frequency_max = 3.0;
  /// Probability that a run's reference is a set point only (regulation).
  double setpoint_probability = 0.3;
  /// Uncertainty cases cycled through (default all four).
  std::vector<robot::UncertaintySelection> uncertainty_cases = {
      robot::UncertaintySelection::kNone, robot::UncertaintySelection::kTauD, robot::UncertaintySelection::kTauC,
      robot::UncertaintySelection::kBoth};
  /// Nominal masses and lengths (n each) and their relative tolerances (>= 0, < 1).
  Eigen::VectorXd masses, lengths;
  double mass_tolerance = 0.0;
  double length_tolerance = 0.0;
  /// Include the strongest-coupling runs (two-link arm only; others use vertices instead).
  bool coupling_extremes = true;
  /// What the certificate's set covers (not available: draws are not restricted).
  ModelEnvelope envelope;
  /// Draws of the model per run before giving up (then the nominal arm is used if it is
  /// inside, else the last draw is kept and the run is marked `outside_envelope`).
  int max_model_draws = 200;

  bool IsValid(std::string* why) const;
};

/// One run of a campaign.
struct RunScenario {
  int index = 0;
  std::uint64_t seed = 0;
  Eigen::VectorXd x0;     ///< x(0), 2n
  Eigen::VectorXd xhat0;  ///< x-hat(0), 2n
  ReferenceSignal reference;
  robot::UncertaintySelection uncertainty = robot::UncertaintySelection::kNone;
  PerturbationKind perturbation = PerturbationKind::kInterior;
  Eigen::VectorXd masses, lengths;
  /// Model draws rejected because the arm left the envelope, by reason.
  int rejected_draws = 0;
  int rejected_coupling = 0;    ///< of which: |g12| beyond the set's coupling
  int rejected_input_gain = 0;  ///< of which: g_ii beyond the set's g* (obd)
  /// A strongest-coupling run whose box corner lies beyond the envelope's coupling, moved
  /// onto the envelope's extreme (m1, l1, l2 raised by one common factor).
  bool placed_on_envelope = false;
  /// No draw was inside within max_model_draws: the nominal arm was used instead.
  bool nominal_fallback = false;
  /// The model finally used is outside the envelope (reported, never hidden).
  bool outside_envelope = false;
};

/// Run `index` of the campaign seeded with `seed`. Throws InputError when `options` is
/// not valid.
RunScenario SampleRun(const SamplingOptions& options, std::uint64_t seed, int index);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
