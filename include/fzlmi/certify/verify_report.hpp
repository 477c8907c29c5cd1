#pragma once
/// @file
/// The outputs of `fzlmi verify` (docs/usage.md, docs/verification.md):
///  - verify.json: runs, violations, the worst ratio of every check (run, time), the seed,
///    what was checked (bound forms, claims, the certificate), and one summary per run;
///  - report.md with three PNG plots (the worst run's |e| and |z| against their bounds, the
///    distribution of every run's worst ratio per check, the dV/dt margin of the run with the
///    worst decrease ratio over time);
///  - worst_run.yaml: the config that `fzlmi simulate` replays for the worst (violating, or
///    else highest-ratio) run, with its seed and index in comments, and worst_run.csv, its
///    trajectory.

#include <filesystem>
#include <string>

#include "fzlmi/certify/campaign_result.hpp"
#include "fzlmi/certify/verifier.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

struct ReportInputs {
  std::string input_file;   ///< what the user gave (certificate or config)
  std::string config_file;  ///< the config the loop came from
  bool certified_here = false;  ///< the certificate was made from the config by this run
  bool plots = true;
};

/// verify.json text.
std::string VerifyJson(const Verifier& v, const CampaignResult& r, const ReportInputs& in);

/// The run the report shows and saves: the worst violating run, or the run with the worst
/// ratio of the e check when nothing was violated.
int ReportedRun(const CampaignResult& r);

/// The replay config of run `index`: the config file's YAML with the run's masses, lengths,
/// controller gains and Q, and the simulation section replaced.
std::string ReplayConfigYaml(const Verifier& v, int index, const std::string& config_file);

/// What `fzlmi verify --diagnostic` prints after its name: the verdict line (runs violating a certified
/// bound, incomplete runs, runs outside the certified set, seed, bound forms), then one
/// indented line per checked quantity with its worst ratio, run and time.
std::string VerifyBriefReport(const Verifier& v, const CampaignResult& r);

/// Writes every output into `out` (staged; the caller commits). Replays the reported run
/// and the run with the worst dV/dt ratio to get their time series.
void WriteVerifyOutputs(const Verifier& v, const CampaignResult& r, const ReportInputs& in, StagedOutput* out);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
