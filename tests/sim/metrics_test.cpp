// sim/metrics: RunMetrics' figures and TrajectoryRecorder's grid, fed samples built by hand so
// every figure can be worked out on paper.
#include "fzlmi/sim/metrics.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace fzlmi::sim {
namespace {

// A sample of the two-link loop at time t: joint errors e1, e2 (e(0), e(2)), velocities and
// their estimates, torques, g_hat and two theta vectors owned by the fixture.
struct Hand {
  ClosedLoopSample<2> s;
  std::vector<double> tf, tg;
  Hand(double t, double e1, double e2) {
    s.t = t;
    s.x << 0.0, 0.2, 0.0, 0.4;  // q = 0: e(0), e(2) are exactly e1, e2
    s.x_hat << 0.1, 0.25, 0.3, 0.1;
    s.x_r << e1, 0.0, e2, 0.0;
    s.e = s.x_r - s.x;
    s.e_hat = s.x_r - s.x_hat;
    s.u << 1.0, -2.0;
    s.f_hat << 0.5, -0.5;
    s.g_hat_raw << 1.0, 1.0;
    s.g_hat << 1.0, 1.0;
    tf = {0.0, 0.0, 0.0};
    tg = {1.0, 1.0};
    Point();
  }
  void Point() {
    s.theta_f = tf.data();
    s.theta_f_size = static_cast<Eigen::Index>(tf.size());
    s.theta_g = tg.data();
    s.theta_g_size = static_cast<Eigen::Index>(tg.size());
  }
};

TEST(RunMetrics, StartsEmpty) {
  RunMetrics<2> m(2, 1.0, 1.0);
  EXPECT_EQ(m.samples, 0);
  EXPECT_EQ(m.tail_max_abs_error, Eigen::Vector2d::Zero());
  EXPECT_EQ(m.tail_rms_error, Eigen::Vector2d::Zero());
  EXPECT_TRUE(std::isinf(m.min_theta_g) && m.min_theta_g > 0);
  EXPECT_TRUE(std::isinf(m.max_g_hat) && m.max_g_hat < 0);
}

TEST(RunMetrics, ConstantErrorHasThatRms) {
  RunMetrics<2> m(2, 0.5, 1.0);
  for (int k = 0; k <= 20; ++k) {
    Hand h(0.1 * k, 0.3, -0.2);
    m.OnSample(h.s);
  }
  EXPECT_NEAR(m.tail_rms_error(0), 0.3, 1e-14);
  EXPECT_NEAR(m.tail_rms_error(1), 0.2, 1e-14);
  EXPECT_NEAR(m.tail_max_abs_error(0), 0.3, 1e-15);
  EXPECT_NEAR(m.tail_max_abs_error(1), 0.2, 1e-15);
  EXPECT_EQ(m.samples, 21);
  EXPECT_DOUBLE_EQ(m.t_last, 2.0);
}

TEST(RunMetrics, TailWindowAndTimeWeights) {
  // tail_start = 1. Samples (t, e1): (0, 5) (1, 1) (1.5, 2) (3, -1).
  // Before the window: e = 5 counts for nothing in the tail figures.
  // Weights as implemented: a sample's value weighs the interval since the previous sample,
  // counted when that previous sample is in the window: 0.5 * 2^2 + 1.5 * (-1)^2 = 3.5 over 2 s.
  RunMetrics<2> m(2, 1.0, 10.0);
  const double pts[][2] = {{0, 5}, {1, 1}, {1.5, 2}, {3, -1}};
  for (const auto& p : pts) {
    Hand h(p[0], p[1], 0.0);
    m.OnSample(h.s);
  }
  EXPECT_DOUBLE_EQ(m.tail_max_abs_error(0), 2.0);
  EXPECT_DOUBLE_EQ(m.tail_rms_error(0), std::sqrt(3.5 / 2.0));
  EXPECT_EQ(m.tail_max_abs_error(1), 0.0);
  EXPECT_EQ(m.tail_rms_error(1), 0.0);
  // Uneven steps do not bias the mean: one long and many short steps of the same error.
  RunMetrics<2> uneven(2, 0.0, 10.0);
  {
    Hand a(0.0, 1.0, 0.0);
    uneven.OnSample(a.s);
    Hand b(1.0, 3.0, 0.0);  // weighs [0, 1]
    uneven.OnSample(b.s);
    for (int k = 1; k <= 100; ++k) {  // 100 steps of 0.01 s: weigh [1, 2] with e = 1
      Hand c(1.0 + 0.01 * k, 1.0, 0.0);
      uneven.OnSample(c.s);
    }
  }
  EXPECT_NEAR(uneven.tail_rms_error(0), std::sqrt((1 * 9.0 + 1 * 1.0) / 2.0), 1e-12);
}

TEST(RunMetrics, TorqueVelocityErrorAndAdaptationFigures) {
  RunMetrics<2> m(2, 0.0, 1.0);
  Hand a(0.5, 0, 0);  // before the velocity window: |qd - qd_hat| = 0.05, 0.3 ignored
  a.s.u << 3.0, -7.0;
  a.s.g_hat_raw << 0.4, 1.2;
  a.tf = {3.0, 4.0, 0.0};  // |theta_f| = 5
  a.tg = {0.6, 0.8};       // |theta_g| = 1
  a.s.f_projection_active = true;
  a.s.g_clipped = 2;
  a.Point();
  m.OnSample(a.s);
  Hand b(1.5, 0, 0);
  b.s.x(1) = 2.0;
  b.s.x_hat(1) = 1.25;  // 0.75
  b.s.x(3) = -1.0;
  b.s.x_hat(3) = -1.1;  // 0.1
  b.s.u << -4.0, 1.0;
  b.s.g_hat_raw << 2.5, 0.9;
  b.tf = {1.0, 0.0, 0.0};
  b.tg = {1.5, 2.0};  // |theta_g| = 2.5
  b.s.g_hat_clamped = 1;
  b.Point();
  m.OnSample(b.s);
  EXPECT_EQ(m.max_abs_u, Eigen::Vector2d(4.0, 7.0));
  EXPECT_NEAR(m.max_abs_velocity_estimation_error(0), 0.75, 1e-15);
  EXPECT_NEAR(m.max_abs_velocity_estimation_error(1), 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(m.final_norm_theta_f, 1.0);
  EXPECT_DOUBLE_EQ(m.max_norm_theta_f, 5.0);
  EXPECT_DOUBLE_EQ(m.final_norm_theta_g, 2.5);
  EXPECT_DOUBLE_EQ(m.max_norm_theta_g, 2.5);
  EXPECT_EQ(m.min_theta_g, 0.6);
  EXPECT_EQ(m.max_theta_g, 2.0);
  EXPECT_EQ(m.min_g_hat, 0.4);
  EXPECT_EQ(m.max_g_hat, 2.5);
  EXPECT_EQ(m.samples, 2);
  EXPECT_EQ(m.f_projection_samples, 1);
  EXPECT_EQ(m.g_clip_samples, 1);
  EXPECT_EQ(m.g_hat_clamp_samples, 1);
  EXPECT_EQ(m.t_last, 1.5);
}

TEST(RunMetrics, AnyJointCount) {
  // The Eigen::Dynamic instantiation with three joints: per-joint figures by joint.
  ClosedLoopSample<Eigen::Dynamic> s;
  std::vector<double> tf = {2.0}, tg = {1.0, 0.5, 1.5};
  s.theta_f = tf.data();
  s.theta_f_size = 1;
  s.theta_g = tg.data();
  s.theta_g_size = 3;
  s.x = Eigen::VectorXd::Zero(6);
  s.x_hat = Eigen::VectorXd::Zero(6);
  s.x_r = Eigen::VectorXd::Zero(6);
  s.e = Eigen::VectorXd::Zero(6);
  s.u = Eigen::Vector3d(1.0, -5.0, 2.0);
  s.g_hat_raw = Eigen::Vector3d(1.0, 0.7, 1.9);
  s.g_hat = s.g_hat_raw;
  s.f_hat = Eigen::VectorXd::Zero(3);
  RunMetrics<Eigen::Dynamic> m(3, 0.0, 0.0);
  TrajectoryRecorder<Eigen::Dynamic> rec(3, 0.0);
  for (int k = 0; k <= 4; ++k) {
    s.t = 0.25 * k;
    s.e << 0.1 * k, 0, -0.2, 0, 0.3, 0;  // joint errors at e(0), e(2), e(4)
    s.x(5) = 0.5;                        // qd_3 - qd_hat_3 = 0.5
    m.OnSample(s);
    rec.OnSample(s);
  }
  rec.Finish();
  EXPECT_NEAR(m.tail_max_abs_error(0), 0.4, 1e-15);
  EXPECT_NEAR(m.tail_max_abs_error(1), 0.2, 1e-15);
  EXPECT_NEAR(m.tail_max_abs_error(2), 0.3, 1e-15);
  // Joint 1: (0.1^2 + 0.2^2 + 0.3^2 + 0.4^2) * 0.25 / 1 = 0.075.
  EXPECT_NEAR(m.tail_rms_error(0), std::sqrt(0.075), 1e-15);
  EXPECT_NEAR(m.tail_rms_error(2), 0.3, 1e-15);
  EXPECT_EQ(m.max_abs_u, Eigen::Vector3d(1.0, 5.0, 2.0));
  EXPECT_EQ(m.max_abs_velocity_estimation_error, Eigen::Vector3d(0.0, 0.0, 0.5));
  EXPECT_EQ(m.min_theta_g, 0.5);
  EXPECT_EQ(m.max_g_hat, 1.9);
  EXPECT_EQ(rec.rows().size(), 5u);
  EXPECT_EQ(rec.Column("qd_3"), std::vector<double>(5, 0.5));
  EXPECT_EQ(rec.Column("u_2"), std::vector<double>(5, -5.0));
}

TEST(TrajectoryRecorder, ColumnNames) {
  TrajectoryRecorder<2> r(2, 0.0);
  const std::vector<std::string> want = {"t",        "q_1",      "q_2",      "qd_1",         "qd_2",        "q_hat_1",
                                         "q_hat_2",  "qd_hat_1", "qd_hat_2", "q_r_1",        "q_r_2",       "u_1",
                                         "u_2",      "norm_theta_f", "norm_theta_g", "qd_r_1", "qd_r_2",
                                         "g_hat_1",  "g_hat_2",  "f_hat_1",  "f_hat_2"};
  EXPECT_EQ(r.columns(), want);
  TrajectoryRecorder<Eigen::Dynamic> three(3, 0.0);
  EXPECT_EQ(three.columns().size(), 1u + 9 * 3 + 2);  // t, 9 per-joint groups of 3, two norms
  EXPECT_EQ(three.columns()[3], "q_3");
}

TEST(TrajectoryRecorder, KeepsTheGridAndTheLastSample) {
  TrajectoryRecorder<2> r(2, 0.1);
  // 0.1 - 1e-12 counts as on the grid point 0.1 (relative slack 1e-9).
  for (double t : {0.0, 0.04, 0.1 - 1e-12, 0.13, 0.19, 0.2, 0.25, 0.27}) {
    Hand h(t, 0, 0);
    r.OnSample(h.s);
  }
  EXPECT_EQ(r.Column("t"), (std::vector<double>{0.0, 0.1 - 1e-12, 0.2}));
  r.Finish();
  EXPECT_EQ(r.Column("t"), (std::vector<double>{0.0, 0.1 - 1e-12, 0.2, 0.27}));
  r.Finish();  // a second call adds nothing
  EXPECT_EQ(r.rows().size(), 4u);
  // A step jumping over grid points: the next one kept is the first sample past the next point.
  TrajectoryRecorder<2> jump(2, 0.1);
  for (double t : {0.0, 0.35, 0.38, 0.41}) {
    Hand h(t, 0, 0);
    jump.OnSample(h.s);
  }
  jump.Finish();
  EXPECT_EQ(jump.Column("t"), (std::vector<double>{0.0, 0.35, 0.41}));
  // The last sample on the grid is not duplicated by Finish.
  TrajectoryRecorder<2> exact(2, 0.5);
  for (double t : {0.0, 0.25, 0.5}) {
    Hand h(t, 0, 0);
    exact.OnSample(h.s);
  }
  exact.Finish();
  EXPECT_EQ(exact.Column("t"), (std::vector<double>{0.0, 0.5}));
  // Interval 0: every sample.
  TrajectoryRecorder<2> all(2, 0.0);
  for (double t : {0.0, 0.001, 0.0015}) {
    Hand h(t, 0, 0);
    all.OnSample(h.s);
  }
  all.Finish();
  EXPECT_EQ(all.rows().size(), 3u);
}

TEST(TrajectoryRecorder, RowsCarryTheSample) {
  TrajectoryRecorder<2> r(2, 0.0);
  Hand h(0.75, 0.2, -0.4);
  h.tf = {3.0, 4.0, 0.0};
  h.Point();
  r.OnSample(h.s);
  ASSERT_EQ(r.rows().size(), 1u);
  EXPECT_EQ(r.Column("q_2"), std::vector<double>{0.0});
  EXPECT_EQ(r.Column("qd_2"), std::vector<double>{0.4});
  EXPECT_EQ(r.Column("qd_hat_1"), std::vector<double>{0.25});
  EXPECT_EQ(r.Column("q_r_2"), std::vector<double>{-0.4});
  EXPECT_EQ(r.Column("u_2"), std::vector<double>{-2.0});
  EXPECT_EQ(r.Column("norm_theta_f"), std::vector<double>{5.0});
  EXPECT_EQ(r.Column("norm_theta_g"), std::vector<double>{std::sqrt(2.0)});
  EXPECT_EQ(r.Column("f_hat_2"), std::vector<double>{-0.5});
  EXPECT_TRUE(r.Column("no_such_column").empty());
  EXPECT_EQ(r.rows()[0].size(), r.columns().size());
}

TEST(TrajectoryRecorder, CsvRoundTripsEveryNumberExactly) {
  TrajectoryRecorder<2> r(2, 0.0);
  for (int k = 0; k < 3; ++k) {
    Hand h(k / 3.0, std::sqrt(2.0) * k, -1e-300 * k);
    h.s.u << M_PI * k, 1.0 / 7.0;
    r.OnSample(h.s);
  }
  r.Finish();
  std::istringstream in(r.Csv());
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::string header;
  for (std::size_t k = 0; k < r.columns().size(); ++k) header += (k ? "," : "") + r.columns()[k];
  EXPECT_EQ(line, header);
  std::size_t row = 0;
  while (std::getline(in, line)) {
    ASSERT_LT(row, r.rows().size());
    std::istringstream cells(line);
    std::string cell;
    std::size_t k = 0;
    while (std::getline(cells, cell, ',')) {
      ASSERT_LT(k, r.rows()[row].size());
      EXPECT_EQ(std::strtod(cell.c_str(), nullptr), r.rows()[row][k]) << "row " << row << " column " << k;
      ++k;
    }
    EXPECT_EQ(k, r.columns().size());
    ++row;
  }
  EXPECT_EQ(row, 3u);
  EXPECT_EQ(r.Csv().back(), '\n');
}

}  // namespace
}  // namespace fzlmi::sim
