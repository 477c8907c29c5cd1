#pragma once
/// @file
/// What a verification campaign found: one summary per run (stored at its index) and the
/// reductions over runs, always taken in index order (so the worst run of a check is the
/// lowest-index run reaching the largest ratio, whatever the number of threads).

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "fzlmi/certify/checks.hpp"
#include "fzlmi/certify/run_sampling.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// Diagnostics that explain a dV/dt result (sampled every few steps, not checks):
/// the smallest eigenvalue of the condition's matrix at the run's actual (Lambda, Delta)
/// against the certified mu, and |Gamma| against the certified Gamma_0.
struct RunDiagnostics {
  double condition_ratio = 0.0;  ///< max over samples of mu / lambda_min(M(t)) (> 1: outside the certified set)
  double condition_time = 0.0;
  double gamma_ratio = 0.0;      ///< max over samples of |Gamma(t)| / Gamma_0 (> 1: an assumption fails)
  double gamma_time = 0.0;
  long long samples = 0;
};

struct RunSummary {
  RunScenario scenario;
  sim::Termination termination = sim::Termination::kCompleted;  ///< the simulator's
  double t_final = 0.0;
  double transient = 0.0;   ///< T of the run (s)
  std::array<CheckWorst, kCheckCount> worst{};
  RunDiagnostics diagnostics;
  bool completed = true;    ///< the simulation reached t_end
  bool violated = false;    ///< some check was violated
  /// The derived condition failed at the run's actual (Lambda, Delta) at some diagnostic
  /// sample (condition_ratio > 1): the run left what the certificate covers.
  bool left_certified_set() const { return diagnostics.samples > 0 && !(diagnostics.condition_ratio <= 1.0); }
};

struct CampaignResult {
  int runs = 0;
  std::uint64_t seed = 0;
  int jobs = 1;
  double wall_s = 0.0;                       ///< wall-clock time of the campaign (not deterministic)
  std::vector<RunSummary> per_run;
  std::array<CheckWorst, kCheckCount> worst{};  ///< over runs (run = the index)
  RunDiagnostics worst_diagnostics;             ///< over runs
  int condition_run = -1, gamma_run = -1;
  int violating_runs = 0;
  int runs_outside_set = 0;                  ///< runs that left the certified set (diagnostics)
  int violating_runs_outside_set = 0;        ///< violating runs among them
  int incomplete_runs = 0;                   ///< diverged or stopped before t_end
  int worst_violating_run = -1;              ///< the run with the largest ratio among violating runs (-1: none)
  /// Model draws rejected for leaving the certificate's envelope (run_sampling.hpp), in all
  /// and by reason; runs that needed a redraw; runs that fell back to the nominal arm; runs
  /// whose model is outside the envelope all the same (not even the nominal arm is inside).
  long long rejected_draws = 0, rejected_coupling = 0, rejected_input_gain = 0;
  int runs_redrawn = 0, nominal_fallbacks = 0, runs_outside_envelope = 0;
  int runs_placed_on_envelope = 0;  ///< strongest-coupling runs moved onto the envelope's extreme

  bool violated() const { return violating_runs > 0 || incomplete_runs > 0; }
};

/// Fills the reductions of `result` from result.per_run (index order).
void Reduce(CampaignResult* result);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
