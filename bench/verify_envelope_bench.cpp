// Speed of an envelope campaign (docs/performance.md, "verify: envelope certificates"), on the
// shipped certified example (data/two_link_certified.yaml, sf_envelope; 5 s at dt = 1e-4, RK4):
//  - BM_EnvelopeRunGroup: four campaign runs integrated together (EnvelopeVerifier::RunGroup,
//    what a campaign's worker does), every check at every sample;
//  - BM_EnvelopeSimulationOnly: the same four loops by sim::SimulateBatch without observers
//    (what the simulator costs; the difference is the checks' share).
// The certificate comes from tests/certify/support/shipped_envelope.hpp (certified once and
// cached in the temporary folder, checked against the config at every start).
// Run: build/bench/bench_verify_envelope --benchmark_repetitions=3
#include <benchmark/benchmark.h>

#include "../tests/certify/support/shipped_envelope.hpp"
#include "fzlmi/certify/envelope_verifier.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/batch_simulator.hpp"

namespace {

using namespace fzlmi;

const certify::EnvelopeVerifier& Verifier() {
  static const certify::EnvelopeVerifier v = [] {
    certify::EnvelopeVerifySettings s;
    s.runs = 4;
    return certify::EnvelopeVerifier(io::ReadScenario(io::Config::Load(certify::testing::ShippedConfigPath())),
                                     certify::testing::Shipped().recomputed, s);
  }();
  return v;
}

void BM_EnvelopeRunGroup(benchmark::State& state) {
  const auto& v = Verifier();
  const double steps = 4.0 * v.scenario().simulation.options.t_end / v.scenario().simulation.options.dt;
  for (auto _ : state) benchmark::DoNotOptimize(v.RunGroup(0, 4).front().e_max);
  state.counters["steps_per_s"] = benchmark::Counter(steps * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EnvelopeRunGroup)->Unit(benchmark::kMillisecond);

void BM_EnvelopeSimulationOnly(benchmark::State& state) {
  const auto& v = Verifier();
  std::vector<sim::BuiltScenario> built;
  for (int i = 0; i < 4; ++i) built.push_back(sim::BuildScenario(v.ReplayScenario(i)));
  std::vector<sim::ClosedLoop<2>*> loops;
  std::vector<Eigen::VectorXd> y0;
  for (auto& b : built) {
    loops.push_back(b.loop.get());
    y0.push_back(b.y0);
  }
  const std::vector<std::vector<sim::SampleObserver<2>*>> none(4);
  const auto& o = v.scenario().simulation.options;
  for (auto _ : state) benchmark::DoNotOptimize(sim::SimulateBatch<2>(loops, y0, o, none).front().steps);
  state.counters["steps_per_s"] = benchmark::Counter(4.0 * o.t_end / o.dt * state.iterations(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EnvelopeSimulationOnly)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
