// The design section (docs/config.md, design; fzlmi/design/design_config.hpp): the paper's
// section reads as written, absent keys give their documented defaults (and absent
// subsections leave the caller's values), every key the header documents is consumed, and
// each bad value is an InputError naming its key (an inverted box its gain and joint).
#include <gtest/gtest.h>

#include <regex>
#include <string>

#include "fzlmi/design/design_config.hpp"
#include "fzlmi/io/config.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"

namespace fzlmi::design {
namespace {

const char* kSearch = R"(design:
  search:
    kp: [[1, 400], [2, 300]]
    kd: [[0.5, 80], [0.25, 70]]
    l1: [[1, 1000], [3, 900]]
    l2: [[1, 1.0e6], [5, 2.0e5]]
)";

DesignOptions Read(const std::string& text, int n = 2, DesignOptions o = DesignOptions()) {
  const io::Config c = io::Config::Parse(text, "test.yaml");
  ReadDesignSection(c.Root()["design"], n, &o);
  return o;
}

std::string ErrorOf(const std::string& text, int n = 2) {
  return testing::InputErrorOf([&] { Read(text, n); }, "(no error)");
}

// kSearch with `extra` lines appended to the design section.
std::string With(const std::string& extra) { return std::string(kSearch) + extra; }

// kSearch with one box row replaced.
std::string Box(const std::string& key, const std::string& rows) {
  return std::regex_replace(std::string(kSearch), std::regex(key + ": \\[\\[[^\n]*"), key + ": " + rows);
}

TEST(DesignConfig, ReadsThePaperSectionAsWritten) {
  const io::Config c = io::Config::Load(testing::PaperConfig().string());
  DesignOptions o;
  ReadDesignSection(c.Root()["design"], 2, &o);
  const GainSearchOptions& s = o.search;
  EXPECT_EQ(s.objective, DesignObjective::kScaleMargin);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(s.box.pd_min(i, 0), 1.0);
    EXPECT_EQ(s.box.pd_max(i, 0), 400.0);
    EXPECT_EQ(s.box.pd_min(i, 1), 0.5);
    EXPECT_EQ(s.box.pd_max(i, 1), 100.0);
    EXPECT_EQ(s.box.observer_min(i, 0), 1.0);
    EXPECT_EQ(s.box.observer_max(i, 0), 1000.0);
    EXPECT_EQ(s.box.observer_min(i, 1), 10.0);
    EXPECT_EQ(s.box.observer_max(i, 1), 1.0e6);
  }
  EXPECT_EQ(s.budget, 60);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.global_algorithm, "GN_DIRECT_L");
  EXPECT_EQ(s.global_fraction, 0.4);
  EXPECT_EQ(s.local_algorithm, "LN_BOBYQA");
  EXPECT_EQ(s.x_tolerance, 1e-4);
  EXPECT_EQ(s.scale_margin.tolerance, 1e-3);
  EXPECT_TRUE(o.refine);
  EXPECT_EQ(o.refine_rounds, 2);
  EXPECT_EQ(o.refinement.max_points, 48);
  EXPECT_EQ(o.refinement.max_iterations, 60);
  EXPECT_EQ(o.refinement.barrier_weights, (std::vector<double>{0.1, 0.01, 0.001}));
  std::string why;
  EXPECT_TRUE(s.box.IsValid(2, &why)) << why;
}

TEST(DesignConfig, BoxesGoToTheirRowAndColumn) {
  const GainBox b = Read(kSearch).search.box;
  // rows are joints; column 0 kp / l1, column 1 kd / l2.
  EXPECT_EQ(b.pd_min, (Eigen::MatrixXd(2, 2) << 1, 0.5, 2, 0.25).finished());
  EXPECT_EQ(b.pd_max, (Eigen::MatrixXd(2, 2) << 400, 80, 300, 70).finished());
  EXPECT_EQ(b.observer_min, (Eigen::MatrixXd(2, 2) << 1, 1, 3, 5).finished());
  EXPECT_EQ(b.observer_max, (Eigen::MatrixXd(2, 2) << 1000, 1e6, 900, 2e5).finished());
}

TEST(DesignConfig, AbsentKeysTakeTheDocumentedDefaults) {
  DesignOptions pre;
  pre.search.objective = DesignObjective::kBound;
  pre.search.budget = 7;
  pre.search.seed = 99;
  pre.search.scale_margin.tolerance = 0.5;
  pre.search.condition = Condition::kSf;  // the caller's
  pre.search.scale = 0.25;                // the caller's
  const DesignOptions o = Read(kSearch, 2, pre);
  EXPECT_EQ(o.search.objective, DesignObjective::kScaleMargin);
  EXPECT_EQ(o.search.budget, 60);
  EXPECT_EQ(o.search.seed, 1u);
  EXPECT_EQ(o.search.scale_margin.tolerance, 1e-3);  // inner_tolerance replaces it
  EXPECT_EQ(o.search.condition, Condition::kSf);
  EXPECT_EQ(o.search.scale, 0.25);
}

TEST(DesignConfig, AbsentSubsectionsLeaveTheCallersValues) {
  DesignOptions pre;
  pre.search.global_algorithm = "GN_CRS2_LM";
  pre.search.global_fraction = 0.7;
  pre.search.local_algorithm = "LN_SBPLX";
  pre.search.x_tolerance = 0.01;
  pre.refine = false;
  pre.refine_rounds = 5;
  pre.refinement.max_points = 3;
  const DesignOptions o = Read(kSearch, 2, pre);
  EXPECT_EQ(o.search.global_algorithm, "GN_CRS2_LM");
  EXPECT_EQ(o.search.global_fraction, 0.7);
  EXPECT_EQ(o.search.local_algorithm, "LN_SBPLX");
  EXPECT_EQ(o.search.x_tolerance, 0.01);
  EXPECT_FALSE(o.refine);
  EXPECT_EQ(o.refine_rounds, 5);
  EXPECT_EQ(o.refinement.max_points, 3);
}

TEST(DesignConfig, EmptySubsectionsTakeTheirDefaults) {
  DesignOptions pre;
  pre.search.global_algorithm = "GN_CRS2_LM";
  pre.search.global_fraction = 0.7;
  pre.refine = false;
  pre.refine_rounds = 5;
  pre.refinement.barrier_weights = {0.5};
  const DesignOptions o = Read(With("  global: {}\n  refine: {}\n"), 2, pre);
  EXPECT_EQ(o.search.global_algorithm, "GN_DIRECT_L");
  EXPECT_EQ(o.search.global_fraction, 0.4);
  EXPECT_TRUE(o.refine);
  EXPECT_EQ(o.refine_rounds, 2);
  EXPECT_EQ(o.refinement.max_points, 48);
  EXPECT_EQ(o.refinement.max_iterations, 60);
  EXPECT_EQ(o.refinement.barrier_weights, (std::vector<double>{0.5}));  // only when given
}

TEST(DesignConfig, EveryChoiceAndBoundaryValue) {
  EXPECT_EQ(Read(With("  objective: margin\n")).search.objective, DesignObjective::kMargin);
  EXPECT_EQ(Read(With("  objective: bound\n")).search.objective, DesignObjective::kBound);
  EXPECT_EQ(Read(With("  global: {algorithm: GN_CRS2_LM, fraction: 0}\n")).search.global_fraction, 0.0);
  EXPECT_EQ(Read(With("  global: {fraction: 1}\n")).search.global_fraction, 1.0);
  EXPECT_EQ(Read(With("  local: {algorithm: LN_SBPLX}\n")).search.local_algorithm, "LN_SBPLX");
  EXPECT_EQ(Read(With("  budget: 1\n")).search.budget, 1);
  EXPECT_EQ(Read(With("  budget: 100000\n")).search.budget, 100000);
  EXPECT_EQ(Read(With("  seed: 0\n")).search.seed, 0u);
  EXPECT_EQ(Read(With("  seed: 4294967295\n")).search.seed, 4294967295u);
  const DesignOptions r = Read(With("  refine: {enabled: false, rounds: 0, max_points: 0, max_iterations: 1}\n"));
  EXPECT_FALSE(r.refine);
  EXPECT_EQ(r.refine_rounds, 0);
  EXPECT_EQ(r.refinement.max_points, 0);  // 0: every point
  EXPECT_EQ(r.refinement.max_iterations, 1);
  // min == max holds a gain fixed.
  const GainBox b = Read(Box("kp", "[[5, 5], [2, 300]]")).search.box;
  EXPECT_EQ(b.pd_min(0, 0), 5.0);
  EXPECT_EQ(b.pd_max(0, 0), 5.0);
}

TEST(DesignConfig, ReadsOneJoint) {
  const GainBox b = Read(R"(design:
  search: {kp: [[1, 2]], kd: [[3, 4]], l1: [[5, 6]], l2: [[7, 8]]}
)", 1).search.box;
  EXPECT_EQ(b.pd_min.rows(), 1);
  EXPECT_EQ(b.pd_max(0, 1), 4.0);
  EXPECT_EQ(b.observer_min(0, 1), 7.0);
}

TEST(DesignConfig, EveryDocumentedKeyIsConsumed) {
  const io::Config c = io::Config::Parse(With(R"(  objective: scale_margin
  budget: 60
  seed: 1
  global: {algorithm: GN_DIRECT_L, fraction: 0.4}
  local: {algorithm: LN_BOBYQA, x_tolerance: 1.0e-4}
  inner_tolerance: 1.0e-3
  refine: {enabled: true, rounds: 2, max_points: 48, max_iterations: 60, barrier_weights: [0.1, 0.01, 0.001]}
)"), "test.yaml");
  DesignOptions o;
  ReadDesignSection(c.Root()["design"], 2, &o);
  EXPECT_NO_THROW(c.RejectUnknownKeys());
  const io::Config typo = io::Config::Parse(With("  budgett: 60\n"), "test.yaml");
  ReadDesignSection(typo.Root()["design"], 2, &o);
  EXPECT_NE(testing::InputErrorOf([&] { typo.RejectUnknownKeys(); }).find("design.budgett"), std::string::npos);
}

struct BadCase {
  std::string text;
  std::string key;
  std::string says;
};

TEST(DesignConfig, EachBadValueNamesItsKey) {
  const std::vector<BadCase> cases = {
      {Box("kd", "[[0.5, 80], [70, 0.25]]"), "design.search.kd", "joint 2: inverted box"},
      {Box("kp", "[[0, 400], [2, 300]]"), "design.search.kp", "joint 1: min must be > 0"},
      {Box("l1", "[[-1, 1000], [3, 900]]"), "design.search.l1", "min must be > 0"},
      {Box("l2", "[[1, 1.0e6]]"), "design.search.l2", ""},         // one row for two joints
      {Box("kp", "[[1, 2, 3], [2, 300]]"), "design.search.kp[0]", "expected 2 numbers, got 3"},
      {"design:\n  budget: 60\n", "design.search", "missing"},
      {std::regex_replace(std::string(kSearch), std::regex("    l2:[^\n]*\n"), ""), "design.search.l2", "missing"},
      {With("  objective: fastest\n"), "design.objective", "fastest"},
      {With("  budget: 0\n"), "design.budget", "[1, 100000]"},
      {With("  budget: 100001\n"), "design.budget", "[1, 100000]"},
      {With("  seed: -1\n"), "design.seed", "2^32 - 1"},
      {With("  seed: 4294967296\n"), "design.seed", "2^32 - 1"},
      {With("  global: {algorithm: GN_ISRES}\n"), "design.global.algorithm", "GN_ISRES"},
      {With("  global: {fraction: 1.5}\n"), "design.global.fraction", "[0, 1]"},
      {With("  global: {fraction: -0.1}\n"), "design.global.fraction", ""},
      {With("  local: {algorithm: LN_COBYLA}\n"), "design.local.algorithm", "LN_COBYLA"},
      {With("  local: {x_tolerance: 0}\n"), "design.local.x_tolerance", ""},
      {With("  inner_tolerance: -1.0e-3\n"), "design.inner_tolerance", ""},
      {With("  refine: {rounds: 101}\n"), "design.refine.rounds", "[0, 100]"},
      {With("  refine: {rounds: -1}\n"), "design.refine.rounds", "[0, 100]"},
      {With("  refine: {max_points: -1}\n"), "design.refine.max_points", "0: every point"},
      {With("  refine: {max_iterations: 0}\n"), "design.refine.max_iterations", "[1, 100000]"},
      {With("  refine: {barrier_weights: []}\n"), "design.refine.barrier_weights", "at least one weight"},
      {With("  refine: {barrier_weights: [0.1, 0]}\n"), "design.refine.barrier_weights", "weights must be > 0"},
      {With("  refine: {enabled: maybe}\n"), "design.refine.enabled", ""},
  };
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.text);
    const std::string e = ErrorOf(c.text);
    EXPECT_NE(e.find("'" + c.key + "'"), std::string::npos) << e;
    EXPECT_NE(e.find(c.says), std::string::npos) << e;
  }
}

}  // namespace
}  // namespace fzlmi::design
