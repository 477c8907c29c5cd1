// The bad-input suite (issue 6): for every subcommand, configs and files that are
// malformed, truncated, of the wrong type, with NaN/inf, negative or absurd values,
// contradictory bounds, mismatched dimensions, and unwritable output folders. Each must
// give exit status 2, one line on stderr that names the key or line, and leave no file
// behind in the output folder.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;

const fs::path& Scratch() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("fzlmi_badinput_" + std::to_string(::getpid()));
    fs::remove_all(d);
    fs::create_directories(d);
    return d;
  }();
  return dir;
}

fs::path PaperConfig() { return fs::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml"; }

bool HasSubcommand(const std::string& name) {
  static const std::string help = RunCli({"--help"}).out;
  return help.find("  " + name + " ") != std::string::npos;
}

// Expects exit 2, a single line mentioning `expect` (a regex), and an output folder with
// no file in it.
void ExpectBadInput(const std::vector<std::string>& args, const std::string& expect, const fs::path& out_dir) {
  std::string cmd;
  for (const auto& a : args) cmd += a + " ";
  SCOPED_TRACE("fzlmi " + cmd);
  const CliResult r = RunCli(args);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_TRUE(std::regex_search(r.err, std::regex(expect))) << "expected /" << expect << "/ in: " << r.err;
  if (fs::exists(out_dir)) {
    for (const auto& e : fs::recursive_directory_iterator(out_dir)) {
      ADD_FAILURE() << "left behind: " << e.path();
    }
  }
}

// A config made from the paper's by replacing `from` (which must occur) with `to`.
fs::path Mutated(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = Slurp(PaperConfig());
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << "mutation '" << name << "': '" << from << "' not in the config";
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const fs::path p = Scratch() / (name + ".yaml");
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

struct Mutation {
  std::string name, from, to, expect;
};

// Mutations of the paper's config that every config-reading subcommand must reject.
std::vector<Mutation> ConfigMutations() {
  return {
      {"negative_mass", "masses: [1.0, 1.0]", "masses: [1.0, -1.0]", "robot\\.masses"},
      {"zero_length", "lengths: [1.0, 1.0]", "lengths: [0.0, 1.0]", "robot\\.lengths"},
      {"nan_gravity", "gravity: 9.81", "gravity: .nan", "robot\\.gravity"},
      {"inf_gravity", "gravity: 9.81", "gravity: .inf", "robot\\.gravity"},
      {"string_gravity", "gravity: 9.81", "gravity: heavy", "robot\\.gravity"},
      {"masses_wrong_count", "masses: [1.0, 1.0]", "masses: [1.0]", "robot\\.masses"},
      {"masses_wrong_type", "masses: [1.0, 1.0]", "masses: {a: 1}", "robot\\.masses"},
      {"unknown_robot_key", "gravity: 9.81", "gravity: 9.81\n  gravty: 9.81", "robot\\.gravty"},
      {"unknown_top_key", "robot:", "robto: 1\nrobot:", "robto"},
      {"gains_for_one_joint", "K: [[16, 8], [16, 8]]", "K: [[16, 8]]", "controller\\.K"},
      {"K_not_hurwitz", "K: [[16, 8], [16, 8]]", "K: [[16, -8], [16, 8]]", "controller\\.K"},
      {"L_wrong_count", "L: [[50, 2500], [50, 2500]]", "L: [[50, 2500]]", "controller\\.L"},
      {"g_m_above_g_M", "g_m: 0.5", "g_m: 3.0", "controller\\.g_"},
      {"negative_gamma", "gamma1: 1.0", "gamma1: -1.0", "controller\\.gamma1"},
      {"zero_width", "widths: [1.0, 1.0, 1.0]", "widths: [1.0, 0.0, 1.0]", "fuzzy\\.sets"},
      {"nan_center", "centers: [-2.0, 0.0, 2.0]", "centers: [-2.0, .nan, 2.0]", "fuzzy\\.sets"},
      {"missing_controller", "controller:", "controler:", "controller"},
      {"malformed_yaml", "masses: [1.0, 1.0]", "masses: [1.0, 1.0", ":[0-9]+:[0-9]+: "},
      {"truncated", "simulation:", "simulation:\n  t_end: [", ":[0-9]+:[0-9]+: "},
      // Strict reading (issue 15 item 7).
      {"duplicate_key", "gravity: 9.81", "gravity: 9.81\n  gravity: 9.81",
       ":11:3: key 'robot\\.gravity' is written twice \\(first at line 10\\)"},
      {"quoted_number", "gravity: 9.81", "gravity: \"9.81\"",
       ":10:12: key 'robot\\.gravity': expected a number, got the quoted string \"9\\.81\""},
      {"second_document", "robot:", "robot:\n  masses: [1.0, 1.0]\n---\nrobot:",
       ":7:1: a second YAML document starts here"},
  };
}

struct Command {
  std::string name;
  std::vector<std::string> extra;  // flags that keep a valid run short
};

std::vector<Command> ConfigCommands() {
  std::vector<Command> out;
  for (const Command& c : std::vector<Command>{{"simulate", {"--t-end", "0.01"}},
                                               {"certify", {}},
                                               {"design", {}},
                                               {"verify", {"--runs", "2", "--diagnostic"}}}) {
    if (HasSubcommand(c.name)) out.push_back(c);
  }
  return out;
}

TEST(BadInput, ConfigMutationsAreRejectedByEverySubcommand) {
  if (!fs::exists(PaperConfig())) GTEST_SKIP() << "no data/two_link_paper.yaml yet";
  const auto commands = ConfigCommands();
  ASSERT_FALSE(commands.empty());
  for (const auto& c : commands) {
    for (const auto& m : ConfigMutations()) {
      const fs::path config = Mutated(m.name, m.from, m.to);
      const fs::path out = Scratch() / ("out_" + c.name + "_" + m.name);
      std::vector<std::string> args = {c.name, config.string()};
      args.insert(args.end(), c.extra.begin(), c.extra.end());
      args.insert(args.end(), {"--out", out.string()});
      ExpectBadInput(args, m.expect, out);
    }
  }
}

TEST(BadInput, UnreadableOrMissingConfig) {
  for (const auto& c : ConfigCommands()) {
    const fs::path out = Scratch() / ("out_missing_" + c.name);
    ExpectBadInput({c.name, (Scratch() / "does_not_exist.yaml").string(), "--out", out.string()},
                   "does_not_exist\\.yaml", out);
    ExpectBadInput({c.name, Scratch().string(), "--out", out.string()}, "is a folder", out);
    const fs::path empty = Scratch() / "empty.yaml";
    std::ofstream(empty).close();
    ExpectBadInput({c.name, empty.string(), "--out", out.string()}, "empty\\.yaml", out);
  }
}

TEST(BadInput, UnwritableOutputFolder) {
  if (!fs::exists(PaperConfig())) GTEST_SKIP() << "no data/two_link_paper.yaml yet";
  const fs::path file = Scratch() / "a_file";
  std::ofstream(file) << "x";
  for (const auto& c : ConfigCommands()) {
    std::vector<std::string> args = {c.name, PaperConfig().string()};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    auto as_file = args;
    as_file.insert(as_file.end(), {"--out", file.string()});
    ExpectBadInput(as_file, "a_file", Scratch() / "nonexistent_out");
    auto under_file = args;
    under_file.insert(under_file.end(), {"--out", (file / "sub").string()});
    ExpectBadInput(under_file, "a_file", Scratch() / "nonexistent_out");
  }
}

TEST(BadInput, SimulateFlags) {
  if (!HasSubcommand("simulate") || !fs::exists(PaperConfig())) GTEST_SKIP();
  const fs::path out = Scratch() / "out_flags";
  const std::string cfg = PaperConfig().string();
  ExpectBadInput({"simulate", cfg, "--dt", "-1", "--out", out.string()}, "--dt", out);
  ExpectBadInput({"simulate", cfg, "--dt", "nan", "--out", out.string()}, "--dt", out);
  ExpectBadInput({"simulate", cfg, "--t-end", "inf", "--out", out.string()}, "--t-end", out);
  ExpectBadInput({"simulate", cfg, "--t-end", "-3", "--out", out.string()}, "--t-end", out);
  ExpectBadInput({"simulate", cfg, "--reference", "circle", "--out", out.string()}, "--reference", out);
  ExpectBadInput({"simulate", cfg, "--uncertainty", "all", "--out", out.string()}, "--uncertainty", out);
  ExpectBadInput({"simulate", cfg, "--mode", "magic", "--out", out.string()}, "--mode", out);
  ExpectBadInput({"simulate", cfg, "--integrator", "euler", "--out", out.string()}, "--integrator", out);
  ExpectBadInput({"simulate", cfg, "--no-such-flag", "--out", out.string()}, "no-such-flag", out);
}

// Malformed SDPA files: exit 2 with FILE:LINE:COL.
TEST(BadInput, SdpSolveMalformedFiles) {
  if (!HasSubcommand("sdp")) GTEST_SKIP();
  if (RunCli({"sdp", "--help"}).out.find("  solve ") == std::string::npos) GTEST_SKIP() << "no sdp solve yet";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"truncated", "2\n1\n2\n1.0 2.0\n0 1 1 1"},
      {"not_a_number", "2\n1\n2\n1.0 x\n"},
      {"nan_value", "1\n1\n2\n1.0\n1 1 1 1 nan\n"},
      {"index_out_of_range", "1\n1\n2\n1.0\n1 1 3 1 1.0\n"},
      {"matno_out_of_range", "1\n1\n2\n1.0\n5 1 1 1 1.0\n"},
      {"zero_block", "1\n1\n0\n1.0\n"},
      {"negative_m", "-1\n1\n2\n"},
      {"absurd_sizes", "1\n1\n2000000000\n1.0\n1 1 1 1 1.0\n"},
      {"offdiag_in_lp_block", "1\n1\n-2\n1.0\n1 1 1 2 1.0\n"},
      {"empty", ""},
  };
  for (const auto& [name, text] : cases) {
    const fs::path f = Scratch() / (name + ".dat-s");
    std::ofstream(f, std::ios::binary) << text;
    ExpectBadInput({"sdp", "solve", f.string()}, name + "\\.dat-s(:[0-9]+:[0-9]+)?: ", Scratch() / "none");
  }
}

// Strict reading through the CLI (issue 15 item 7): the exact line, exit 2, and the output
// folder is never created.
TEST(BadInput, StrictReadingGivesOneExactLineAndNoOutputFolder) {
  if (!HasSubcommand("simulate") || !fs::exists(PaperConfig())) GTEST_SKIP();
  struct Case {
    std::string name, from, to, line;  // `line` after "fzlmi: error: CONFIG"
  };
  const std::vector<Case> cases = {
      {"strict_duplicate", "gravity: 9.81", "gravity: 9.81\n  gravity: 9.81",
       ":11:3: key 'robot.gravity' is written twice (first at line 10)"},
      {"strict_quoted", "gravity: 9.81", "gravity: '9.81'",
       ":10:12: key 'robot.gravity': expected a number, got the quoted string \"9.81\""},
      {"strict_second_document", "robot:", "robot:\n  masses: [1.0, 1.0]\n---\nrobot:",
       ":7:1: a second YAML document starts here (a config file holds one YAML document)"},
      {"strict_budget", "  t_end: 20.0 ", "  t_end: 2000.0 ",
       ":53:10: key 'simulation.t_end': t_end / dt = 2000 / 0.0001 = 2e+07 RK4 steps exceeds the step budget "
       "max_steps = 10000000 (shorten t_end, lengthen dt or raise max_steps)"},
      {"strict_rtol", "  integrator: rk4 ", "  rtol: 1.0e-14\n  integrator: rk4 ",
       ":55:9: key 'simulation.rtol': rtol = 1e-14 is below 1e-13 (an error estimate that fine is rounding noise; "
       "docs/simulation.md)"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path config = Mutated(c.name, c.from, c.to);
    const fs::path out = Scratch() / ("out_" + c.name);
    const CliResult r = RunCli({"simulate", config.string(), "--no-plots", "--out", out.string()});
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "fzlmi: error: " + config.string() + c.line + "\n");
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(out));
  }
  // A flag that breaks the budget is named.
  const fs::path out = Scratch() / "out_strict_flag";
  const CliResult r = RunCli({"simulate", PaperConfig().string(), "--t-end", "5000", "--out", out.string()});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.err,
            "fzlmi: error: --t-end: t_end / dt = 5000 / 0.0001 = 5e+07 RK4 steps exceeds the step budget max_steps = "
            "10000000 (shorten t_end, lengthen dt or raise max_steps)\n");
  EXPECT_FALSE(fs::exists(out));
}

}  // namespace
}  // namespace fzlmi::testing
