// `fzlmi design` end to end: outputs, exit statuses, determinism, bad inputs, and the
// design.yaml it writes going through `fzlmi certify` and `fzlmi simulate`.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>

#include "fzlmi/design/certification.hpp"
#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;

const fs::path kConfig = PaperConfig();

fs::path Scratch(const std::string& name) { return testing::Scratch("design_cli", name); }

fs::path Variant(const fs::path& dir, const std::string& pattern, const std::string& replacement) {
  return testing::Variant(kConfig, dir, pattern, replacement);
}

// A small problem: SPEC's 8-point grid, state feedback, a short search.
std::vector<std::string> Small(const fs::path& out, const std::string& scale) {
  return {"design", kConfig.string(), "--grid", "paper:2,2,2", "--condition", "sf", "--scale", scale,
          "--budget", "6", "--no-plots", "--out", out.string()};
}

// The JSON without its timings.
nlohmann::json WithoutTimes(nlohmann::json j) {
  if (j.is_object()) {
    j.erase("seconds");
    for (auto& [k, v] : j.items()) v = WithoutTimes(v);
  } else if (j.is_array()) {
    for (auto& v : j) v = WithoutTimes(v);
  }
  return j;
}

TEST(DesignCli, CertifiedDesignRoundTripsThroughCertifyAndSimulate) {
  const fs::path dir = Scratch("ok");
  const CliResult r = RunCli(Small(dir / "out", "0.3"));
  ASSERT_EQ(r.status, 1) << r.out << r.err;  // the condition holds on the set scaled by 0.3: a diagnostic
  for (const char* f : {"design.yaml", "certificate.json", "report.md"}) EXPECT_TRUE(fs::exists(dir / "out" / f)) << f;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "out" / "certificate.json"));
  EXPECT_EQ(j.at("status"), "scaled_diagnostic");
  const nlohmann::json& d = j.at("design");
  EXPECT_EQ(d.at("objective"), "scale_margin");
  EXPECT_EQ(d.at("evaluations"), 1 + 6 + d.at("phases")[3].at("evaluations").get<int>());
  EXPECT_EQ(d.at("chosen").at("K"), j.at("K"));
  // certify's reader accepts it (the design keys are extra).
  const design::Certificate c = design::CertificateFromJson(Slurp(dir / "out" / "certificate.json"));
  EXPECT_GE(c.scale_margin, 0.3);
  const std::string report = Slurp(dir / "out" / "report.md");
  EXPECT_EQ(report.rfind("# fzlmi design (scaled-set condition sf): scaled_diagnostic", 0), 0u);
  EXPECT_NE(report.find("Chosen gains"), std::string::npos);
  EXPECT_NE(report.find("What next"), std::string::npos);

  // design.yaml: `fzlmi certify` on it gives the same certificate, `fzlmi simulate` runs it.
  const fs::path yaml = dir / "out" / "design.yaml";
  const CliResult cr = RunCli({"certify", yaml.string(), "--grid", "paper:2,2,2", "--condition", "sf", "--scale", "0.3",
                               "--no-plots", "--out", (dir / "cert").string()});
  ASSERT_EQ(cr.status, 1) << cr.out << cr.err;
  const design::Certificate again = design::CertificateFromJson(Slurp(dir / "cert" / "certificate.json"));
  EXPECT_EQ(again.K, c.K);
  EXPECT_EQ(again.scale_margin, c.scale_margin);
  const CliResult sr = RunCli({"simulate", yaml.string(), "--t-end", "0.05", "--no-plots", "--quiet", "--out",
                               (dir / "sim").string()});
  EXPECT_EQ(sr.status, 0) << sr.err;
  fs::remove_all(dir);
}

TEST(DesignCli, SameInputSameNumbers) {
  const fs::path dir = Scratch("det");
  const CliResult a = RunCli(Small(dir / "a", "0.3"));
  const CliResult b = RunCli(Small(dir / "b", "0.3"));
  ASSERT_EQ(a.status, b.status);
  std::string ja = Slurp(dir / "a" / "certificate.json"), jb = Slurp(dir / "b" / "certificate.json");
  EXPECT_EQ(WithoutTimes(nlohmann::json::parse(ja)), WithoutTimes(nlohmann::json::parse(jb)));
  // design.yaml: identical apart from its header comment (which names the output folder).
  auto body = [](const std::string& s) {
    std::istringstream in(s);
    std::string out;
    for (std::string line; std::getline(in, line);)
      if (line.rfind("#", 0) != 0) out += line + "\n";
    return out;
  };
  EXPECT_EQ(body(Slurp(dir / "a" / "design.yaml")), body(Slurp(dir / "b" / "design.yaml")));
  EXPECT_NE(body(Slurp(dir / "a" / "design.yaml")).find("controller:"), std::string::npos);
  fs::remove_all(dir);
}

TEST(DesignCli, MarginAndBoundObjectives) {
  const fs::path dir = Scratch("obj");
  for (const char* objective : {"margin", "bound"}) {
    std::vector<std::string> args = Small(dir / objective, "0.3");
    args.insert(args.end(), {"--objective", objective});
    const CliResult r = RunCli(args);
    ASSERT_EQ(r.status, 1) << objective << ": " << r.out << r.err;  // scale 0.3: a diagnostic
    const nlohmann::json j = nlohmann::json::parse(Slurp(dir / objective / "certificate.json"));
    const nlohmann::json& d = j.at("design");
    EXPECT_EQ(d.at("objective"), objective);
    const nlohmann::json& chosen = d.at("chosen").at("evaluation");
    const nlohmann::json& start = d.at("start").at("evaluation");
    EXPECT_GE(chosen.at("score").get<double>(), start.at("score").get<double>()) << objective;
    if (std::string(objective) == "bound") {
      ASSERT_TRUE(chosen.at("bound_e").is_number());
      EXPECT_GT(chosen.at("bound_e").get<double>(), 0.0);
      EXPECT_NEAR(chosen.at("score").get<double>(), -std::log10(chosen.at("bound_e").get<double>()), 1e-12);
    } else {
      EXPECT_GT(chosen.at("margin").get<double>(), 0.0);
    }
  }
  fs::remove_all(dir);
}

TEST(DesignCli, NotCertifiedExitsOne) {
  const fs::path dir = Scratch("no");
  std::vector<std::string> args = Small(dir / "out", "50");
  args.push_back("--no-refine");
  const CliResult r = RunCli(args);
  EXPECT_EQ(r.status, 1) << r.out << r.err;
  const nlohmann::json j = nlohmann::json::parse(Slurp(dir / "out" / "certificate.json"));
  EXPECT_EQ(j.at("status"), "not_certified");
  EXPECT_FALSE(j.at("reasons").empty());
  EXPECT_EQ(Slurp(dir / "out" / "report.md").rfind("# fzlmi design (scaled-set condition sf): not_certified", 0), 0u);
  fs::remove_all(dir);
}

TEST(DesignCli, BadInputsExitTwoWithOneLineAndNoOutput) {
  const fs::path dir = Scratch("bad");
  struct Case {
    std::vector<std::string> args;
    std::string pattern, replacement, message;
  };
  const std::vector<Case> cases = {
      {{"--budget", "0"}, "", "", "--budget"},
      {{"--objective", "speed"}, "", "", "--objective: expected scale_margin, margin or bound, got 'speed'"},
      {{"--seed", "-3"}, "", "", "--seed"},
      {{"--scale", "0"}, "", "", "--scale / certify.scale: design needs a factor > 0, got 0"},
      {{}, "  objective: scale_margin", "  objective: speed", "design.objective"},
      {{}, "  budget: 60 ", "  budget: 0 ", "design.budget"},
      {{}, "    kp: \\[\\[1\\.0, 400\\.0\\], \\[1\\.0, 400\\.0\\]\\]", "    kp: [[1.0, 400.0], [500.0, 400.0]]",
       "design.search.kp"},
      {{}, "    l2: \\[\\[10\\.0, 1\\.0e6\\], \\[10\\.0, 1\\.0e6\\]\\]", "    l2: [[0.0, 1.0e6], [10.0, 1.0e6]]",
       "design.search.l2"},
      {{}, "  seed: 1\n  global", "  seed: 1\n  typo: 2\n  global", "design.typo"},
      {{}, "  global: \\{algorithm: GN_DIRECT_L", "  global: {algorithm: GN_ORIG_DIRECT", "design.global.algorithm"},
  };
  for (const auto& c : cases) {
    const fs::path cfg = c.pattern.empty() ? kConfig : Variant(dir, c.pattern, c.replacement);
    std::vector<std::string> args = {"design", cfg.string(), "--no-plots", "--out", (dir / "out").string()};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.message << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "certificate.json")) << c.message;
    EXPECT_FALSE(fs::exists(dir / "out" / "design.yaml")) << c.message;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fzlmi::testing
