#include "fzlmi/design/envelope_setup.hpp"

#include <cmath>
#include <sstream>

#include "fzlmi/control/controller_config.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_config.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/io/controller_config.hpp"
#include "fzlmi/io/fuzzy_config.hpp"
#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::design {

const std::vector<std::string>& CertifiedSections() {
  static const std::vector<std::string> s = {"controller", "envelope", "fuzzy", "robot"};
  return s;
}

std::string ResolveCondition(const io::ConfigNode& root, const std::string& flag) {
  std::string cfg;
  if (root.Has("certify")) {
    const io::ConfigNode cs = root["certify"];
    if (cs.IsMap() && cs.Has("condition"))
      cfg = cs.Choice("condition", {"sf", "ob57", "obd", "ob_envelope", "sf_envelope"});
  }
  if (!flag.empty()) return flag;
  if (!cfg.empty()) return cfg;
  return root.Has("envelope") ? "ob_envelope" : "obd";
}

EnvelopeSetup ReadEnvelopeSetup(const io::ConfigNode& root, const EnvelopeOverrides& flags) {
  EnvelopeSetup s;
  const robot::TwoLinkArmOptions arm = io::ReadTwoLinkArmOptions(root["robot"]);
  const int n = 2;
  s.bases = fuzzy::FuzzyRuleBases(io::ReadFuzzyRuleBases(root.Find("fuzzy"), n));
  const fuzzy::FuzzyRuleBases& bases = s.bases;
  const control::ControllerConfig ctrl = io::ReadControllerConfig(root["controller"], n);
  if (!root.Has("envelope"))
    root["envelope"];  // throws "missing required key": the envelope conditions need it
  s.envelope = ReadOperatingEnvelope(root["envelope"], arm);
  if (arm.variant != s.envelope.parameters.variant) s.envelope.parameters.variant = arm.variant;

  ControllerBounds& c = s.controller;
  c.gains.pd = ctrl.K;
  c.gains.observer = ctrl.L;
  c.f_M = ctrl.f_M;
  c.g_m = ctrl.GLowerJoints();
  c.g_M = ctrl.GUpperJoints();
  c.normalized_basis = bases.options().normalized;
  if (ctrl.theta_g_bound != control::ThetaGBound::kElementwise)
    root["controller"]["theta_g_bound"].Fail(
        "the envelope conditions need the element-wise reading (g-hat_i in [g_m,i, g_M,i]); frobenius does not bound "
        "each g-hat_i");

  EnvelopeCertifyOptions& o = s.options;
  const std::string cond = ResolveCondition(root, flags.condition);
  if (!ParseEnvelopeCondition(cond, &o.loop))
    throw InputError("condition '" + cond + "' is not an envelope condition (ob_envelope, sf_envelope)");
  if (const auto cs = root.Find("certify")) {
    o.scale = cs->Positive("scale", 1.0, false);
    const long long it = cs->Integer("max_iterations", o.max_iterations);
    if (it < 1 || it > 10000) (*cs)["max_iterations"].Fail("must be in [1, 10000]");
    o.max_iterations = static_cast<int>(it);
    if (const auto en = cs->Find("enclosure")) {
      const long long cells = en->Integer("cells_per_joint", o.enclosure.cells_per_joint);
      if (cells < 1 || cells > 64) (*en)["cells_per_joint"].Fail("must be in [1, 64]");
      o.enclosure.cells_per_joint = static_cast<int>(cells);
      o.enclosure.relative_gap = en->Positive("relative_gap", o.enclosure.relative_gap);
      if (o.enclosure.relative_gap >= 1) (*en)["relative_gap"].Fail("must be in (0, 1)");
      const long long boxes = en->Integer("max_boxes", o.enclosure.max_boxes);
      if (boxes < 1 || boxes > 10000000) (*en)["max_boxes"].Fail("must be in [1, 10^7]");
      o.enclosure.max_boxes = static_cast<int>(boxes);
    }
    if (const auto al = cs->Find("alpha")) {
      o.alpha_min = al->Positive("min", o.alpha_min);
      o.alpha_max = al->Positive("max", o.alpha_max);
      if (!(o.alpha_max > o.alpha_min)) (*al)["max"].Fail("must be > alpha.min");
      const long long g = al->Integer("grid", o.alpha_grid);
      if (g < 2 || g > 200) (*al)["grid"].Fail("must be in [2, 200]");
      o.alpha_grid = static_cast<int>(g);
      const long long r = al->Integer("refine", o.alpha_refine);
      if (r < 0 || r > 100) (*al)["refine"].Fail("must be in [0, 100]");
      o.alpha_refine = static_cast<int>(r);
    }
    if (const auto mg = cs->Find("margins")) {
      o.margin_quantities.clear();
      for (const auto& q : mg->Elements()) {
        const std::string name = q.AsString();
        if (name != "reference" && name != "initial_error" && name != "payload" && name != "velocity")
          q.Fail("expected reference, initial_error, payload or velocity");
        o.margin_quantities.push_back(name);
      }
    }
    if (const auto bis = cs->Find("margin_bisections")) {
      const long long b = bis->AsInteger();
      if (b < 0 || b > 50) bis->Fail("must be in [0, 50]");
      o.margin_bisections = static_cast<int>(b);
    }
    if (const auto sb = cs->Find("s_star_bisections")) {
      const long long b = sb->AsInteger();
      if (b < 0 || b > 50) sb->Fail("must be in [0, 50]");
      o.s_star_bisections = static_cast<int>(b);
    }
    if (const auto ft = cs->Find("fits")) {
      s.fits = ft->Bool("enabled", true);
      EnvelopeFitOptions& f = s.fit_options;
      const long long n_s = ft->Integer("samples", f.samples);
      if (n_s < 2 || n_s > 12) (*ft)["samples"].Fail("must be in [2, 12]");
      f.samples = static_cast<int>(n_s);
      f.relative_gap = ft->Positive("relative_gap", f.relative_gap);
      if (f.relative_gap >= 1) (*ft)["relative_gap"].Fail("must be in (0, 1)");
      const long long boxes = ft->Integer("max_boxes", f.max_boxes);
      if (boxes < 3 || boxes > 10000000) (*ft)["max_boxes"].Fail("must be in [3, 10^7]");
      f.max_boxes = static_cast<int>(boxes);
    }
    // The scaled-set conditions' keys: checked, compared with the envelope, never used.
    cs->Choice("route", {"synthesis", "lyapunov"}, "synthesis");
    cs->Choice("solver", {"barrier", "csdp"}, "barrier");
    cs->Skip("scale_margin");
    std::ostringstream os;
    if (cs->Has("q0")) {
      const double q0 = cs->Positive("q0", false);
      os << "certify.q0 = " << q0 << " (given, for the scaled-set conditions) is not used: the envelope's reference class gives |qdd_r| <= "
         << s.envelope.AccelerationBound();
      s.notes.push_back(os.str());
      os.str("");
    }
    if (cs->Has("omega0")) {
      const double w0 = cs->Positive("omega0", false);
      os << "certify.omega0 = " << w0
         << " (given, an assumption of the scaled-set conditions) is not used: the envelope certificate encloses sup |F + d| instead";
      s.notes.push_back(os.str());
    }
  }
  if (flags.scale) {
    if (!std::isfinite(*flags.scale) || *flags.scale < 0) throw InputError("--scale: must be finite and >= 0");
    o.scale = *flags.scale;
  }
  if (flags.no_margins) {
    o.margin_quantities.clear();
    o.s_star_bisections = 0;
  }
  if (flags.no_fits) s.fits = false;
  std::string why;
  if (!o.IsValid(&why)) throw InputError("certify: " + why);
  if (!s.fit_options.IsValid(&why)) throw InputError("certify.fits: " + why);
  return s;
}

void AddApproximationFits(const EnvelopeSetup& setup, EnvelopeCertificate* cert) {
  if (!setup.fits) return;
  cert->fits = FitOverEnvelope(setup.envelope, setup.bases, setup.controller, setup.fit_options);
  for (auto& f : FitFindings(*cert->fits, setup.controller)) cert->findings.push_back(std::move(f));
}

}  // namespace fzlmi::design
