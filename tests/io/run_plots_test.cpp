// io::WriteRunPlots: the four figures of a simulated run (the paper's Figs. 3-6), as PNG files.
#include "fzlmi/io/run_plots.hpp"

#include <gtest/gtest.h>

#include "fzlmi/io/config.hpp"
#include "fzlmi/io/plot.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "support/files.hpp"

namespace fzlmi::io {
namespace {

TEST(RunPlots, FourPngFilesNamedAsReturned) {
  if (!GnuplotAvailable()) GTEST_SKIP() << "gnuplot (pngcairo) is not installed";
  sim::Scenario sc = ReadScenario(Config::Load(testing::PaperConfig().string()));
  sc.simulation.options.t_end = 0.05;
  auto built = sim::BuildScenario(sc);
  sim::TrajectoryRecorder<2> rec(2, 0.005);
  sim::Simulate<2>(*built.loop, built.y0, sc.simulation.options, {&rec});
  rec.Finish();
  const auto dir = testing::Scratch("run_plots", "four");
  std::vector<std::string> asked;
  const std::vector<std::string> names = WriteRunPlots(rec, "a short paper run", [&](const std::string& name) {
    asked.push_back(name);
    return dir / name;
  });
  EXPECT_EQ(names, (std::vector<std::string>{"positions.png", "velocities.png", "torques.png", "parameters.png"}));
  EXPECT_EQ(asked, names);  // every file through the caller's path (a staged output set)
  for (const auto& n : names) {
    const std::string png = testing::Slurp(dir / n);
    ASSERT_GT(png.size(), 1000u) << n;
    EXPECT_EQ(png.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << n;
  }
}

}  // namespace
}  // namespace fzlmi::io
