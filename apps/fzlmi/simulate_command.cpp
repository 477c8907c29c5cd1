// `fzlmi simulate CONFIG`: the closed loop of section 5 from a config file to
// trajectory.csv, summary.json and PNG plots like the paper's Figs. 3-6 (docs/simulation.md).
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/core/staged_output.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/plot.hpp"
#include "fzlmi/io/run_plots.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/run_report.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::app {
namespace {

struct SimulateFlags {
  std::string config;
  // Set only when the flag is given (the config's value stands otherwise).
  std::optional<sim::Reference::Kind> reference;
  std::optional<robot::UncertaintySelection> uncertainty;
  std::optional<sim::ControlMode> mode;
  std::optional<sim::IntegratorKind> integrator;
  std::optional<double> t_end, dt;
  std::string out = "simulate-out";
  bool no_plots = false;
  bool quiet = false;
};

/// A progress line on a terminal, refreshed at most every 0.2 s of wall time.
class Progress final : public sim::SampleObserver<2> {
 public:
  explicit Progress(double t_end) : t_end_(t_end), last_(std::chrono::steady_clock::now()) {}
  void OnSample(const sim::ClosedLoopSample<2>& s) override {
    if (++count_ % 4096 != 0) return;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_).count() < 0.2) return;
    last_ = now;
    std::fprintf(stderr, "\rsimulate: t = %6.2f / %.2f s (%3.0f%%)", s.t, t_end_, 100.0 * s.t / t_end_);
    shown_ = true;
  }
  ~Progress() override {
    if (shown_) std::fprintf(stderr, "\r%60s\r", "");
  }

 private:
  double t_end_;
  std::chrono::steady_clock::time_point last_;
  long long count_ = 0;
  bool shown_ = false;
};

int RunSimulate(const SimulateFlags& flags) {
  const io::Config config = io::Config::Load(flags.config);
  sim::Scenario sc = io::ReadScenario(config);
  auto& s = sc.simulation;
  if (flags.reference) s.reference.kind = *flags.reference;
  if (flags.uncertainty) s.uncertainty = *flags.uncertainty;
  if (flags.mode) s.mode = *flags.mode;
  if (flags.integrator) s.options.integrator = *flags.integrator;
  if (flags.t_end) s.options.t_end = *flags.t_end;
  if (flags.dt) s.options.dt = *flags.dt;
  std::string why, field;
  if (!s.options.IsValid(&why, &field) || !s.options.FitsStepBudget(&why, &field)) {
    // Only flags can make valid config options invalid here: name the flag at fault.
    const bool t_end_flag = flags.t_end.has_value(), dt_flag = flags.dt.has_value();
    std::string what = "--t-end/--dt";
    if (field == "t_end" && t_end_flag) what = "--t-end";
    else if (field == "dt" && dt_flag) what = "--dt";
    else if (field == "t_end" && dt_flag) what = "--dt";
    else if (!t_end_flag && !dt_flag) what = "--integrator";
    throw InputError(what + ": " + why);
  }
  sim::BuiltScenario built = sim::BuildScenario(sc);
  if (!flags.no_plots && !io::GnuplotAvailable())
    throw InputError("gnuplot (with the pngcairo terminal) is not available: install gnuplot or pass --no-plots");

  // Input is valid: only now touch the output folder.
  const auto wall_start = std::chrono::steady_clock::now();
  StagedOutput out(flags.out);
  sim::RunMetrics<2> metrics(2, s.options.t_end / 2, 1.0);
  sim::TrajectoryRecorder<2> recorder(2, s.options.output_dt);
  std::vector<sim::SampleObserver<2>*> observers{&metrics, &recorder};
  std::unique_ptr<Progress> progress;
  if (!flags.quiet && StderrIsTerminal()) {
    progress = std::make_unique<Progress>(s.options.t_end);
    observers.push_back(progress.get());
  }
  sim::SimulationSummary summary = sim::Simulate<2>(*built.loop, built.y0, s.options, observers);
  progress.reset();
  recorder.Finish();

  out.WriteText("trajectory.csv", recorder.Csv());
  if (!flags.no_plots) {
    std::string what = std::string(sim::ToString(s.reference.kind)) + ", uncertainty " +
                       robot::ToString(s.uncertainty) + ", " + sim::ToString(s.mode) + " mode, " +
                       built.arm->name();
    for (char& ch : what)
      if (ch == '_') ch = ' ';  // gnuplot's enhanced text would read '_' as a subscript
    io::WriteRunPlots(recorder, what, [&](const std::string& name) { return out.Stage(name); });
  }
  summary.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  out.WriteText("summary.json", sim::RunSummaryJson(sc, *built.loop, summary, metrics, flags.config));
  out.Commit();

  if (!flags.quiet) {
    std::cout << summary.BriefReport() << "\n";
    std::printf("tail max |q_r - q| = [%.4g, %.4g] rad, tail rms = [%.4g, %.4g] rad, max |u| = [%.4g, %.4g] N m\n",
                metrics.tail_max_abs_error(0), metrics.tail_max_abs_error(1), metrics.tail_rms_error(0),
                metrics.tail_rms_error(1), metrics.max_abs_u(0), metrics.max_abs_u(1));
    std::cout << "outputs in " << flags.out << "/ (trajectory.csv, summary.json"
              << (flags.no_plots ? "" : ", positions.png, velocities.png, torques.png, parameters.png") << ")\n";
  }
  if (summary.termination != sim::Termination::kCompleted) {
    // Not a success: said on standard error even with --quiet (the outputs are written).
    std::cerr << "fzlmi simulate: the run stopped early at t = " << summary.t_final
              << " s (termination: " << sim::ToString(summary.termination) << "): " << summary.message
              << "; outputs in " << flags.out << "/\n";
    return kExitNegative;
  }
  return kExitOk;
}

std::function<int()> SetupSimulate(CLI::App& parent) {
  auto flags = std::make_shared<SimulateFlags>();
  CLI::App* cmd = parent.add_subcommand(
      "simulate", "Simulate the closed loop (robot, observer, fuzzy adaptive controller) of a config file");
  cmd->add_option("CONFIG", flags->config, "YAML config (e.g. data/two_link_paper.yaml)")->required();
  // Enum flags: a CLI11 transformer turns the word into the value (Choice, command.hpp); the
  // optional is set after parsing, only when the flag was given.
  auto reference = std::make_shared<sim::Reference::Kind>();
  auto uncertainty = std::make_shared<robot::UncertaintySelection>();
  auto mode = std::make_shared<sim::ControlMode>();
  auto integrator = std::make_shared<sim::IntegratorKind>();
  CLI::Option* reference_flag =
      cmd->add_option("--reference", *reference, "regulation | tracking (overrides simulation.reference)")
          ->transform(Choice<sim::Reference::Kind>(
              {{"regulation", sim::Reference::Kind::kRegulation}, {"tracking", sim::Reference::Kind::kTracking}}));
  CLI::Option* uncertainty_flag =
      cmd->add_option("--uncertainty", *uncertainty, "none | tau_d | tau_c | both (overrides simulation.uncertainty)")
          ->transform(Choice<robot::UncertaintySelection>({{"none", robot::UncertaintySelection::kNone},
                                                           {"tau_d", robot::UncertaintySelection::kTauD},
                                                           {"tau_c", robot::UncertaintySelection::kTauC},
                                                           {"both", robot::UncertaintySelection::kBoth}}));
  CLI::Option* mode_flag =
      cmd->add_option("--mode", *mode, "observer (37) | state (9) (overrides simulation.mode)")
          ->transform(Choice<sim::ControlMode>({{"observer", sim::ControlMode::kObserver}, {"state", sim::ControlMode::kState}}));
  cmd->add_option("--t-end", flags->t_end, "final time in s (overrides simulation.t_end)")
      ->check(Number(0.0, std::numeric_limits<double>::infinity(), true));
  cmd->add_option("--dt", flags->dt, "RK4 step / dopri5 first step in s (overrides simulation.dt)")
      ->check(Number(0.0, std::numeric_limits<double>::infinity(), true));
  CLI::Option* integrator_flag =
      cmd->add_option("--integrator", *integrator, "rk4 | dopri5 (overrides simulation.integrator)")
          ->transform(Choice<sim::IntegratorKind>({{"rk4", sim::IntegratorKind::kRk4}, {"dopri5", sim::IntegratorKind::kDopri5}}));
  cmd->add_option("--out", flags->out, "output folder (default simulate-out)");
  cmd->add_flag("--no-plots", flags->no_plots, "write no PNG plots");
  cmd->add_flag("--quiet", flags->quiet, "print nothing on success");
  return [=] {
    if (reference_flag->count()) flags->reference = *reference;
    if (uncertainty_flag->count()) flags->uncertainty = *uncertainty;
    if (mode_flag->count()) flags->mode = *mode;
    if (integrator_flag->count()) flags->integrator = *integrator;
    return RunSimulate(*flags);
  };
}

RegisterCommand reg("simulate", SetupSimulate);

}  // namespace
}  // namespace fzlmi::app
