// design::RunDesign and its JSON: the search, the rounding of the chosen gains and the
// certificate of exactly those gains, which must be what Certify says of them.
#include "fzlmi/design/design_run.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/design_config.hpp"
#include "fzlmi/design/design_report.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::design {
namespace {

io::Config PaperConfig() {
  std::ifstream in(std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return io::Config::Parse(s.str(), "paper.yaml");
}

// SPEC's 8-point grid, state feedback, a short search without the Ipopt phase.
struct Small {
  io::Config config = PaperConfig();
  CertifySetup setup;
  DesignOptions options;
  explicit Small(double scale) {
    CertifyOverrides ov;
    ov.condition = "sf";
    ov.grid = "paper:2,2,2";
    ov.route = "synthesis";
    ov.scale = scale;
    setup = ReadCertifySetup(config.Root(), ov);
    ReadDesignSection(config.Root()["design"], setup.n, &options);
    options.search.budget = 6;
    options.refine = false;
  }
};

TEST(DesignRun, GainsAreRoundedToTheDigitsDesignYamlStores) {
  EXPECT_EQ(RoundedGain(16.0), 16.0);
  EXPECT_EQ(RoundedGain(1.23456789), 1.23457);
  EXPECT_EQ(RoundedGain(-98765.4321), -98765.4);
  EXPECT_EQ(RoundedGain(2.5e-9 + 1e-20), 2.5e-9);
  EXPECT_TRUE(std::isinf(RoundedGain(std::numeric_limits<double>::infinity())));
  Gains g = Gains::Paper(2);
  g.pd(0, 0) = 16.0000004;
  g.observer(1, 1) = 2500.00049;
  const Gains r = RoundedGains(g);
  EXPECT_EQ(r.pd(0, 0), 16.0);
  EXPECT_EQ(r.observer(1, 1), 2500.0);
  EXPECT_EQ(r.pd(1, 1), g.pd(1, 1));
}

TEST(DesignRun, TheChosenGainsCertificateIsCertifysOwn) {
  Small s(0.3);
  const DesignRun run = RunDesign(s.setup, s.options);
  EXPECT_EQ(run.options.search.condition, Condition::kSf);  // copied from the certify options
  EXPECT_EQ(run.options.search.scale, 0.3);
  EXPECT_EQ(run.chosen.pd, RoundedGains(run.search.best.gains).pd);
  EXPECT_EQ(run.chosen.observer, s.setup.gains.observer);  // sf does not search L
  // Certify on the chosen gains, independently of design: the same verdict and margins.
  const MarginSolver solver = MakeMarginSolver(s.setup.solver, s.setup.barrier);
  const Certificate again =
      Certify(s.setup.set, run.chosen, s.setup.bounds, s.setup.options, solver, s.setup.rechecks, s.setup.violations);
  EXPECT_EQ(run.certificate.status, again.status);
  EXPECT_EQ(run.certificate.scale_margin, again.scale_margin);
  EXPECT_EQ(run.certificate.margin, again.margin);
  EXPECT_EQ(run.ConditionHolds(), ConditionHoldsOnItsSet(again.status));
  int evaluations = 0;
  for (const auto& ph : run.search.phases) evaluations += ph.evaluations;
  EXPECT_EQ(run.Evaluations(), evaluations);
  EXPECT_GT(evaluations, 1);
  EXPECT_EQ(run.BriefReport().rfind(std::string(ToString(again.status)) + " (condition sf, objective scale_margin, " +
                                        std::to_string(evaluations) + " evaluations): s* = ",
                                    0),
            0u)
      << run.BriefReport();

  const nlohmann::json j = nlohmann::json::parse(DesignRunToJson(run));
  EXPECT_EQ(j["status"], ToString(run.certificate.status));  // the certificate's own keys first
  const nlohmann::json& d = j["design"];
  EXPECT_EQ(d["condition"], "sf");
  EXPECT_EQ(d["certified"], run.ConditionHolds());
  EXPECT_EQ(d["evaluations"], evaluations);
  EXPECT_EQ(d["history"].size(), run.search.history.size());
  EXPECT_EQ(d["phases"].size(), run.search.phases.size() + 1);
  EXPECT_EQ(d["phases"].back()["name"], "certify");
  EXPECT_EQ(d["chosen"]["K"][0][0].get<double>(), run.chosen.pd(0, 0));
  EXPECT_EQ(d["start"]["K"][1][1].get<double>(), s.setup.gains.pd(1, 1));

  ReportContext ctx;
  ctx.command = "fzlmi design x.yaml";
  const std::string report = DesignReport(run, ctx, "out", 1.0);
  EXPECT_EQ(report.rfind("# fzlmi design (scaled-set condition sf): " + std::string(ToString(again.status)), 0), 0u);
  EXPECT_NE(report.find("# The certificate of the chosen gains\n\n##"), std::string::npos);  // one level down
  EXPECT_NE(report.find(run.ConditionHolds() ? "`fzlmi certify out/design.yaml`" : "no gains in the search box"),
            std::string::npos);
}

TEST(DesignRun, AScaleThatIsNotPositiveIsRefusedNamingItsSources) {
  Small s(0.3);
  s.setup.options.scale = 0.0;
  try {
    RunDesign(s.setup, s.options);
    ADD_FAILURE() << "a zero factor was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--scale / certify.scale: design needs a factor > 0, got 0");
  }
  Small t(0.3);
  t.options.search.budget = 0;
  EXPECT_THROW(RunDesign(t.setup, t.options), InputError);
}

TEST(DesignRun, EvaluationValuesInTheObjectivesWords) {
  GainEvaluation e;
  e.scale_margin = 0.5;
  e.margin = 1e-3;
  e.bound = 0.02;
  EXPECT_EQ(EvaluationValueText(e, DesignObjective::kScaleMargin), "s* = 0.5");
  EXPECT_EQ(EvaluationValueText(e, DesignObjective::kMargin), "t* = 0.001");
  EXPECT_EQ(EvaluationValueText(e, DesignObjective::kBound), "|e| bound = 0.02 (t* = 0.001)");
  e.status = EvaluationStatus::kSolverFailed;
  e.message = "no P";
  EXPECT_EQ(EvaluationValueText(e, DesignObjective::kScaleMargin), std::string(ToString(e.status)) + " (no P)");
}

}  // namespace
}  // namespace fzlmi::design
