// Speed of the closed-loop simulation core: RK4 steps per second of the full observer-based
// loop of section 5 (robot, observer, four fuzzy systems, adaptation with projection).
// Run: build/bench/bench_sim --benchmark_min_time=2s   (figures: docs/performance.md)
#include <benchmark/benchmark.h>

#include <atomic>
#include <cstring>
#include <random>
#include <cstdlib>
#include <new>

#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "core/vector_math.hpp"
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
  auto sc = fzlmi::io::ReadScenario(cfg);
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

#if FZLMI_HAVE_LIBMVEC
/// The two libmvec variants of core/vector_math.hpp on four arguments, 1,024 calls per
/// iteration (independent calls: throughput). Arg `path`: 0, two two-lane SSE calls from
/// baseline code (the SSE variant); 1, one four-lane AVX2 call by value inside AVX2 code (the
/// batched lanes with GCC); 2, the out-of-line four-lane entry point (internal::Exp4Avx2,
/// SinCos4Avx2) from baseline code (the scalar path on an AVX2 CPU). Arg `fn`: 0 exp, 1 sin and
/// cos. Items are values. The counter `differing_calls` is how many of 1,000,000 four-argument
/// calls on random arguments in [-8, 8] give some lane different bits in the two variants (why
/// every caller must use the same one: vector_math.hpp).
constexpr int kMathCalls = 1024;
__attribute__((target("avx2"))) double Avx2Loop(int f, const double* x0) {
  __m256d x = _mm256_loadu_pd(x0), acc = _mm256_setzero_pd();
  const __m256d dx = _mm256_set1_pd(1e-7);
  for (int i = 0; i < kMathCalls; ++i) {
    x = _mm256_add_pd(x, dx);
    acc = _mm256_add_pd(acc, f == 0 ? _ZGVdN4v_exp(x) : _mm256_add_pd(_ZGVdN4v_sin(x), _ZGVdN4v_cos(x)));
  }
  double o[4];
  _mm256_storeu_pd(o, acc);
  return o[0] + o[1] + o[2] + o[3];
}
double Sse2Loop(int f, const double* x0) {
  __m128d lo = _mm_loadu_pd(x0), hi = _mm_loadu_pd(x0 + 2), acc = _mm_setzero_pd();
  const __m128d dx = _mm_set1_pd(1e-7);
  for (int i = 0; i < kMathCalls; ++i) {
    lo = _mm_add_pd(lo, dx);
    hi = _mm_add_pd(hi, dx);
    if (f == 0) {
      acc = _mm_add_pd(acc, _mm_add_pd(_ZGVbN2v_exp(lo), _ZGVbN2v_exp(hi)));
    } else {
      acc = _mm_add_pd(acc, _mm_add_pd(_ZGVbN2v_sin(lo), _ZGVbN2v_cos(lo)));
      acc = _mm_add_pd(acc, _mm_add_pd(_ZGVbN2v_sin(hi), _ZGVbN2v_cos(hi)));
    }
  }
  double o[2];
  _mm_storeu_pd(o, acc);
  return o[0] + o[1];
}
double EntryPointLoop(int f, const double* x0) {
  double x[4] = {x0[0], x0[1], x0[2], x0[3]}, s[4], c[4], acc = 0.0;
  for (int i = 0; i < kMathCalls; ++i) {
    for (double& v : x) v += 1e-7;
    if (f == 0) {
      fzlmi::internal::Exp4Avx2(x, s);
    } else {
      fzlmi::internal::SinCos4Avx2(x, s, c);
      s[0] += c[0];
    }
    acc += s[0];
  }
  return acc;
}
__attribute__((target("avx2"))) void Avx2Call(int f, const double* x, double* y) {
  const __m256d v = _mm256_loadu_pd(x);
  _mm256_storeu_pd(y, f == 0 ? _ZGVdN4v_exp(v) : _ZGVdN4v_sin(v));
}
void Sse2Calls(int f, const double* x, double* y) {
  for (int k = 0; k < 4; k += 2) {
    const __m128d v = _mm_loadu_pd(x + k);
    _mm_storeu_pd(y + k, f == 0 ? _ZGVbN2v_exp(v) : _ZGVbN2v_sin(v));
  }
}
void BM_LibmvecVariant(benchmark::State& state) {
  if (!__builtin_cpu_supports("avx2")) {
    state.SkipWithError("no AVX2");
    return;
  }
  const int path = static_cast<int>(state.range(0)), f = static_cast<int>(state.range(1));
  const double x0[4] = {0.1, -0.7, 1.3, 2.9};
  for (auto _ : state) {
    const double r = path == 0 ? Sse2Loop(f, x0) : path == 1 ? Avx2Loop(f, x0) : EntryPointLoop(f, x0);
    benchmark::DoNotOptimize(r);
  }
  state.SetItemsProcessed(state.iterations() * kMathCalls * 4);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  long differing = 0;
  for (int i = 0; i < 1000000; ++i) {
    double a[4], ya[4], yb[4];
    for (double& v : a) v = u(rng);
    Avx2Call(f, a, ya);
    Sse2Calls(f, a, yb);
    differing += std::memcmp(ya, yb, sizeof ya) != 0;
  }
  state.counters["differing_calls"] = static_cast<double>(differing);  // fn 1: sin only
}
BENCHMARK(BM_LibmvecVariant)->ArgsProduct({{0, 1, 2}, {0, 1}})->ArgNames({"path", "fn"});
#endif

}  // namespace

BENCHMARK_MAIN();
