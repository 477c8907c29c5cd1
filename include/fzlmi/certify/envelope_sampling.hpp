#pragma once
/// @file
/// What one run of an envelope campaign simulates, drawn from the certificate's operating
/// envelope and from nothing else (docs/verification.md, "Envelope certificates"):
///  - the initial tracking error e(0) in its box and the estimation error x-bar(0) in its box;
///  - a reference of the envelope's class: a set point c in the set-point box (set_point), or
///    q_r,i(t) = c_i + a_i sin(w_i t + p_i) (bounded) with a_i <= min(h_i, v_i / w_i, a_max,i / w_i^2)
///    (h_i the half-width of the reference position box, v_i, a_max,i its velocity and
///    acceleration bounds) and c_i in [r_min,i + a_i, r_max,i - a_i], so that q_r(t) stays in
///    the box and |qd_r,i(t)| <= v_i, |qdd_r,i(t)| <= a_max,i for every t;
///  - x(0) = x_r(0) - e(0) and x-hat(0) = x(0) - x-bar(0);
///  - every robot parameter (masses, lengths, the payload, which adds to m2) and every
///    disturbance coefficient (tau_c: viscous, amplitude, frequency; tau_d: coulomb) in its
///    interval; the envelope's disturbance terms act in every run (`both`: both).
/// Runs cycle by index k through three kinds (k mod 3): `interior` (every quantity uniform in
/// its interval), `parameter_vertex` (the parameters at a random vertex of their box, the rest
/// interior), `extreme` (the parameters, e(0), x-bar(0) and the reference's centre at vertices of
/// their boxes, the largest amplitude the bounds allow).
/// Everything is a function of (seed, k) (RunRandom), so a run is replayed from them alone, and
/// every value is clamped into its interval after the arithmetic that draws it.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "fzlmi/certify/reference_signal.hpp"
#include "fzlmi/design/envelope.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// How the run's quantities were drawn.
enum class EnvelopeDrawKind { kInterior, kParameterVertex, kExtreme };
/// "interior" | "parameter_vertex" | "extreme".
const char* ToString(EnvelopeDrawKind k);

struct EnvelopeSamplingOptions {
  /// Range of the sinusoids' frequencies w_i of a bounded reference (rad/s), drawn
  /// log-uniformly; an extreme run uses the frequency at which the position, velocity and
  /// acceleration bounds allow the largest |qdd_r| (clamped into the range).
  double frequency_min = 0.1;
  double frequency_max = 10.0;
  /// Fraction of the largest allowed amplitude a bounded reference uses (uniform; extreme runs: 1).
  double amplitude_fraction_min = 0.5;
  double amplitude_fraction_max = 1.0;
  bool IsValid(std::string* why) const;
};

/// One run of an envelope campaign.
struct EnvelopeRun {
  int index = 0;
  std::uint64_t seed = 0;
  EnvelopeDrawKind kind = EnvelopeDrawKind::kInterior;
  Eigen::VectorXd e0, xbar0;  ///< e(0) = x_r(0) - x(0), x-bar(0) = x(0) - x-hat(0) (2n, interleaved)
  Eigen::VectorXd x0, xhat0;  ///< x(0), x-hat(0)
  /// q_r: a set point (no term) or one sinusoid per joint with its phase.
  ReferenceSignal reference;
  /// The arm simulated: masses, lengths, disturbance coefficients and terms drawn from the
  /// envelope (m2 includes the payload); variant, gravity and sign smoothing the envelope's.
  robot::TwoLinkArmOptions arm;
  double link_mass2 = 0.0;  ///< m2 without the payload (kg)
  double payload = 0.0;     ///< kg at the tip of link 2
};

/// x_r(0) = (q_r,i(0), qd_r,i(0)) interleaved, with the simulator's own evaluation of the
/// reference (sim::Reference), so that e(0) is what the simulated loop starts from.
Eigen::VectorXd ReferenceState0(const ReferenceSignal& reference);

/// Run `index` of the campaign seeded with `seed`. InputError when the envelope or the
/// options are not valid.
EnvelopeRun SampleEnvelopeRun(const design::OperatingEnvelope& envelope, const EnvelopeSamplingOptions& options,
                              std::uint64_t seed, int index);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
