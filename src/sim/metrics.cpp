#include "fzlmi/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace fzlmi::sim {

template <int N>
RunMetrics<N>::RunMetrics(int n, double tail_start, double velocity_error_start)
    : tail_start_(tail_start), vel_start_(velocity_error_start) {
  tail_max_abs_error = Eigen::VectorXd::Zero(n);
  tail_rms_error = Eigen::VectorXd::Zero(n);
  max_abs_u = Eigen::VectorXd::Zero(n);
  max_abs_velocity_estimation_error = Eigen::VectorXd::Zero(n);
  tail_sq_ = Eigen::VectorXd::Zero(n);
  min_theta_g = min_g_hat = std::numeric_limits<double>::infinity();
  max_theta_g = max_g_hat = -std::numeric_limits<double>::infinity();
}

template <int N>
void RunMetrics<N>::OnSample(const ClosedLoopSample<N>& s) {
  const int n = static_cast<int>(max_abs_u.size());
  // Right-rectangle weights: the interval since the previous sample is weighted by this
  // sample's value, so the mean is over [the first sample at or after tail_start, t_last]
  // whatever the step sizes (the same as [tail_start, t_last] when a sample falls on it).
  const double w = prev_t_ >= 0 ? s.t - prev_t_ : 0.0;
  for (int i = 0; i < n; ++i) {
    const double e = s.e(2 * i);
    if (s.t >= tail_start_) {
      tail_max_abs_error(i) = std::max(tail_max_abs_error(i), std::abs(e));
      if (prev_t_ >= tail_start_) tail_sq_(i) += w * e * e;
    }
    max_abs_u(i) = std::max(max_abs_u(i), std::abs(s.u(i)));
    if (s.t >= vel_start_)
      max_abs_velocity_estimation_error(i) =
          std::max(max_abs_velocity_estimation_error(i), std::abs(s.x(2 * i + 1) - s.x_hat(2 * i + 1)));
    min_g_hat = std::min(min_g_hat, s.g_hat_raw(i));
    max_g_hat = std::max(max_g_hat, s.g_hat_raw(i));
  }
  if (s.t >= tail_start_ && prev_t_ >= tail_start_) tail_time_ += w;
  if (tail_time_ > 0) tail_rms_error = (tail_sq_ / tail_time_).cwiseSqrt();
  const auto tf = s.ThetaF();
  const auto tg = s.ThetaG();
  final_norm_theta_f = tf.norm();
  final_norm_theta_g = tg.norm();
  max_norm_theta_f = std::max(max_norm_theta_f, final_norm_theta_f);
  max_norm_theta_g = std::max(max_norm_theta_g, final_norm_theta_g);
  min_theta_g = std::min(min_theta_g, tg.minCoeff());
  max_theta_g = std::max(max_theta_g, tg.maxCoeff());
  ++samples;
  if (s.f_projection_active) ++f_projection_samples;
  if (s.g_clipped > 0) ++g_clip_samples;
  if (s.g_hat_clamped > 0) ++g_hat_clamp_samples;
  t_last = s.t;
  prev_t_ = s.t;
}

template <int N>
TrajectoryRecorder<N>::TrajectoryRecorder(int n, double interval) : n_(n), interval_(interval) {
  columns_.push_back("t");
  auto add = [&](const char* base) {
    for (int i = 1; i <= n; ++i) {
      std::string c(base);
      c += std::to_string(i);
      columns_.push_back(c);
    }
  };
  add("q_");
  add("qd_");
  add("q_hat_");
  add("qd_hat_");
  add("q_r_");
  add("u_");
  columns_.push_back("norm_theta_f");
  columns_.push_back("norm_theta_g");
  add("qd_r_");
  add("g_hat_");
  add("f_hat_");
}

template <int N>
void TrajectoryRecorder<N>::FillRow(const ClosedLoopSample<N>& s, std::vector<double>* out) const {
  auto& r = *out;
  r.clear();  // keeps the capacity: no allocation for a buffer that was filled before
  r.reserve(columns_.size());
  r.push_back(s.t);
  for (int i = 0; i < n_; ++i) r.push_back(s.x(2 * i));
  for (int i = 0; i < n_; ++i) r.push_back(s.x(2 * i + 1));
  for (int i = 0; i < n_; ++i) r.push_back(s.x_hat(2 * i));
  for (int i = 0; i < n_; ++i) r.push_back(s.x_hat(2 * i + 1));
  for (int i = 0; i < n_; ++i) r.push_back(s.x_r(2 * i));
  for (int i = 0; i < n_; ++i) r.push_back(s.u(i));
  r.push_back(s.ThetaF().norm());
  r.push_back(s.ThetaG().norm());
  for (int i = 0; i < n_; ++i) r.push_back(s.x_r(2 * i + 1));
  for (int i = 0; i < n_; ++i) r.push_back(s.g_hat(i));
  for (int i = 0; i < n_; ++i) r.push_back(s.f_hat(i));
}

template <int N>
void TrajectoryRecorder<N>::OnSample(const ClosedLoopSample<N>& s) {
  const double grid = static_cast<double>(next_index_) * interval_;
  const bool on_grid = interval_ <= 0.0 || s.t >= grid - 1e-9 * std::max(interval_, 1e-300);
  if (on_grid) {
    rows_.emplace_back();
    FillRow(s, &rows_.back());
    if (interval_ > 0.0) {
      // Next grid point strictly after s.t.
      next_index_ = static_cast<long long>(std::floor(s.t / interval_ + 1e-9)) + 1;
    }
    last_recorded_ = true;
  } else {
    FillRow(s, &last_);  // off the grid: kept in case it is the last sample (Finish)
    last_recorded_ = false;
  }
}

template <int N>
void TrajectoryRecorder<N>::Finish() {
  if (!last_recorded_ && !last_.empty()) {
    rows_.push_back(last_);
    last_recorded_ = true;
  }
}

template <int N>
std::vector<double> TrajectoryRecorder<N>::Column(const std::string& name) const {
  std::vector<double> out;
  const auto it = std::find(columns_.begin(), columns_.end(), name);
  if (it == columns_.end()) return out;
  const std::size_t k = static_cast<std::size_t>(it - columns_.begin());
  out.reserve(rows_.size());
  for (const auto& r : rows_) out.push_back(r[k]);
  return out;
}

template <int N>
std::string TrajectoryRecorder<N>::Csv() const {
  std::string out;
  for (std::size_t k = 0; k < columns_.size(); ++k) {
    if (k) out += ',';
    out += columns_[k];
  }
  out += '\n';
  char buf[40];
  for (const auto& r : rows_) {
    for (std::size_t k = 0; k < r.size(); ++k) {
      if (k) out += ',';
      std::snprintf(buf, sizeof buf, "%.17g", r[k]);
      out += buf;
    }
    out += '\n';
  }
  return out;
}

// Explicit instantiations of public templates: exported like the header that declares them
// (include/fzlmi/core/export.hpp; an instantiation takes the visibility in force where it is).
FZLMI_PUBLIC_BEGIN
template class RunMetrics<2>;
template class RunMetrics<Eigen::Dynamic>;
template class TrajectoryRecorder<2>;
template class TrajectoryRecorder<Eigen::Dynamic>;
FZLMI_PUBLIC_END

}  // namespace fzlmi::sim
