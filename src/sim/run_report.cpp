#include "fzlmi/sim/run_report.hpp"

#include <nlohmann/json.hpp>

#include "core/json_eigen.hpp"

namespace fzlmi::sim {
namespace {

// (core/json_eigen.hpp: one JSON form of numbers and matrices)
nlohmann::ordered_json Vec(const Eigen::VectorXd& v) { return fzlmi::internal::Vector<nlohmann::ordered_json>(v); }
nlohmann::ordered_json Mat(const Eigen::MatrixXd& m) { return fzlmi::internal::Matrix<nlohmann::ordered_json>(m); }

}  // namespace

std::string RunSummaryJson(const Scenario& sc, const ClosedLoop<2>& loop, const SimulationSummary& sum,
                           const RunMetrics<2>& m, const std::string& config_file) {
  const auto& sim = sc.simulation;
  const auto& ctl = sc.controller;
  const auto& mats = loop.matrices();
  nlohmann::ordered_json j;
  j["config"] = config_file;
  j["reference"] = ToString(sim.reference.kind);
  if (sim.reference.kind == Reference::Kind::kRegulation)
    j["set_point"] = Vec(sim.reference.set_point);
  else {
    j["tracking"] = {{"amplitude", Vec(sim.reference.amplitude)},
                     {"frequency", Vec(sim.reference.frequency)},
                     {"offset", Vec(sim.reference.offset)}};
    if (sim.reference.HasPhase()) j["tracking"]["phase"] = Vec(sim.reference.phase);
  }
  j["uncertainty"] = robot::ToString(sim.uncertainty);
  j["mode"] = ToString(sim.mode);
  j["model"] = loop.robot().name();
  j["t_end"] = sim.options.t_end;
  j["integrator"] = ToString(sim.options.integrator);
  j["dt"] = sim.options.dt;
  if (sim.options.integrator == IntegratorKind::kDopri5) {
    j["rtol"] = sim.options.rtol;
    j["atol"] = sim.options.atol;
    j["rejected_steps"] = sum.rejected_steps;
  }
  j["max_steps"] = sim.options.max_steps;
  j["steps"] = sum.steps;
  j["derivative_evaluations"] = sum.derivative_evaluations;
  j["termination"] = ToString(sum.termination);
  j["diverged"] = sum.diverged();
  j["t_final"] = sum.t_final;
  j["message"] = sum.message;
  j["tail_window_s"] = {m.tail_start(), sim.options.t_end};  // the metrics' own windows
  j["tail_max_abs_error"] = Vec(m.tail_max_abs_error);
  j["tail_rms_error"] = Vec(m.tail_rms_error);
  j["max_abs_u"] = Vec(m.max_abs_u);
  j["velocity_error_window_start_s"] = m.velocity_error_start();
  j["max_abs_velocity_estimation_error"] = Vec(m.max_abs_velocity_estimation_error);
  j["final_norm_theta_f"] = m.final_norm_theta_f;
  j["final_norm_theta_g"] = m.final_norm_theta_g;
  j["max_norm_theta_f"] = m.max_norm_theta_f;
  j["max_norm_theta_g"] = m.max_norm_theta_g;
  j["theta_g_element_range"] = {m.min_theta_g, m.max_theta_g};
  j["g_hat_range"] = {m.min_g_hat, m.max_g_hat};
  j["adaptation"] = {
      {"projection", control::ToString(ctl.projection)},
      {"theta_g_bound", control::ToString(ctl.theta_g_bound)},
      {"theta_g0_reading",
       "every element of theta_g,i equals simulation.initial.theta_g (joint i's entry when it is a list), so "
       "g_hat_ii(0) = that value with the normalised basis"},
      {"theta_f0", sim.initial.theta_f},
      {"theta_g0", sim.initial.theta_g_joint.size() ? nlohmann::ordered_json(Vec(sim.initial.theta_g_joint))
                                                     : nlohmann::ordered_json(sim.initial.theta_g)},
      {"gamma1", ctl.gamma1},
      {"gamma2", ctl.gamma2},
      {"f_M", ctl.f_M},
      {"g_m", ctl.g_m},
      {"g_M", ctl.g_M},
      {"g_bounds_per_joint", ctl.PerJointGBounds()},
      {"g_m_joint", Vec(ctl.GLowerJoints())},
      {"g_M_joint", Vec(ctl.GUpperJoints())},
      {"f_projection_active_samples", m.f_projection_samples},
      {"g_bound_active_samples", m.g_clip_samples},
      {"g_hat_clamped_samples", m.g_hat_clamp_samples},
      {"restorations_after_step", sum.restorations},
      {"max_excursion_before_restoration", sum.max_restoration},
      {"samples", m.samples},
  };
  j["fuzzy"] = {{"normalized", sc.fuzzy.normalized},
                {"f_rules", {loop.fuzzy().f_rules(0), loop.fuzzy().f_rules(1)}},
                {"g_rules", {loop.fuzzy().g_rules(0), loop.fuzzy().g_rules(1)}}};
  j["controller"] = {{"K", Mat(ctl.K)}, {"L", Mat(ctl.L)}};
  j["lyapunov_P"] = {{"equation", "(13): Ac^T P + P Ac = -Q"},
                     {"relative_residual", mats.p_solve.relative_residual},
                     {"sep_estimate", mats.p_solve.sep_estimate},
                     {"min_eigenvalue", mats.p_solve.min_eigenvalue_X}};
  if (mats.P0.size() > 0)
    j["lyapunov_P0"] = {{"equation", "(44): A0^T P0 + P0 A0 = -Q0, A0 = A + B K - L C as printed in (39)"},
                        {"relative_residual", mats.p0_solve.relative_residual},
                        {"sep_estimate", mats.p0_solve.sep_estimate},
                        {"min_eigenvalue", mats.p0_solve.min_eigenvalue_X}};
  else
    j["lyapunov_P0"] = {{"message", mats.p0_message}};
  j["sign_handling"] = sc.robot.sign_smoothing > 0
                           ? "tau_d uses tanh(qd / sign_smoothing)"
                           : "tau_d uses the exact sign() (sign(0) = 0), evaluated at every integrator stage";
  j["wall_s"] = sum.wall_s;
  return j.dump(2) + "\n";
}

}  // namespace fzlmi::sim
