// `fzlmi certify` end to end: exit statuses, outputs, bad inputs, flagged assumptions.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;

const fs::path kConfig = PaperConfig();

fs::path Scratch(const std::string& name) { return testing::Scratch("certify_cli", name); }

// The paper's config with one line replaced (regex on the text).
fs::path Variant(const fs::path& dir, const std::string& pattern, const std::string& replacement) {
  return testing::Variant(kConfig, dir, pattern, replacement);
}

TEST(CertifyCli, LyapunovRouteWritesCertificateAndReport) {
  const fs::path dir = Scratch("lyap");
  const CliResult r = RunCli({"certify", kConfig.string(), "--route", "lyapunov", "--condition", "sf", "--scale", "0.1",
                              "--no-plots", "--out", (dir / "out").string()});
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const design::Certificate c = design::CertificateFromJson(Slurp(dir / "out" / "certificate.json"));
  EXPECT_EQ(c.condition, design::Condition::kSf);
  EXPECT_EQ(c.route, design::Route::kLyapunov);
  EXPECT_EQ(c.points, 729);
  EXPECT_EQ(r.status == 0, c.status == design::CertificateStatus::kConditionHolds);
  // a scaled-set condition never certifies the real loop
  EXPECT_EQ(Slurp(dir / "out" / "certificate.json").find("\"certified\""), std::string::npos);
  const std::string report = Slurp(dir / "out" / "report.md");
  EXPECT_EQ(report.rfind("# fzlmi certify (scaled-set condition sf): ", 0), 0u);
  EXPECT_NE(report.find("Scale margin s*"), std::string::npos);
  EXPECT_NE(report.find("What next"), std::string::npos);
  fs::remove_all(dir);
}

// source: fitted computes eps0 (design/approximation_fit.hpp) and records the fit.
TEST(CertifyCli, FittedApproximationErrorIsRecorded) {
  const fs::path dir = Scratch("fitted");
  const fs::path cfg = Variant(dir, "    source: given[^\n]*\n    eps0: \\[0\\.1, 0\\.1\\][^\n]*\n",
                               "    source: fitted\n    region: {q_min: [-1.0, -1.0], q_max: [1.0, 1.0], samples: 9}\n");
  ASSERT_NE(Slurp(cfg), Slurp(kConfig));
  const CliResult r = RunCli({"certify", cfg.string(), "--condition", "sf", "--no-plots", "--out", (dir / "out").string()});
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const design::Certificate c = design::CertificateFromJson(Slurp(dir / "out" / "certificate.json"));
  EXPECT_EQ(c.approximation_error.source, design::ApproximationSource::kFitted);
  ASSERT_EQ(c.approximation_error.eps0.size(), 2);
  // The paper's 3 x 3 bases cannot fit g11, g22 of the arm to 0.1 (docs/derivation.md).
  EXPECT_GT(c.approximation_error.eps0.minCoeff(), 0.1);
  EXPECT_EQ(c.approximation_error.fit_points, 81);
  EXPECT_NE(c.set.find("eps0 = (0.19"), std::string::npos) << c.set;
  EXPECT_NE(Slurp(dir / "out" / "report.md").find("computed: minimax fit"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CertifyCli, GmAboveTheTrueGiiIsFlagged) {
  const fs::path dir = Scratch("gm");
  // min over the region of g11(q) = 1 / (2 - cos^2(q1 - q2)) is 0.5: g_m = 0.6 is violated.
  const fs::path cfg = Variant(dir, "g_m: 0\\.5", "g_m: 0.6");
  const CliResult r = RunCli({"certify", cfg.string(), "--route", "lyapunov", "--no-plots", "--out", (dir / "out").string()});
  EXPECT_EQ(r.status, 1) << r.err;
  const std::string json = Slurp(dir / "out" / "certificate.json");
  EXPECT_NE(json.find("g_11(q) = 0.5 < g_m = 0.6"), std::string::npos) << json.substr(0, 400);
  fs::remove_all(dir);
}

// Per-joint bounds (paper-notes 8): section 5's arm has g_11 in [0.5, 1], g_22 = 2 g_11 in
// [1, 2]; one box per joint instead of the shared [0.5, 2.5].
TEST(CertifyCli, PerJointBoundsReachTheSetTheBoundsAndTheCertificate) {
  const fs::path dir = Scratch("per_joint");
  const fs::path cfg = Variant(dir, "  g_m: 0\\.5\n  g_M: 2\\.5\n", "  g_m: [0.5, 1.0]\n  g_M: [1.0, 2.0]\n");
  ASSERT_NE(Slurp(cfg), Slurp(kConfig));
  const CliResult r = RunCli({"certify", cfg.string(), "--no-plots", "--out", (dir / "pj").string()});
  ASSERT_TRUE(r.status == 0 || r.status == 1) << r.err;
  const std::string text = Slurp(dir / "pj" / "certificate.json");
  const design::Certificate c = design::CertificateFromJson(text);
  EXPECT_EQ(design::CertificateToJson(c), text);  // the per-joint inputs round-trip
  EXPECT_EQ(c.bound_inputs.g_m, 0.5);
  EXPECT_EQ(c.bound_inputs.g_M, 2.0);
  EXPECT_EQ(c.bound_inputs.g_m_joint, Eigen::Vector2d(0.5, 1.0));
  EXPECT_EQ(c.bound_inputs.g_M_joint, Eigen::Vector2d(1.0, 2.0));
  EXPECT_EQ(c.bound_inputs.theta_g_joint_elements, (std::vector<int>{9, 9}));
  EXPECT_NE(c.set.find("d_1 in [1, 2], d_2 in [0.5, 1]"), std::string::npos) << c.set;
  // (2 f_M)^2 / (2 gamma1) + (9 * 0.5^2 + 9 * 1^2) / (2 gamma2).
  EXPECT_DOUBLE_EQ(c.bounds.v_theta_max, 800.0 + 11.25 / 0.2);
  for (const auto& reason : c.reasons) EXPECT_EQ(reason.find("Assumption 2"), std::string::npos) << reason;
  // The shared box certifies a smaller factor of the same set's coupling (measured:
  // s* = 0.273 shared, 0.466 per joint).
  const CliResult s = RunCli({"certify", kConfig.string(), "--no-plots", "--out", (dir / "shared").string()});
  ASSERT_TRUE(s.status == 0 || s.status == 1) << s.err;
  const design::Certificate shared = design::CertificateFromJson(Slurp(dir / "shared" / "certificate.json"));
  EXPECT_EQ(shared.bound_inputs.g_m_joint, Eigen::Vector2d(0.5, 0.5));
  EXPECT_GT(c.scale_margin, 1.2 * shared.scale_margin);
  EXPECT_LT(c.bounds.v_theta_max, shared.bounds.v_theta_max);
  // A joint's box the model leaves (g_22 = 1 < g_m,2 = 1.1) is flagged for that joint.
  const fs::path bad = Variant(dir, "  g_m: 0\\.5\n", "  g_m: [0.5, 1.1]\n");
  const CliResult b = RunCli({"certify", bad.string(), "--route", "lyapunov", "--no-plots", "--out", (dir / "bad").string()});
  EXPECT_EQ(b.status, 1) << b.err;
  EXPECT_NE(Slurp(dir / "bad" / "certificate.json").find("g_22(q) = 1 < g_m,2 = 1.1"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CertifyCli, BadInputsExitTwoAndWriteNothing) {
  const fs::path dir = Scratch("bad");
  struct Case {
    std::vector<std::string> args;
    std::string pattern, replacement, message;
  };
  const std::vector<Case> cases = {
      {{"--condition", "ob55"}, "", "", "--condition: expected ob_envelope, sf_envelope, sf, ob57 or obd, got 'ob55'"},
      {{"--grid", "paper:9,3"}, "", "", "--grid: grid 'paper:9,3'"},
      {{"--mode", "box"}, "", "", "--mode: expected grid or vertex, got 'box'"},
      {{"--scale", "-1"}, "", "", "--scale"},
      {{"--route", "guess"}, "", "", "--route: expected synthesis or lyapunov, got 'guess'"},
      {{}, "  omega0: 10\\.0", "  omega0: -1", "certify.omega0"},
      {{}, "  q0: 25\\.46", "  q0: 25.46\n  typo_key: 1", "certify.typo_key"},
      {{}, "    eps0: \\[0\\.1, 0\\.1\\]", "    eps0: [0.1]", "uncertainty_set.approximation_error.eps0"},
      {{}, "    samples: 9 ", "    samples: 0 ", "uncertainty_set.coupling.samples"},
      {{"--grid", "halton:3,10"}, "", "", "3 joints"},
      {{}, "  g_M: 2\\.5", "  g_M: [2.5, 0.4]", "key 'controller.g_M[1]': joint 2"},
      {{}, "  g_m: 0\\.5\n([^\n]*\n[^\n]*\n)  theta_g_bound: elementwise", "  g_m: [0.1, 0.1]\n$1  theta_g_bound: frobenius",
       "key 'controller.g_m': a per-joint list needs theta_g_bound: elementwise"},
  };
  for (const auto& c : cases) {
    const fs::path cfg = c.pattern.empty() ? kConfig : Variant(dir, c.pattern, c.replacement);
    std::vector<std::string> args = {"certify", cfg.string(), "--no-plots", "--out", (dir / "out").string()};
    if (std::find(c.args.begin(), c.args.end(), "--route") == c.args.end()) {
      args.push_back("--route");
      args.push_back("lyapunov");
    }
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << c.message << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out" / "certificate.json")) << c.message;
  }
  const CliResult missing = RunCli({"certify", (dir / "nope.yaml").string(), "--out", (dir / "out").string()});
  EXPECT_EQ(missing.status, 2);
  fs::remove_all(dir);
}

TEST(CertifyCli, SynthesisCertifiesASmallSetWithCsdp) {
  if (!design::CsdpAvailable()) GTEST_SKIP() << "csdp not installed";
  const fs::path dir = Scratch("syn");
  const CliResult r = RunCli({"certify", kConfig.string(), "--condition", "sf", "--grid", "paper:2,2,2", "--scale", "0.2",
                              "--out", (dir / "out").string()});
  ASSERT_EQ(r.status, 1) << r.out << r.err;  // a scaled set: a diagnostic, exit 1
  const design::Certificate c = design::CertificateFromJson(Slurp(dir / "out" / "certificate.json"));
  EXPECT_EQ(c.status, design::CertificateStatus::kScaledDiagnostic);
  EXPECT_GT(c.margin, 0.0);
  EXPECT_GE(c.scale_margin, 0.2);
  EXPECT_TRUE(c.verification.passed);
  EXPECT_GT(c.verification.min_eigenvalue, 0.0);
  EXPECT_TRUE(c.bounds.available);
  EXPECT_GT(c.bounds.error, 0.0);
  EXPECT_EQ(c.rechecks.size(), 2u);
  if (fs::exists("/usr/bin/gnuplot")) {
    EXPECT_TRUE(fs::exists(dir / "out" / "eigenvalues.png"));
  }
  fs::remove_all(dir);
}


// Every verdict and failure of `fzlmi certify` from the LMI core (issue 6, item 4):
// certified (exit 0), not certified (exit 1), marginal (ob57's t* = 0: exit 1, never
// certified) and the solver's iteration limit (exit 3: a numerical failure, no files).
TEST(CertifyCli, EveryOutcomeOfTheBarrierSolverHasItsExitStatus) {
  const fs::path dir = Scratch("outcomes");
  struct Case {
    std::vector<std::string> flags;
    int status;
    std::string verdict;
  };
  const std::vector<Case> cases = {
      {{"--condition", "obd", "--scale", "0.25"}, 1, "scaled_diagnostic"},
      {{"--condition", "obd", "--scale", "1"}, 1, "not_certified"},
      {{"--condition", "sf", "--scale", "1"}, 1, "not_certified"},
      {{"--condition", "ob57", "--scale", "1"}, 1, "not_certified"},
  };
  int k = 0;
  for (const auto& c : cases) {
    const fs::path out = dir / ("out" + std::to_string(k++));
    std::vector<std::string> args = {"certify", kConfig.string(), "--solver", "barrier", "--no-plots", "--out", out.string()};
    args.insert(args.end(), c.flags.begin(), c.flags.end());
    const CliResult r = RunCli(args);
    ASSERT_EQ(r.status, c.status) << c.flags[1] << " " << c.flags[3] << ": " << r.err;
    const design::Certificate cert = design::CertificateFromJson(Slurp(out / "certificate.json"));
    EXPECT_EQ(design::ToString(cert.status), c.verdict) << c.flags[1];
    EXPECT_NE(r.out.find("certify: " + c.verdict + " "), std::string::npos) << r.out;
    if (c.verdict == "scaled_diagnostic") {
      EXPECT_TRUE(cert.verification.passed);
      EXPECT_GT(cert.verification.min_eigenvalue, 0.0);
      EXPECT_GT(cert.margin, 1e-7);
      EXPECT_GE(cert.scale_margin, 0.25);
    } else {
      EXPECT_FALSE(cert.reasons.empty());
      EXPECT_EQ(Slurp(out / "report.md").find("# fzlmi certify (scaled-set condition " + c.flags[1] + "): not_certified"), 0u);
    }
    if (c.flags[1] == "ob57") {
      EXPECT_LE(std::abs(cert.margin), 1e-7) << "ob57 is degenerate: t* = 0";
    }
  }
  // Two interior-point iterations cannot solve a margin problem: exit 3, one line, nothing written.
  const fs::path cfg = Variant(dir, "\n  scale: 1\\.0", "\n  scale: 0.25\n  max_iterations: 2");
  const fs::path out = dir / "limit";
  const CliResult r = RunCli({"certify", cfg.string(), "--no-plots", "--out", out.string()});
  EXPECT_EQ(r.status, 3) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("iteration"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("certified"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  // A value out of range names the key.
  const CliResult bad = RunCli({"certify", Variant(dir, "\n  scale: 1\\.0", "\n  scale: 1.0\n  max_iterations: 0").string(),
                                "--no-plots", "--out", out.string()});
  EXPECT_EQ(bad.status, 2) << bad.err;
  EXPECT_NE(bad.err.find("certify.max_iterations"), std::string::npos) << bad.err;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace fzlmi::testing
