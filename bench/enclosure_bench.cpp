// Speed of the rigorous enclosures of the two-link arm (robot/two_link_enclosure.hpp): the
// branch and bound of sup |F + d| and the cell enclosures of G, on the envelope of section 5
// (q in [-0.6, 0.6]^2, |qd_i| <= 3, masses and lengths +-5 %, payload [0, 0.5] kg, tau_c and
// tau_d with the section-5 coefficients +-10 %), and the strategies behind them.
// Run: build/bench/bench_enclosure   (figures: docs/performance.md)
#include <benchmark/benchmark.h>

#include "fzlmi/robot/two_link_enclosure.hpp"
#include "robot/two_link_enclosure_internal.hpp"

namespace {

using fzlmi::robot::EnclosureOptions;
using fzlmi::robot::Interval;
using fzlmi::robot::StateBox;
using fzlmi::robot::TwoLinkParameterBox;
namespace ri = fzlmi::robot::internal;

Interval Around(double v, double rel) { return {v * (1.0 - rel), v * (1.0 + rel)}; }

TwoLinkParameterBox Envelope() {
  TwoLinkParameterBox p;
  p.m1 = Around(1.0, 0.05);
  p.m2 = Around(1.0, 0.05);
  p.l1 = Around(1.0, 0.05);
  p.l2 = Around(1.0, 0.05);
  p.payload = {0.0, 0.5};
  p.uncertainty = fzlmi::robot::UncertaintySelection::kBoth;
  const double b[2] = {1.0, 1.2}, a[2] = {10.0, 5.0}, w[2] = {3.0, 2.0}, f[2] = {2.0, 1.0};
  for (int i = 0; i < 2; ++i) {
    p.viscous[i] = Around(b[i], 0.1);
    p.amplitude[i] = Around(a[i], 0.1);
    p.frequency[i] = Around(w[i], 0.1);
    p.coulomb[i] = Around(f[i], 0.1);
  }
  return p;
}

StateBox EnvelopeStates() {
  StateBox s;
  s.q[0] = s.q[1] = {-0.6, 0.6};
  s.qd[0] = s.qd[1] = {-3.0, 3.0};
  return s;
}

/// EncloseDriftNorm at relative_gap 0.02 (the library's default strategy).
void BM_EncloseDriftNorm(benchmark::State& state) {
  const auto p = Envelope();
  const auto s = EnvelopeStates();
  EnclosureOptions o;
  o.relative_gap = 0.02;
  fzlmi::robot::DriftBound r;
  for (auto _ : state) {
    r = fzlmi::robot::EncloseDriftNorm(p, s, o);
    benchmark::DoNotOptimize(r.upper);
  }
  state.counters["upper"] = r.upper;
  state.counters["lower"] = r.lower;
  state.counters["boxes"] = r.boxes;
  state.counters["converged"] = r.converged;
  state.counters["comp0"] = r.component_upper[0];
  state.counters["comp1"] = r.component_upper[1];
}
BENCHMARK(BM_EncloseDriftNorm)->Unit(benchmark::kMillisecond);

/// The strategies, one at a time around the library's defaults (internal::DriftSearch):
/// arg 0 the factor, arg 1 its value:
///   0 split rule (0 best bound, 1 widest relative, 2 scored), 1 parameter splits (0 none,
///   1 inertial, 2 all), 2 corner ascent for the lower bound (0, 1), 3 monotonicity test and
///   mean value form (0, 1), 4 gradient_depth, 5 rescore_every, 6 the form centred in the
///   angles at every box (0, 1).
/// Budget 200,000 boxes: runs that do not converge within it say so (converged = 0).
void BM_DriftStrategy(benchmark::State& state) {
  const auto p = Envelope();
  const auto s = EnvelopeStates();
  EnclosureOptions o;
  o.relative_gap = 0.02;
  ri::DriftSearch search;
  const int v = static_cast<int>(state.range(1));
  switch (state.range(0)) {
    case 0: search.split = static_cast<ri::SplitRule>(v); break;
    case 1: search.parameter_splits = static_cast<ri::ParameterSplits>(v); break;
    case 2: search.parameter_ascent = v != 0; break;
    case 3: search.monotonicity = v != 0; break;
    case 4: search.gradient_depth = v; break;
    case 5: search.rescore_every = v; break;
    case 6: search.centered_q = v != 0; break;
  }
  fzlmi::robot::DriftBound r;
  for (auto _ : state) {
    r = ri::EncloseDriftNormWith(p, s, o, search);
    benchmark::DoNotOptimize(r.upper);
  }
  state.counters["upper"] = r.upper;
  state.counters["lower"] = r.lower;
  state.counters["boxes"] = r.boxes;
  state.counters["converged"] = r.converged;
}
BENCHMARK(BM_DriftStrategy)
    ->Args({0, 0})->Args({0, 1})->Args({0, 2})
    ->Args({1, 0})->Args({1, 1})->Args({1, 2})
    ->Args({2, 0})->Args({2, 1})
    ->Args({3, 0})->Args({3, 1})
    ->Args({4, 0})->Args({4, 8})->Args({4, 16})->Args({4, 20})->Args({4, 24})->Args({4, 32})
    ->Args({5, 2})->Args({5, 4})->Args({5, 8})
    ->Args({6, 0})->Args({6, 1})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

/// CellEnclosures with 8 cells per joint (the library's default method).
void BM_CellEnclosures(benchmark::State& state) {
  const auto p = Envelope();
  const Interval q[2] = {{-0.6, 0.6}, {-0.6, 0.6}};
  EnclosureOptions o;
  o.cells_per_joint = 8;
  std::vector<fzlmi::robot::InputMatrixCell> cells;
  for (auto _ : state) {
    cells = fzlmi::robot::CellEnclosures(p, q, o);
    benchmark::DoNotOptimize(cells.data());
  }
  Interval G[2][2];
  fzlmi::robot::HullOfCells(cells, G);
  state.counters["G00_hi"] = G[0][0].hi;
  state.counters["G11_hi"] = G[1][1].hi;
}
BENCHMARK(BM_CellEnclosures)->Unit(benchmark::kMillisecond);

/// The cell methods: arg 0 sub-cells per joint (1-4), arg 1 rule (0 whole box, 1 monotone
/// corners). Counters: the mean width of the cells' G entries (smaller is tighter).
void BM_CellMethod(benchmark::State& state) {
  const auto p = Envelope();
  const Interval q[2] = {{-0.6, 0.6}, {-0.6, 0.6}};
  EnclosureOptions o;
  o.cells_per_joint = 8;
  ri::CellMethod m;
  m.sub_cells = static_cast<int>(state.range(0));
  m.rule = state.range(1) == 0 ? ri::CellParameterRule::kWholeBox : ri::CellParameterRule::kMonotoneCorners;
  std::vector<fzlmi::robot::InputMatrixCell> cells;
  for (auto _ : state) {
    cells = ri::CellEnclosuresWith(p, q, o, m);
    benchmark::DoNotOptimize(cells.data());
  }
  double w00 = 0, w01 = 0, w11 = 0;
  for (const auto& c : cells) {
    w00 += c.G[0][0].Width();
    w01 += c.G[0][1].Width();
    w11 += c.G[1][1].Width();
  }
  const double n = static_cast<double>(cells.size());
  state.counters["width_G00"] = w00 / n;
  state.counters["width_G01"] = w01 / n;
  state.counters["width_G11"] = w11 / n;
}
BENCHMARK(BM_CellMethod)->ArgsProduct({{1, 2, 3, 4}, {0, 1}})->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
