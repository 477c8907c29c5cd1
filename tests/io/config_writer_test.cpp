// io::ConfigWithValues: a config written back with some values replaced (design.yaml).
#include "fzlmi/io/config_writer.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"

namespace fzlmi::io {
namespace {

constexpr const char* kConfig = R"(# a comment that is not kept
robot:
  model: two_link   # the paper's
  m: [0.5, 0.5]
controller:
  K: [[16, 8], [16, 8]]
  L: [[50, 2500], [50, 2500]]
  name: "keep me"
)";

std::string Written(const std::string& name, const std::string& text) {
  const auto dir = testing::Scratch("config_writer", name);
  const auto file = dir / "in.yaml";
  std::ofstream(file) << text;
  return file.string();
}

TEST(ConfigWriter, ReplacesTheValuesAndKeepsEveryOtherKey) {
  const std::string file = Written("replace", kConfig);
  Eigen::MatrixXd K(2, 2);
  K << 0.1, 1.0 / 3.0, 123456.789, 2e-300;
  const std::string out = ConfigWithValues(file, {{{"controller", "K"}, K}}, "line one\nline two");
  EXPECT_EQ(out.rfind("# line one\n# line two\n", 0), 0u) << out;
  EXPECT_EQ(out.find("a comment that is not kept"), std::string::npos);
  const Config back = Config::Parse(out, "out.yaml");
  const ConfigNode root = back.Root();
  // Every number reads back exactly (the shortest digits that round-trip).
  EXPECT_EQ(root["controller"].Matrix("K", 2, 2), K);
  EXPECT_EQ(root["controller"].Matrix("L", 2, 2), (Eigen::MatrixXd(2, 2) << 50, 2500, 50, 2500).finished());
  EXPECT_EQ(root["controller"].String("name"), "keep me");
  EXPECT_EQ(root["robot"].String("model"), "two_link");
  EXPECT_EQ(root["robot"].Vector("m", 2), Eigen::Vector2d(0.5, 0.5));
  EXPECT_NE(out.find("0.1"), std::string::npos);
  EXPECT_EQ(out.find("0.10000000000000001"), std::string::npos);  // fewest digits
}

TEST(ConfigWriter, SeveralValuesAndAnUnchangedRoundTrip) {
  const std::string file = Written("several", kConfig);
  const Eigen::MatrixXd K = (Eigen::MatrixXd(2, 2) << 1, 2, 3, 4).finished();
  const Eigen::MatrixXd L = (Eigen::MatrixXd(2, 2) << 5, 6, 7, 8).finished();
  const Config back = Config::Parse(ConfigWithValues(file, {{{"controller", "K"}, K}, {{"controller", "L"}, L}}, ""),
                                    "out.yaml");
  EXPECT_EQ(back.Root()["controller"].Matrix("K"), K);
  EXPECT_EQ(back.Root()["controller"].Matrix("L"), L);
  // No values: the same document (every key and value) again.
  const Config same = Config::Parse(ConfigWithValues(file, {}, ""), "same.yaml");
  EXPECT_EQ(same.CanonicalText({"robot", "controller"}), Config::Parse(kConfig, "in.yaml").CanonicalText({"robot", "controller"}));
}

TEST(ConfigWriter, AMissingPathOrFileIsAnInputError) {
  const std::string file = Written("missing", kConfig);
  const Eigen::MatrixXd K = Eigen::MatrixXd::Ones(2, 2);
  EXPECT_NE(testing::InputErrorOf([&] { ConfigWithValues(file, {{{"controller", "Kx"}, K}}, ""); }), "");
  EXPECT_NE(testing::InputErrorOf([&] { ConfigWithValues(file, {{{"observer", "L"}, K}}, ""); }), "");
  EXPECT_NE(testing::InputErrorOf([&] { ConfigWithValues(file + ".absent", {{{"controller", "K"}, K}}, ""); }), "");
}

}  // namespace
}  // namespace fzlmi::io
