// The command line's own behaviour: subcommand dispatch, version, bad flags.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {

TEST(Cli, VersionExitsZero) {
  const CliResult r = RunCli({"--version"});
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_FALSE(r.out.empty());
}

TEST(Cli, UnknownSubcommandIsBadInputOnOneLine) {
  const CliResult r = RunCli({"no-such-command"});
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'no-such-command'"), std::string::npos) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
}

TEST(Cli, NoSubcommandIsBadInput) {
  const CliResult r = RunCli({});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
}

TEST(Cli, UnknownFlagIsBadInput) {
  const CliResult r = RunCli({"--no-such-flag"});
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
}

// A numeric flag says what it expected and what it got, on one line (issue 15: CLI11's own
// validators printed double's range with 309 digits and called a non-number "not in range").
TEST(Cli, NumericFlagsSayWhatTheyExpected) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"simulate", "c.yaml", "--t-end", "1e400"}, "--t-end: expected a finite number > 0, got '1e400'"},
      {{"simulate", "c.yaml", "--t-end", "abc"}, "--t-end: expected a finite number > 0, got 'abc'"},
      {{"simulate", "c.yaml", "--dt", "0"}, "--dt: expected a finite number > 0, got '0'"},
      {{"verify", "c.json", "--runs", "1e6"}, "--runs: expected an integer in [1, 100000000], got '1e6'"},
      {{"verify", "c.json", "--jobs", "-1"}, "--jobs: expected an integer in [0, 1024], got '-1'"},
      {{"certify", "c.yaml", "--scale", "nan"}, "--scale: expected a finite number >= 0, got 'nan'"},
      {{"design", "c.yaml", "--seed", "4294967296"}, "--seed: expected an integer in [0, 4294967295], got '4294967296'"},
      {{"sdp", "solve", "f.dat-s", "--gap-tol", "2"}, "--gap-tol: expected a finite number in (0, 1], got '2'"},
      {{"sdp", "solve", "f.dat-s", "--threads", "x"}, "--threads: expected an integer in [0, 256], got 'x'"},
      {{"sdp", "export", "--family", "sf", "--grid", "S", "--kp", "-5"}, "--kp: expected a finite number > 0, got '-5'"},
  };
  for (const auto& c : cases) {
    const CliResult r = RunCli(c.args);
    EXPECT_EQ(r.status, 2) << c.message << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("179769313486231570814527423731704356798070567525844996598917476803157260780028538760589558632766878171540458953514382464234321326889464182768467546703537516986049910576551282076245490090389328944075868508455133942304583236903222948165808559332123348274797826204144723168738177180919299881250404026184124858368"), std::string::npos);
  }
}


// A word flag says which words it takes and what it got, whether it is bound to an enum (the
// Choice transformer) or kept as text (OneOf); the words are the ones the help lists.
TEST(Cli, WordFlagsSayWhichWordsTheyTake) {
  struct Case {
    std::vector<std::string> args;
    std::string message;
  };
  const std::vector<Case> cases = {
      {{"simulate", "c.yaml", "--integrator", "euler"}, "--integrator: expected rk4 or dopri5, got 'euler'"},
      {{"simulate", "c.yaml", "--uncertainty", "tau"}, "--uncertainty: expected none, tau_d, tau_c or both, got 'tau'"},
      {{"simulate", "c.yaml", "--reference", ""}, "--reference: expected regulation or tracking, got ''"},
      {{"sdp", "solve", "f.dat-s", "--schur", "1"}, "--schur: expected auto, dense or sparse, got '1'"},
      {{"sdp", "solve", "f.dat-s", "--coefficients", "Dense"}, "--coefficients: expected auto, dense or sparse, got 'Dense'"},
      {{"verify", "c.json", "--bounds", "0"}, "--bounds: expected corrected or printed, got '0'"},
      {{"certify", "c.yaml", "--solver", "mosek"}, "--solver: expected barrier or csdp, got 'mosek'"},
      {{"design", "c.yaml", "--objective", "fast"}, "--objective: expected scale_margin, margin or bound, got 'fast'"},
      {{"sdp", "export", "--family", "ob", "--grid", "S", "-o", "x"}, "--family: expected sf, ob57 or obd, got 'ob'"},
  };
  for (const auto& c : cases) {
    const CliResult r = RunCli(c.args);
    EXPECT_EQ(r.status, 2) << c.message << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace fzlmi::testing
