#pragma once
/// @file
/// The verification campaign of an envelope certificate (docs/verification.md, "Envelope
/// certificates"): the REAL closed loop of the config, runs drawn from the certificate's
/// operating envelope only (envelope_sampling.hpp), every claim and premise checked at every
/// sample (envelope_checks.hpp).
///
/// The loop is the config's, unchanged: its robot parameters are replaced by each run's draw
/// from the envelope, its fuzzy systems, controller (K, L, Q, f_M, g_m,i, g_M,i, the laws) and
/// initial theta are the config's, the mode follows the certificate's loop (observer for
/// ob_envelope, state for sf_envelope), the integrator and step the config's simulation section
/// (or verify.t_end, verify.dt). No plant is scaled and no box of the `verify` section is used.
/// The claims are those of the certificate recomputed from the config
/// (design::CheckEnvelopeCertificate's `recomputed`), never the file's numbers.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fzlmi/certify/campaign.hpp"
#include "fzlmi/certify/envelope_checks.hpp"
#include "fzlmi/certify/envelope_sampling.hpp"
#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// Settings of an envelope campaign (the `verify` section and the flags).
struct EnvelopeVerifySettings {
  int runs = 1000;
  std::uint64_t seed = 1;
  int jobs = 0;         ///< 0: every hardware thread
  double t_end = 0.0;   ///< s; 0: the config's simulation.t_end
  double dt = 0.0;      ///< s; 0: the config's simulation.dt
  EnvelopeSamplingOptions sampling;
  /// Relative tolerance of every check (ratio > 1 + tolerance: violated).
  double tolerance = 1e-9;
  double trace_interval = 1e-3;  ///< s between points of a replayed run's trace (the transients last ms)
  bool IsValid(std::string* why) const;
};

/// One run's result.
struct EnvelopeRunSummary {
  EnvelopeRun run;
  sim::Termination termination = sim::Termination::kCompleted;  ///< the simulator's
  double t_final = 0.0;
  bool completed = true;
  bool violated = false;
  double v1_initial = 0.0, v2_initial = 0.0;  ///< V1(z(0)), V2(z(0))
  std::array<CheckWorst, kEnvelopeCheckCount> worst{};
  ModelResidual residual;
  /// Largest observed |e| and |u| over the run.
  double e_max = 0.0, u_max = 0.0;
};

struct EnvelopeCampaignResult {
  int runs = 0;
  std::uint64_t seed = 0;
  int jobs = 1;
  double wall_s = 0.0;  ///< wall time (not deterministic; verify.json does not hold it)
  std::vector<EnvelopeRunSummary> per_run;
  std::array<CheckWorst, kEnvelopeCheckCount> worst{};  ///< over runs (run = the index)
  ModelResidual residual;                               ///< over runs
  int violating_runs = 0;
  int incomplete_runs = 0;
  int worst_violating_run = -1;  ///< the violating (or else incomplete) run with the largest ratio
  bool violated() const { return violating_runs > 0 || incomplete_runs > 0; }
};

/// Fills the reductions of `r` from r.per_run, in index order.
void Reduce(EnvelopeCampaignResult* r);

/// A replayed run's time series (for the plots).
struct EnvelopeRunTrace {
  std::vector<double> t, e_norm, u_norm, v1, v2, level, e_ultimate, u_ultimate, decrease_ratio;
};

class EnvelopeVerifier {
 public:
  /// `scenario`: the config's loop (robot, fuzzy, controller, simulation); `certificate`: the
  /// certificate recomputed from the config. InputError when the certificate is not certified,
  /// its controller is not the config's, or the settings are invalid.
  EnvelopeVerifier(const sim::Scenario& scenario, const design::EnvelopeCertificate& certificate,
                   const EnvelopeVerifySettings& settings);

  EnvelopeRun Draw(int index) const;
  /// The scenario `fzlmi simulate` replays for run `index` (same loop, same initial values).
  sim::Scenario ReplayScenario(int index) const;
  /// One run (thread-safe). `trace` and `trajectory_csv` receive its time series when given.
  EnvelopeRunSummary RunOne(int index, EnvelopeRunTrace* trace = nullptr, std::string* trajectory_csv = nullptr) const;
  /// Runs first..first+count-1 integrated together (sim::SimulateBatch: bit for bit RunOne's).
  std::vector<EnvelopeRunSummary> RunGroup(int first, int count) const;
  static constexpr int kGroup = 4;
  /// The campaign: the same numbers for a seed whatever options.jobs.
  EnvelopeCampaignResult Run(const RunnerOptions& options) const;

  const EnvelopeClaims& claims() const { return claims_; }
  const design::EnvelopeCertificate& certificate() const { return certificate_; }
  const EnvelopeVerifySettings& settings() const { return settings_; }
  const sim::Scenario& scenario() const { return scenario_; }

 private:
  struct Prepared;
  std::unique_ptr<Prepared> Prepare(int index, EnvelopeRunTrace* trace, bool trajectory) const;
  EnvelopeRunSummary Collect(Prepared& p, const sim::SimulationSummary& sum, std::string* trajectory_csv) const;
  sim::Scenario scenario_;
  design::EnvelopeCertificate certificate_;
  EnvelopeVerifySettings settings_;
  EnvelopeClaims claims_;
};

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
