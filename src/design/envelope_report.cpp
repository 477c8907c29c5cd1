#include "fzlmi/design/envelope_report.hpp"

#include <cmath>
#include <sstream>

namespace fzlmi::design {

namespace {

std::string N(double v) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s.precision(4);
  s << v;
  return s.str();
}

std::string V(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (int i = 0; i < v.size(); ++i) s += (i ? ", " : "") + N(v(i));
  return s + "]";
}

void Claim(std::ostringstream& r, const char* title, const design::EllipsoidClaim& c) {
  r << "- **" << title << "**: ";
  if (c.P.size() == 0) {
    r << "none found\n";
    return;
  }
  r << "alpha = " << N(c.alpha) << ", beta_a = " << N(c.beta_a) << ", beta_r = " << N(c.beta_r) << "; |e| <= "
    << N(c.e_bound) << ", |z| <= " << N(c.z_bound) << ", |u| <= " << N(c.u_bound) << "; reach of e_q " << V(c.e_q_reach)
    << ", of e_qd " << V(c.e_qd_reach) << "; " << c.blocks << " vertex blocks, verified smallest eigenvalue "
    << N(c.verified_min_eigenvalue) << (c.verified ? " (proved)" : " (NOT proved)") << "\n";
}

}  // namespace

std::string EnvelopeBriefReport(const design::EnvelopeCertificate& c) {
  std::ostringstream s;
  s << design::ToString(c.verdict) << " (" << design::ConditionName(c.loop) << ")";
  if (c.ultimate.P.size()) s << ": ultimately |e| <= " << N(c.ultimate.e_bound) << ", |u| <= " << N(c.ultimate.u_bound);
  if (c.invariant.P.size())
    s << "; for all t |e| <= " << N(c.invariant.e_bound) << ", |u| <= " << N(c.invariant.u_bound)
      << "; invariance ratio " << N(c.invariance_ratio);
  return s.str();
}

std::string EnvelopeCertificateReport(const design::EnvelopeCertificate& c, const EnvelopeReportContext& ctx) {
  const auto& e = c.envelope;
  std::ostringstream r;
  r << "# Envelope certificate\n\n";
  r << "Asked: does the " << (c.loop == design::EnvelopeLoop::kObserver ? "observer-based controller (37)" : "state-feedback controller (9)")
    << " of `" << ctx.config << "` keep the real arm inside its operating envelope, with bounds on |e| and |u|? (`"
    << ctx.command << "`)\n\n";
  r << "Verdict: **" << design::ToString(c.verdict) << "**";
  if (c.verdict == design::Verdict::kCertified) r << ": every premise is enclosed over the envelope, both ellipsoids are proved, the initial set is inside and the loop stays in the envelope.\n\n";
  else r << ".\n\n";
  if (!c.reasons.empty()) {
    r << "Why not:\n\n";
    for (const auto& x : c.reasons) r << "- " << x << "\n";
    r << "\n";
  }
  if (!c.findings.empty()) {
    r << "Findings:\n\n";
    for (const auto& x : c.findings) r << "- " << x << "\n";
    r << "\n";
  }
  r << "Argument: the invariant-ellipsoid form of the error dynamics (" << c.derivation
    << "); the adaptive estimates enter only through what the projection guarantees (|f-hat| <= f_M, g-hat_i in [g_m,i, g_M,i]).\n\n";
  r << "## Envelope\n\n";
  r << "- positions q in " << V(e.q_min) << " .. " << V(e.q_max) << " rad; |qd_i| <= " << V(e.qd_max) << " rad/s\n";
  r << "- reference class `" << design::ToString(e.reference) << "`: q_r in " << V(e.r_min) << " .. " << V(e.r_max)
    << ", |qd_r,i| <= " << V(e.rd_max) << ", |qdd_r,i| <= " << V(e.rdd_max) << "\n";
  r << "- initial tracking error e(0) in " << V(e.e0_min) << " .. " << V(e.e0_max) << "; estimation error x-bar(0) in "
    << V(e.xbar0_min) << " .. " << V(e.xbar0_max) << "\n";
  const auto& p = e.parameters;
  r << "- m1 in [" << N(p.m1.lo) << ", " << N(p.m1.hi) << "], m2 in [" << N(p.m2.lo) << ", " << N(p.m2.hi)
    << "], l1 in [" << N(p.l1.lo) << ", " << N(p.l1.hi) << "], l2 in [" << N(p.l2.lo) << ", " << N(p.l2.hi)
    << "], payload in [" << N(p.payload.lo) << ", " << N(p.payload.hi) << "] kg; disturbance terms `"
    << robot::ToString(p.uncertainty) << "`\n\n";
  r << "## Premises (computed over the envelope)\n\n| premise | value | witness | how | binds |\n|---|---|---|---|---|\n";
  for (const auto& x : c.premises)
    r << "| " << x.symbol << " | " << N(x.value) << " | " << N(x.witness) << " | " << design::ToString(x.source) << ": "
      << x.detail << " | " << x.binds << " |\n";
  r << "\nD = diag(1/g-hat_i) in " << V(c.d_min) << " .. " << V(c.d_max) << "; a0 = " << N(c.a0) << ", q0 = " << N(c.q0)
    << "; " << c.cells.size() << " cells.\n\n";
  r << "## Argument\n\n";
  Claim(r, "invariant ellipsoid", c.invariant);
  Claim(r, "ultimate ellipsoid", c.ultimate);
  r << "- initial set inside the invariant ellipsoid: " << (c.initial_set_contained ? "yes" : "no") << "\n";
  r << "- invariance ratio (reach / room)^2: " << N(c.invariance_ratio) << (c.invariance_closes ? " < 1: closes" : ": does not close")
    << "; room per error coordinate (q, qd per joint) " << V(c.room) << "\n";
  r << "- " << c.lmi_solves << " LMI solves (alpha searched on a log grid, then golden section)";
  if (ctx.seconds > 0) r << "; " << N(ctx.seconds) << " s";
  r << "\n\n";
  if (!c.margins.empty()) {
    r << "## Physical margins\n\nHow far each envelope quantity can be scaled (about its centre; the initial errors about zero) with the certificate still holding, everything recomputed:\n\n| quantity | certifies up to | fails at | certifications |\n|---|---|---|---|\n";
    for (const auto& m : c.margins)
      r << "| " << m.quantity << " | " << N(m.factor) << " | " << (m.failing > 0 ? N(m.failing) : "not found") << " | "
        << m.certifications << " |\n";
    r << "\n";
  }
  if (!c.s_star.empty()) {
    r << "## s*, per part of the model error (a diagnostic, not part of the verdict)\n\n"
         "The largest factor on one part of E = G D - I, the other as enclosed, for which the invariant ellipsoid still "
         "holds at alpha = "
      << N(c.invariant.alpha)
      << " (decrease verified, initial set inside, invariance closes; premises fixed). A scaled E is no real plant: "
         "this says which part of the model error limits the certificate.\n\n| part | holds up to | fails at | solves |\n|---|---|---|---|\n";
    for (const auto& u : c.s_star)
      r << "| " << (u.part == "coupling" ? "coupling Lambda (E_ij, i != j)" : "input gain Delta (E_ii = g_ii/g-hat_i - 1)") << " | "
        << N(u.factor) << " | " << (u.failing > 0 ? N(u.failing) : "not found") << " | " << u.solves << " |\n";
    r << "\n";
  }
  if (c.fits) {
    const design::EnvelopeFits& f = *c.fits;
    r << "## Approximation errors over the envelope (informational, not part of the verdict)\n\n"
         "The best fuzzy approximations of F = -M^-1 (c + g + tau_c) and of g_ii = [M^-1(q)]_ii over the envelope's states and "
         "parameter box, with Theta* in the controller's projection sets (Assumption 1 and (7) of the paper, computed). "
         "The certificate does not use them: (E2) credits the adaptation with nothing. "
      << f.method << ".\n\n| system | joint | projection set | error on the samples | enclosed sup (attained >=) | "
         "without the set | contains a minimax Theta* | bound that would |\n|---|---|---|---|---|---|---|---|\n";
    for (const design::TermFit* t : {&f.f, &f.g}) {
      for (size_t i = 0; i < t->eps.size(); ++i) {
        const auto& b = t->eps[i];
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        std::string would;
        std::ostringstream w;  // (a stream: GCC 12 warns falsely on "literal" + string, -Wrestrict)
        if (t->term == "f")
          w << "f_M >= " << N(t->radius_needed);
        else
          w << "[" << N(t->lower_needed(k)) << ", " << N(t->upper_needed(k)) << "]";
        would = w.str();
        r << "| " << t->term << " | " << i + 1 << " | " << t->projection_set << " | " << N(t->eps_samples(k)) << " | "
          << N(b.upper) << " (" << N(b.lower) << (b.converged ? "" : "; budget reached") << ") | "
          << N(t->eps_unconstrained(k)) << " | " << (t->contains_minimax ? "yes" : "no") << " | "
          << (t->contains_minimax ? "-" : would) << " |\n";
      }
    }
    r << "\n";
  }
  if (!ctx.notes.empty()) {
    r << "## Notes\n\n";
    for (const auto& x : ctx.notes) r << "- " << x << "\n";
    r << "\n";
  }
  r << "Config digest (sha256 of the canonical robot, fuzzy, controller and envelope sections): `" << c.config_sha256
    << "`; fzlmi " << c.fzlmi_version << ".\n";
  return r.str();
}

}  // namespace fzlmi::design
