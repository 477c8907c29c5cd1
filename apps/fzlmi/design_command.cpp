// `fzlmi design CONFIG`: which gains K, L make the stability condition hold over the
// config's uncertainty set with the largest certified value? NLopt (global, then local)
// on the gains, Ipopt on gains and Lyapunov matrices together, every value by the LMI
// core, the chosen gains certified by design::Certify. Writes design.yaml (the config with
// the chosen gains), certificate.json (certify's, plus the gains and the search) and
// report.md with plots. Exit 0 certified, 1 not certified, 2 bad input, 3 numerical failure.
#include <chrono>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/design/certificate_report.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/design/design_config.hpp"
#include "fzlmi/design/design_report.hpp"
#include "fzlmi/design/design_run.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/config_writer.hpp"
#include "fzlmi/io/plot.hpp"

namespace fzlmi::app {
namespace {

struct DesignFlags {
  std::string config;
  std::string condition, objective, mode, grid, solver;
  std::optional<double> scale;
  std::optional<long long> budget, seed;
  std::string out = "design-out";
  bool no_refine = false;
  bool no_plots = false;
  std::string command;
};

int RunDesign(const DesignFlags& flags) {
  const auto t_start = std::chrono::steady_clock::now();
  const io::Config config = io::Config::Load(flags.config);
  const io::ConfigNode root = config.Root();
  design::CertifyOverrides ov{flags.condition, flags.mode, flags.grid, "synthesis", flags.solver, flags.scale};
  const design::CertifySetup setup = design::ReadCertifySetup(root, ov);
  design::DesignOptions o;
  design::ReadDesignSection(root["design"], setup.n, &o);
  root.Skip("simulation");
  root.Skip("verify");
  root.Skip("envelope");
  config.RejectUnknownKeys();
  // (the flags' values are checked by their validators)
  if (!flags.objective.empty()) o.search.objective = design::ParseDesignObjective(flags.objective);
  if (flags.budget) o.search.budget = static_cast<int>(*flags.budget);
  if (flags.seed) o.search.seed = static_cast<unsigned>(*flags.seed);
  if (flags.no_refine) o.refine = false;
  StagedOutput out(flags.out);

  const design::DesignRun run = design::RunDesign(setup, o);
  const design::Certificate& cert = run.certificate;
  const bool obs = run.UsesObserver();

  // design.yaml: the input config with the chosen gains.
  std::ostringstream header;
  header << "Written by `" << flags.command << "` from " << flags.config << ".\n"
         << "controller.K" << (obs ? " and controller.L are" : " is") << " the chosen gains ("
         << design::ToString(cert.status) << ": s* = " << design::ReportNumber(cert.scale_margin) << " for condition "
         << design::ConditionName(cert.condition) << "); every other value is the input's.\n"
         << "Comments of the input are not kept: docs/config.md explains every key.";
  std::vector<io::ConfigMatrixValue> values = {{{"controller", "K"}, run.chosen.pd}};
  if (obs) values.push_back({{"controller", "L"}, run.chosen.observer});
  out.WriteText("design.yaml", io::ConfigWithValues(flags.config, values, header.str()));
  out.WriteText("certificate.json", design::DesignRunToJson(run));

  design::ReportContext ctx;
  ctx.command = flags.command;
  ctx.config = flags.config;
  ctx.notes = setup.notes;
  if (flags.no_plots) {
    ctx.plots_missing = "--no-plots";
  } else if (!io::GnuplotAvailable()) {
    ctx.plots_missing = "gnuplot (pngcairo) is not installed";
  } else {
    ctx.plots = design::WriteDesignPlots(run, [&](const std::string& name) { return out.Stage(name); });
  }
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.WriteText("report.md", design::DesignReport(run, ctx, flags.out, total));
  out.Commit();

  std::cout << "design: " << run.BriefReport() << "; " << flags.out << "/design.yaml\n";
  for (const auto& reason : cert.reasons) std::cout << "  reason: " << reason << "\n";
  // The same rule as certify's: exit 0 only when the condition holds on the configured set itself.
  return cert.status == design::CertificateStatus::kConditionHolds ? kExitOk : kExitNegative;
}

std::function<int()> SetupDesign(CLI::App& parent) {
  auto flags = std::make_shared<DesignFlags>();
  CLI::App* c = parent.add_subcommand("design", "Search the gains K, L that certify the condition with the largest margin");
  c->add_option("config", flags->config, "Configuration file (YAML)")->required();
  c->add_option("--condition", flags->condition, "sf | ob57 | obd (default: certify.condition, else obd)")
      ->check(OneOf({"sf", "ob57", "obd"}));
  c->add_option("--objective", flags->objective, "scale_margin | margin | bound (default: design.objective)")
      ->check(OneOf({"scale_margin", "margin", "bound"}));
  c->add_option("--mode", flags->mode, "grid | vertex (default: uncertainty_set.mode)")->check(OneOf({"grid", "vertex"}));
  c->add_option("--grid", flags->grid, "A SPEC grid instead of the config's set: paper:ND,NE,NDD, halton:n,N, S, M, L, XL");
  c->add_option("--scale", flags->scale, "Factor on the set to certify (default: certify.scale, else 1)")->check(Number(0.0));
  c->add_option("--budget", flags->budget, "Inner evaluations of the NLopt phases (default: design.budget)")->check(Integer(1, 100000));
  c->add_option("--seed", flags->seed, "Seed of the global phase (default: design.seed)")->check(Integer(0, 4294967295LL));
  c->add_option("--solver", flags->solver, "SDP solver of the inner problems: barrier | csdp (default: certify.solver)")
      ->check(OneOf({"barrier", "csdp"}));
  c->add_flag("--no-refine", flags->no_refine, "Skip the Ipopt refinement of gains and Lyapunov matrices");
  c->add_option("--out", flags->out, "Output folder (design.yaml, certificate.json, report.md, plots)");
  c->add_flag("--no-plots", flags->no_plots, "Do not write the PNG plots");
  return [flags, c] {
    flags->command = RecordedCommand("design", flags->config, *c);
    return RunDesign(*flags);
  };
}

RegisterCommand reg("design", SetupDesign);

}  // namespace
}  // namespace fzlmi::app
