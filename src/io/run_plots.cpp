#include "fzlmi/io/run_plots.hpp"

#include <string>

#include "fzlmi/io/plot.hpp"

namespace fzlmi::io {

namespace {

PlotSeries Series(const sim::TrajectoryRecorder<2>& rec, const std::string& col, const std::string& label,
                      int color, bool dashed = false) {
  PlotSeries s;
  s.label = label;
  s.x = rec.Column("t");
  s.y = rec.Column(col);
  s.color = color;
  s.dashed = dashed;
  return s;
}

PlotPanel Panel(const std::string& title, const std::string& ylabel) {
  PlotPanel p;
  p.title = title;
  p.xlabel = "time t (s)";
  p.ylabel = ylabel;
  p.legend = "outside right top";  // never over the curves
  return p;
}

}  // namespace

std::vector<std::string> WriteRunPlots(const sim::TrajectoryRecorder<2>& rec, const std::string& what,
                                       const std::function<std::filesystem::path(const std::string&)>& path_for) {
  {  // Figs. 3a/4/5a/6: joint positions against the reference.
    PlotFigure f;
    f.title = "Joint positions: " + what;
    for (int i = 1; i <= 2; ++i) {
      PlotPanel p = Panel("Joint " + std::to_string(i) + ": position and reference", "q_" + std::to_string(i) + " (rad)");
      p.series.push_back(Series(rec, "q_" + std::to_string(i), "q_" + std::to_string(i), 0));
      p.series.push_back(Series(rec, "q_r_" + std::to_string(i), "q_{r," + std::to_string(i) + "}", 1, true));
      f.panels.push_back(p);
    }
    WritePng(f, path_for("positions.png"));
  }
  {  // Figs. 3b/5b: real against estimated velocities.
    PlotFigure f;
    f.title = "Observer performance: " + what;
    for (int i = 1; i <= 2; ++i) {
      PlotPanel p = Panel("Joint " + std::to_string(i) + ": real and estimated velocity",
                              "velocity (rad/s)");
      p.series.push_back(Series(rec, "qd_" + std::to_string(i), "real", 0));
      p.series.push_back(Series(rec, "qd_hat_" + std::to_string(i), "estimated", 1, true));
      f.panels.push_back(p);
    }
    WritePng(f, path_for("velocities.png"));
  }
  {  // Control torques.
    PlotFigure f;
    f.title = "Control torques: " + what;
    PlotPanel p = Panel("Joint torques", "torque u_i (N m)");
    p.series.push_back(Series(rec, "u_1", "u_1", 0));
    p.series.push_back(Series(rec, "u_2", "u_2", 1));
    f.panels.push_back(p);
    WritePng(f, path_for("torques.png"));
  }
  {  // Norms of the adaptive parameters.
    PlotFigure f;
    f.title = "Adaptive parameters: " + what;
    PlotPanel p = Panel("Frobenius norms of the parameter matrices", "norm (-)");
    p.series.push_back(Series(rec, "norm_theta_f", "|{/Symbol Q}_f|", 0));
    p.series.push_back(Series(rec, "norm_theta_g", "|{/Symbol Q}_g|", 1));
    f.panels.push_back(p);
    PlotPanel g = Panel("Fuzzy estimates of g_{11}, g_{22} (kept in [g_{m,i}, g_{M,i}])", "g-hat_{ii} (1/(kg m^2))");
    g.series.push_back(Series(rec, "g_hat_1", "g-hat_{11}", 0));
    g.series.push_back(Series(rec, "g_hat_2", "g-hat_{22}", 1));
    f.panels.push_back(g);
    WritePng(f, path_for("parameters.png"));
  }
  return {"positions.png", "velocities.png", "torques.png", "parameters.png"};
}

}  // namespace fzlmi::io
