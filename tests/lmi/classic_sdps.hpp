#pragma once
// Classic SDPs with one large sparse block, as SDPLIB writes them (the mcp and theta
// problems): for the tests and benchmarks of sparse coefficient storage.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

#include "fzlmi/lmi/sdp_problem.hpp"

namespace fzlmi::testing {

// max-cut relaxation of a random graph (the SDPA dual of max <L/4, X>, diag X = 1) and the
// Lovasz theta function of another, as SDPLIB writes them.
inline lmi::SdpProblem MaxCut(int n, double p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  lmi::SdpProblem s;
  s.num_vars = n;
  s.c = Eigen::VectorXd::Ones(n);
  lmi::SdpBlock b;
  b.size = n;
  Eigen::MatrixXd lap = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (u(rng) < p) {
        lap(i, j) = lap(j, i) = -1.0;
        lap(i, i) += 1.0;
        lap(j, j) += 1.0;
      }
  lmi::BlockCoefficient f0;
  for (int i = 0; i < n; ++i)
    for (int j = i; j < n; ++j)
      if (lap(i, j) != 0.0) f0.entries.push_back({i, j, lap(i, j) / 4.0});
  b.coefficients.push_back(f0);
  for (int i = 0; i < n; ++i) b.coefficients.push_back({i + 1, Eigen::MatrixXd(), {{i, i, 1.0}}});
  s.blocks.push_back(b);
  return s;
}

inline lmi::SdpProblem Theta(int n, double p, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j)
      if (u(rng) < p) edges.push_back({i, j});
  lmi::SdpProblem s;
  s.num_vars = 1 + int(edges.size());
  s.c = Eigen::VectorXd::Zero(s.num_vars);
  s.c[0] = 1.0;
  lmi::SdpBlock b;
  b.size = n;
  lmi::BlockCoefficient f0;  // J
  f0.dense = Eigen::MatrixXd::Ones(n, n);
  b.coefficients.push_back(f0);
  lmi::BlockCoefficient t;
  t.var = 1;
  for (int i = 0; i < n; ++i) t.entries.push_back({i, i, 1.0});
  b.coefficients.push_back(t);
  for (std::size_t e = 0; e < edges.size(); ++e)
    b.coefficients.push_back({int(e) + 2, Eigen::MatrixXd(), {{edges[e].first, edges[e].second, 1.0}}});
  s.blocks.push_back(b);
  return s;
}

}  // namespace fzlmi::testing
