#pragma once
// The gain box of the gain-search tests: kp, kd in [0.5, pd_max] (200 unless asked), l1, l2 in
// [1, 1e5] for every one of n joints (wide enough for SPEC's sets and the paper's start gains).
#include <Eigen/Core>

#include "fzlmi/design/gain_search.hpp"

namespace fzlmi::design::testing_support {

inline GainBox Box(int n, double pd_max = 200.0) {
  GainBox b;
  b.pd_min = Eigen::MatrixXd::Constant(n, 2, 0.5);
  b.pd_max = Eigen::MatrixXd::Constant(n, 2, pd_max);
  b.observer_min = Eigen::MatrixXd::Constant(n, 2, 1.0);
  b.observer_max = Eigen::MatrixXd::Constant(n, 2, 1e5);
  return b;
}

}  // namespace fzlmi::design::testing_support
