// fzlmi::Version: the project's version as CMakeLists.txt declares it.
#include "fzlmi/core/version.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "support/files.hpp"

namespace fzlmi {
namespace {

TEST(Version, IsTheProjectVersionOfCMakeLists) {
  const std::string cmake = testing::Slurp(std::filesystem::path(FZLMI_SOURCE_DIR) / "CMakeLists.txt");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(cmake, m, std::regex(R"(project\(fzlmi VERSION ([0-9]+\.[0-9]+\.[0-9]+))")));
  EXPECT_EQ(Version(), m[1].str());
  EXPECT_TRUE(std::regex_match(Version(), std::regex(R"([0-9]+\.[0-9]+\.[0-9]+)"))) << Version();
}

}  // namespace
}  // namespace fzlmi
