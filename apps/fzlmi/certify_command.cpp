// `fzlmi certify CONFIG`: does the stability condition hold over the uncertainty set of the
// config, with what margins and bounds? Writes certificate.json and report.md (with plots).
// Exit 0 certified, 1 not certified, 2 bad input, 3 numerical failure.
#include <chrono>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "command.hpp"
#include "fzlmi/control/controller_config.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/design/certificate_report.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/design/envelope_certificate_json.hpp"
#include "fzlmi/design/envelope_report.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/design/uncertainty_config.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/digest.hpp"
#include "fzlmi/io/fuzzy_config.hpp"
#include "fzlmi/io/plot.hpp"
#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::app {
namespace {

struct CertifyFlags {
  std::string config;
  std::string condition, mode, grid, route, solver;
  std::optional<double> scale;
  std::string out = "certify-out";
  bool no_plots = false;
  bool no_margins = false;
  bool no_fits = false;
  std::string command;
};

int RunEnvelopeCertify(const CertifyFlags& flags, const io::Config& config, const io::ConfigNode& root) {
  if (!flags.mode.empty() || !flags.grid.empty() || !flags.route.empty() || !flags.solver.empty())
    throw InputError("--mode, --grid, --route and --solver apply to the scaled-set conditions (sf, ob57, obd), not to " +
                     design::ResolveCondition(root, flags.condition));
  design::EnvelopeOverrides ov;
  ov.condition = flags.condition;
  ov.scale = flags.scale;
  ov.no_margins = flags.no_margins;
  ov.no_fits = flags.no_fits;
  const design::EnvelopeSetup setup = design::ReadEnvelopeSetup(root, ov);
  for (const char* s : {"simulation", "design", "verify", "uncertainty_set"}) root.Skip(s);
  config.RejectUnknownKeys();
  StagedOutput out(flags.out);
  const auto t0 = std::chrono::steady_clock::now();
  design::EnvelopeCertificate cert = design::CertifyEnvelope(setup.envelope, setup.controller, setup.options);
  design::AddApproximationFits(setup, &cert);
  cert.config_sha256 = io::Sha256Hex(config.CanonicalText(design::CertifiedSections()));
  design::EnvelopeReportContext ctx;
  ctx.command = flags.command;
  ctx.config = flags.config;
  ctx.notes = setup.notes;
  if (root.Has("uncertainty_set"))
    ctx.notes.push_back("uncertainty_set is not used by the envelope conditions: the coupling is enclosed over the envelope");
  ctx.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.WriteText("certificate.json", design::EnvelopeCertificateToJson(cert));
  out.WriteText("report.md", design::EnvelopeCertificateReport(cert, ctx));
  out.Commit();
  std::cout << "certify: " << design::EnvelopeBriefReport(cert) << "; " << (flags.out + "/certificate.json") << "\n";
  for (const auto& r : cert.reasons) std::cout << "  reason: " << r << "\n";
  return cert.verdict == design::Verdict::kCertified ? kExitOk : kExitNegative;
}

int RunCertify(const CertifyFlags& flags) {
  const io::Config config = io::Config::Load(flags.config);
  const io::ConfigNode root = config.Root();
  {
    design::EnvelopeLoop loop;
    if (design::ParseEnvelopeCondition(design::ResolveCondition(root, flags.condition), &loop))
      return RunEnvelopeCertify(flags, config, root);
  }
  root.Skip("envelope");
  design::CertifyOverrides ov{flags.condition, flags.mode, flags.grid, flags.route, flags.solver, flags.scale};
  const design::CertifySetup setup = design::ReadCertifySetup(root, ov);
  root.Skip("simulation");
  root.Skip("design");
  root.Skip("verify");
  config.RejectUnknownKeys();
  StagedOutput out(flags.out);
  design::Certificate cert = design::CertifyAsConfigured(setup);

  design::ReportContext ctx;
  ctx.command = flags.command;
  ctx.config = flags.config;
  ctx.notes = setup.notes;
  if (flags.no_plots) {
    ctx.plots_missing = "--no-plots";
  } else if (!io::GnuplotAvailable()) {
    ctx.plots_missing = "gnuplot (pngcairo) is not installed";
  } else {
    ctx.plots = design::WriteCertificatePlots(cert, [&](const std::string& name) { return out.Stage(name); });
  }
  out.WriteText("certificate.json", design::CertificateToJson(cert));
  out.WriteText("report.md", design::CertificateReport(cert, ctx));
  out.Commit();
  std::cout << "certify: " << design::ToString(cert.status) << " (condition " << design::ConditionName(cert.condition)
            << ", " << design::ToString(cert.mode) << ", "
            << cert.points << " points, scale " << cert.scale << "): t* = " << cert.margin
            << ", s* = " << cert.scale_margin << "; " << (flags.out + "/certificate.json") << "\n";
  for (const auto& r : cert.reasons) std::cout << "  reason: " << r << "\n";
  // Exit 0 only when the condition holds on the configured set itself (scale 1); a scaled
  // set is a diagnostic of no real plant (exit 1), and neither is a certificate of the real
  // loop (the envelope conditions are: ob_envelope, sf_envelope).
  return cert.status == design::CertificateStatus::kConditionHolds ? kExitOk : kExitNegative;
}

std::function<int()> SetupCertify(CLI::App& parent) {
  auto flags = std::make_shared<CertifyFlags>();
  CLI::App* c = parent.add_subcommand("certify", "Certify a configuration: the LMI condition over its uncertainty set");
  c->add_option("config", flags->config, "Configuration file (YAML)")->required();
  c->add_option("--condition", flags->condition, "ob_envelope | sf_envelope (the real loop over the config's envelope) | sf | ob57 | obd (scaled-set diagnostics) (default: certify.condition, else ob_envelope when the config has an envelope, else obd)")
      ->check(OneOf({"ob_envelope", "sf_envelope", "sf", "ob57", "obd"}));
  c->add_option("--mode", flags->mode, "grid | vertex (default: uncertainty_set.mode)")->check(OneOf({"grid", "vertex"}));
  c->add_option("--grid", flags->grid, "A SPEC grid instead of the config's set: paper:ND,NE,NDD, halton:n,N, S, M, L, XL");
  c->add_option("--scale", flags->scale, "Factor on the uncertainty set (default: certify.scale, else 1)")->check(Number(0.0));
  c->add_option("--route", flags->route, "synthesis (LMI core) | lyapunov (P, P0 of (13)/(44))")
      ->check(OneOf({"synthesis", "lyapunov"}));
  c->add_option("--solver", flags->solver, "SDP solver for the synthesis route: barrier | csdp (default: certify.solver, else barrier)")
      ->check(OneOf({"barrier", "csdp"}));
  c->add_option("--out", flags->out, "Output folder (certificate.json, report.md, plots)");
  c->add_flag("--no-plots", flags->no_plots, "Do not write the PNG plots");
  c->add_flag("--no-margins", flags->no_margins, "Envelope conditions: skip the physical-margin bisections");
  c->add_flag("--no-fits", flags->no_fits, "Envelope conditions: skip the approximation fits of f and g (informational)");
  return [flags, c] {
    flags->command = RecordedCommand("certify", flags->config, *c);
    return RunCertify(*flags);
  };
}

RegisterCommand reg("certify", SetupCertify);

}  // namespace
}  // namespace fzlmi::app
