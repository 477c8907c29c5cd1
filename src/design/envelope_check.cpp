#include "fzlmi/design/envelope_check.hpp"

#include <cmath>
#include <sstream>

#include "design/envelope_internal.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/version.hpp"

namespace fzlmi::design {

namespace {

class Comparer {
 public:
  explicit Comparer(std::vector<std::string>* problems) : problems_(problems) {}

  /// Values recomputed on another machine may differ in the last bits of floating-point
  /// steps (the eigenvalue estimates behind the proved bounds): `rel` is the slack allowed.
  void Num(const std::string& key, double claimed, double actual, double rel) {
    const bool both_inf = std::isinf(claimed) && std::isinf(actual) && (claimed > 0) == (actual > 0);
    if (both_inf) return;
    if (!(std::fabs(claimed - actual) <= rel * std::max(std::fabs(claimed), std::fabs(actual)) + 1e-300)) {
      std::ostringstream os;
      os.precision(17);
      os << key << ": the certificate says " << claimed << ", recomputed " << actual;
      problems_->push_back(os.str());
    }
  }
  void Vec(const std::string& key, const Eigen::VectorXd& a, const Eigen::VectorXd& b, double rel) {
    if (a.size() != b.size()) {
      problems_->push_back(key + ": sizes differ");
      return;
    }
    for (int i = 0; i < a.size(); ++i) Num(key + "[" + std::to_string(i) + "]", a(i), b(i), rel);
  }
  void Mat(const std::string& key, const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
    if (a.rows() != b.rows() || a.cols() != b.cols() || a != b) problems_->push_back(key + ": differs from the config's");
  }
  void Flag(const std::string& key, bool claimed, bool actual) {
    if (claimed != actual)
      problems_->push_back(key + ": the certificate says " + (claimed ? "true" : "false") + ", recomputed " +
                           (actual ? "true" : "false"));
  }
  void Text(const std::string& key, const std::string& claimed, const std::string& actual) {
    if (claimed != actual) problems_->push_back(key + ": the certificate says '" + claimed + "', recomputed '" + actual + "'");
  }
  void Iv(const std::string& key, const robot::Interval& a, const robot::Interval& b, double rel) {
    Num(key + ".lo", a.lo, b.lo, rel);
    Num(key + ".hi", a.hi, b.hi, rel);
  }

 private:
  std::vector<std::string>* problems_;
};

void CompareEnvelope(Comparer& c, const OperatingEnvelope& a, const OperatingEnvelope& b) {
  c.Num("envelope.joints", a.n, b.n, 0);
  if (a.n != b.n) return;
  c.Vec("envelope.q_min", a.q_min, b.q_min, 0);
  c.Vec("envelope.q_max", a.q_max, b.q_max, 0);
  c.Vec("envelope.qd_max", a.qd_max, b.qd_max, 0);
  c.Text("envelope.reference", ToString(a.reference), ToString(b.reference));
  c.Vec("envelope.r_min", a.r_min, b.r_min, 0);
  c.Vec("envelope.r_max", a.r_max, b.r_max, 0);
  c.Vec("envelope.rd_max", a.rd_max, b.rd_max, 0);
  c.Vec("envelope.rdd_max", a.rdd_max, b.rdd_max, 0);
  c.Vec("envelope.e0_min", a.e0_min, b.e0_min, 0);
  c.Vec("envelope.e0_max", a.e0_max, b.e0_max, 0);
  c.Vec("envelope.xbar0_min", a.xbar0_min, b.xbar0_min, 0);
  c.Vec("envelope.xbar0_max", a.xbar0_max, b.xbar0_max, 0);
  const auto &p = a.parameters, &q = b.parameters;
  c.Text("envelope.parameters.variant", robot::ToString(p.variant), robot::ToString(q.variant));
  c.Iv("envelope.parameters.m1", p.m1, q.m1, 0);
  c.Iv("envelope.parameters.m2", p.m2, q.m2, 0);
  c.Iv("envelope.parameters.l1", p.l1, q.l1, 0);
  c.Iv("envelope.parameters.l2", p.l2, q.l2, 0);
  c.Iv("envelope.parameters.payload", p.payload, q.payload, 0);
  c.Num("envelope.parameters.gravity", p.gravity, q.gravity, 0);
  c.Text("envelope.parameters.terms", robot::ToString(p.uncertainty), robot::ToString(q.uncertainty));
  c.Num("envelope.parameters.sign_smoothing", p.sign_smoothing, q.sign_smoothing, 0);
  for (int i = 0; i < 2; ++i) {
    const std::string s = std::to_string(i + 1);
    c.Iv("envelope.parameters.viscous" + s, p.viscous[i], q.viscous[i], 0);
    c.Iv("envelope.parameters.amplitude" + s, p.amplitude[i], q.amplitude[i], 0);
    c.Iv("envelope.parameters.frequency" + s, p.frequency[i], q.frequency[i], 0);
    c.Iv("envelope.parameters.coulomb" + s, p.coulomb[i], q.coulomb[i], 0);
  }
}

void CompareClaim(Comparer& c, const std::string& name, const EllipsoidClaim& a, const EllipsoidClaim& b) {
  constexpr double kBound = 1e-6;  // proved bounds: eigenvalue estimates and their proofs
  c.Flag(name + ".verified", a.verified, b.verified);
  if (a.P.size() == 0 || b.P.size() == 0) return;
  c.Num(name + ".e_bound", a.e_bound, b.e_bound, kBound);
  c.Num(name + ".z_bound", a.z_bound, b.z_bound, kBound);
  c.Num(name + ".u_bound", a.u_bound, b.u_bound, kBound);
  c.Num(name + ".k_reach", a.k_reach, b.k_reach, kBound);
  c.Num(name + ".d_max", a.d_max, b.d_max, 0);
  c.Vec(name + ".e_q_reach", a.e_q_reach, b.e_q_reach, kBound);
  c.Vec(name + ".e_qd_reach", a.e_qd_reach, b.e_qd_reach, kBound);
  c.Num(name + ".verified_min_eigenvalue", a.verified_min_eigenvalue, b.verified_min_eigenvalue, 1e-3);
  c.Num(name + ".blocks", a.blocks, b.blocks, 0);
}

// A claimed fit against the config. The claimed theta is measured here, as certify measured
// its own (ErrorsOfTheta: its errors depend on theta alone, ball arithmetic is deterministic),
// and must lie in the projection set; the optimal values are compared with the config's own
// fit `b` (objective values are unique, an optimal theta need not be: the rules far from the
// envelope are barely active, so another build's interior point may differ).
void CompareFit(Comparer& c, std::vector<std::string>* problems, const std::string& name, const TermFit& a,
                const TermFit& b, const EnvelopeSetup& setup) {
  constexpr double kOptimum = 1e-6;   // interior-point optima
  constexpr double kMeasured = 1e-12; // the claimed theta's own errors, recomputed
  c.Text(name + ".term", a.term, b.term);
  c.Text(name + ".projection_set", a.projection_set, b.projection_set);
  if (a.theta.size() != b.theta.size() || a.eps.size() != b.eps.size() || a.eps_samples.size() != b.eps_samples.size()) {
    problems->push_back(name + ": expected one theta, eps and eps_samples entry per joint");
    return;
  }
  std::string why;
  if (!InProjectionSet(b.term, a.theta, setup.controller, &why)) problems->push_back(name + ".theta: " + why);
  ThetaErrors m;
  try {
    m = ErrorsOfTheta(setup.envelope, setup.bases, b.term, a.theta, setup.fit_options);
  } catch (const InputError& e) {
    problems->push_back(name + ".theta: " + e.what());
    return;
  }
  c.Vec(name + ".eps_samples", a.eps_samples, m.eps_samples, kMeasured);
  for (size_t i = 0; i < m.eps.size(); ++i) {
    const std::string e = name + ".eps[" + std::to_string(i) + "]";
    c.Num(e + ".lower", a.eps[i].lower, m.eps[i].lower, kMeasured);
    c.Num(e + ".upper", a.eps[i].upper, m.eps[i].upper, kMeasured);
    c.Vec(e + ".witness", a.eps[i].witness, m.eps[i].witness, kMeasured);
    c.Num(e + ".boxes", a.eps[i].boxes, m.eps[i].boxes, 0);
    c.Flag(e + ".converged", a.eps[i].converged, m.eps[i].converged);
  }
  // Optimal: the claimed theta reaches the config's optimum (f: the larger of the joints'
  // errors relative to their own minimax; g: each joint's error).
  c.Vec(name + ".eps_unconstrained", a.eps_unconstrained, b.eps_unconstrained, kOptimum);
  if (b.term == "f") {
    auto ratio = [&](const Eigen::VectorXd& e) {
      double r = 0.0;
      for (Eigen::Index i = 0; i < e.size(); ++i) r = std::max(r, e(i) / std::max(b.eps_unconstrained(i), 1e-300));
      return r;
    };
    c.Num(name + ".objective (max_i eps_samples_i / eps_unconstrained_i)", ratio(m.eps_samples), ratio(b.eps_samples),
          kOptimum);
    c.Num(name + ".radius_needed", a.radius_needed, b.radius_needed, 1e-4);
  } else {
    for (Eigen::Index i = 0; i < b.eps_samples.size(); ++i)
      c.Num(name + ".objective[" + std::to_string(i) + "] (eps_samples)", m.eps_samples(i), b.eps_samples(i), kOptimum);
    c.Vec(name + ".lower_needed", a.lower_needed, b.lower_needed, 1e-4);
    c.Vec(name + ".upper_needed", a.upper_needed, b.upper_needed, 1e-4);
  }
  c.Flag(name + ".contains_minimax", a.contains_minimax, b.contains_minimax);
  c.Num(name + ".samples", a.samples, b.samples, 0);
}

EnvelopeSetup EnvelopeSetupWithFits(const EnvelopeSetup& setup) {
  EnvelopeSetup s = setup;
  s.fits = true;
  return s;
}

}  // namespace

EnvelopeCheckResult CheckEnvelopeCertificate(const EnvelopeCertificate& claimed, const EnvelopeSetup& setup,
                                             const std::string& config_sha256) {
  EnvelopeCheckResult r;
  std::vector<std::string> config_problems;
  {
    Comparer c(&config_problems);
    c.Text("config_sha256", claimed.config_sha256, config_sha256);
    c.Text("condition", ConditionName(claimed.loop), ConditionName(setup.options.loop));
    c.Num("scale", claimed.scale, setup.options.scale, 0);
    CompareEnvelope(c, claimed.envelope, setup.envelope);
    c.Mat("controller.K", claimed.controller.gains.pd, setup.controller.gains.pd);
    c.Mat("controller.L", claimed.controller.gains.observer, setup.controller.gains.observer);
    c.Num("controller.f_M", claimed.controller.f_M, setup.controller.f_M, 0);
    c.Vec("controller.g_m", claimed.controller.g_m, setup.controller.g_m, 0);
    c.Vec("controller.g_M", claimed.controller.g_M, setup.controller.g_M, 0);
    c.Flag("controller.normalized_basis", claimed.controller.normalized_basis, setup.controller.normalized_basis);
  }
  r.matches_config = config_problems.empty();
  r.problems = config_problems;
  // Everything below is rebuilt from the config: the certificate contributes its ellipsoids only.
  r.recomputed = internal::ReverifyClaims(claimed, setup.envelope, setup.controller, setup.options);
  r.recomputed.config_sha256 = config_sha256;
  r.recomputed.fzlmi_version = Version();
  r.verdict = r.recomputed.verdict;
  const EnvelopeCertificate& x = r.recomputed;
  std::vector<std::string> claim_problems;
  Comparer c(&claim_problems);
  c.Text("status", ToString(claimed.verdict), ToString(x.verdict));
  if (claimed.premises.size() != x.premises.size()) {
    claim_problems.push_back("premises: the certificate lists " + std::to_string(claimed.premises.size()) +
                             ", recomputed " + std::to_string(x.premises.size()));
  } else {
    for (size_t i = 0; i < x.premises.size(); ++i) {
      const std::string k = "premises[" + std::to_string(i) + "]";
      c.Text(k + ".name", claimed.premises[i].name, x.premises[i].name);
      c.Num(k + ".value", claimed.premises[i].value, x.premises[i].value, 1e-9);
      c.Num(k + ".witness", claimed.premises[i].witness, x.premises[i].witness, 1e-9);
      c.Text(k + ".source", ToString(claimed.premises[i].source), ToString(x.premises[i].source));
    }
  }
  if (claimed.cells.size() != x.cells.size()) {
    claim_problems.push_back("cells: the certificate lists " + std::to_string(claimed.cells.size()) + ", recomputed " +
                             std::to_string(x.cells.size()));
  } else {
    for (size_t k = 0; k < x.cells.size(); ++k) {
      const std::string key = "cells[" + std::to_string(k) + "]";
      for (int i = 0; i < 2; ++i) c.Iv(key + ".q" + std::to_string(i + 1), claimed.cells[k].q[i], x.cells[k].q[i], 0);
      c.Iv(key + ".G11", claimed.cells[k].G[0][0], x.cells[k].G[0][0], 1e-12);
      c.Iv(key + ".G12", claimed.cells[k].G[0][1], x.cells[k].G[0][1], 1e-12);
      c.Iv(key + ".G22", claimed.cells[k].G[1][1], x.cells[k].G[1][1], 1e-12);
    }
  }
  c.Vec("d_min", claimed.d_min, x.d_min, 0);
  c.Vec("d_max", claimed.d_max, x.d_max, 0);
  c.Num("a0", claimed.a0, x.a0, 1e-9);
  c.Num("q0", claimed.q0, x.q0, 0);
  c.Vec("room", claimed.room, x.room, 0);
  CompareClaim(c, "invariant", claimed.invariant, x.invariant);
  CompareClaim(c, "ultimate", claimed.ultimate, x.ultimate);
  c.Num("invariance_ratio", claimed.invariance_ratio, x.invariance_ratio, 1e-5);
  c.Flag("invariance_closes", claimed.invariance_closes, x.invariance_closes);
  c.Flag("initial_set_contained", claimed.initial_set_contained, x.initial_set_contained);
  // Each claimed physical margin is certified again at its factor (and its failing factor
  // fails again): a margin is a claim too.
  if (x.verdict == Verdict::kCertified) {
    for (const auto& m : claimed.margins) {
      std::ostringstream os;
      if (!(m.factor >= 0 && std::isfinite(m.factor)) || m.quantity.empty()) {
        claim_problems.push_back("margins: malformed entry for '" + m.quantity + "'");
        continue;
      }
      try {
        if (m.factor > 0 && !internal::MarginCertifies(x, m.quantity, m.factor, setup.options)) {
          os << "margins." << m.quantity << ": the certificate says it certifies up to " << m.factor << "; it does not";
          claim_problems.push_back(os.str());
        } else if (m.failing > 0 && internal::MarginCertifies(x, m.quantity, m.failing, setup.options)) {
          os << "margins." << m.quantity << ": the certificate says it fails at " << m.failing << "; it certifies there";
          claim_problems.push_back(os.str());
        }
      } catch (const InputError& e) {
        claim_problems.push_back("margins." + m.quantity + ": " + e.what());
      }
    }
  }
  // The s* diagnostics are claims too: each holds at its factor and fails at its failing one.
  if (x.invariant.P.size() > 0) {
    for (const auto& u : claimed.s_star) {
      std::ostringstream os;
      if (!(u.factor >= 0 && std::isfinite(u.factor)) || !(u.failing >= 0 && std::isfinite(u.failing))) {
        claim_problems.push_back("s_star." + u.part + ": malformed entry");
        continue;
      }
      try {
        if (u.factor > 0 && !internal::UncertaintyScaleHolds(x, u.part, u.factor, setup.options)) {
          os << "s_star." << u.part << ": the certificate says the invariant ellipsoid holds up to " << u.factor << "; it does not";
          claim_problems.push_back(os.str());
        } else if (u.failing > 0 && internal::UncertaintyScaleHolds(x, u.part, u.failing, setup.options)) {
          os << "s_star." << u.part << ": the certificate says it fails at " << u.failing << "; it holds there";
          claim_problems.push_back(os.str());
        }
      } catch (const InputError& e) {
        claim_problems.push_back("s_star." + u.part + ": " + e.what());
      }
    }
  }
  // The approximation fits are informational (absent: not computed), but when a certificate
  // states them they are claims like any other: recomputed from the config and compared.
  if (claimed.fits) {
    try {
      AddApproximationFits(EnvelopeSetupWithFits(setup), &r.recomputed);
      CompareFit(c, &claim_problems, "approximation_fits.f", claimed.fits->f, r.recomputed.fits->f, setup);
      CompareFit(c, &claim_problems, "approximation_fits.g", claimed.fits->g, r.recomputed.fits->g, setup);
    } catch (const NumericalError& e) {
      claim_problems.push_back(std::string("approximation_fits: ") + e.what());
    }
  }
  r.consistent = claim_problems.empty();
  r.problems.insert(r.problems.end(), claim_problems.begin(), claim_problems.end());
  return r;
}

}  // namespace fzlmi::design
