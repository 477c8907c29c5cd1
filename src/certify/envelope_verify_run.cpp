#include "fzlmi/certify/envelope_verify_run.hpp"

#include <stdexcept>
#include <utility>
#include <vector>

#include "fzlmi/certify/envelope_verify_config.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_certificate_json.hpp"
#include "fzlmi/design/envelope_check.hpp"
#include "fzlmi/design/envelope_setup.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/digest.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::certify {
namespace {

std::string Joined(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& r : items) s += (s.empty() ? "" : "; ") + r;
  return s;
}

void Apply(const CampaignOverrides& o, EnvelopeVerifySettings* settings) {
  if (o.runs) settings->runs = *o.runs;
  if (o.seed) settings->seed = *o.seed;
  if (o.jobs) settings->jobs = *o.jobs;
  if (o.t_end) settings->t_end = *o.t_end;
  if (o.dt) settings->dt = *o.dt;
}

}  // namespace

std::string ToString(EnvelopeVerifyOutcome outcome) {
  switch (outcome) {
    case EnvelopeVerifyOutcome::kPassed: return "passed";
    case EnvelopeVerifyOutcome::kViolated: return "violated";
    case EnvelopeVerifyOutcome::kNotCertified: return "not_certified";
    case EnvelopeVerifyOutcome::kClaimsDoNotHold: return "claims_do_not_hold";
  }
  return "unknown";
}

const EnvelopeVerifier& EnvelopeVerification::verifier() const {
  if (!verifier_) throw std::logic_error("EnvelopeVerification::verifier: no campaign ran (" + ToString(outcome_) + ")");
  return *verifier_;
}

const EnvelopeCampaignResult& EnvelopeVerification::result() const {
  if (!result_) throw std::logic_error("EnvelopeVerification::result: no campaign ran (" + ToString(outcome_) + ")");
  return *result_;
}

std::string EnvelopeVerification::ToJson() const { return EnvelopeVerifyJson(verifier(), result(), inputs_); }

void EnvelopeVerification::WriteOutputs(StagedOutput* out) const {
  WriteEnvelopeVerifyOutputs(verifier(), result(), inputs_, out);
}

std::string EnvelopeVerification::BriefReport() const { return EnvelopeVerifySummary(verifier(), result()); }

std::string EnvelopeVerification::WorstLines() const { return EnvelopeVerifyWorstLines(result()); }

EnvelopeVerification RunEnvelopeVerify(const EnvelopeVerifyRequest& request) {
  // The config first (strictly), so that a bad key is named whatever else is wrong.
  design::EnvelopeCertificate claimed;
  design::EnvelopeOverrides ov;
  if (request.certificate_given) {
    claimed = design::EnvelopeCertificateFromJson(request.input_text, request.input_file);
    ov.condition = design::ConditionName(claimed.loop);  // the certificate says which loop it is about
  }
  const io::Config config = io::Config::Load(request.config_file);
  const io::ConfigNode root = config.Root();
  const design::EnvelopeSetup setup = design::ReadEnvelopeSetup(root, ov);
  EnvelopeVerifySettings settings = ReadEnvelopeVerifySettings(root);
  for (const char* s : {"simulation", "design", "uncertainty_set"}) root.Skip(s);
  config.RejectUnknownKeys();
  const sim::Scenario scenario = io::ReadScenario(io::Config::Load(request.config_file));
  Apply(request.overrides, &settings);
  if (request.inputs_read) request.inputs_read();

  EnvelopeVerification v;
  const std::string sha = io::Sha256Hex(config.CanonicalText(design::CertifiedSections()));
  design::EnvelopeCertificate recomputed;
  v.inputs_.input_file = request.input_file;
  v.inputs_.config_file = request.config_file;
  v.inputs_.plots = request.plots;
  if (request.certificate_given) {
    const design::EnvelopeCheckResult check = design::CheckEnvelopeCertificate(claimed, setup, sha);
    if (!check.matches_config)
      throw InputError(request.input_file + ": a certificate for another config than " + request.config_file + " (" +
                       Joined(check.problems) + ")");
    if (check.verdict != design::Verdict::kCertified) {
      v.outcome_ = EnvelopeVerifyOutcome::kNotCertified;
      v.message_ = request.input_file + ": not certified: nothing to verify (recomputed from " + request.config_file +
                   ": " + Joined(check.recomputed.reasons) + ")";
      return v;
    }
    if (!check.consistent) {
      v.outcome_ = EnvelopeVerifyOutcome::kClaimsDoNotHold;
      v.message_ = request.input_file + ": FAILED: the certificate's claims do not hold when recomputed from " +
                   request.config_file + " (" + Joined(check.problems) + "); `fzlmi check` lists them";
      return v;
    }
    recomputed = check.recomputed;
  } else {
    // Certified here as `fzlmi certify` would, without the margins (not claims the runs check).
    design::EnvelopeCertifyOptions o = setup.options;
    o.margin_quantities.clear();
    recomputed = design::CertifyEnvelope(setup.envelope, setup.controller, o);
    recomputed.config_sha256 = sha;
    v.inputs_.certified_here = true;
    if (recomputed.verdict != design::Verdict::kCertified) {
      v.outcome_ = EnvelopeVerifyOutcome::kNotCertified;
      v.message_ = request.config_file + ": not certified: nothing to verify (" + Joined(recomputed.reasons) + ")";
      return v;
    }
    design::AddApproximationFits(setup, &recomputed);  // checked along the runs (premise_fit_f, premise_fit_g)
  }

  auto verifier = std::make_shared<const EnvelopeVerifier>(scenario, recomputed, settings);
  RunnerOptions ro;
  ro.jobs = settings.jobs;
  ro.progress = request.progress;
  auto result = std::make_shared<const EnvelopeCampaignResult>(verifier->Run(ro));
  v.outcome_ = result->violated() ? EnvelopeVerifyOutcome::kViolated : EnvelopeVerifyOutcome::kPassed;
  v.verifier_ = std::move(verifier);
  v.result_ = std::move(result);
  return v;
}

}  // namespace fzlmi::certify
