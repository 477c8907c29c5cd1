#pragma once
// The bodies of the fuzz targets, shared by the libFuzzer programs and by the regression
// test that replays every input kept in tests/fuzz/regressions/ (a crash found once
// stays a test).
#include <functional>
#include <string>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "fzlmi/sim/scenario.hpp"

namespace fzlmi::fuzz {

/// Parses `text` as a config and reads every node in every way a reader may.
inline void FuzzConfigText(const std::string& text) {
  try {
    const io::Config config = io::Config::Parse(text, "fuzz.yaml");
    std::function<void(const io::ConfigNode&, int)> visit = [&](const io::ConfigNode& n, int depth) {
      if (depth > 64) return;
      try {
        if (n.IsMap()) {
          for (const auto& k : n.Keys()) visit(n[k], depth + 1);
        } else if (n.IsList()) {
          for (const auto& e : n.Elements()) visit(e, depth + 1);
          (void)n.AsVector();
        } else {
          (void)n.AsNumber();
        }
      } catch (const InputError&) {
      }
      try {
        (void)n.AsMatrix();
      } catch (const InputError&) {
      }
      try {
        (void)n.AsInteger();
      } catch (const InputError&) {
      }
      try {
        (void)n.AsBool();
      } catch (const InputError&) {
      }
    };
    visit(config.Root(), 0);
    config.RejectUnknownKeys();
  } catch (const InputError&) {
  }
}

/// Parses `text` as an SDPA sparse file; whatever parses must be well formed and must
/// survive a write/read round trip unchanged.
inline void FuzzSdpaText(const std::string& text) {
  lmi::SdpProblem p;
  try {
    p = lmi::ParseSdpa(text, "fuzz.dat-s");
  } catch (const InputError&) {
    return;
  }
  std::string why;
  if (!lmi::IsWellFormed(p, &why)) __builtin_trap();
  const std::string again = lmi::FormatSdpa(p);
  const lmi::SdpProblem q = lmi::ParseSdpa(again, "fuzz-roundtrip.dat-s");
  if (lmi::FormatSdpa(q) != again) __builtin_trap();
}

/// Reads `text` as a simulate config (robot, fuzzy, controller, simulation); whatever
/// is accepted must build and run a short simulation without crashing (NaN or divergence
/// is a status, not a crash).
inline void FuzzScenarioText(const std::string& text) {
  try {
    const io::Config config = io::Config::Parse(text, "fuzz.yaml");
    sim::Scenario scenario = io::ReadScenario(config);
    scenario.simulation.options.t_end = std::min(scenario.simulation.options.t_end, 50 * scenario.simulation.options.dt);
    scenario.simulation.options.max_steps = 200;
    sim::BuiltScenario built = sim::BuildScenario(scenario);
    (void)sim::Simulate<2>(*built.loop, built.y0, scenario.simulation.options, {});
  } catch (const InputError&) {
  } catch (const NumericalError&) {
  }
}

}  // namespace fzlmi::fuzz
