// `fzlmi verify CERTIFICATE_OR_CONFIG`: a simulation campaign that checks every claim of a
// certificate on the closed loop (docs/verification.md, docs/usage.md).
//  - An envelope certificate (ob_envelope, sf_envelope) is a claim about the real loop: it is
//    checked against the config first (design::CheckEnvelopeCertificate: nothing it says about
//    itself is trusted), then every recomputed claim and premise is checked along runs of the
//    real loop drawn from its envelope (certify/envelope_verifier.hpp).
//  - A scaled-set certificate (sf, ob57, obd) describes a scaled plant, not the real robot: its
//    campaign runs only with --diagnostic, and says so in its first line.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "command.hpp"
#include "fzlmi/certify/campaign.hpp"
#include "fzlmi/certify/envelope_verify_run.hpp"
#include "fzlmi/certify/verifier.hpp"
#include "fzlmi/certify/verify_config.hpp"
#include "fzlmi/certify/verify_report.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/certify/certificate_view.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/design/envelope_certificate_json.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/plot.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::app {
namespace {

struct VerifyFlags {
  std::string input;
  std::string config;
  std::optional<long long> runs, seed;
  std::optional<int> jobs;
  std::optional<double> t_end, dt;
  std::optional<certify::BoundForms> bounds;  ///< --bounds (scaled-set certificates)
  std::string out = "verify-out";
  bool no_plots = false;
  bool quiet = false;
  bool diagnostic = false;
};

// Given a config, verify certifies it first, exactly as `fzlmi certify CONFIG` would (the
// same reader, design::ReadCertifySetup, and the same solver), and reads the certificate
// back through its JSON so that the campaign sees what a certificate file would hold.
certify::CertificateView CertifyConfigForVerify(const std::string& config_file,
                                                std::shared_ptr<const design::LambdaSet>* set) {
  const io::Config config = io::Config::Load(config_file);
  const io::ConfigNode root = config.Root();
  const design::CertifySetup setup = design::ReadCertifySetup(root, design::CertifyOverrides{});
  for (const char* other : {"simulation", "design", "verify", "envelope"}) root.Skip(other);
  config.RejectUnknownKeys();
  const design::Certificate cert = design::CertifyAsConfigured(setup);
  *set = std::make_shared<design::LambdaSet>(setup.set);
  return certify::ReadCertificateJson(design::CertificateToJson(cert), config_file + " (certified by verify)");
}

// The config's own set, when a given certificate names it (its `set` is the description the
// config's uncertainty_set gives): the envelope the model draws are kept in. A SPEC grid name
// needs no config (the Verifier rebuilds it); a config whose certify sections do not read
// gives none (the report then says the draws are not restricted).
std::shared_ptr<const design::LambdaSet> ConfigSetNamed(const std::string& config_file, const std::string& name) {
  try {
    design::ParseGridSpec(name);
    return nullptr;
  } catch (const InputError&) {
  }
  try {
    const io::Config config = io::Config::Load(config_file);
    const design::CertifySetup setup = design::ReadCertifySetup(config.Root(), design::CertifyOverrides{});
    if (setup.set.description == name) return std::make_shared<design::LambdaSet>(setup.set);
  } catch (const InputError&) {
  }
  return nullptr;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot read it");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A certificate is a JSON object; anything else is read as a YAML config.
bool LooksLikeJson(const std::string& text) {
  for (char c : text) {
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t') continue;
    return c == '{';
  }
  return false;
}

/// The campaign flags over the config's verify section of a scaled-set certificate (the
/// values are range-checked by the flags' validators).
void ApplyCampaignFlags(const VerifyFlags& f, certify::VerifySettings* settings) {
  if (f.runs) settings->runs = static_cast<int>(*f.runs);
  if (f.seed) settings->seed = static_cast<std::uint64_t>(*f.seed);
  if (f.jobs) settings->jobs = *f.jobs;
  if (f.t_end) settings->t_end = *f.t_end;
  if (f.dt) settings->dt = *f.dt;
}

// An envelope certificate (or an envelope config, certified here) checked on the real loop:
// certify::RunEnvelopeVerify does it; here, the flags, the output folder and the exit status.
int RunEnvelopeVerify(const VerifyFlags& f, const std::string& text, bool certificate_given,
                      const std::string& config_file) {
  if (f.diagnostic)
    throw InputError("--diagnostic: applies to scaled-set certificates (sf, ob57, obd) only; an envelope certificate "
                     "is checked on the real loop");
  if (f.bounds)
    throw InputError("--bounds: applies to scaled-set certificates only; an envelope certificate's bounds are its own");
  certify::EnvelopeVerifyRequest request;
  request.input_file = f.input;
  request.certificate_given = certificate_given;
  if (certificate_given) request.input_text = text;
  request.config_file = config_file;
  if (f.runs) request.overrides.runs = static_cast<int>(*f.runs);
  if (f.seed) request.overrides.seed = static_cast<std::uint64_t>(*f.seed);
  request.overrides.jobs = f.jobs;
  request.overrides.t_end = f.t_end;
  request.overrides.dt = f.dt;
  request.plots = !f.no_plots;
  std::optional<StagedOutput> out;
  request.inputs_read = [&] {
    if (!f.no_plots && !io::GnuplotAvailable())
      throw InputError("gnuplot with the pngcairo terminal is not available: install it or pass --no-plots");
    out.emplace(f.out);  // checks the folder before anything long runs
  };
  std::optional<certify::ProgressBar> bar;
  if (!f.quiet && StderrIsTerminal()) {
    bar.emplace(std::cerr, "verify");
    request.progress = [&](const certify::CampaignProgress& p) { bar->Update(p); };
  }
  const certify::EnvelopeVerification v = certify::RunEnvelopeVerify(request);
  if (bar) bar->Finish();
  if (!v.ran()) {
    std::cerr << "fzlmi verify: " << v.message() << "\n";
    return kExitNegative;
  }
  v.WriteOutputs(&*out);
  out->Commit();
  const bool violated = v.outcome() == certify::EnvelopeVerifyOutcome::kViolated;
  // Loud whatever --quiet says: a certified claim about the real loop failed.
  if (violated) std::cerr << "fzlmi verify: " << v.BriefReport() << "\n";
  if (!f.quiet) {
    std::cout << "fzlmi verify: " << v.BriefReport() << "\n" << v.WorstLines();
    std::cout << "  outputs: " << f.out << "/verify.json, report.md\n";
  }
  return violated ? kExitNegative : kExitOk;
}

int RunVerify(const VerifyFlags& f) {
  if (std::filesystem::is_directory(f.input))
    throw InputError(f.input + ": is a folder, not a certificate or a config");
  const std::string text = Slurp(f.input);
  if (text.find_first_not_of(" \t\r\n") == std::string::npos)
    throw InputError(f.input + ": is empty: expected certificate.json or a config");
  const bool certificate_given = LooksLikeJson(text);
  std::string config_file;
  if (certificate_given) {
    if (f.config.empty())
      throw InputError(f.input + ": a certificate needs --config CONFIG (the loop it certifies: robot, fuzzy, controller, simulation)");
    config_file = f.config;
  } else {
    if (!f.config.empty() && f.config != f.input)
      throw InputError("--config: given a config as input, there is no other config to read (" + f.config + ")");
    config_file = f.input;
  }
  if (std::filesystem::is_directory(config_file))
    throw InputError(config_file + ": is a folder, not a config");
  {
    bool envelope = false;
    if (certificate_given) {
      envelope = design::IsEnvelopeCertificateJson(text);
    } else {
      const io::Config probe = io::Config::Load(config_file);
      design::EnvelopeLoop loop;
      envelope = design::ParseEnvelopeCondition(design::ResolveCondition(probe.Root(), ""), &loop);
    }
    if (envelope) return RunEnvelopeVerify(f, text, certificate_given, config_file);
  }

  // A scaled-set certificate: the config first (strictly), so that a bad key is named whatever else is wrong.
  const io::Config scenario_cfg = io::Config::Load(config_file);
  const sim::Scenario scenario = io::ReadScenario(scenario_cfg);
  const io::Config verify_cfg = io::Config::Load(config_file);
  certify::VerifySettings settings = certify::ReadVerifySettings(verify_cfg, scenario);
  {
    const io::ConfigNode root = verify_cfg.Root();
    for (const char* other : {"robot", "fuzzy", "controller", "simulation", "uncertainty_set", "certify", "design", "envelope"})
      root.Skip(other);
    verify_cfg.RejectUnknownKeys();
  }
  ApplyCampaignFlags(f, &settings);
  if (f.bounds) settings.bounds = *f.bounds;
  if (!f.diagnostic) {
    if (certificate_given) certify::ReadCertificateJson(text, f.input);  // a malformed file is bad input first
    std::cerr << "fzlmi verify: " << f.input << ": a scaled-set " << (certificate_given ? "certificate" : "config")
              << " (conditions sf, ob57, obd) describes a plant with a scaled input coupling, not the real robot, so no "
                 "campaign of it can say a certificate of the real loop passed: certify with an envelope condition "
                 "(certify.condition: sf_envelope or ob_envelope, with an envelope section) and verify that "
                 "certificate, or pass --diagnostic to run the scaled-plant diagnostic\n";
    return kExitNegative;
  }
  if (!f.no_plots && !io::GnuplotAvailable())
    throw InputError("gnuplot with the pngcairo terminal is not available: install it or pass --no-plots");
  StagedOutput out(f.out);  // checks the folder before anything long runs

  certify::CertificateView cert;
  bool certified_here = false;
  if (certificate_given) {
    cert = certify::ReadCertificateJson(text, f.input);
    settings.certified_set = ConfigSetNamed(config_file, cert.set);
  } else {
    cert = CertifyConfigForVerify(config_file, &settings.certified_set);
    certified_here = true;
    if (!design::ConditionHoldsOnItsSet(cert.status)) {
      std::string why;
      for (const auto& r : cert.reasons) why += (why.empty() ? "" : "; ") + r;
      throw InputError(config_file + ": certification is not possible, so there is nothing to verify (status '" +
                       design::ToString(cert.status) + "'" + (why.empty() ? "" : ": " + why) + ")");
    }
  }

  const certify::Verifier verifier(scenario, cert, settings);

  certify::RunnerOptions ro;
  ro.jobs = settings.jobs;
  std::optional<certify::ProgressBar> bar;
  if (!f.quiet && StderrIsTerminal()) {
    bar.emplace(std::cerr, "verify");
    ro.progress = [&](const certify::CampaignProgress& p) { bar->Update(p); };
  }
  const certify::CampaignResult result = verifier.Run(ro);
  if (bar) bar->Finish();

  certify::ReportInputs in;
  in.input_file = f.input;
  in.config_file = config_file;
  in.certified_here = certified_here;
  in.plots = !f.no_plots;
  certify::WriteVerifyOutputs(verifier, result, in, &out);
  out.Commit();

  if (!f.quiet) {
    std::cout << "fzlmi verify --diagnostic (a scaled plant, not the real robot): "
              << certify::VerifyBriefReport(verifier, result);
    std::cout << "  outputs: " << f.out << "/verify.json, report.md\n";
  }
  return result.violated() ? kExitNegative : kExitOk;
}

std::function<int()> SetupVerify(CLI::App& parent) {
  auto flags = std::make_shared<VerifyFlags>();
  auto* cmd = parent.add_subcommand("verify", "Check a certificate's claims on the closed loop by a simulation campaign");
  cmd->add_option("CERTIFICATE_OR_CONFIG", flags->input,
                  "certificate.json (with --config) or a config (certified first)")
      ->required();
  cmd->add_option("--config", flags->config, "the config whose loop the certificate certifies (with a certificate)");
  cmd->add_option("--runs", flags->runs, "number of runs (default verify.runs, else 1000)")->check(Integer(1, 100000000));
  cmd->add_option("--seed", flags->seed, "campaign seed (default verify.seed, else 1)")->check(Integer(0, std::numeric_limits<long long>::max()));
  cmd->add_option("--jobs", flags->jobs, "worker threads (default 0: every hardware thread)")->check(Integer(0, 1024));
  cmd->add_option("--t-end", flags->t_end, "simulated time per run (s; default verify.t_end, else simulation.t_end)")->check(Number(0.0, std::numeric_limits<double>::infinity(), true));
  cmd->add_option("--dt", flags->dt, "integration step (s; default verify.dt, else simulation.dt)")->check(Number(0.0, std::numeric_limits<double>::infinity(), true));
  auto bounds = std::make_shared<certify::BoundForms>(certify::BoundForms::kCorrected);
  CLI::Option* bounds_flag =
      cmd->add_option("--bounds", *bounds, "scaled-set certificates (--diagnostic): which bounds to check, corrected (default) or printed")
          ->transform(Choice<certify::BoundForms>(
              {{"corrected", certify::BoundForms::kCorrected}, {"printed", certify::BoundForms::kPrinted}}));
  cmd->add_option("--out", flags->out, "output folder (default verify-out)");
  cmd->add_flag("--no-plots", flags->no_plots, "do not write PNG plots (no gnuplot needed)");
  cmd->add_flag("--quiet", flags->quiet, "no progress bar and no summary on standard output");
  cmd->add_flag("--diagnostic", flags->diagnostic,
                "run the campaign of a scaled-set certificate (sf, ob57, obd): a diagnostic of a scaled plant, not a "
                "check of the real robot");
  return [flags, bounds, bounds_flag] {
    if (bounds_flag->count() > 0) flags->bounds = *bounds;
    return RunVerify(*flags);
  };
}

RegisterCommand reg("verify", SetupVerify);

}  // namespace
}  // namespace fzlmi::app
