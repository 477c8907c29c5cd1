// certify/verify_report: the reported run, the brief report `fzlmi verify --diagnostic` prints,
// verify.json of a tiny campaign (2 runs of 0.1 s at dt = 1e-3 with the paper's sf certificate)
// against the campaign's own figures, and the replay config read back as a scenario.
// (The full outputs and plots: tests/app/verify_command_test.cpp.)
#include "fzlmi/certify/verify_report.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>

#include "fzlmi/certify/verify_config.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "support/errors.hpp"
#include "certify/support/paper_certificate.hpp"

namespace fzlmi::certify {
namespace {

constexpr std::size_t kE = static_cast<std::size_t>(CheckKind::kErrorUltimate);
constexpr std::size_t kU = static_cast<std::size_t>(CheckKind::kInputBound);

VerifySettings Tiny(const sim::Scenario& sc) {
  VerifySettings s = DefaultVerifySettings(sc);
  s.runs = 2;
  s.seed = 2024;
  s.t_end = 0.1;
  s.dt = 1e-3;
  return s;
}

const Verifier& TinyVerifier() {
  static const sim::Scenario sc = testing::PaperScenario();
  static const Verifier v(sc, testing::SfCertificate(), Tiny(sc));
  return v;
}

const CampaignResult& TinyCampaign() {
  static const CampaignResult r = [] {
    RunnerOptions ro;
    ro.jobs = 1;
    return TinyVerifier().Run(ro);
  }();
  return r;
}

TEST(VerifyReport, ReportedRun) {
  CampaignResult r;
  EXPECT_EQ(ReportedRun(r), -1);  // no run
  r.runs = 4;
  EXPECT_EQ(ReportedRun(r), 0);  // nothing checked: the first run
  r.worst[kE].samples = 10;
  r.worst[kE].ratio = 0.4;
  r.worst[kE].run = 3;
  EXPECT_EQ(ReportedRun(r), 3);  // the worst e ratio
  r.worst_violating_run = 1;
  EXPECT_EQ(ReportedRun(r), 1);  // a violating run first
}

TEST(VerifyReport, BriefReportLines) {
  CampaignResult r;
  r.runs = 3;
  r.seed = 7;
  r.violating_runs = 1;
  r.incomplete_runs = 1;
  r.runs_outside_set = 2;
  r.violating_runs_outside_set = 1;
  r.worst[kE].samples = 5;
  r.worst[kE].ratio = 0.5;
  r.worst[kE].run = 2;
  r.worst[kE].time = 1.25;
  r.worst[kU].samples = 5;
  r.worst[kU].ratio = 1.5;
  r.worst[kU].run = 0;
  r.worst[kU].time = 0.125;
  EXPECT_EQ(VerifyBriefReport(TinyVerifier(), r),
            "VIOLATED: 1 of 3 runs violated a certified bound, 1 did not reach t_end; 2 runs left the certified set "
            "(1 of them violating) (seed 7, corrected bounds)\n"
            "  e_ultimate: worst ratio 0.5 (run 2, t = 1.25 s)\n"
            "  " + std::string(ToString(CheckKind::kInputBound)) + ": worst ratio 1.5 (run 0, t = 0.125 s)\n");
  CampaignResult ok;
  ok.runs = 10;
  ok.seed = 3;
  EXPECT_EQ(VerifyBriefReport(TinyVerifier(), ok), "passed: 0 of 10 runs violated a certified bound (seed 3, corrected bounds)\n");
}

TEST(VerifyReport, VerifyJsonHoldsTheCampaignsFigures) {
  const CampaignResult& r = TinyCampaign();
  ASSERT_EQ(r.runs, 2);
  ReportInputs in;
  in.input_file = "cert.json";
  in.config_file = "paper.yaml";
  const nlohmann::json j = nlohmann::json::parse(VerifyJson(TinyVerifier(), r, in));
  EXPECT_EQ(j["verdict"], r.violated() ? "violated" : "passed");
  EXPECT_EQ(j["runs"], 2);
  EXPECT_EQ(j["violations"], r.violating_runs);
  EXPECT_EQ(j["seed"], 2024);
  EXPECT_EQ(j["input"], "cert.json");
  EXPECT_EQ(j["config"], "paper.yaml");
  EXPECT_EQ(j["certified_here"], false);
  // State feedback: no z check; e's worst as the campaign found it.
  EXPECT_FALSE(j["worst"].contains(ToString(CheckKind::kStateUltimate)));
  const auto& e = j["worst"]["e_ultimate"];
  ASSERT_TRUE(r.worst[kE].checked());
  EXPECT_EQ(e["ratio"].get<double>(), r.worst[kE].ratio);
  EXPECT_EQ(e["run"].get<int>(), r.worst[kE].run);
  EXPECT_EQ(e["samples"].get<long long>(), r.worst[kE].samples);
  EXPECT_EQ(e["certified"].get<double>(), TinyVerifier().claims().e_bound);
  EXPECT_EQ(j["checked"]["t_end"].get<double>(), 0.1);
  EXPECT_EQ(j["checked"]["dt"].get<double>(), 1e-3);
  EXPECT_EQ(j["checked"]["bound_forms"], "corrected");
  EXPECT_EQ(j["sampling"]["state_lower"].get<std::vector<double>>().size(), 4u);
  ASSERT_EQ(j["per_run"].size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const auto& pr = j["per_run"][static_cast<std::size_t>(i)];
    const RunSummary& s = r.per_run[static_cast<std::size_t>(i)];
    EXPECT_EQ(pr["run"], i);
    EXPECT_EQ(pr["masses"].get<std::vector<double>>(),
              (std::vector<double>{s.scenario.masses(0), s.scenario.masses(1)}));
    EXPECT_EQ(pr["reference"], s.scenario.reference.IsSetPoint() ? "setpoint" : "tracking");
    EXPECT_EQ(pr["termination"], sim::ToString(s.termination));
    EXPECT_DOUBLE_EQ(pr["t_final"].get<double>(), 0.1);
    EXPECT_EQ(pr["worst"]["e_ultimate"]["ratio"].get<double>(), s.worst[kE].ratio);
  }
  // The per-run worst e ratios reduce to the campaign's.
  EXPECT_EQ(std::max(r.per_run[0].worst[kE].ratio, r.per_run[1].worst[kE].ratio), r.worst[kE].ratio);
}

TEST(VerifyReport, ReplayConfigReadsBackAsTheRunsScenario) {
  const Verifier& v = TinyVerifier();
  for (int index : {0, 1}) {
    const std::string yaml = ReplayConfigYaml(v, index, testing::PaperConfigPath());
    EXPECT_EQ(yaml.rfind("# Written by fzlmi verify: run " + std::to_string(index) +
                             " of the campaign with seed 2024",
                         0),
              0u)
        << yaml.substr(0, 200);
    const sim::Scenario back = io::ReadScenario(io::Config::Parse(yaml, "worst_run.yaml"));
    const RunScenario draw = v.Draw(index);
    EXPECT_EQ(back.robot.m1, draw.masses(0));
    EXPECT_EQ(back.robot.m2, draw.masses(1));
    EXPECT_EQ(back.robot.l1, draw.lengths(0));
    EXPECT_EQ(back.robot.l2, draw.lengths(1));
    EXPECT_EQ(back.simulation.initial.x, draw.x0);
    EXPECT_EQ(back.simulation.initial.x_hat, draw.xhat0);
    EXPECT_EQ(back.simulation.uncertainty, draw.uncertainty);
    EXPECT_EQ(back.simulation.reference.kind == sim::Reference::Kind::kRegulation, draw.reference.IsSetPoint());
    EXPECT_EQ(back.simulation.options.t_end, 0.1);
    EXPECT_EQ(back.simulation.options.dt, 1e-3);
    // The certificate's gains, not the config's (17 significant digits: exact).
    const sim::Scenario replay = v.ReplayScenario(index);
    EXPECT_EQ(back.controller.K, replay.controller.K);
    EXPECT_EQ(back.controller.Q, replay.controller.Q);
  }
  const std::string e = fzlmi::testing::InputErrorOf([&] { ReplayConfigYaml(v, 0, "/nonexistent/dir/c.yaml"); });
  EXPECT_EQ(e.rfind("/nonexistent/dir/c.yaml: cannot read it again for the replay config", 0), 0u) << e;
}

}  // namespace
}  // namespace fzlmi::certify
