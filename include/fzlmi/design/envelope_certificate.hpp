#pragma once
/// @file
/// The envelope certificate: a claim about the real closed loop over an operating envelope
/// (docs/derivation.md, "The envelope certificate"). Its premises are enclosed over the
/// envelope (robot/two_link_enclosure.hpp), never taken from the config; its argument is an
/// invariant ellipsoid of the error dynamics
///
///   z-dot = A_cl(E) z + B_a a + B_r r,   E = G D - I,  a = F + d + G D w,  r = qdd_r,
///
/// (observer loop (37): z = (x-bar, e); state feedback (9): z = e), which treats the adaptive
/// estimates as what the projection guarantees them to be (|f-hat| <= f_M, g-hat_i in
/// [g_m,i, g_M,i]) and nothing more. For V(z) = z^T P z the vertex LMIs
///
///   [[A_k^T P + P A_k + alpha P, P B_a a0, P B_r q0], [., -beta_a I, 0], [., 0, -beta_r I]] <= 0,
///   beta_a + beta_r <= alpha,
///
/// at every vertex k of the enclosed (G, D) cells give dV/dt <= -alpha (V - 1) wherever the
/// premises hold, so {V <= 1} is invariant and attracting. The invariant ellipsoid contains
/// the initial set and lies inside the envelope (invariance), so the premises hold along
/// every trajectory; a second ellipsoid, optimised for the bound on |e|, gives the ultimate
/// bounds.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "fzlmi/design/envelope.hpp"
#include "fzlmi/design/envelope_fits.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// The verdict of a certificate, decided in one place (DecideVerdict).
enum class Verdict {
  kCertified,         ///< holds for the real loop over the envelope
  kNotCertified,      ///< some item fails; every failing item is named in `reasons`
  kScaledDiagnostic,  ///< a --scale run: it describes no real plant and is never certified
};
const char* ToString(Verdict v);
/// "certified" | "not_certified" | "scaled_diagnostic"; InputError otherwise.
Verdict ParseVerdict(const std::string& text, const std::string& what = "verdict");

/// Which loop the certificate is about.
enum class EnvelopeLoop {
  kObserver,       ///< controller (37) with the observer (33)-(34): z = (x-bar, e), size 4n
  kStateFeedback,  ///< controller (9) with measured velocities: z = e, size 2n
};
const char* ToString(EnvelopeLoop l);
/// "ob_envelope" | "sf_envelope".
const char* ConditionName(EnvelopeLoop l);
/// Parses "ob_envelope" | "sf_envelope"; returns false for anything else.
bool ParseEnvelopeCondition(const std::string& text, EnvelopeLoop* loop);

/// How a premise's value was obtained.
enum class PremiseSource {
  kEnclosed,  ///< a rigorous enclosure over the envelope (ball arithmetic, subdivision)
  kDerived,   ///< exact arithmetic of enclosed values and the config's controller bounds
  kGuaranteed,  ///< guaranteed by the controller itself (projection, clamp)
};
const char* ToString(PremiseSource s);
PremiseSource ParsePremiseSource(const std::string& text);

/// One premise of the argument, with its value and where it binds.
struct Premise {
  std::string name;    ///< "coupling", "drift", "input_gain_norm", "disturbance", ...
  std::string symbol;  ///< in the paper's or derivation's terms ("sup |F + d|")
  double value = 0.0;  ///< the bound used by the argument
  double witness = 0.0;  ///< a value attained at some point of the envelope (<= value)
  PremiseSource source = PremiseSource::kEnclosed;
  std::string binds;   ///< where the value is reached or binds ("q = (0.5, -0.5), qd = (3, 3)")
  std::string detail;  ///< how it was computed (boxes, gap)
};

/// The controller data a certificate is about (from the config; the certificate is bound
/// to the config by its hash, and `check` compares these too).
struct ControllerBounds {
  Gains gains;
  double f_M = 0.0;
  Eigen::VectorXd g_m, g_M;  ///< per joint
  bool normalized_basis = true;
};

/// An ellipsoid {z : z^T P z <= 1} with the decrease rate of its vertex LMIs, and what it
/// implies: the largest |e|, per-coordinate reaches and |u| on it.
struct EllipsoidClaim {
  Eigen::MatrixXd P;
  double alpha = 0.0;
  double beta_a = 0.0, beta_r = 0.0;
  /// Rigorous upper bounds over the ellipsoid: |e|, |z|, |u|, and per joint i the reach
  /// of the position and velocity errors |e_q,i|, |e_qd,i|.
  double e_bound = 0.0, z_bound = 0.0, u_bound = 0.0;
  Eigen::VectorXd e_q_reach, e_qd_reach;
  /// max |K e-hat| over the ellipsoid (observer: e-hat = x-bar + e; state feedback: e), and
  /// d_max = max_i 1/g_m,i: u_bound = d_max (q0 + f_M + k_reach). On {V <= c} the reaches
  /// scale by sqrt(c).
  double k_reach = 0.0, d_max = 0.0;
  /// Smallest verified eigenvalue over the negated vertex blocks (> 0: proved).
  double verified_min_eigenvalue = 0.0;
  int blocks = 0;
  bool verified = false;
};

/// A physical margin: how far one envelope quantity can be scaled (about its centre) with
/// the certificate still holding, by bisection with everything recomputed.
struct PhysicalMargin {
  std::string quantity;  ///< "reference", "initial_error", "payload", "velocity"
  double factor = 0.0;   ///< largest factor found that still certifies (1: the envelope as given)
  double failing = 0.0;  ///< smallest factor found that does not (0: none searched)
  int certifications = 0;
};

/// A diagnostic, never part of the verdict (a scaled E describes no real plant): the largest
/// factor s on one part of E = G D - I, the off-diagonal coupling Lambda (E_ij, i != j) or
/// the diagonal input-gain error Delta (E_ii = g_ii/g-hat_i - 1), the other part as
/// enclosed, for which the invariant ellipsoid still holds at the certificate's alpha
/// (decrease blocks verified, initial set inside, invariance closes), the premises fixed.
/// It says which part of the model error limits the certificate.
struct UncertaintyScale {
  std::string part;      ///< "coupling" (Lambda) or "input_gain" (Delta)
  double factor = 0.0;   ///< largest factor found that holds
  double failing = 0.0;  ///< smallest factor found that does not (0: none found below the cap)
  int solves = 0;
};

/// "coupling" | "input_gain" (UncertaintyScale::part).
inline constexpr const char* kUncertaintyParts[] = {"coupling", "input_gain"};

struct EnvelopeCertificate {
  Verdict verdict = Verdict::kNotCertified;
  std::vector<std::string> reasons;  ///< every failing item, with its value
  std::vector<std::string> findings; ///< named findings with the value that would meet them
  EnvelopeLoop loop = EnvelopeLoop::kObserver;
  OperatingEnvelope envelope;
  ControllerBounds controller;
  double scale = 1.0;  ///< factor on E (1: the real plant; anything else: a diagnostic)
  // Premises (enclosed over the envelope).
  std::vector<Premise> premises;
  std::vector<robot::InputMatrixCell> cells;  ///< G over each cell of the position box
  Eigen::VectorXd d_min, d_max;  ///< D = diag(1/g-hat_i) box, outward rounded
  double a0 = 0.0;   ///< |a| <= a0
  double q0 = 0.0;   ///< |qdd_r| <= q0
  // The argument.
  EllipsoidClaim invariant;   ///< contains the initial set, stays in the envelope
  EllipsoidClaim ultimate;    ///< optimised for the ultimate bound on |e|
  /// Invariance ratio rho: max over coordinates of (reach / room)^2 of the invariant
  /// ellipsoid; rho < 1 closes (the loop stays in the envelope). +inf when infeasible.
  double invariance_ratio = 0.0;
  bool invariance_closes = false;
  bool initial_set_contained = false;
  /// Room between the reference box and the envelope per coordinate of e (position then
  /// velocity per joint, interleaved): what the reaches are compared with.
  Eigen::VectorXd room;
  std::vector<PhysicalMargin> margins;
  /// s* diagnostics, one per part of E (empty when not searched).
  std::vector<UncertaintyScale> s_star;
  /// The approximation fits of f and g over the envelope (informational: the argument
  /// credits the adaptation with nothing; design/envelope_fits.hpp). Absent when not computed.
  std::optional<EnvelopeFits> fits;
  int lmi_solves = 0;
  std::vector<std::pair<double, double>> alpha_history;  ///< (alpha, objective) per solve
  // Traceability.
  std::string config_sha256;
  std::string fzlmi_version;
  std::string derivation = "docs/derivation.md#the-envelope-certificate";
};

/// Options of CertifyEnvelope.
struct EnvelopeCertifyOptions {
  EnvelopeLoop loop = EnvelopeLoop::kObserver;
  /// A factor on E = G D - I (a diagnostic only: a scale != 1 is never certified).
  double scale = 1.0;
  robot::EnclosureOptions enclosure;
  /// alpha is searched on a log grid in [alpha_min sigma, min(alpha_max, 1.98 sigma)], sigma
  /// the smallest stability margin over the vertices (alpha < 2 sigma is necessary), then
  /// refined by golden section.
  double alpha_min = 1e-3, alpha_max = 1e4;
  int alpha_grid = 6;
  int alpha_refine = 4;
  /// Each vertex block is asked to be <= -margin_tolerance * scale_of_block (so that the
  /// rigorous verification has room).
  double lmi_margin = 1e-7;
  /// Physical margins to search (each a bisection of full certifications).
  std::vector<std::string> margin_quantities = {"reference", "initial_error", "payload", "velocity"};
  int margin_bisections = 6;
  double margin_max_factor = 4.0;
  /// The s* diagnostics (UncertaintyScale): bisection steps per part (0: not searched), and
  /// the largest factor tried.
  int s_star_bisections = 6;
  double s_star_max_factor = 8.0;
  int max_iterations = 200;
  bool IsValid(std::string* why) const;
};

/// Certifies the loop over the envelope. Throws InputError on invalid input (naming the
/// item), NumericalError when an enclosure cannot be completed (naming the sub-box).
EnvelopeCertificate CertifyEnvelope(const OperatingEnvelope& envelope, const ControllerBounds& controller,
                                    const EnvelopeCertifyOptions& options);

/// The verdict rule (one function, used by certify, design and check): certified only when
/// scale == 1, every premise is computed, both ellipsoids are verified, the initial set is
/// contained and invariance closes; otherwise the reasons.
Verdict DecideVerdict(const EnvelopeCertificate& c, std::vector<std::string>* reasons);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
