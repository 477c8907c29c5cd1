#include "fzlmi/certify/run_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fzlmi/certify/run_random.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {

const char* ToString(PerturbationKind k) {
  switch (k) {
    case PerturbationKind::kInterior: return "interior";
    case PerturbationKind::kVertex: return "vertex";
    case PerturbationKind::kCouplingExtreme: return "coupling_extreme";
  }
  return "?";
}

bool SamplingOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const int n = joints;
  if (n < 1) return fail("joints must be >= 1");
  auto box = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int size, const char* name) -> bool {
    if (lo.size() != size || hi.size() != size) return fail(std::string(name) + ": needs " + std::to_string(size) + " values");
    if (!lo.allFinite() || !hi.allFinite()) return fail(std::string(name) + ": a value is not finite");
    if ((hi - lo).minCoeff() < 0.0) return fail(std::string(name) + ": an upper end is below its lower end");
    return true;
  };
  if (!box(state_lower, state_upper, 2 * n, "initial state box")) return false;
  if (!box(estimation_error_lower, estimation_error_upper, 2 * n, "initial estimation error box")) return false;
  if (!box(setpoint_lower, setpoint_upper, n, "set point box")) return false;
  if (!(q0 >= 0.0) || !std::isfinite(q0)) return fail("q0 must be a finite number >= 0");
  if (!(acceleration_fraction_min >= 0.0 && acceleration_fraction_min <= acceleration_fraction_max &&
        acceleration_fraction_max <= 1.0))
    return fail("acceleration fractions must satisfy 0 <= min <= max <= 1");
  if (sinusoids < 0) return fail("sinusoids must be >= 0");
  if (!(frequency_min > 0.0 && frequency_min <= frequency_max && std::isfinite(frequency_max)))
    return fail("frequencies must satisfy 0 < min <= max");
  if (!(setpoint_probability >= 0.0 && setpoint_probability <= 1.0)) return fail("set point probability must be in [0, 1]");
  if (uncertainty_cases.empty()) return fail("no uncertainty case selected");
  if (masses.size() != n || lengths.size() != n) return fail("masses and lengths need one value per joint");
  if (!masses.allFinite() || !lengths.allFinite() || masses.minCoeff() <= 0.0 || lengths.minCoeff() <= 0.0)
    return fail("masses and lengths must be finite and > 0");
  if (!(mass_tolerance >= 0.0 && mass_tolerance < 1.0) || !(length_tolerance >= 0.0 && length_tolerance < 1.0))
    return fail("tolerances must be in [0, 1)");
  if (max_model_draws < 1) return fail("max_model_draws must be >= 1");
  if (envelope.available) {
    const auto& e = envelope;
    if (!std::isfinite(e.coupling_lower) || !std::isfinite(e.coupling_upper) || e.coupling_lower > e.coupling_upper)
      return fail("model envelope: the coupling range must be finite with lower <= upper");
    if (e.input_gain && (!e.g_lower.allFinite() || !e.g_upper.allFinite() || (e.g_upper - e.g_lower).minCoeff() < 0.0))
      return fail("model envelope: the input-gain ranges must be finite with lower <= upper");
    if (!(e.tolerance >= 0.0) || !std::isfinite(e.tolerance)) return fail("model envelope: tolerance must be >= 0");
  }
  return true;
}

TwoLinkGainRange TwoLinkGains(const Eigen::VectorXd& m, const Eigen::VectorXd& l) {
  // det M = l1^2 l2^2 m2 (m1 + m2 sin^2(q1 - q2)); the extremes are at sin^2 in {0, 1}.
  TwoLinkGainRange g;
  g.coupling_max = 1.0 / (m(0) * l(0) * l(1));
  g.g_min(0) = 1.0 / (l(0) * l(0) * (m(0) + m(1)));
  g.g_max(0) = 1.0 / (l(0) * l(0) * m(0));
  g.g_min(1) = 1.0 / (l(1) * l(1) * m(1));
  g.g_max(1) = (m(0) + m(1)) / (l(1) * l(1) * m(0) * m(1));
  return g;
}

unsigned EnvelopeRejection(const ModelEnvelope& e, const Eigen::VectorXd& masses, const Eigen::VectorXd& lengths) {
  if (!e.available || masses.size() != 2 || lengths.size() != 2) return 0u;
  const TwoLinkGainRange g = TwoLinkGains(masses, lengths);
  const double tol = e.tolerance;
  auto below = [tol](double v, double bound) { return v <= bound + tol * std::abs(bound); };
  unsigned why = 0u;
  // g12 ranges over [-c, c]: inside when c <= upper and -c >= lower.
  const bool coupling_ok = below(g.coupling_max, e.coupling_upper) && below(g.coupling_max, -e.coupling_lower);
  if (!coupling_ok) why |= kRejectCoupling;
  if (e.input_gain) {
    for (int i = 0; i < 2; ++i)
      if (!below(g.g_max(i), e.g_upper(i)) || !below(-g.g_min(i), -e.g_lower(i))) why |= kRejectInputGain;
  }
  return why;
}

namespace {

double Draw(RunRandom& r, double lo, double hi) { return lo == hi ? lo : r.Uniform(lo, hi); }

// A tracking reference: per joint, `k` sinusoids with random frequencies and phases and
// random positive weights, then every amplitude scaled by one factor so that
// AccelerationBound() equals `target`.
ReferenceSignal Tracking(RunRandom& r, const SamplingOptions& o, const Eigen::VectorXd& offset, double target) {
  const int n = o.joints, k = o.sinusoids;
  ReferenceSignal ref;
  ref.offset = offset;
  ref.amplitude.resize(n, k);
  ref.frequency.resize(n, k);
  ref.phase.resize(n, k);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < k; ++j) {
      ref.frequency(i, j) = Draw(r, o.frequency_min, o.frequency_max);
      // One sinusoid per joint starts at phase 0: the form `fzlmi simulate` replays.
      ref.phase(i, j) = k == 1 ? 0.0 : r.Uniform(0.0, 2.0 * std::numbers::pi);
      ref.amplitude(i, j) = r.Uniform(0.1, 1.0) * r.Sign();
    }
  }
  const double bound = ref.AccelerationBound();
  if (bound > 0.0 && target > 0.0) {
    ref.amplitude *= target / bound;
  } else {
    ref.amplitude.setZero();
  }
  return ref;
}

}  // namespace

RunScenario SampleRun(const SamplingOptions& o, std::uint64_t seed, int index) {
  std::string why;
  if (!o.IsValid(&why)) throw InputError("verify sampling: " + why);
  if (index < 0) throw InputError("verify sampling: negative run index");
  const int n = o.joints;
  RunRandom r(seed, static_cast<std::uint64_t>(index));
  RunScenario s;
  s.index = index;
  s.seed = seed;
  const int cases = static_cast<int>(o.uncertainty_cases.size());
  s.uncertainty = o.uncertainty_cases[static_cast<size_t>(index % cases)];
  const int kind = (index / cases) % 3;
  s.perturbation = kind == 0 ? PerturbationKind::kInterior : kind == 1 ? PerturbationKind::kVertex
                                                                         : PerturbationKind::kCouplingExtreme;
  const bool two_link = n == 2;
  if (s.perturbation == PerturbationKind::kCouplingExtreme && (!o.coupling_extremes || !two_link))
    s.perturbation = PerturbationKind::kVertex;

  // Model parameters, drawn until the arm is inside the certificate's envelope (rejection
  // sampling from the run's own stream: the first draw is the unrestricted one, so a run
  // whose first draw is inside is the run an unrestricted campaign would have drawn).
  const double tm = o.mass_tolerance, tl = o.length_tolerance;
  auto draw_model = [&](int attempt) {
    s.masses = o.masses;
    s.lengths = o.lengths;
    for (int i = 0; i < n; ++i) {
      double dm = 0.0, dl = 0.0;
      switch (s.perturbation) {
        case PerturbationKind::kInterior:
          dm = r.Uniform(-1.0, 1.0);
          dl = r.Uniform(-1.0, 1.0);
          break;
        case PerturbationKind::kVertex:
          dm = r.Sign();
          dl = r.Sign();
          break;
        case PerturbationKind::kCouplingExtreme:
          // |g12| at q1 = q2 is 1 / (l1 l2 m1): smallest m1, l1, l2; m2 at a random end (on
          // later attempts anywhere in its range).
          dm = i == 0 ? -1.0 : (attempt == 0 ? r.Sign() : r.Uniform(-1.0, 1.0));
          dl = -1.0;
          break;
      }
      s.masses(i) *= 1.0 + tm * dm;
      s.lengths(i) *= 1.0 + tl * dl;
    }
    if (s.perturbation == PerturbationKind::kCouplingExtreme && o.envelope.available) {
      // Beyond the envelope's coupling: raise m1, l1, l2 by one common factor (within their
      // boxes) until 1 / (m1 l1 l2) is the envelope's extreme, so the run sits on it.
      const double cap = std::min(o.envelope.coupling_upper, -o.envelope.coupling_lower);
      const double c = 1.0 / (s.masses(0) * s.lengths(0) * s.lengths(1));
      if (cap > 0.0 && c > cap) {
        const double f = std::cbrt(c / cap);
        s.masses(0) = std::min(s.masses(0) * f, o.masses(0) * (1.0 + tm));
        s.lengths(0) = std::min(s.lengths(0) * f, o.lengths(0) * (1.0 + tl));
        s.lengths(1) = std::min(s.lengths(1) * f, o.lengths(1) * (1.0 + tl));
        s.placed_on_envelope = true;
      }
    }
  };
  for (int attempt = 0;; ++attempt) {
    s.placed_on_envelope = false;
    draw_model(attempt);
    const unsigned why = two_link ? EnvelopeRejection(o.envelope, s.masses, s.lengths) : 0u;
    if (why == 0u) break;
    ++s.rejected_draws;
    if (why & kRejectCoupling) ++s.rejected_coupling;
    if (why & kRejectInputGain) ++s.rejected_input_gain;
    if (attempt + 1 >= o.max_model_draws) {
      if (EnvelopeRejection(o.envelope, o.masses, o.lengths) == 0u) {
        s.masses = o.masses;
        s.lengths = o.lengths;
        s.nominal_fallback = true;
      } else {
        s.outside_envelope = true;  // not even the nominal arm is inside: kept and reported
      }
      break;
    }
  }

  // Reference.
  Eigen::VectorXd offset(n);
  for (int i = 0; i < n; ++i) offset(i) = Draw(r, o.setpoint_lower(i), o.setpoint_upper(i));
  const bool setpoint = r.Uniform() < o.setpoint_probability;
  if (s.perturbation == PerturbationKind::kCouplingExtreme) {
    // Hold the strongest coupling: q2 = q1 + delta with delta in {0, pi, -pi}, q1 drawn
    // where both joints stay in their set-point boxes; no such q1: a vertex run instead.
    const double pi = std::numbers::pi;
    double candidates[3] = {0.0, pi, -pi};
    if (r.Sign() > 0) std::swap(candidates[0], candidates[1]);
    bool placed = false;
    for (double delta : candidates) {
      const double lo = std::max(o.setpoint_lower(0), o.setpoint_lower(1) - delta);
      const double hi = std::min(o.setpoint_upper(0), o.setpoint_upper(1) - delta);
      if (lo > hi) continue;
      offset(0) = Draw(r, lo, hi);
      offset(1) = offset(0) + delta;
      placed = true;
      break;
    }
    if (!placed) s.perturbation = PerturbationKind::kVertex;
  }
  const double fraction = Draw(r, o.acceleration_fraction_min, o.acceleration_fraction_max);
  if (setpoint || o.sinusoids == 0 || o.q0 == 0.0) {
    s.reference = ReferenceSignal::SetPoint(offset);
  } else {
    s.reference = Tracking(r, o, offset, fraction * o.q0);
  }

  // Initial state and estimate.
  s.x0.resize(2 * n);
  s.xhat0.resize(2 * n);
  for (int j = 0; j < 2 * n; ++j) s.x0(j) = Draw(r, o.state_lower(j), o.state_upper(j));
  if (s.perturbation == PerturbationKind::kCouplingExtreme) {
    // Start at the strongest-coupling pose too (q2 - q1 as in the set point).
    s.x0(2) = std::clamp(s.x0(0) + (offset(1) - offset(0)), o.state_lower(2), o.state_upper(2));
  }
  for (int j = 0; j < 2 * n; ++j) {
    s.xhat0(j) = s.x0(j) - Draw(r, o.estimation_error_lower(j), o.estimation_error_upper(j));
  }
  return s;
}

}  // namespace fzlmi::certify
