#pragma once
/// @file
/// `fzlmi verify` for an envelope certificate as one library call (docs/verification.md,
/// "Envelope certificates"): the config read strictly, the certificate checked against it
/// (design::CheckEnvelopeCertificate: nothing it says about itself is trusted) or, given a
/// config, certified here as `fzlmi certify` would (without the margins, which no run checks),
/// then the campaign of certify::EnvelopeVerifier on the real loop. The result owns its
/// reports (verify.json, report.md and the rest of the output set, the summary, the worst
/// lines), as Ceres's Solver::Summary owns FullReport: a program that links fzlmi gets the
/// command line's words and files.

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "fzlmi/certify/campaign.hpp"
#include "fzlmi/certify/envelope_verifier.hpp"
#include "fzlmi/certify/envelope_verify_report.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// Campaign settings given over the config's verify section (the command line's --runs,
/// --seed, --jobs, --t-end, --dt); an empty one keeps the config's value.
struct CampaignOverrides {
  std::optional<int> runs;
  std::optional<std::uint64_t> seed;
  std::optional<int> jobs;
  std::optional<double> t_end, dt;
};

/// What an envelope verification is given.
struct EnvelopeVerifyRequest {
  /// The certificate.json or the config, as the user named it (reports and messages say it).
  std::string input_file;
  /// True when `input_text` is an envelope certificate (JSON); else `input_file` is the
  /// config, certified here.
  bool certificate_given = false;
  /// The certificate's text (read by the caller; unused for a config).
  std::string input_text;
  /// The config the loop comes from (robot, fuzzy, controller, simulation, envelope, certify,
  /// verify): `input_file` itself when that is the config.
  std::string config_file;
  CampaignOverrides overrides;
  /// Plots in the output set (gnuplot; the caller checks it is there).
  bool plots = true;
  /// Called once the config has been read and checked, before the certificate is checked or
  /// certified and the runs start: the command line checks its output folder there, so that a
  /// bad --out is refused before anything long runs. An InputError it throws ends the call.
  std::function<void()> inputs_read;
  /// Campaign progress (RunnerOptions::progress), on the calling thread.
  std::function<void(const CampaignProgress&)> progress;
};

/// What came of an envelope verification.
enum class EnvelopeVerifyOutcome {
  kPassed,           ///< the campaign ran and every claim and premise held at every sample
  kViolated,         ///< the campaign ran and some claim or premise failed (or a run did not complete)
  kNotCertified,     ///< the certificate (recomputed) or the config is not certified: nothing ran
  kClaimsDoNotHold,  ///< the certificate's claims differ from their recomputation: nothing ran
};

/// "passed", "violated", "not_certified", "claims_do_not_hold".
std::string ToString(EnvelopeVerifyOutcome outcome);

/// The outcome of RunEnvelopeVerify, with its reports.
class EnvelopeVerification {
 public:
  EnvelopeVerifyOutcome outcome() const { return outcome_; }
  /// True when the campaign ran (kPassed or kViolated): the output set and reports exist.
  bool ran() const { return verifier_ != nullptr; }
  /// When nothing ran: why, in one line without the program's name ("c.json: not certified:
  /// nothing to verify (...)", "c.json: FAILED: the certificate's claims do not hold ...").
  const std::string& message() const { return message_; }

  /// The campaign's parts (ran() only; std::logic_error otherwise).
  const EnvelopeVerifier& verifier() const;
  const EnvelopeCampaignResult& result() const;
  const EnvelopeReportInputs& inputs() const { return inputs_; }

  /// verify.json (EnvelopeVerifyJson).
  std::string ToJson() const;
  /// The whole output set into `out` (verify.json, report.md, worst_run.yaml, worst_run.csv
  /// and, with plots, worst_run.png and ratio_distribution.png), staged: the caller commits.
  void WriteOutputs(StagedOutput* out) const;
  /// The one-paragraph summary (EnvelopeVerifySummary; also report.md's verdict line).
  std::string BriefReport() const;
  /// One indented line per checked claim or premise (EnvelopeVerifyWorstLines).
  std::string WorstLines() const;

 private:
  friend EnvelopeVerification RunEnvelopeVerify(const EnvelopeVerifyRequest& request);
  EnvelopeVerifyOutcome outcome_ = EnvelopeVerifyOutcome::kNotCertified;
  std::string message_;
  std::shared_ptr<const EnvelopeVerifier> verifier_;
  std::shared_ptr<const EnvelopeCampaignResult> result_;
  EnvelopeReportInputs inputs_;
};

/// Reads request.config_file strictly (unknown keys, the envelope, certify and verify
/// sections, the loop), checks the certificate against it or certifies it, and runs the
/// campaign. InputError for bad input (a bad key, a certificate for another config, bad
/// settings), never for a "no": that is the outcome.
EnvelopeVerification RunEnvelopeVerify(const EnvelopeVerifyRequest& request);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
