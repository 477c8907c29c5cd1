#include "fzlmi/certify/envelope_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fzlmi/certify/run_random.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {

const char* ToString(EnvelopeDrawKind k) {
  switch (k) {
    case EnvelopeDrawKind::kInterior: return "interior";
    case EnvelopeDrawKind::kParameterVertex: return "parameter_vertex";
    case EnvelopeDrawKind::kExtreme: return "extreme";
  }
  return "?";
}

bool EnvelopeSamplingOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(frequency_min > 0.0 && frequency_min <= frequency_max && std::isfinite(frequency_max)))
    return fail("reference frequencies must satisfy 0 < min <= max < inf");
  if (!(amplitude_fraction_min > 0.0 && amplitude_fraction_min <= amplitude_fraction_max &&
        amplitude_fraction_max <= 1.0))
    return fail("amplitude fractions must satisfy 0 < min <= max <= 1");
  return true;
}

Eigen::VectorXd ReferenceState0(const ReferenceSignal& reference) {
  const sim::Reference r = reference.ToSimulatorReference();
  const int n = reference.joints();
  Eigen::VectorXd q(n), qd(n), qdd(n), x(2 * n);
  r.Evaluate(0.0, q.data(), qd.data(), qdd.data());
  for (int i = 0; i < n; ++i) {
    x(2 * i) = q(i);
    x(2 * i + 1) = qd(i);
  }
  return x;
}

namespace {

/// The run's draws: uniform in [lo, hi], or an end of it (vertex draws), clamped into it.
class Draw {
 public:
  Draw(std::uint64_t seed, int index) : rng_(seed, static_cast<std::uint64_t>(index)) {}
  double Interior(double lo, double hi) { return std::clamp(rng_.Uniform(lo, hi), lo, hi); }
  double Vertex(double lo, double hi) { return rng_.Sign() > 0 ? hi : lo; }
  double In(double lo, double hi, bool vertex) { return vertex ? Vertex(lo, hi) : Interior(lo, hi); }
  double In(const robot::Interval& iv, bool vertex) { return In(iv.lo, iv.hi, vertex); }
  double LogUniform(double lo, double hi) {
    if (lo == hi) return lo;
    return std::clamp(std::exp(rng_.Uniform(std::log(lo), std::log(hi))), lo, hi);
  }

 private:
  RunRandom rng_;
};

// Relative room left below each bound of a bounded reference, so that the rounding of
// c + a sin(.), a w cos(.) and (-a w) w sin(.) keeps the bounds (a few ulps).
constexpr double kRoom = 1e-9;

}  // namespace

EnvelopeRun SampleEnvelopeRun(const design::OperatingEnvelope& env, const EnvelopeSamplingOptions& o,
                              std::uint64_t seed, int index) {
  std::string why;
  if (!env.IsValid(&why)) throw InputError("envelope: " + why);
  if (!o.IsValid(&why)) throw InputError("verify sampling: " + why);
  if (index < 0) throw InputError("verify sampling: run index must be >= 0");
  const int n = env.n;
  EnvelopeRun run;
  run.index = index;
  run.seed = seed;
  run.kind = static_cast<EnvelopeDrawKind>(index % 3);
  const bool param_vertex = run.kind != EnvelopeDrawKind::kInterior;
  const bool extreme = run.kind == EnvelopeDrawKind::kExtreme;
  Draw d(seed, index);

  // The robot: every parameter in its interval; the payload adds to m2.
  const robot::TwoLinkParameterBox& p = env.parameters;
  robot::TwoLinkArmOptions& a = run.arm;
  a.variant = p.variant;
  a.gravity = p.gravity;
  a.sign_smoothing = p.sign_smoothing;
  a.uncertainty = p.uncertainty;
  a.m1 = d.In(p.m1, param_vertex);
  run.link_mass2 = d.In(p.m2, param_vertex);
  run.payload = d.In(p.payload, param_vertex);
  a.m2 = run.link_mass2 + run.payload;
  a.l1 = d.In(p.l1, param_vertex);
  a.l2 = d.In(p.l2, param_vertex);
  for (int i = 0; i < 2; ++i) {
    a.viscous(i) = d.In(p.viscous[i], param_vertex);
    a.amplitude(i) = d.In(p.amplitude[i], param_vertex);
    a.frequency(i) = d.In(p.frequency[i], param_vertex);
    a.coulomb(i) = d.In(p.coulomb[i], param_vertex);
  }
  if (!a.IsValid(&why)) throw InputError("verify sampling: the drawn arm is not valid: " + why);

  // The reference of the envelope's class.
  ReferenceSignal& ref = run.reference;
  ref.offset.resize(n);
  if (env.reference == design::ReferenceClass::kSetPoint) {
    for (int i = 0; i < n; ++i) ref.offset(i) = d.In(env.r_min(i), env.r_max(i), extreme);
    ref.amplitude.resize(n, 0);
    ref.frequency.resize(n, 0);
    ref.phase.resize(n, 0);
  } else {
    ref.amplitude.resize(n, 1);
    ref.frequency.resize(n, 1);
    ref.phase.resize(n, 1);
    for (int i = 0; i < n; ++i) {
      const double h = 0.5 * (env.r_max(i) - env.r_min(i)), v = env.rd_max(i), acc = env.rdd_max(i);
      double w;
      if (extreme && h > 0 && v > 0 && acc > 0) {
        // a w^2 = min(h w^2, v w, acc) reaches acc from w = max(sqrt(acc / h), acc / v) on.
        w = std::clamp(std::max(std::sqrt(acc / h), acc / v), o.frequency_min, o.frequency_max);
      } else {
        w = d.LogUniform(o.frequency_min, o.frequency_max);
      }
      const double largest = std::max(0.0, std::min({h, v / w, acc / (w * w)}) * (1.0 - kRoom));
      const double amp = largest * (extreme ? 1.0 : d.Interior(o.amplitude_fraction_min, o.amplitude_fraction_max));
      const double lo = env.r_min(i) + amp, hi = env.r_max(i) - amp;
      double c = hi >= lo ? d.In(lo, hi, extreme) : 0.5 * (env.r_min(i) + env.r_max(i));
      c = std::clamp(c, env.r_min(i), env.r_max(i));
      ref.offset(i) = c;
      ref.amplitude(i, 0) = amp;
      ref.frequency(i, 0) = w;
      ref.phase(i, 0) = d.Interior(0.0, 2.0 * std::numbers::pi);
    }
  }

  // Initial errors, then the states they give.
  run.e0.resize(2 * n);
  run.xbar0.resize(2 * n);
  for (int k = 0; k < 2 * n; ++k) run.e0(k) = d.In(env.e0_min(k), env.e0_max(k), extreme);
  for (int k = 0; k < 2 * n; ++k) run.xbar0(k) = d.In(env.xbar0_min(k), env.xbar0_max(k), extreme);
  run.x0 = ReferenceState0(ref) - run.e0;
  run.xhat0 = run.x0 - run.xbar0;
  return run;
}

}  // namespace fzlmi::certify
