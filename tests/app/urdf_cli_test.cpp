// A config whose robot is a URDF arm (robot.model: urdf), through the command line: a bad URDF
// file is exit 2 with one line naming the file, the line and the element, and no output; a
// good one with more than two joints is refused by the two-link commands naming robot.model.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>

#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;

/// The paper's config with its robot section replaced by a URDF arm (file relative to the config).
fs::path UrdfConfig(const fs::path& dir, const std::string& file, const std::string& base, const std::string& tip) {
  std::string text = Slurp(PaperConfig());
  const std::size_t from = text.find("robot:"), to = text.find("\n# Fig. 2");
  EXPECT_NE(from, std::string::npos);
  EXPECT_NE(to, std::string::npos);
  text.replace(from, to - from,
               "robot:\n  model: urdf\n  file: " + file + "\n  base_link: " + base + "\n  tip_link: " + tip + "\n");
  const fs::path p = dir / "arm.yaml";
  std::ofstream(p) << text;
  return p;
}

struct BadUrdf {
  std::string name, body, expect;  // expect: a regex of the one line on stderr
};

const char* kMass = "<inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>";

std::string Joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child) {
  return "  <joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/></joint>\n";
}

TEST(UrdfCli, SimulateOnABadUrdfIsExitTwoWithOneLineNamingTheElement) {
  const std::string link_b = std::string("  <link name=\"b\">") + kMass + "</link>\n";
  const std::vector<BadUrdf> cases = {
      {"floating", Joint("j1", "floating", "base", "b") + link_b, "bad\\.urdf:4: <joint name='j1'>: a floating joint"},
      {"planar", Joint("j1", "planar", "base", "b") + link_b, "bad\\.urdf:4: <joint name='j1'>: a planar joint"},
      {"unknown_type", Joint("j1", "ball", "base", "b") + link_b, "bad\\.urdf:4: <joint name='j1'>: unknown joint type 'ball'"},
      {"two_parents", Joint("j1", "continuous", "base", "b") + link_b + Joint("j2", "continuous", "base", "b"),
       "bad\\.urdf:6: <joint name='j2'>: link 'b' has two parents"},
      {"not_psd", Joint("j1", "continuous", "base", "b") +
                      "  <link name=\"b\">\n    <inertial><mass value=\"1\"/><inertia ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" "
                      "iyz=\"0\" izz=\"1\"/></inertial></link>\n",
       "bad\\.urdf:6: <inertial> of <link name='b'>: .*not positive semidefinite"},
      {"no_inertia", Joint("j1", "continuous", "base", "b") + "  <link name=\"b\"/>\n",
       "bad\\.urdf:5: <link name='b'>: .*zero mass and zero inertia"},
      {"two_roots", Joint("j1", "continuous", "base", "b") + link_b + "  <link name=\"c\"/>\n",
       "bad\\.urdf:6: <link name='c'>: no joint has this link as its child, nor link 'base'"},
      {"no_chain", Joint("j1", "continuous", "base", "b") + link_b + "  <link name=\"c\">" + kMass + "</link>\n" +
                       Joint("j2", "continuous", "base", "c"),
       "bad\\.urdf:6: <link name='c'>: no chain from base link 'b'"},
      {"not_xml", "  <joint name=\"j1\">\n", "bad\\.urdf:[0-9]+: not well-formed XML"},
  };
  for (const BadUrdf& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path dir = Scratch("urdfcli", c.name);
    std::ofstream(dir / "bad.urdf") << "<?xml version=\"1.0\"?>\n<robot name=\"r\">\n  <link name=\"base\"/>\n" + c.body +
                                           "</robot>\n";
    const fs::path config = UrdfConfig(dir, "bad.urdf", c.name == "no_chain" ? "b" : "base", c.name == "no_chain" ? "c" : "b");
    const fs::path out = dir / "out";
    const CliResult r = RunCli({"simulate", config.string(), "--t-end", "0.01", "--out", out.string()});
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_TRUE(std::regex_search(r.err, std::regex(c.expect))) << "expected /" << c.expect << "/ in: " << r.err;
    // The file is named as the config resolved it: the config's folder, not the working one.
    EXPECT_NE(r.err.find((dir / "bad.urdf").string()), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out) && !fs::is_empty(out)) << "output left behind";
  }
}

TEST(UrdfCli, TwoLinkCommandsRefuseAnArmOfSixJointsNamingTheModelKey) {
  const fs::path dir = Scratch("urdfcli", "puma");
  const fs::path config = UrdfConfig(dir, (fs::path(FZLMI_SOURCE_DIR) / "data" / "robots" / "puma560.urdf").string(),
                                     "base_link", "link6");
  const CliResult r = RunCli({"simulate", config.string(), "--t-end", "0.01", "--out", (dir / "out").string()});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_EQ(LineCount(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("key 'robot.model': 'urdf' (puma560, 6 joints): this command runs the two-link arm"),
            std::string::npos)
      << r.err;
}

}  // namespace
}  // namespace fzlmi::testing
