// design::DesignReport and WriteDesignPlots: report.md of `fzlmi design` and its plots, from a
// DesignRun (the report is a function of the run: a hand-made run, no search needed).
#include "fzlmi/design/design_report.hpp"

#include <gtest/gtest.h>

#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/plot.hpp"
#include "support/files.hpp"

namespace fzlmi::design {
namespace {

bool Has(const std::string& text, const std::string& what) { return text.find(what) != std::string::npos; }

DesignRun HandMadeRun(CertificateStatus status) {
  DesignRun run;
  run.options.search.objective = DesignObjective::kScaleMargin;
  run.options.search.scale = 0.3;
  run.start = Gains::Paper(2);
  run.chosen = Gains::Paper(2);
  run.chosen.pd(0, 0) = 20.0;
  GainEvaluation start;
  start.phase = SearchPhase::kStart;
  start.scale_margin = 0.25;
  start.score = 0.25;
  GainEvaluation best = start;
  best.phase = SearchPhase::kGlobal;
  best.scale_margin = 0.4;
  best.score = 0.4;
  PhaseSummary p0, p1;
  p0.name = SearchPhase::kStart;
  p0.algorithm = "the config's gains";
  p0.evaluations = 1;
  p0.best = start;
  p0.termination = "ok";
  p1.name = SearchPhase::kGlobal;
  p1.algorithm = "GN_DIRECT_L";
  p1.evaluations = 2;
  p1.best = best;
  p1.termination = "evaluation budget reached";
  run.search.phases = {p0, p1};
  run.search.history = {start, best, best};
  run.search.best = best;
  run.certificate.status = status;
  run.certificate.condition = Condition::kSf;
  run.certificate.scale_margin = 0.41;
  run.certificate.set = "paper:2,2,2";
  run.certificate.reasons = status == CertificateStatus::kNotCertified
                                ? std::vector<std::string>{"the scale margin s* = 0.41 is below the asked factor 0.5"}
                                : std::vector<std::string>{};
  return run;
}

TEST(DesignReport, SaysTheVerdictTheGainsTheSearchAndWhatNext) {
  ReportContext ctx;
  ctx.command = "fzlmi design x.yaml";
  const std::string r = DesignReport(HandMadeRun(CertificateStatus::kScaledDiagnostic), ctx, "out", 2.5);
  SCOPED_TRACE(r);
  EXPECT_EQ(r.rfind("# fzlmi design (scaled-set condition sf): scaled_diagnostic\n", 0), 0u);
  EXPECT_TRUE(Has(r, "the chosen gains give s* = **0.41** (the start gave s* = 0.25)"));
  EXPECT_TRUE(Has(r, "Chosen gains: joint 1: kp = 20, kd = 8; joint 2: kp = 16, kd = 8."));
  EXPECT_TRUE(Has(r, "`fzlmi certify out/design.yaml` reproduces this certificate"));
  EXPECT_TRUE(Has(r, "| global | GN_DIRECT_L | 2 | s* = 0.4 |"));
  EXPECT_TRUE(Has(r, "Total time 2.5 s."));
  EXPECT_TRUE(Has(r, "# The certificate of the chosen gains\n\n## fzlmi certify"));  // one level down
  EXPECT_FALSE(Has(r, "![search history]"));  // no plots in the context
}

TEST(DesignReport, ANegativeVerdictSaysWhatIsWithinReach) {
  const std::string r = DesignReport(HandMadeRun(CertificateStatus::kNotCertified), ReportContext{}, "out", 1.0);
  EXPECT_TRUE(Has(r, "no gains in the search box certify the asked set (best s* = 0.41)")) << r;
  EXPECT_TRUE(Has(r, "`--scale 0.406` is within reach")) << r;  // 0.99 s*, three digits
  EXPECT_TRUE(Has(r, "- the scale margin s* = 0.41 is below the asked factor 0.5")) << r;
}

TEST(DesignReport, ThePlotsAreWrittenThroughTheCallersPaths) {
  if (!io::GnuplotAvailable()) GTEST_SKIP() << "gnuplot (pngcairo) is not installed";
  const auto dir = testing::Scratch("design_report", "plots");
  DesignRun run = HandMadeRun(CertificateStatus::kScaledDiagnostic);
  // The certificate's plots need its points: a real certificate of the paper's grid.
  const io::Config cfg = io::Config::Load(testing::PaperConfig().string());
  CertifyOverrides ov;
  ov.condition = "sf";
  ov.grid = "paper:2,2,2";
  ov.route = "lyapunov";
  ov.scale = 0.05;
  run.certificate = CertifyAsConfigured(ReadCertifySetup(cfg.Root(), ov));
  const std::vector<std::string> names = WriteDesignPlots(run, [&](const std::string& n) { return dir / n; });
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names.front(), "search_history.png");
  for (const auto& n : names) EXPECT_EQ(testing::Slurp(dir / n).substr(0, 4), "\x89PNG") << n;
}

}  // namespace
}  // namespace fzlmi::design
