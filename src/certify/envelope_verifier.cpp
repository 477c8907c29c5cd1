#include "fzlmi/certify/envelope_verifier.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include "fzlmi/core/error.hpp"
#include "fzlmi/sim/batch_simulator.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/simulator.hpp"

namespace fzlmi::certify {

bool EnvelopeVerifySettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (runs < 1) return fail("runs must be >= 1");
  if (jobs < 0) return fail("jobs must be >= 0 (0: every hardware thread)");
  if (!(t_end >= 0.0) || !std::isfinite(t_end)) return fail("t_end must be >= 0 (0: the config's)");
  if (!(dt >= 0.0) || !std::isfinite(dt)) return fail("dt must be >= 0 (0: the config's)");
  if (!(tolerance >= 0.0) || !std::isfinite(tolerance)) return fail("tolerance must be >= 0");
  if (!(trace_interval >= 0.0) || !std::isfinite(trace_interval)) return fail("trace_interval must be >= 0");
  std::string w;
  if (!sampling.IsValid(&w)) return fail(w);
  return true;
}

void Reduce(EnvelopeCampaignResult* r) {
  r->runs = static_cast<int>(r->per_run.size());
  r->worst = {};
  r->residual = {};
  r->violating_runs = r->incomplete_runs = 0;
  r->worst_violating_run = -1;
  double worst_violation = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < r->runs; ++i) {
    const EnvelopeRunSummary& s = r->per_run[static_cast<size_t>(i)];
    for (int k = 0; k < kEnvelopeCheckCount; ++k) {
      const CheckWorst& w = s.worst[static_cast<size_t>(k)];
      CheckWorst& acc = r->worst[static_cast<size_t>(k)];
      acc.samples += w.samples;
      acc.violations += w.violations;
      // Strictly greater (NaN first): the lowest-index run reaching the worst ratio is kept.
      if (w.checked() && (w.ratio > acc.ratio || (std::isnan(w.ratio) && !std::isnan(acc.ratio)))) {
        acc.ratio = w.ratio;
        acc.time = w.time;
        acc.run = i;
      }
      if (w.violations > 0 && !(w.ratio <= worst_violation)) {
        worst_violation = w.ratio;
        r->worst_violating_run = i;
      }
    }
    if (r->residual.run < 0 || s.residual.worst > r->residual.worst) {
      r->residual = s.residual;
      r->residual.run = i;
    }
    if (s.violated) ++r->violating_runs;
    if (!s.completed) {
      ++r->incomplete_runs;
      if (r->worst_violating_run < 0 && !s.violated) r->worst_violating_run = i;
    }
  }
}

namespace {

// Watches one run: every check at every sample, a trace on a time grid when asked.
class EnvelopeObserver final : public sim::SampleObserver<2> {
 public:
  EnvelopeObserver(const EnvelopeClaims& claims, const Eigen::VectorXd& z0, EnvelopeRunTrace* trace, double interval)
      : checker_(claims, z0), claims_(claims), trace_(trace), interval_(interval) {}

  void OnSample(const sim::ClosedLoopSample<2>& s) override {
    EnvelopeSample& c = sample_;
    c.t = s.t;
    c.x = s.x;
    c.x_hat = s.x_hat;
    c.x_r = s.x_r;
    c.qdd_r = s.qdd_r;
    c.u = s.u;
    c.f_hat = s.f_hat;
    c.g_hat_raw = s.g_hat_raw;
    c.g_hat = s.g_hat;
    c.G = s.robot.G;
    c.F = s.robot.F;
    c.d = s.robot.d;
    checker_.Observe(c);
    const double e = s.e.norm(), u = s.u.norm();
    e_max_ = std::max(e_max_, e);
    u_max_ = std::max(u_max_, u);
    if (trace_ && s.t >= next_ - 1e-12) {
      const double root = std::sqrt(checker_.last_level());
      trace_->t.push_back(s.t);
      trace_->e_norm.push_back(e);
      trace_->u_norm.push_back(u);
      trace_->v1.push_back(checker_.last_v1());
      trace_->v2.push_back(checker_.last_v2());
      trace_->level.push_back(checker_.last_level());
      trace_->e_ultimate.push_back(claims_.ultimate.e_bound * root);
      trace_->u_ultimate.push_back(claims_.ultimate.d_max * (claims_.q0 + claims_.f_M + claims_.ultimate.k_reach * root));
      trace_->decrease_ratio.push_back(checker_.last_ratio(EnvelopeCheck::kInvariantDecrease));
      next_ = s.t + interval_;
    }
  }

  const EnvelopeRunChecker& checker() const { return checker_; }
  double e_max() const { return e_max_; }
  double u_max() const { return u_max_; }

 private:
  EnvelopeRunChecker checker_;
  const EnvelopeClaims& claims_;
  EnvelopeRunTrace* trace_;
  double interval_;
  double next_ = 0.0;
  double e_max_ = 0.0, u_max_ = 0.0;
  EnvelopeSample sample_;
};

bool Same(double a, double b) { return a == b || std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); }

}  // namespace

EnvelopeVerifier::EnvelopeVerifier(const sim::Scenario& scenario, const design::EnvelopeCertificate& certificate,
                                   const EnvelopeVerifySettings& settings)
    : scenario_(scenario), certificate_(certificate), settings_(settings) {
  std::string why;
  if (!settings_.IsValid(&why)) throw InputError("verify: " + why);
  claims_ = EnvelopeClaims::From(certificate_);
  claims_.tolerance = settings_.tolerance;
  // The fits are about the config's rule bases (the scenario's), which the certificate does not hold.
  if (claims_.fits) claims_.bases = std::make_shared<const fuzzy::FuzzyRuleBases>(scenario_.fuzzy);
  if (certificate_.scale != 1.0)
    throw InputError("verify: the certificate's scale is not 1: it describes no real plant");
  // The loop must be the one the certificate is about (CheckEnvelopeCertificate compares the
  // config's digest; these are what the campaign uses).
  const auto& ctl = scenario_.controller;
  const auto& cc = certificate_.controller;
  const int n = claims_.n;
  if (ctl.n != n) throw InputError("verify: the config's controller is not for " + std::to_string(n) + " joints");
  auto mismatch = [](const std::string& what) {
    throw InputError("verify: " + what + " differs between the config and the certificate: it is a certificate for another config");
  };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < 2; ++j) {
      if (!Same(ctl.K(i, j), cc.gains.pd(i, j))) mismatch("controller.K");
      if (!Same(ctl.L(i, j), cc.gains.observer(i, j))) mismatch("controller.L");
    }
  if (!Same(ctl.f_M, cc.f_M)) mismatch("controller.f_M");
  for (int i = 0; i < n; ++i) {
    if (!Same(ctl.GLower(i), cc.g_m(i))) mismatch("controller.g_m (joint " + std::to_string(i + 1) + ")");
    if (!Same(ctl.GUpper(i), cc.g_M(i))) mismatch("controller.g_M (joint " + std::to_string(i + 1) + ")");
  }
  if (ctl.theta_g_bound != control::ThetaGBound::kElementwise) mismatch("controller.theta_g_bound");
  if (scenario_.fuzzy.normalized != cc.normalized_basis) mismatch("fuzzy.normalized");
  scenario_.simulation.mode =
      certificate_.loop == design::EnvelopeLoop::kObserver ? sim::ControlMode::kObserver : sim::ControlMode::kState;
  scenario_.simulation.uncertainty = certificate_.envelope.parameters.uncertainty;
  if (settings_.t_end > 0.0) scenario_.simulation.options.t_end = settings_.t_end;
  if (settings_.dt > 0.0) scenario_.simulation.options.dt = settings_.dt;
  if (!scenario_.simulation.options.FitsStepBudget(&why)) throw InputError("verify: simulation options: " + why);
  // Every run must start with theta in the projection's sets: checked on run 0's loop.
  (void)ReplayScenario(0);
}

EnvelopeRun EnvelopeVerifier::Draw(int index) const {
  return SampleEnvelopeRun(certificate_.envelope, settings_.sampling, settings_.seed, index);
}

sim::Scenario EnvelopeVerifier::ReplayScenario(int index) const {
  const EnvelopeRun run = Draw(index);
  sim::Scenario sc = scenario_;
  sc.robot = run.arm;
  sc.simulation.uncertainty = run.arm.uncertainty;
  sc.simulation.reference = run.reference.ToSimulatorReference();
  sc.simulation.initial.x = run.x0;
  sc.simulation.initial.x_hat = run.xhat0;
  return sc;
}

struct EnvelopeVerifier::Prepared {
  EnvelopeRunSummary out;
  sim::Scenario sc;
  sim::BuiltScenario built;
  std::unique_ptr<EnvelopeObserver> obs;
  std::unique_ptr<sim::TrajectoryRecorder<2>> rec;
  std::vector<sim::SampleObserver<2>*> observers;
};

std::unique_ptr<EnvelopeVerifier::Prepared> EnvelopeVerifier::Prepare(int index, EnvelopeRunTrace* trace,
                                                                      bool trajectory) const {
  auto p = std::make_unique<Prepared>();
  p->out.run = Draw(index);
  p->sc = ReplayScenario(index);
  p->built = sim::BuildScenario(p->sc);  // the loop `fzlmi simulate` builds from the replay config
  // z(0) from the loop's own start: e(0) = x_r(0) - x(0), x-bar(0) = x(0) - x-hat(0).
  const Eigen::VectorXd& x0 = p->sc.simulation.initial.x;
  const Eigen::VectorXd e0 = ReferenceState0(p->out.run.reference) - x0;
  Eigen::VectorXd z0(claims_.z_size());
  if (claims_.loop == design::EnvelopeLoop::kObserver) {
    z0 << x0 - p->sc.simulation.initial.x_hat, e0;
  } else {
    z0 = e0;
  }
  p->out.v1_initial = z0.dot(claims_.invariant.P * z0);
  p->out.v2_initial = z0.dot(claims_.ultimate.P * z0);
  p->obs = std::make_unique<EnvelopeObserver>(claims_, z0, trace, settings_.trace_interval);
  p->observers.push_back(p->obs.get());
  if (trajectory) {
    p->rec = std::make_unique<sim::TrajectoryRecorder<2>>(2, p->sc.simulation.options.output_dt);
    p->observers.push_back(p->rec.get());
  }
  return p;
}

EnvelopeRunSummary EnvelopeVerifier::Collect(Prepared& p, const sim::SimulationSummary& sum,
                                             std::string* trajectory_csv) const {
  if (p.rec && trajectory_csv) {
    p.rec->Finish();
    *trajectory_csv = p.rec->Csv();
  }
  EnvelopeRunSummary& out = p.out;
  out.termination = sum.termination;
  out.t_final = sum.t_final;
  out.completed = sum.termination == sim::Termination::kCompleted;
  out.worst = p.obs->checker().worst();
  out.residual = p.obs->checker().residual();
  out.residual.run = out.run.index;
  out.violated = p.obs->checker().violated();
  out.e_max = p.obs->e_max();
  out.u_max = p.obs->u_max();
  return std::move(out);
}

EnvelopeRunSummary EnvelopeVerifier::RunOne(int index, EnvelopeRunTrace* trace, std::string* trajectory_csv) const {
  auto p = Prepare(index, trace, trajectory_csv != nullptr);
  const sim::SimulationSummary sum =
      sim::Simulate<2>(*p->built.loop, p->built.y0, p->sc.simulation.options, p->observers);
  return Collect(*p, sum, trajectory_csv);
}

std::vector<EnvelopeRunSummary> EnvelopeVerifier::RunGroup(int first, int count) const {
  std::vector<std::unique_ptr<Prepared>> runs;
  std::vector<sim::ClosedLoop<2>*> loops;
  std::vector<Eigen::VectorXd> y0;
  std::vector<std::vector<sim::SampleObserver<2>*>> observers;
  for (int i = first; i < first + count; ++i) {
    runs.push_back(Prepare(i, nullptr, false));
    loops.push_back(runs.back()->built.loop.get());
    y0.push_back(runs.back()->built.y0);
    observers.push_back(runs.back()->observers);
  }
  const auto sums = sim::SimulateBatch<2>(loops, y0, scenario_.simulation.options, observers);
  std::vector<EnvelopeRunSummary> out;
  for (std::size_t k = 0; k < runs.size(); ++k) out.push_back(Collect(*runs[k], sums[k], nullptr));
  return out;
}

EnvelopeCampaignResult EnvelopeVerifier::Run(const RunnerOptions& options) const {
  EnvelopeCampaignResult r;
  r.seed = settings_.seed;
  r.jobs = ResolveJobs(options.jobs, settings_.runs);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::optional<EnvelopeRunSummary>> slots(static_cast<std::size_t>(settings_.runs));
  RunGrouped(settings_.runs, kGroup, options, [&](int first, int count) {
    auto group = RunGroup(first, count);
    for (int k = 0; k < count; ++k)
      slots[static_cast<std::size_t>(first + k)].emplace(std::move(group[static_cast<std::size_t>(k)]));
  });
  r.per_run.reserve(slots.size());
  for (auto& s : slots) r.per_run.push_back(std::move(*s));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Reduce(&r);
  return r;
}

}  // namespace fzlmi::certify
