// Google Benchmark of the LMI core's BarrierSolver on the SPEC reference sizes
// (../shared/bench/SPEC.md), of building a 30,000-block problem with the modelling API,
// of the dense and CHOLMOD Schur paths, of one versus two threads, and of dense versus
// sparse coefficient storage on one large sparse block (max-cut, theta).
//
//   build/bench/bench_lmi --benchmark_filter=Spec
//
// Spec/* solve with the defaults (block generation on: counters rounds, active_blocks,
// check_s); SpecWhole/* solve the whole problem at once, for comparison.
//
// Every solve's status, t*, iterations and phase times are reported as counters; a
// solve that is not optimal/marginal is reported as an error so that no timing of a
// failed solve is mistaken for a result.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "../tests/lmi/classic_sdps.hpp"
#include "../tests/lmi/spec_families.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"

namespace {

using namespace fzlmi;

struct SpecSize {
  const char* name;
  design::Condition condition;
  const char* grid;
  double scale;
};

const SpecSize kSizes[] = {
    {"sf-M", design::Condition::kSf, "paper:9,3,3", 0.3},
    {"sf-L", design::Condition::kSf, "paper:17,3,5", 0.3},
    {"sf-XL", design::Condition::kSf, "paper:33,3,10", 0.3},
    {"ob57-M", design::Condition::kOb57, "paper:9,3,3", 1.0},
    {"obd-M", design::Condition::kObd, "paper:9,3,3", 0.3},
    {"obd-L", design::Condition::kObd, "paper:17,3,5", 0.3},
    {"sf-h2", design::Condition::kSf, "halton:2,1000", 0.3},
    {"sf-h3", design::Condition::kSf, "halton:3,1000", 0.3},
    {"sf-h4", design::Condition::kSf, "halton:4,1000", 0.3},
    {"sf-h6", design::Condition::kSf, "halton:6,1000", 0.3},
    {"obd-h2", design::Condition::kObd, "halton:2,1000", 0.3},
    {"obd-h3", design::Condition::kObd, "halton:3,1000", 0.3},
    {"obd-h4", design::Condition::kObd, "halton:4,1000", 0.3},
    {"obd-h6", design::Condition::kObd, "halton:6,1000", 0.3},
};

const lmi::SdpProblem& Problem(const SpecSize& s) {
  static std::map<std::string, lmi::SdpProblem> cache;
  auto it = cache.find(s.name);
  if (it == cache.end()) {
    const design::GridSpec g = design::ParseGridSpec(s.grid);
    const design::LambdaSet set = design::MakeSpecGrid(g);
    it = cache.emplace(s.name, design::BuildSpecFamily(s.condition, set, design::Gains::Paper(set.n), s.scale)).first;
  }
  return it->second;
}

void Report(benchmark::State& state, const lmi::BarrierSolverResult& r) {
  const auto& s = r.summary;
  state.counters["t_star"] = s.margin;
  state.counters["iterations"] = s.iterations;
  state.counters["blocks"] = s.num_blocks;
  state.counters["vars"] = s.num_vars;
  state.counters["setup_s"] = s.setup_s;
  state.counters["schur_s"] = s.schur_s;
  state.counters["factor_s"] = s.factor_s;
  state.counters["steps_s"] = s.line_search_s;
  state.counters["check_s"] = s.check_s;
  state.counters["rounds"] = s.block_generation_rounds;
  state.counters["active_blocks"] = s.active_blocks;
  if (s.status != lmi::SolverStatus::kOptimal && s.status != lmi::SolverStatus::kMarginal) {
    state.SkipWithError((std::string("status ") + lmi::ToString(s.status) + ": " + s.message).c_str());
  }
}

void BM_Spec(benchmark::State& state, const SpecSize* size, int threads, bool block_generation) {
  const lmi::SdpProblem& p = Problem(*size);
  lmi::BarrierSolverOptions o;
  o.num_threads = threads;
  o.block_generation = block_generation;
  const lmi::BarrierSolver solver(o);
  lmi::BarrierSolverResult r;
  for (auto _ : state) {
    r = solver.Solve(p, lmi::SolveMode::kMaximiseMargin);
    benchmark::DoNotOptimize(r.x.data());
  }
  Report(state, r);
}

// The modelling API on sf-XL's 29,700 blocks: expressions, AddLmi and Compile.
void BM_BuildSfXlWithModellingApi(benchmark::State& state) {
  const auto lambdas = lmi::testing::PaperGrid(33, 3, 10, 0.3);
  for (auto _ : state) {
    auto sp = lmi::testing::BuildSf(2, lambdas);
    lmi::SdpProblem p = std::move(sp.problem).Compile();
    benchmark::DoNotOptimize(p.blocks.data());
  }
  state.counters["blocks"] = double(lambdas.size() + 2);
}

// min sum s_k s.t. [[s_k, u_k^T P u_k - 1], [., 1]] >= 0: one local variable per block,
// an arrow-shaped Schur matrix (the structure per-point S-procedure multipliers give).
lmi::SdpProblem FitProblem(int count) {
  lmi::LmiProblem prob;
  auto P = prob.NewSymmetricMatrix(2, "P");
  std::vector<lmi::ScalarVariable> s;
  for (int k = 0; k < count; ++k) s.push_back(prob.NewScalar("s"));
  lmi::AffineExpression cost(1, 1);
  for (int k = 0; k < count; ++k) {
    const double th = 0.1 + 3.0 * k / count;
    const Eigen::Vector2d u(std::cos(th), (1.0 + 0.3 * std::sin(3 * th)) * std::sin(th));
    const lmi::AffineExpression q = u.transpose() * P * u - Eigen::MatrixXd::Ones(1, 1);
    prob.AddLmi(lmi::Block({{lmi::AffineExpression(s[k]), q}, {q, Eigen::MatrixXd::Ones(1, 1)}}) >= 0);
    cost += lmi::AffineExpression(s[k]);
  }
  prob.Minimise(cost);
  return std::move(prob).Compile();
}

void BM_SchurPath(benchmark::State& state) {
  const int count = int(state.range(0));
  const bool sparse = state.range(1) != 0;
  const lmi::SdpProblem p = FitProblem(count);
  lmi::BarrierSolverOptions o;
  o.schur = sparse ? lmi::SchurMethod::kSparse : lmi::SchurMethod::kDense;
  const lmi::BarrierSolver solver(o);
  lmi::BarrierSolverResult r;
  for (auto _ : state) {
    r = solver.Solve(p, lmi::SolveMode::kMinimiseObjective);
    benchmark::DoNotOptimize(r.x.data());
  }
  Report(state, r);
  state.SetLabel(sparse ? "cholmod" : "dense");
}

// CoefficientStorage on SDPLIB-style problems with one large sparse block.
void BM_CoefficientStorage(benchmark::State& state) {
  const int n = int(state.range(0));
  const bool theta = state.range(1) != 0;
  const bool sparse = state.range(2) != 0;
  const lmi::SdpProblem p = theta ? testing::Theta(n, 0.2, 4) : testing::MaxCut(n, 0.1, 1);
  lmi::BarrierSolverOptions o;
  o.coefficient_storage = sparse ? lmi::CoefficientStorage::kSparse : lmi::CoefficientStorage::kDense;
  const lmi::BarrierSolver solver(o);
  lmi::BarrierSolverResult r;
  for (auto _ : state) {
    r = solver.Solve(p, lmi::SolveMode::kMinimiseObjective);
    benchmark::DoNotOptimize(r.x.data());
  }
  Report(state, r);
  state.counters["m"] = p.num_vars;
  state.SetLabel(std::string(theta ? "theta" : "maxcut") + (sparse ? " sparse" : " dense"));
}

int RegisterAll() {
  for (const SpecSize& s : kSizes) {
    benchmark::RegisterBenchmark((std::string("Spec/") + s.name).c_str(), BM_Spec, &s, 1, true)
        ->Unit(benchmark::kMillisecond)
        ->MinTime(0.5)
        ->UseRealTime();
  }
  for (const char* name : {"sf-L", "obd-L", "obd-h6"}) {
    for (const SpecSize& s : kSizes) {
      if (std::string(s.name) != name) continue;
      benchmark::RegisterBenchmark((std::string("Threads2/") + s.name).c_str(), BM_Spec, &s, 2, true)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5)
          ->UseRealTime();
    }
  }
  // The whole problem at once (block generation off): what block generation saves.
  for (const char* name : {"sf-M", "sf-L", "sf-XL", "obd-L", "sf-h4"}) {
    for (const SpecSize& s : kSizes) {
      if (std::string(s.name) != name) continue;
      benchmark::RegisterBenchmark((std::string("SpecWhole/") + s.name).c_str(), BM_Spec, &s, 1, false)
          ->Unit(benchmark::kMillisecond)
          ->MinTime(0.5)
          ->UseRealTime();
    }
  }
  benchmark::RegisterBenchmark("BuildSfXlWithModellingApi", BM_BuildSfXlWithModellingApi)
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.5);
  benchmark::RegisterBenchmark("SchurPath", BM_SchurPath)
      ->ArgsProduct({{50, 200, 800, 3200}, {0, 1}})
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.2);
  benchmark::RegisterBenchmark("CoefficientStorage", BM_CoefficientStorage)
      ->Args({50, 0, 0})->Args({50, 0, 1})->Args({100, 0, 0})->Args({100, 0, 1})->Args({200, 0, 0})->Args({200, 0, 1})
      ->Args({400, 0, 1})->Args({50, 1, 0})->Args({50, 1, 1})->Args({100, 1, 0})->Args({100, 1, 1})->Args({200, 1, 1})
      ->Unit(benchmark::kMillisecond)
      ->MinTime(0.2)
      ->UseRealTime();
  return 0;
}
const int registered = RegisterAll();

}  // namespace

BENCHMARK_MAIN();
