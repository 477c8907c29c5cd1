// docs/config.md cannot drift from the code: each subcommand is run on the paper's
// example config with FZLMI_CONFIG_KEYS_OUT set, which makes the config reader list every
// key it read; each of those keys must be documented in docs/config.md as `key.path`.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;

struct Case {
  std::string command;
  // After the subcommand: "CONFIG" is replaced by the paper's config, "OUT" by a scratch
  // folder, "CERT" by a certificate fixture of the paper's example.
  std::vector<std::string> args;
};

TEST(ConfigDoc, EveryKeyReadIsDocumented) {
  const fs::path config = fs::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml";
  if (!fs::exists(config)) GTEST_SKIP() << "data/two_link_paper.yaml not there yet";
  const std::string doc = Slurp(fs::path(FZLMI_SOURCE_DIR) / "docs" / "config.md");
  ASSERT_FALSE(doc.empty()) << "docs/config.md is missing";
  const std::string help = RunCli({"--help"}).out;
  const std::vector<Case> cases = {
      {"simulate", {"CONFIG", "--t-end", "0.01", "--out", "OUT"}},
      {"certify", {"CONFIG", "--out", "OUT"}},
      {"certify", {"CONFIG", "--condition", "ob_envelope", "--no-margins", "--out", "OUT"}},
      {"certify", {"CERTIFIED", "--no-margins", "--out", "OUT"}},
      {"design", {"CONFIG", "--condition", "sf", "--budget", "4", "--no-plots", "--out", "OUT"}},
      {"verify", {"CERT", "--config", "CONFIG", "--runs", "2", "--t-end", "0.05", "--no-plots", "--quiet", "--out", "OUT",
                  "--diagnostic"}},
      {"design", {"CONFIG", "--grid", "paper:2,2,2", "--budget", "2", "--no-refine", "--no-plots", "--out", "OUT"}},
  };
  const fs::path cert = fs::path(FZLMI_SOURCE_DIR) / "tests" / "certify" / "data" / "paper_obd_certificate.json";
  const fs::path scratch = fs::temp_directory_path() / ("fzlmi_configdoc_" + std::to_string(::getpid()));
  int ran = 0;
  for (const auto& c : cases) {
    if (help.find("  " + c.command + " ") == std::string::npos) continue;
    fs::remove_all(scratch);
    fs::create_directories(scratch);
    const fs::path keys_file = scratch / "keys.txt";
    ::setenv("FZLMI_CONFIG_KEYS_OUT", keys_file.c_str(), 1);
    std::vector<std::string> args = {c.command};
    for (const auto& a : c.args) {
      args.push_back(a == "OUT" ? (scratch / "out").string()
                     : a == "CONFIG" ? config.string()
                     : a == "CERT"   ? cert.string()
                     : a == "CERTIFIED" ? (fs::path(FZLMI_SOURCE_DIR) / "data" / "two_link_certified.yaml").string()
                                     : a);
    }
    const CliResult r = RunCli(args);
    ::unsetenv("FZLMI_CONFIG_KEYS_OUT");
    ASSERT_TRUE(r.status == 0 || r.status == 1) << c.command << ": " << r.err;
    std::istringstream keys(Slurp(keys_file));
    std::string key;
    int n = 0;
    while (std::getline(keys, key)) {
      if (key.empty()) continue;
      ++n;
      EXPECT_NE(doc.find("`" + key + "`"), std::string::npos)
          << "docs/config.md does not document the key `" << key << "` that 'fzlmi " << c.command
          << "' reads (write it in backticks, with its unit, default and meaning)";
    }
    EXPECT_GT(n, 0) << c.command << " read no keys";
    ++ran;
  }
  fs::remove_all(scratch);
  if (ran == 0) GTEST_SKIP() << "no subcommand reading the config exists yet";
}

}  // namespace
}  // namespace fzlmi::testing
