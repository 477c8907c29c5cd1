#pragma once
/// @file
/// The outputs of `fzlmi verify` for an envelope certificate (docs/verification.md, "Envelope
/// certificates"), in the style of the scaled-set campaign's (verify_report.hpp):
///  - verify.json: the verdict, runs, violations, the worst ratio of every check (run, time,
///    samples, violating samples), the claims checked (the certificate recomputed from the
///    config), the envelope the runs were drawn from, the error model's residual, and one
///    summary per run with everything it drew;
///  - report.md (and, unless --no-plots, worst_run.png and ratio_distribution.png);
///  - worst_run.yaml: the config `fzlmi simulate` replays for the worst (violating, or else the
///    highest |e| ratio) run, and worst_run.csv, its trajectory.

#include <string>

#include "fzlmi/certify/envelope_verifier.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

struct EnvelopeReportInputs {
  std::string input_file;   ///< what the user gave (certificate or config)
  std::string config_file;  ///< the config the loop came from
  bool certified_here = false;  ///< the certificate was computed from the config by this run
  /// What CheckEnvelopeCertificate said (empty when certified here): kept in the report.
  std::vector<std::string> check_problems;
  bool plots = true;
};

std::string EnvelopeVerifyJson(const EnvelopeVerifier& v, const EnvelopeCampaignResult& r,
                               const EnvelopeReportInputs& in);

/// The run the report shows and saves: the worst violating run, else the run with the
/// largest |e| ratio to the invariant bound.
int ReportedEnvelopeRun(const EnvelopeCampaignResult& r);

/// The replay config of run `index`: the config file's YAML with the run's robot (masses with
/// the payload in m2, lengths, tau_c and tau_d coefficients) and simulation section replaced.
std::string EnvelopeReplayConfigYaml(const EnvelopeVerifier& v, int index, const std::string& config_file);

/// Writes every output into `out` (staged; the caller commits); replays the reported run.
void WriteEnvelopeVerifyOutputs(const EnvelopeVerifier& v, const EnvelopeCampaignResult& r,
                                const EnvelopeReportInputs& in, StagedOutput* out);

/// The one-paragraph summary `fzlmi verify` prints (also the report's verdict line).
std::string EnvelopeVerifySummary(const EnvelopeVerifier& v, const EnvelopeCampaignResult& r);

/// One indented line per checked claim or premise: its worst ratio, run and time, and
/// VIOLATED when some sample violated it (what `fzlmi verify` prints under the summary).
std::string EnvelopeVerifyWorstLines(const EnvelopeCampaignResult& r);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
