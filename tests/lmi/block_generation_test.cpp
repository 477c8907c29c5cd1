// Block generation inside BarrierSolver (BarrierSolverOptions::block_generation): the same
// answer as the whole solve, and that answer verified on the whole problem, on the SPEC
// families and on random many-block problems; relaxations that are infeasible or unbounded;
// the fallback to the whole problem; options and reports.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstring>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/random_sdp.hpp"
#include "fzlmi/lmi/verification.hpp"
#include "lmi/spec_families.hpp"

namespace fzlmi::lmi {
namespace {

using Eigen::MatrixXd;
using Eigen::VectorXd;

BarrierSolverOptions Whole() {
  BarrierSolverOptions o;
  o.block_generation = false;
  return o;
}

// The answer of a block-generation solve is a point of the whole problem: x satisfies every
// block (verified), the dual padded with zeros is PSD (verified) with <F_i, Y> = c_i and
// <F_0, Y> = the dual objective reported.
void ExpectVerifiedOnTheWholeProblem(const SdpProblem& p, const BarrierSolverResult& r, double tol) {
  ASSERT_EQ(r.slack.size(), p.blocks.size());
  ASSERT_EQ(r.dual.size(), p.blocks.size());
  const PrimalVerification pv = VerifyPrimal(p, r.x);
  EXPECT_GE(pv.min_bound, -tol) << pv.BriefReport();
  const DualVerification dv = VerifyDual(p, r.dual);
  EXPECT_TRUE(dv.y_psd) << dv.BriefReport();
  EXPECT_LE(dv.residual_upper, tol * (1.0 + p.c.lpNorm<Eigen::Infinity>()));
  EXPECT_NEAR(dv.f0_dot_y_lower, r.summary.dual_objective, 1e-9 * (1.0 + std::abs(r.summary.dual_objective)));
  int zero_blocks = 0;
  for (const MatrixXd& y : r.dual) zero_blocks += y.isZero(0.0) ? 1 : 0;
  EXPECT_GE(zero_blocks, int(p.blocks.size()) - r.summary.active_blocks);
}

TEST(BlockGeneration, SfMediumSameMarginAsTheWholeSolveAndVerified) {
  // sf-M: 731 blocks, 11 variables.
  auto sp = testing::BuildSf(2, testing::PaperGrid(9, 3, 3, 0.3));
  const SdpProblem p = sp.problem.Compile();
  const auto whole = BarrierSolver(Whole()).Solve(p, SolveMode::kMaximiseMargin);
  const auto gen = BarrierSolver().Solve(p, SolveMode::kMaximiseMargin);
  ASSERT_EQ(whole.summary.status, SolverStatus::kOptimal) << whole.summary.FullReport();
  ASSERT_EQ(gen.summary.status, SolverStatus::kOptimal) << gen.summary.FullReport();
  EXPECT_EQ(whole.summary.block_generation_rounds, 0);
  EXPECT_EQ(whole.summary.active_blocks, 731);
  EXPECT_GE(gen.summary.block_generation_rounds, 1);
  EXPECT_LT(gen.summary.active_blocks, 731 / 4);
  EXPECT_FALSE(gen.summary.block_generation_fallback);
  EXPECT_EQ(gen.summary.num_blocks, 731);
  EXPECT_NEAR(gen.summary.margin, whole.summary.margin, 1e-7);
  EXPECT_NEAR(gen.summary.margin, 0.15592204, 1e-7);
  EXPECT_NEAR(gen.summary.dual_objective, whole.summary.dual_objective, 1e-7);
  ExpectVerifiedOnTheWholeProblem(p, gen, 1e-8);
  // The normalisations (blocks 1, 2: P - tI, I - P) are always in the relaxation, and the
  // slack of every left-out block is F_b(x).
  for (int b = 2; b < 731; ++b) {
    if (!gen.dual[b].isZero(0.0)) continue;
    EXPECT_GE(Eigen::SelfAdjointEigenSolver<MatrixXd>(gen.slack[b]).eigenvalues()[0], 0.0) << b;
  }
  EXPECT_NE(gen.summary.BriefReport().find("block generation"), std::string::npos);
  EXPECT_NE(gen.summary.FullReport().find("rounds"), std::string::npos);
  EXPECT_NE(whole.summary.FullReport().find("not used"), std::string::npos);
}

TEST(BlockGeneration, OtherSpecFamiliesAgreeWithTheWholeSolve) {
  // ob57-M (degenerate, t* = 0: marginal both ways), obd on a Halton grid of 400 points, sf
  // with three joints.
  struct Case {
    const char* name;
    SdpProblem p;
  };
  std::vector<Case> cases;
  cases.push_back({"ob57-M", testing::BuildOb57(2, testing::PaperGrid(9, 3, 3, 1.0)).problem.Compile()});
  {
    const design::LambdaSet set = design::MakeSpecGrid(design::ParseGridSpec("halton:2,400"));
    cases.push_back({"obd-h2-400", design::BuildSpecFamily(design::Condition::kObd, set, design::Gains::Paper(2), 0.3)});
  }
  cases.push_back({"sf-h3-300", testing::BuildSf(3, testing::HaltonGrid(3, 300, 0.3)).problem.Compile()});
  for (const Case& c : cases) {
    const auto whole = BarrierSolver(Whole()).Solve(c.p, SolveMode::kMaximiseMargin);
    const auto gen = BarrierSolver().Solve(c.p, SolveMode::kMaximiseMargin);
    EXPECT_EQ(gen.summary.status, whole.summary.status) << c.name << "\n" << gen.summary.FullReport();
    EXPECT_NEAR(gen.summary.margin, whole.summary.margin, 1e-7) << c.name;
    EXPECT_GE(gen.summary.block_generation_rounds, 1) << c.name;
    EXPECT_FALSE(gen.summary.block_generation_fallback) << c.name << "\n" << gen.summary.FullReport();
    EXPECT_LT(gen.summary.active_blocks, int(c.p.blocks.size()) / 2) << c.name;
    ExpectVerifiedOnTheWholeProblem(c.p, gen, 1e-8);
  }
}

RandomSdpOptions ManyBlocks(RandomSdpOptions::Kind kind, std::uint64_t seed) {
  RandomSdpOptions o;
  o.kind = kind;
  o.seed = seed;
  o.num_vars = 6;
  o.num_blocks = 400;
  o.min_block_size = 2;
  o.max_block_size = 4;
  o.diagonal_fraction = 0.1;
  o.var_density = 1.0;  // every block touches every variable: a few large groups
  return o;
}

TEST(BlockGeneration, RandomManyBlockProblemsSameOptimumAsTheWholeSolve) {
  int used = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    const RandomSdp rs = GenerateRandomSdp(ManyBlocks(RandomSdpOptions::Kind::kFeasible, seed));
    const SdpProblem& p = rs.problem;
    // The relative gap is measured on the scaled problem, where these objectives are ~1/30 of
    // the caller's: 1e-9 asks for them to ~3e-8, so that both answers are within 1e-7.
    BarrierSolverOptions o;
    o.gap_tolerance = 1e-9;
    BarrierSolverOptions ow = o;
    ow.block_generation = false;
    const auto whole = BarrierSolver(ow).Solve(p, SolveMode::kMinimiseObjective);
    const auto gen = BarrierSolver(o).Solve(p, SolveMode::kMinimiseObjective);
    ASSERT_EQ(whole.summary.status, SolverStatus::kOptimal) << seed << whole.summary.FullReport();
    ASSERT_EQ(gen.summary.status, SolverStatus::kOptimal) << seed << gen.summary.FullReport();
    const double ref = whole.summary.primal_objective;
    EXPECT_NEAR(gen.summary.primal_objective, ref, 1e-7 * (1.0 + std::abs(ref))) << seed;
    EXPECT_NEAR(gen.summary.dual_objective, ref, 1e-7 * (1.0 + std::abs(ref))) << seed << "\n" << gen.summary.FullReport() << whole.summary.FullReport();
    ExpectVerifiedOnTheWholeProblem(p, gen, 1e-7);
    if (gen.summary.block_generation_rounds > 0 && !gen.summary.block_generation_fallback) ++used;
  }
  EXPECT_GE(used, 4) << "block generation should have given the answer on most of these problems";
}

TEST(BlockGeneration, InfeasibleRandomProblemGetsAVerifiedFarkasCertificate) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const RandomSdp rs = GenerateRandomSdp(ManyBlocks(RandomSdpOptions::Kind::kInfeasible, seed));
    const auto gen = BarrierSolver().Solve(rs.problem, SolveMode::kMinimiseObjective);
    ASSERT_EQ(gen.summary.status, SolverStatus::kInfeasible) << seed << gen.summary.FullReport();
    ASSERT_EQ(gen.dual.size(), rs.problem.blocks.size());
    const DualVerification dv = VerifyInfeasibility(rs.problem, gen.dual);
    EXPECT_TRUE(dv.certified) << seed << " " << dv.BriefReport();
  }
}

// min c x s.t. x >= a_k (1 x 1 blocks, k = 1..N) and x <= -1/2 (a kept block): the a_k are
// below -1/2 except for the last three blocks, which the first relaxation leaves out. The
// first relaxation is feasible, its answer violates those three, and once they are in, the
// relaxation is infeasible: its Farkas certificate, padded, is the whole problem's.
SdpProblem InfeasibleInTheLastBlocks(int n) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = VectorXd::Ones(1);
  for (int k = 0; k < n; ++k) {
    SdpBlock b;
    b.size = 1;
    const double a = k >= n - 3 ? 0.25 : -1.0 + 0.4 * k / n;
    b.coefficients.push_back({0, MatrixXd::Constant(1, 1, a), {}});
    b.coefficients.push_back({1, MatrixXd::Ones(1, 1), {}});
    p.blocks.push_back(b);
  }
  SdpBlock cap;
  cap.size = 2;  // [[-1/2 - x, 0], [0, 1]] >= 0: its own group
  MatrixXd f0 = MatrixXd::Zero(2, 2), f1 = MatrixXd::Zero(2, 2);
  f0(0, 0) = 0.5;
  f0(1, 1) = -1.0;
  f1(0, 0) = -1.0;
  cap.coefficients.push_back({0, f0, {}});
  cap.coefficients.push_back({1, f1, {}});
  p.blocks.push_back(cap);
  return p;
}

TEST(BlockGeneration, RelaxationFeasibleFirstThenInfeasible) {
  const SdpProblem p = InfeasibleInTheLastBlocks(300);
  const auto gen = BarrierSolver().Solve(p, SolveMode::kMinimiseObjective);
  ASSERT_EQ(gen.summary.status, SolverStatus::kInfeasible) << gen.summary.FullReport();
  EXPECT_GE(gen.summary.block_generation_rounds, 2);
  EXPECT_FALSE(gen.summary.block_generation_fallback);
  EXPECT_LT(gen.summary.active_blocks, 100);
  const DualVerification dv = VerifyInfeasibility(p, gen.dual);
  EXPECT_TRUE(dv.certified) << dv.BriefReport();
  // The whole solve agrees.
  EXPECT_EQ(BarrierSolver(Whole()).Solve(p, SolveMode::kMinimiseObjective).summary.status, SolverStatus::kInfeasible);
}

// maximise x1 s.t. a_k . x <= 1 for unit vectors a_k: all of them point left (a_k1 < 0)
// except the last three, which the first relaxation leaves out; so the first relaxation is
// unbounded (ray x1 -> +inf), its ray violates those three, and once they are in the
// problem has its optimum, x1* = 1 / cos(theta) for the right-pointing a at angle theta.
SdpProblem UnboundedWithoutTheLastBlocks(int n) {
  SdpProblem p;
  p.num_vars = 2;
  p.c = VectorXd::Zero(2);
  p.c[0] = -1.0;
  for (int k = 0; k < n; ++k) {
    double th = 0.6 * M_PI + 0.8 * M_PI * k / n;  // pointing left
    if (k == n - 3) th = -0.3;
    if (k == n - 2) th = 0.0;
    if (k == n - 1) th = 0.3;
    SdpBlock b;
    b.size = 1;
    b.coefficients.push_back({0, MatrixXd::Constant(1, 1, -1.0), {}});
    b.coefficients.push_back({1, MatrixXd::Constant(1, 1, -std::cos(th)), {}});
    b.coefficients.push_back({2, MatrixXd::Constant(1, 1, -std::sin(th)), {}});
    p.blocks.push_back(b);
  }
  return p;
}

TEST(BlockGeneration, UnboundedRelaxationAddsTheBlocksItsRayViolates) {
  const SdpProblem p = UnboundedWithoutTheLastBlocks(300);
  const auto gen = BarrierSolver().Solve(p, SolveMode::kMinimiseObjective);
  ASSERT_EQ(gen.summary.status, SolverStatus::kOptimal) << gen.summary.FullReport();
  EXPECT_GE(gen.summary.block_generation_rounds, 2);
  EXPECT_FALSE(gen.summary.block_generation_fallback);
  // x1* = 1 (the block a = (1, 0)); the whole solve agrees.
  EXPECT_NEAR(gen.summary.primal_objective, -1.0, 1e-7);
  const auto whole = BarrierSolver(Whole()).Solve(p, SolveMode::kMinimiseObjective);
  EXPECT_NEAR(gen.summary.primal_objective, whole.summary.primal_objective, 1e-7);
  ExpectVerifiedOnTheWholeProblem(p, gen, 1e-8);
}

TEST(BlockGeneration, UnboundedWholeProblemGetsTheRelaxationsRayVerified) {
  const RandomSdp rs = GenerateRandomSdp(ManyBlocks(RandomSdpOptions::Kind::kUnbounded, 2));
  const auto gen = BarrierSolver().Solve(rs.problem, SolveMode::kMinimiseObjective);
  ASSERT_EQ(gen.summary.status, SolverStatus::kUnbounded) << gen.summary.FullReport();
  EXPECT_GE(gen.summary.block_generation_rounds, 1);
  EXPECT_NEAR(rs.problem.c.dot(gen.x), -1.0, 1e-9);
  const RayVerification rv = VerifyDualInfeasibility(rs.problem, gen.x);
  EXPECT_TRUE(rv.certified) << rv.BriefReport();
}

TEST(BlockGeneration, RoundLimitFallsBackToTheWholeProblem) {
  auto sp = testing::BuildSf(2, testing::PaperGrid(9, 3, 3, 0.3));
  const SdpProblem p = sp.problem.Compile();
  BarrierSolverOptions o;
  o.block_generation_max_rounds = 1;  // sf-M needs two
  const auto gen = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
  const auto whole = BarrierSolver(Whole()).Solve(p, SolveMode::kMaximiseMargin);
  ASSERT_EQ(gen.summary.status, SolverStatus::kOptimal) << gen.summary.FullReport();
  EXPECT_TRUE(gen.summary.block_generation_fallback);
  EXPECT_EQ(gen.summary.block_generation_rounds, 1);
  EXPECT_EQ(gen.summary.active_blocks, 731);
  EXPECT_GT(gen.summary.iterations, whole.summary.iterations);  // the relaxation's count too
  // The fallback is the whole solve, to the last bit.
  ASSERT_EQ(gen.x.size(), whole.x.size());
  EXPECT_EQ(std::memcmp(gen.x.data(), whole.x.data(), sizeof(double) * whole.x.size()), 0);
  EXPECT_NE(gen.summary.message.find("max_rounds"), std::string::npos) << gen.summary.message;
  // A relaxation that would be too large is not tried at all.
  o = BarrierSolverOptions();
  o.block_generation_max_fraction = 0.01;
  const auto none = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
  EXPECT_EQ(none.summary.block_generation_rounds, 0);
  EXPECT_EQ(std::memcmp(none.x.data(), whole.x.data(), sizeof(double) * whole.x.size()), 0);
}

TEST(BlockGeneration, WithoutTheWholeFallbackARoundLimitIsAnIterationLimit) {
  auto sp = testing::BuildSf(2, testing::PaperGrid(9, 3, 3, 0.3));
  const SdpProblem p = sp.problem.Compile();
  BarrierSolverOptions o;
  o.block_generation_max_rounds = 1;  // sf-M needs two
  o.block_generation_whole_fallback = false;
  const auto gen = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
  EXPECT_EQ(gen.summary.status, SolverStatus::kIterationLimit) << gen.summary.FullReport();
  EXPECT_FALSE(gen.summary.block_generation_fallback);
  EXPECT_EQ(gen.summary.block_generation_rounds, 1);
  EXPECT_LT(gen.summary.active_blocks, 731);
  EXPECT_NE(gen.summary.message.find("whole_fallback is off"), std::string::npos) << gen.summary.message;
  ASSERT_EQ(gen.slack.size(), p.blocks.size());
  ASSERT_EQ(gen.dual.size(), p.blocks.size());
  // The relaxation's x violates some left-out block: it is no answer, and not reported as one.
  const PrimalVerification pv = VerifyPrimal(p, gen.x);
  EXPECT_LT(pv.min_bound, 0.0);
  // With enough rounds the switch changes nothing.
  o.block_generation_max_rounds = 25;
  const auto ok = BarrierSolver(o).Solve(p, SolveMode::kMaximiseMargin);
  const auto dflt = BarrierSolver().Solve(p, SolveMode::kMaximiseMargin);
  ASSERT_EQ(ok.summary.status, SolverStatus::kOptimal);
  EXPECT_EQ(std::memcmp(ok.x.data(), dflt.x.data(), sizeof(double) * dflt.x.size()), 0);
}

TEST(BlockGeneration, NotUsedBelowTheThresholdOrOnSingletonGroups) {
  // sf-S has 82 blocks (< 200).
  auto small = testing::BuildSf(2, testing::PaperGrid(5, 2, 2, 0.3));
  EXPECT_EQ(BarrierSolver().Solve(small.problem.Compile(), SolveMode::kMaximiseMargin).summary.block_generation_rounds, 0);
  // Every block with its own variable: all groups are singletons, all kept.
  SdpProblem p;
  p.num_vars = 300;
  p.c = VectorXd::Ones(300);
  for (int k = 0; k < 300; ++k) {
    SdpBlock b;
    b.size = 1;
    b.coefficients.push_back({0, MatrixXd::Constant(1, 1, 1.0 + k), {}});
    b.coefficients.push_back({k + 1, MatrixXd::Ones(1, 1), {}});
    p.blocks.push_back(b);
  }
  const auto r = BarrierSolver().Solve(p, SolveMode::kMinimiseObjective);
  ASSERT_EQ(r.summary.status, SolverStatus::kOptimal) << r.summary.FullReport();
  EXPECT_EQ(r.summary.block_generation_rounds, 0);
  EXPECT_NEAR(r.summary.primal_objective, 300.0 * 301.0 / 2.0, 1e-7 * 45150.0);
}

TEST(BlockGeneration, BitwiseTheSameForAnyThreadCount) {
  const RandomSdp rs = GenerateRandomSdp(ManyBlocks(RandomSdpOptions::Kind::kFeasible, 4));
  BarrierSolverOptions o;
  o.num_threads = 1;
  const auto r1 = BarrierSolver(o).Solve(rs.problem, SolveMode::kMinimiseObjective);
  ASSERT_GE(r1.summary.block_generation_rounds, 1);
  for (int threads : {2, 3}) {
    o.num_threads = threads;
    const auto rt = BarrierSolver(o).Solve(rs.problem, SolveMode::kMinimiseObjective);
    EXPECT_EQ(rt.summary.block_generation_rounds, r1.summary.block_generation_rounds);
    EXPECT_EQ(rt.summary.active_blocks, r1.summary.active_blocks);
    EXPECT_EQ(std::memcmp(rt.x.data(), r1.x.data(), sizeof(double) * r1.x.size()), 0) << threads;
  }
}

TEST(BlockGeneration, WarmStartFromTheActiveBlocksOfANearbySolve) {
  // sf-M solved once; a nearby problem (the grid's scale 0.3 -> 0.31) seeded with the first
  // answer's active blocks needs fewer relaxations and reaches the same answer as unseeded.
  auto sp = testing::BuildSf(2, testing::PaperGrid(9, 3, 3, 0.3));
  const SdpProblem p = sp.problem.Compile();
  const auto first = BarrierSolver().Solve(p, SolveMode::kMaximiseMargin);
  ASSERT_EQ(first.summary.status, SolverStatus::kOptimal) << first.summary.FullReport();
  ASSERT_EQ(int(first.active_block_indices.size()), first.summary.active_blocks);
  ASSERT_TRUE(std::is_sorted(first.active_block_indices.begin(), first.active_block_indices.end()));
  auto sq = testing::BuildSf(2, testing::PaperGrid(9, 3, 3, 0.31));
  const SdpProblem q = sq.problem.Compile();
  ASSERT_EQ(q.blocks.size(), p.blocks.size());
  const auto cold = BarrierSolver().Solve(q, SolveMode::kMaximiseMargin);
  BarrierSolverOptions o;
  o.block_generation_seed_blocks = first.active_block_indices;
  const auto warm = BarrierSolver(o).Solve(q, SolveMode::kMaximiseMargin);
  ASSERT_EQ(cold.summary.status, SolverStatus::kOptimal) << cold.summary.FullReport();
  ASSERT_EQ(warm.summary.status, SolverStatus::kOptimal) << warm.summary.FullReport();
  EXPECT_GE(cold.summary.block_generation_rounds, 2);
  EXPECT_LT(warm.summary.block_generation_rounds, cold.summary.block_generation_rounds);
  EXPECT_NEAR(warm.summary.margin, cold.summary.margin, 1e-7);
  EXPECT_LT(warm.summary.margin, first.summary.margin);  // a larger set: a smaller margin
  ExpectVerifiedOnTheWholeProblem(q, warm, 1e-8);
  // A seed is an index into the problem's blocks.
  o.block_generation_seed_blocks = {int(q.blocks.size())};
  EXPECT_THROW(BarrierSolver(o).Solve(q, SolveMode::kMaximiseMargin), InputError);
  o.block_generation_seed_blocks = {-1};
  EXPECT_THROW(BarrierSolver(o).Solve(q, SolveMode::kMaximiseMargin), InputError);
  // The whole solve reports every block active.
  const auto whole = BarrierSolver(Whole()).Solve(q, SolveMode::kMaximiseMargin);
  ASSERT_EQ(whole.active_block_indices.size(), q.blocks.size());
  EXPECT_EQ(whole.active_block_indices.back(), int(q.blocks.size()) - 1);
}

TEST(BlockGeneration, OptionsAreValidated) {
  auto bad = [](auto set) {
    BarrierSolverOptions o;
    set(o);
    std::string why;
    EXPECT_FALSE(o.IsValid(&why));
    EXPECT_NE(why.find("block_generation"), std::string::npos) << why;
    EXPECT_THROW(BarrierSolver{o}, InputError);
  };
  bad([](BarrierSolverOptions& o) { o.block_generation_min_blocks = 0; });
  bad([](BarrierSolverOptions& o) { o.block_generation_keep_group = -1; });
  bad([](BarrierSolverOptions& o) { o.block_generation_initial = 0; });
  bad([](BarrierSolverOptions& o) { o.block_generation_add = 0; });
  bad([](BarrierSolverOptions& o) { o.block_generation_max_rounds = 0; });
  bad([](BarrierSolverOptions& o) { o.block_generation_max_fraction = 0.0; });
  bad([](BarrierSolverOptions& o) { o.block_generation_max_fraction = 1.5; });
  bad([](BarrierSolverOptions& o) { o.block_generation_tolerance = -1e-9; });
  bad([](BarrierSolverOptions& o) { o.block_generation_tolerance = std::nan(""); });
  EXPECT_TRUE(BarrierSolverOptions().IsValid(nullptr));
}

}  // namespace
}  // namespace fzlmi::lmi
