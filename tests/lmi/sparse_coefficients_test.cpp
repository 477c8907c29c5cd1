// Blocks whose coefficients are stored as entry lists (CoefficientStorage): the sparse
// Schur formulas against the dense definition, the layout's access functions against the
// dense layout, the automatic choice, and whole solves (every mode, feasible / infeasible /
// unbounded) that agree with the dense storage and with CSDP on max-cut and theta problems.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/random_sdp.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "lmi/classic_sdps.hpp"
#include "lmi/csdp_peer.hpp"
#include "lmi/sdp_layout.hpp"
#include "lmi/sparse_schur.hpp"

namespace fzlmi::lmi {
namespace {

namespace fs = std::filesystem;
using internal::BuildLayout;
using internal::SdpLayout;

Eigen::MatrixXd RandomSpd(int n, std::mt19937_64* rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd a(n, n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) a(i, j) = g(*rng);
  return a * a.transpose() / n + Eigen::MatrixXd::Identity(n, n);
}

// One block of size n: coefficient kinds mixed (a diagonal unit E_ii, an off-diagonal pair,
// full rows and columns i, j as in control LMIs, a random sparse pattern), F_0 = 0.
SdpProblem MixedBlock(int n, int m, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  std::normal_distribution<double> g;
  SdpProblem p;
  p.num_vars = m;
  p.c = Eigen::VectorXd::Ones(m);
  SdpBlock b;
  b.size = n;
  for (int v = 1; v <= m; ++v) {
    BlockCoefficient k;
    k.var = v;
    const int i = pick(rng), j = pick(rng);
    switch (v % 4) {
      case 0: k.entries.push_back({i, i, 1.0 + std::abs(g(rng))}); break;
      case 1:
        if (i == j) k.entries.push_back({i, i, g(rng)});
        else k.entries.push_back({std::min(i, j), std::max(i, j), g(rng)});
        break;
      case 2: {
        Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
        for (int r = 0; r < n; ++r) {
          d(r, i) = d(i, r) = g(rng);
          d(r, j) = d(j, r) = g(rng);
        }
        k.dense = d;
        break;
      }
      default:
        for (int r = 0; r < n; ++r)
          for (int c = r; c < n; ++c)
            if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.05) k.entries.push_back({r, c, g(rng)});
        if (k.entries.empty()) k.entries.push_back({0, 0, 1.0});
    }
    b.coefficients.push_back(std::move(k));
  }
  p.blocks.push_back(std::move(b));
  return p;
}

Eigen::MatrixXd Full(const SdpBlock& b, const BlockCoefficient& k) {
  if (k.IsDense()) return k.dense;
  Eigen::MatrixXd f = Eigen::MatrixXd::Zero(b.size, b.size);
  for (const SymEntry& e : k.entries) f(e.row, e.col) = f(e.col, e.row) = e.value;
  return f;
}

TEST(SparseCoefficients, SchurPartEqualsTheDenseDefinitionWithBothFormulas) {
  const int n = 30, m = 24;
  const SdpProblem p = MixedBlock(n, m, 7);
  const SdpLayout L = BuildLayout(p, false, nullptr, CoefficientStorage::kSparse);
  ASSERT_TRUE(L.blocks[0].sparse);
  std::mt19937_64 rng(3);
  const Eigen::MatrixXd Zi = RandomSpd(n, &rng), Y = RandomSpd(n, &rng);
  internal::SparseSchurScratch scratch;
  scratch.Init(m, n);
  std::vector<double> g(std::size_t(m) * m, 0.0), t1(std::size_t(n) * n), t3(std::size_t(n) * n);
  internal::SparseSchurPart(L, L.blocks[0], Zi.data(), Y.data(), 0.5, g.data(), t1.data(), t3.data(), &scratch);
  EXPECT_GT(scratch.pair_columns, 0);
  EXPECT_GT(scratch.product_columns, 0);
  const SdpBlock& b = p.blocks[0];
  double worst = 0.0;
  for (int q = 0; q < m; ++q) {
    for (int pp = q; pp < m; ++pp) {
      const double want = 0.5 * (Full(b, b.coefficients[pp]) * Zi * Full(b, b.coefficients[q]) * Y).trace();
      const double got = g[std::size_t(q) * m + pp];
      worst = std::max(worst, std::abs(got - want) / (1.0 + std::abs(want)));
    }
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(SparseCoefficients, LayoutAccessMatchesTheDenseLayout) {
  const SdpProblem p = MixedBlock(26, 16, 11);
  const SdpLayout D = BuildLayout(p, true, nullptr, CoefficientStorage::kDense);
  const SdpLayout S = BuildLayout(p, true, nullptr, CoefficientStorage::kSparse);
  ASSERT_FALSE(D.blocks[0].sparse);
  ASSERT_TRUE(S.blocks[0].sparse);
  EXPECT_TRUE(D.coef.size() > 0 && S.coef.empty());
  for (int i = 0; i < p.num_vars; ++i) EXPECT_NEAR(S.d[i], D.d[i], 1e-15 * D.d[i]);
  EXPECT_DOUBLE_EQ(S.s0, D.s0);
  std::mt19937_64 rng(5);
  const int n = 26;
  const Eigen::MatrixXd X = RandomSpd(n, &rng) + Eigen::MatrixXd::Random(n, n);  // not symmetric on purpose
  for (int j = 0; j < 16; ++j) {
    SCOPED_TRACE(j);
    EXPECT_NEAR(internal::CoefDot(S, S.blocks[0], j, X.data()), internal::CoefDot(D, D.blocks[0], j, X.data()), 1e-12);
    EXPECT_NEAR(internal::CoefNorm2(S, S.blocks[0], j), internal::CoefNorm2(D, D.blocks[0], j), 1e-12);
    Eigen::MatrixXd a = X, c = X;
    internal::CoefAxpy(S, S.blocks[0], j, -1.5, a.data());
    internal::CoefAxpy(D, D.blocks[0], j, -1.5, c.data());
    EXPECT_LT((a - c).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(SparseCoefficients, AutoChoosesByBlockSizeAndFill) {
  SdpProblem maxcut_like = MixedBlock(40, 40, 1);
  for (auto& k : maxcut_like.blocks[0].coefficients) {  // every coefficient a unit E_ii
    k.dense.resize(0, 0);
    k.entries = {{k.var - 1, k.var - 1, 1.0}};
  }
  EXPECT_TRUE(BuildLayout(maxcut_like).blocks[0].sparse);
  SdpProblem small = maxcut_like;  // the same pattern on a block of 20: dense
  small.num_vars = 20;
  small.c = Eigen::VectorXd::Ones(20);
  small.blocks[0].size = 20;
  small.blocks[0].coefficients.resize(20);
  EXPECT_FALSE(BuildLayout(small).blocks[0].sparse);
  SdpProblem filled = maxcut_like;  // full coefficients: dense
  for (auto& k : filled.blocks[0].coefficients) k.dense = Eigen::MatrixXd::Ones(40, 40);
  EXPECT_FALSE(BuildLayout(filled).blocks[0].sparse);
  EXPECT_FALSE(BuildLayout(maxcut_like, true, nullptr, CoefficientStorage::kDense).blocks[0].sparse);
  EXPECT_TRUE(internal::PreferSparseCoefficients(24, 10, 30));
  EXPECT_FALSE(internal::PreferSparseCoefficients(23, 10, 30));
}

RandomSdpOptions LargeSparseBlocks(RandomSdpOptions::Kind kind, std::uint64_t seed) {
  RandomSdpOptions o;
  o.kind = kind;
  o.seed = seed;
  o.num_vars = 12;
  o.num_blocks = 3;
  o.min_block_size = 24;
  o.max_block_size = 32;
  o.diagonal_fraction = 0.0;
  o.var_density = 0.7;
  o.entry_density = 0.03;
  return o;
}

BarrierSolverResult SolveWith(const SdpProblem& p, SolveMode mode, CoefficientStorage s, int threads = 1) {
  BarrierSolverOptions o;
  o.coefficient_storage = s;
  o.num_threads = threads;
  return BarrierSolver(o).Solve(p, mode);
}

TEST(SparseCoefficients, SolvesAgreeWithDenseStorageForEveryKind) {
  using Kind = RandomSdpOptions::Kind;
  for (Kind kind : {Kind::kFeasible, Kind::kInfeasible, Kind::kUnbounded}) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      SCOPED_TRACE("kind " + std::to_string(int(kind)) + " seed " + std::to_string(seed));
      const RandomSdp r = GenerateRandomSdp(LargeSparseBlocks(kind, seed));
      const auto d = SolveWith(r.problem, SolveMode::kMinimiseObjective, CoefficientStorage::kDense);
      const auto s = SolveWith(r.problem, SolveMode::kMinimiseObjective, CoefficientStorage::kSparse);
      EXPECT_EQ(s.summary.sparse_coefficient_blocks, 3);
      EXPECT_EQ(d.summary.sparse_coefficient_blocks, 0);
      ASSERT_EQ(ToString(s.summary.status), ToString(d.summary.status));
      if (kind == Kind::kInfeasible) {
        EXPECT_EQ(s.summary.status, SolverStatus::kInfeasible);
      }
      if (kind == Kind::kUnbounded) {
        EXPECT_EQ(s.summary.status, SolverStatus::kUnbounded);
      }
      if (kind == Kind::kFeasible) {
        EXPECT_EQ(s.summary.status, SolverStatus::kOptimal);
        const double pd = d.summary.primal_objective, ps = s.summary.primal_objective;
        EXPECT_NEAR(ps, pd, 1e-7 * (1.0 + std::abs(pd)));
      }
    }
  }
}

TEST(SparseCoefficients, BarrierModesAgreeWithDenseStorage) {
  const RandomSdp r = GenerateRandomSdp(LargeSparseBlocks(RandomSdpOptions::Kind::kFeasible, 4));
  SdpProblem bounded = r.problem;  // analytic centre needs a bounded set: add -10 <= x_i <= 10
  SdpBlock box;
  box.size = 2 * bounded.num_vars;
  box.diagonal = true;
  BlockCoefficient f0;
  f0.var = 0;
  for (int i = 0; i < bounded.num_vars; ++i) {
    f0.entries.push_back({2 * i, 2 * i, -10.0 + r.x0[i]});
    f0.entries.push_back({2 * i + 1, 2 * i + 1, -10.0 - r.x0[i]});
  }
  box.coefficients.push_back(f0);
  for (int i = 0; i < bounded.num_vars; ++i) {
    BlockCoefficient k;
    k.var = i + 1;
    k.entries = {{2 * i, 2 * i, 1.0}, {2 * i + 1, 2 * i + 1, -1.0}};
    box.coefficients.push_back(k);
  }
  bounded.blocks.push_back(box);
  for (SolveMode mode : {SolveMode::kAnalyticCentre, SolveMode::kMaxDet}) {
    SCOPED_TRACE(ToString(mode));
    BarrierSolverOptions o;
    o.logdet_blocks = {0, 1};
    o.coefficient_storage = CoefficientStorage::kDense;
    const auto d = BarrierSolver(o).Solve(bounded, mode);
    o.coefficient_storage = CoefficientStorage::kSparse;
    const auto s = BarrierSolver(o).Solve(bounded, mode);
    ASSERT_EQ(d.summary.status, SolverStatus::kOptimal) << d.summary.FullReport();
    ASSERT_EQ(s.summary.status, SolverStatus::kOptimal) << s.summary.FullReport();
    EXPECT_GT(s.summary.sparse_coefficient_blocks, 0);
    EXPECT_LT((s.x - d.x).lpNorm<Eigen::Infinity>(), 1e-6 * (1.0 + d.x.lpNorm<Eigen::Infinity>()));
  }
}

TEST(SparseCoefficients, ResultsDoNotDependOnTheThreadCount) {
  RandomSdpOptions o = LargeSparseBlocks(RandomSdpOptions::Kind::kFeasible, 9);
  o.num_blocks = 8;
  const RandomSdp r = GenerateRandomSdp(o);
  const auto a = SolveWith(r.problem, SolveMode::kMinimiseObjective, CoefficientStorage::kSparse, 1);
  const auto b = SolveWith(r.problem, SolveMode::kMinimiseObjective, CoefficientStorage::kSparse, 2);
  EXPECT_EQ(a.summary.iterations, b.summary.iterations);
  EXPECT_EQ(a.x, b.x);  // bitwise
}

TEST(SparseCoefficients, MaxCutAndThetaAgreeWithCsdp) {
  const std::string csdp = fzlmi::testing::FindCsdp();
  if (csdp.empty()) GTEST_SKIP() << "csdp is not installed (scripts/install-deps --peers)";
  const fs::path dir = fs::temp_directory_path() / ("fzlmi_sparse_coef_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::pair<std::string, SdpProblem>> cases = {
      {"maxcut60", fzlmi::testing::MaxCut(60, 0.15, 1)}, {"maxcut90", fzlmi::testing::MaxCut(90, 0.08, 2)}, {"theta30", fzlmi::testing::Theta(30, 0.3, 3)},
      {"theta45", fzlmi::testing::Theta(45, 0.2, 4)}};
  for (const auto& [name, p] : cases) {
    SCOPED_TRACE(name);
    const fs::path f = dir / (name + ".dat-s");
    WriteSdpaFile(p, f, name);
    const SdpProblem q = ReadSdpaFile(f);
    const auto c = fzlmi::testing::RunCsdp(csdp, f, q);
    ASSERT_EQ(c.code, 0) << c.output;
    const auto r = SolveWith(q, SolveMode::kMinimiseObjective, CoefficientStorage::kAuto);
    EXPECT_EQ(r.summary.sparse_coefficient_blocks, 1);
    ASSERT_EQ(r.summary.status, SolverStatus::kOptimal) << r.summary.FullReport();
    EXPECT_NEAR(r.summary.primal_objective, c.primal_objective, 1e-6 * (1.0 + std::abs(c.primal_objective)));
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fzlmi::lmi
