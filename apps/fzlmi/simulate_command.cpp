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
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/run_report.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::app {
namespace {

struct SimulateFlags {
  std::string config;
  std::string reference, uncertainty, mode, integrator;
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

io::PlotSeries Series(const sim::TrajectoryRecorder<2>& rec, const std::string& col, const std::string& label,
                      int color, bool dashed = false) {
  io::PlotSeries s;
  s.label = label;
  s.x = rec.Column("t");
  s.y = rec.Column(col);
  s.color = color;
  s.dashed = dashed;
  return s;
}

io::PlotPanel Panel(const std::string& title, const std::string& ylabel) {
  io::PlotPanel p;
  p.title = title;
  p.xlabel = "time t (s)";
  p.ylabel = ylabel;
  p.legend = "outside right top";  // never over the curves
  return p;
}

void WritePlots(const sim::TrajectoryRecorder<2>& rec, const std::string& what, StagedOutput* out) {
  {  // Figs. 3a/4/5a/6: joint positions against the reference.
    io::PlotFigure f;
    f.title = "Joint positions: " + what;
    for (int i = 1; i <= 2; ++i) {
      io::PlotPanel p = Panel("Joint " + std::to_string(i) + ": position and reference", "q_" + std::to_string(i) + " (rad)");
      p.series.push_back(Series(rec, "q_" + std::to_string(i), "q_" + std::to_string(i), 0));
      p.series.push_back(Series(rec, "q_r_" + std::to_string(i), "q_{r," + std::to_string(i) + "}", 1, true));
      f.panels.push_back(p);
    }
    io::WritePng(f, out->Stage("positions.png"));
  }
  {  // Figs. 3b/5b: real against estimated velocities.
    io::PlotFigure f;
    f.title = "Observer performance: " + what;
    for (int i = 1; i <= 2; ++i) {
      io::PlotPanel p = Panel("Joint " + std::to_string(i) + ": real and estimated velocity",
                              "velocity (rad/s)");
      p.series.push_back(Series(rec, "qd_" + std::to_string(i), "real", 0));
      p.series.push_back(Series(rec, "qd_hat_" + std::to_string(i), "estimated", 1, true));
      f.panels.push_back(p);
    }
    io::WritePng(f, out->Stage("velocities.png"));
  }
  {  // Control torques.
    io::PlotFigure f;
    f.title = "Control torques: " + what;
    io::PlotPanel p = Panel("Joint torques", "torque u_i (N m)");
    p.series.push_back(Series(rec, "u_1", "u_1", 0));
    p.series.push_back(Series(rec, "u_2", "u_2", 1));
    f.panels.push_back(p);
    io::WritePng(f, out->Stage("torques.png"));
  }
  {  // Norms of the adaptive parameters.
    io::PlotFigure f;
    f.title = "Adaptive parameters: " + what;
    io::PlotPanel p = Panel("Frobenius norms of the parameter matrices", "norm (-)");
    p.series.push_back(Series(rec, "norm_theta_f", "|{/Symbol Q}_f|", 0));
    p.series.push_back(Series(rec, "norm_theta_g", "|{/Symbol Q}_g|", 1));
    f.panels.push_back(p);
    io::PlotPanel g = Panel("Fuzzy estimates of g_{11}, g_{22} (kept in [g_{m,i}, g_{M,i}])", "g-hat_{ii} (1/(kg m^2))");
    g.series.push_back(Series(rec, "g_hat_1", "g-hat_{11}", 0));
    g.series.push_back(Series(rec, "g_hat_2", "g-hat_{22}", 1));
    f.panels.push_back(g);
    io::WritePng(f, out->Stage("parameters.png"));
  }
}

int RunSimulate(const SimulateFlags& flags) {
  const io::Config config = io::Config::Load(flags.config);
  sim::Scenario sc = io::ReadScenario(config);
  auto& s = sc.simulation;
  if (!flags.reference.empty())
    s.reference.kind = flags.reference == "tracking" ? sim::Reference::Kind::kTracking : sim::Reference::Kind::kRegulation;
  if (!flags.uncertainty.empty()) robot::ParseUncertainty(flags.uncertainty, &s.uncertainty);
  if (!flags.mode.empty()) s.mode = flags.mode == "state" ? sim::ControlMode::kState : sim::ControlMode::kObserver;
  if (!flags.integrator.empty())
    s.options.integrator = flags.integrator == "dopri5" ? sim::IntegratorKind::kDopri5 : sim::IntegratorKind::kRk4;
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
    WritePlots(recorder, what, &out);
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
  cmd->add_option("--reference", flags->reference, "regulation | tracking (overrides simulation.reference)")
      ->check(CLI::IsMember({"regulation", "tracking"}));
  cmd->add_option("--uncertainty", flags->uncertainty, "none | tau_d | tau_c | both (overrides simulation.uncertainty)")
      ->check(CLI::IsMember({"none", "tau_d", "tau_c", "both"}));
  cmd->add_option("--mode", flags->mode, "observer (37) | state (9) (overrides simulation.mode)")
      ->check(CLI::IsMember({"observer", "state"}));
  cmd->add_option("--t-end", flags->t_end, "final time in s (overrides simulation.t_end)")
      ->check(Number(0.0, std::numeric_limits<double>::infinity(), true));
  cmd->add_option("--dt", flags->dt, "RK4 step / dopri5 first step in s (overrides simulation.dt)")
      ->check(Number(0.0, std::numeric_limits<double>::infinity(), true));
  cmd->add_option("--integrator", flags->integrator, "rk4 | dopri5 (overrides simulation.integrator)")
      ->check(CLI::IsMember({"rk4", "dopri5"}));
  cmd->add_option("--out", flags->out, "output folder (default simulate-out)");
  cmd->add_flag("--no-plots", flags->no_plots, "write no PNG plots");
  cmd->add_flag("--quiet", flags->quiet, "print nothing on success");
  return [flags] { return RunSimulate(*flags); };
}

RegisterCommand reg("simulate", SetupSimulate);

}  // namespace
}  // namespace fzlmi::app
