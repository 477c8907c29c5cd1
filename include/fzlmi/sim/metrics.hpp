#pragma once
/// @file
/// Observers that every run uses: the figures of summary.json (RunMetrics) and the
/// decimated trajectory of trajectory.csv and the plots (TrajectoryRecorder).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/sim/closed_loop.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

/// Figures over a run, from every accepted step (time-weighted where it matters).
template <int N>
class RunMetrics final : public SampleObserver<N> {
 public:
  /// `tail_start`: start of the tail window (the "second half": t_end / 2);
  /// `velocity_error_start`: start of the observer's window (1 s).
  RunMetrics(int n, double tail_start, double velocity_error_start);
  double tail_start() const { return tail_start_; }
  double velocity_error_start() const { return vel_start_; }
  void OnSample(const ClosedLoopSample<N>& s) override;

  Eigen::VectorXd tail_max_abs_error;  ///< per joint, max |q_r,i - q_i| for t >= tail_start
  Eigen::VectorXd tail_rms_error;      ///< per joint, time-weighted RMS of q_r,i - q_i for t >= tail_start
  Eigen::VectorXd max_abs_u;           ///< per joint, over the whole run
  Eigen::VectorXd max_abs_velocity_estimation_error;  ///< per joint, |qd_i - qd-hat_i| for t >= velocity_error_start
  double final_norm_theta_f = 0, final_norm_theta_g = 0;
  double max_norm_theta_f = 0, max_norm_theta_g = 0;
  double min_theta_g = 0, max_theta_g = 0;  ///< over elements and time
  double min_g_hat = 0, max_g_hat = 0;      ///< theta_g,i^T psi_i before the clamp, over joints and time
  long long samples = 0;
  long long f_projection_samples = 0;  ///< samples where the second line of (11) acted
  long long g_clip_samples = 0;        ///< samples where some theta_g element was held by a bound
  long long g_hat_clamp_samples = 0;   ///< samples where some g_hat_raw left its joint's [g_m,i, g_M,i]
  double t_last = 0;

 private:
  double tail_start_, vel_start_;
  double tail_time_ = 0;
  Eigen::VectorXd tail_sq_;
  double prev_t_ = -1;
};

/// Keeps the samples on a uniform time grid of spacing `interval` (every sample when 0),
/// always including the first and the last one seen.
template <int N>
class TrajectoryRecorder final : public SampleObserver<N> {
 public:
  TrajectoryRecorder(int n, double interval);
  void OnSample(const ClosedLoopSample<N>& s) override;
  /// Must be called after the run so the last sample is kept even off the grid.
  void Finish();

  /// Column names: t, q_i, qd_i, q_hat_i, qd_hat_i, q_r_i, u_i, norm_theta_f, norm_theta_g,
  /// qd_r_i, g_hat_i, f_hat_i.
  const std::vector<std::string>& columns() const { return columns_; }
  const std::vector<std::vector<double>>& rows() const { return rows_; }
  /// A column by name (copy), for plots.
  std::vector<double> Column(const std::string& name) const;
  /// CSV text with a header row; numbers printed with 17 significant digits ("C" locale), so
  /// two identical runs give byte-identical files.
  std::string Csv() const;

 private:
  void FillRow(const ClosedLoopSample<N>& s, std::vector<double>* row) const;
  int n_;
  double interval_;
  long long next_index_ = 0;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  std::vector<double> last_;
  bool last_recorded_ = false;
};

extern template class RunMetrics<2>;
extern template class RunMetrics<Eigen::Dynamic>;
extern template class TrajectoryRecorder<2>;
extern template class TrajectoryRecorder<Eigen::Dynamic>;

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
