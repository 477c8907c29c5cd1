#include "fzlmi/certify/campaign_result.hpp"

namespace fzlmi::certify {

void Reduce(CampaignResult* r) {
  r->runs = static_cast<int>(r->per_run.size());
  r->worst = {};
  r->worst_diagnostics = {};
  r->condition_run = r->gamma_run = -1;
  r->violating_runs = r->incomplete_runs = 0;
  r->runs_outside_set = r->violating_runs_outside_set = 0;
  r->worst_violating_run = -1;
  r->rejected_draws = r->rejected_coupling = r->rejected_input_gain = 0;
  r->runs_redrawn = r->nominal_fallbacks = r->runs_outside_envelope = r->runs_placed_on_envelope = 0;
  double worst_violation = 0.0;
  for (int i = 0; i < r->runs; ++i) {
    const RunSummary& s = r->per_run[static_cast<size_t>(i)];
    for (int k = 0; k < kCheckCount; ++k) {
      const CheckWorst& w = s.worst[static_cast<size_t>(k)];
      CheckWorst& acc = r->worst[static_cast<size_t>(k)];
      acc.samples += w.samples;
      acc.violations += w.violations;
      if (w.checked() && w.ratio > acc.ratio) {
        acc.ratio = w.ratio;
        acc.time = w.time;
        acc.run = i;
      }
      if (w.violations > 0 && w.ratio > worst_violation) {
        worst_violation = w.ratio;
        r->worst_violating_run = i;
      }
    }
    const RunDiagnostics& d = s.diagnostics;
    RunDiagnostics& D = r->worst_diagnostics;
    D.samples += d.samples;
    if (d.samples > 0 && (r->condition_run < 0 || d.condition_ratio > D.condition_ratio)) {
      D.condition_ratio = d.condition_ratio;
      D.condition_time = d.condition_time;
      r->condition_run = i;
    }
    if (d.samples > 0 && (r->gamma_run < 0 || d.gamma_ratio > D.gamma_ratio)) {
      D.gamma_ratio = d.gamma_ratio;
      D.gamma_time = d.gamma_time;
      r->gamma_run = i;
    }
    const RunScenario& sc = s.scenario;
    r->rejected_draws += sc.rejected_draws;
    r->rejected_coupling += sc.rejected_coupling;
    r->rejected_input_gain += sc.rejected_input_gain;
    r->runs_redrawn += sc.rejected_draws > 0;
    r->nominal_fallbacks += sc.nominal_fallback;
    r->runs_outside_envelope += sc.outside_envelope;
    r->runs_placed_on_envelope += sc.placed_on_envelope;
    if (s.violated) ++r->violating_runs;
    if (s.left_certified_set()) {
      ++r->runs_outside_set;
      if (s.violated) ++r->violating_runs_outside_set;
    }
    if (!s.completed) {
      ++r->incomplete_runs;
      if (r->worst_violating_run < 0 && !s.violated) r->worst_violating_run = i;
    }
  }
}

}  // namespace fzlmi::certify
