// Speed of the closed-loop simulation core: RK4 steps per second of the full observer-based
// loop of section 5 (robot, observer, four fuzzy systems, adaptation with projection).
// Run: build/bench/bench_sim --benchmark_min_time=2s   (figures: docs/performance.md)
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "fzlmi/io/config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "sim/batch_simulator_internal.hpp"

// Counts heap allocations, to report allocations per step next to the speed.
static std::atomic<long long> g_allocations{0};
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

fzlmi::sim::Scenario PaperScenario(const char* uncertainty, bool tracking) {
  auto cfg = fzlmi::io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  auto sc = fzlmi::sim::ReadScenario(cfg);
  fzlmi::robot::ParseUncertainty(uncertainty, &sc.simulation.uncertainty);
  sc.simulation.reference.kind =
      tracking ? fzlmi::sim::Reference::Kind::kTracking : fzlmi::sim::Reference::Kind::kRegulation;
  return sc;
}

/// Full observer-based loop, RK4 at dt = 1e-4, no observers: steps/s.
void BM_Rk4ObserverLoop(benchmark::State& state) {
  auto sc = PaperScenario("both", true);
  const long long steps = state.range(0);
  sc.simulation.options.t_end = static_cast<double>(steps) * sc.simulation.options.dt;
  auto built = fzlmi::sim::BuildScenario(sc);
  long long allocs = 0;
  for (auto _ : state) {
    const long long before = g_allocations.load();
    auto summary = fzlmi::sim::Simulate<2>(*built.loop, built.y0, sc.simulation.options, {});
    allocs = g_allocations.load() - before;
    benchmark::DoNotOptimize(summary.steps);
  }
  state.SetItemsProcessed(state.iterations() * steps);
  state.counters["allocs_per_run"] = static_cast<double>(allocs);
}
BENCHMARK(BM_Rk4ObserverLoop)->Arg(20000)->Arg(200000)->Unit(benchmark::kMillisecond);

/// Four copies of that loop (different masses) integrated together by SimulateBatch, one per
/// SIMD lane: items are run steps, so the time per item compares with BM_Rk4ObserverLoop/200000.
/// Arg 0: the variant the CPU selects (AVX2 where present); 1: the baseline (SSE2) variant.
void BM_Rk4ObserverLoopBatch(benchmark::State& state) {
  const long long steps = 200000;
  std::vector<fzlmi::sim::BuiltScenario> built;
  fzlmi::sim::Scenario sc;
  for (int l = 0; l < 4; ++l) {
    sc = PaperScenario("both", true);
    sc.simulation.options.t_end = static_cast<double>(steps) * sc.simulation.options.dt;
    sc.robot.m2 = 1.0 + 0.1 * l;
    built.push_back(fzlmi::sim::BuildScenario(sc));
  }
  std::vector<fzlmi::sim::ClosedLoop<2>*> loops;
  std::vector<Eigen::VectorXd> y0;
  for (auto& b : built) {
    loops.push_back(b.loop.get());
    y0.push_back(b.y0);
  }
  const std::vector<std::vector<fzlmi::sim::SampleObserver<2>*>> observers(4);
  const auto variant = state.range(0) ? fzlmi::sim::internal::BatchVariant::kBaseline
                                      : fzlmi::sim::internal::BatchVariant::kAuto;
  for (auto _ : state) {
    auto sums = fzlmi::sim::internal::SimulateBatchWith(variant, loops, y0, sc.simulation.options, observers, {});
    benchmark::DoNotOptimize(sums[0].steps);
  }
  state.SetItemsProcessed(state.iterations() * steps * 4);
}
BENCHMARK(BM_Rk4ObserverLoopBatch)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The same loop on the general path (ClosedLoop<2> with the specialised kernel off).
void BM_Rk4ObserverLoopGeneralPath(benchmark::State& state) {
  auto sc = PaperScenario("both", true);
  const long long steps = 200000;
  sc.simulation.options.t_end = static_cast<double>(steps) * sc.simulation.options.dt;
  auto built = fzlmi::sim::BuildScenario(sc);
  built.loop->set_specialised(false);
  for (auto _ : state) {
    auto summary = fzlmi::sim::Simulate<2>(*built.loop, built.y0, sc.simulation.options, {});
    benchmark::DoNotOptimize(summary.steps);
  }
  state.SetItemsProcessed(state.iterations() * steps);
}
BENCHMARK(BM_Rk4ObserverLoopGeneralPath)->Unit(benchmark::kMillisecond);

/// The same with the metrics observer and the trajectory recorder (every 100th step) attached.
void BM_Rk4ObserverLoopWithRecording(benchmark::State& state) {
  auto sc = PaperScenario("both", true);
  const long long steps = 200000;
  sc.simulation.options.t_end = static_cast<double>(steps) * sc.simulation.options.dt;
  auto built = fzlmi::sim::BuildScenario(sc);
  for (auto _ : state) {
    fzlmi::sim::RunMetrics<2> metrics(2, sc.simulation.options.t_end / 2, 1.0);
    fzlmi::sim::TrajectoryRecorder<2> rec(2, 0.01);
    auto summary = fzlmi::sim::Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&metrics, &rec});
    rec.Finish();
    benchmark::DoNotOptimize(rec.Csv().size());
  }
  state.SetItemsProcessed(state.iterations() * steps);
}
BENCHMARK(BM_Rk4ObserverLoopWithRecording)->Unit(benchmark::kMillisecond);

/// One evaluation of the closed-loop right-hand side.
void BM_Derivative(benchmark::State& state) {
  auto sc = PaperScenario(state.range(0) ? "both" : "none", state.range(0) != 0);
  auto built = fzlmi::sim::BuildScenario(sc);
  Eigen::VectorXd dy(built.y0.size());
  double t = 0.0;
  for (auto _ : state) {
    built.loop->Derivative(t, built.y0, &dy);
    t += 1e-4;
    benchmark::DoNotOptimize(dy.data());
  }
  state.SetItemsProcessed(state.iterations());
}
// Arg 1: tracking with tau_c + tau_d (every transcendental call); 0: regulation, nominal.
BENCHMARK(BM_Derivative)->Arg(1)->Arg(0);

/// The same loop on run-time-sized types (ClosedLoop<Dynamic>), for comparison.
void BM_Rk4ObserverLoopDynamic(benchmark::State& state) {
  auto sc = PaperScenario("both", true);
  const long long steps = 20000;
  sc.simulation.options.t_end = static_cast<double>(steps) * sc.simulation.options.dt;
  fzlmi::robot::TwoLinkArmOptions ro = sc.robot;
  ro.uncertainty = sc.simulation.uncertainty;
  auto arm = std::make_shared<fzlmi::robot::TwoLinkArm>(ro);
  auto dyn = std::make_shared<fzlmi::robot::DynamicManipulator<2>>(arm);
  fzlmi::sim::ClosedLoop<Eigen::Dynamic> loop(dyn, fzlmi::fuzzy::FuzzyRuleBases(sc.fuzzy), sc.controller,
                                              sc.simulation.reference, sc.simulation.mode);
  Eigen::VectorXd y0 = loop.MakeState(sc.simulation.initial.x, sc.simulation.initial.x_hat,
                                      Eigen::VectorXd::Zero(54), Eigen::VectorXd::Ones(18));
  for (auto _ : state) {
    auto summary = fzlmi::sim::Simulate<Eigen::Dynamic>(loop, y0, sc.simulation.options, {});
    benchmark::DoNotOptimize(summary.steps);
  }
  state.SetItemsProcessed(state.iterations() * steps);
}
BENCHMARK(BM_Rk4ObserverLoopDynamic)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
