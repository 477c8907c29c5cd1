#include "fzlmi/core/staged_output.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "fzlmi/core/error.hpp"

namespace fzlmi {
namespace {
namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / ("fzlmi_staged_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  return p;
}

TEST(StagedOutput, NothingLandsWithoutCommit) {
  const fs::path dir = Scratch("nocommit");
  {
    StagedOutput out(dir);
    out.WriteText("a.json", "{}");
  }
  // The folder it created is gone again; a folder that was there stays, emptied of its
  // staged files only.
  EXPECT_FALSE(fs::exists(dir));
  fs::create_directories(dir);
  std::ofstream(dir / "mine.txt") << "kept";
  {
    StagedOutput out(dir);
    out.WriteText("a.json", "{}");
  }
  ASSERT_TRUE(fs::exists(dir / "mine.txt"));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(StagedOutput, NestedFoldersItCreatedAreRemovedWithoutCommit) {
  const fs::path top = Scratch("nested");
  {
    StagedOutput out(top / "a" / "b");
    out.WriteText("x.json", "{}");
  }
  EXPECT_FALSE(fs::exists(top));
}

TEST(StagedOutput, CommitRenamesIntoPlace) {
  const fs::path dir = Scratch("commit");
  StagedOutput out(dir);
  out.WriteText("a.json", "{}");
  out.Commit();
  std::ifstream in(dir / "a.json");
  std::string s;
  in >> s;
  EXPECT_EQ(s, "{}");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
  fs::remove_all(dir);
}

TEST(StagedOutput, FolderThatIsAFileIsAnInputError) {
  const fs::path f = Scratch("file");
  std::ofstream(f) << "x";
  EXPECT_THROW(StagedOutput out(f), InputError);
  fs::remove(f);
}

}  // namespace
}  // namespace fzlmi

namespace fzlmi {
namespace {

std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// A set whose commit cannot complete lands not at all: the member that would have been
// written first is not there, and a file it would have replaced keeps its old content.
TEST(StagedOutput, ASetThatCannotBeCommittedLeavesNothing) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fzlmi_staged_set_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "report.md" / "inside");  // a folder in the way
  std::ofstream(dir / "certificate.json") << "old";
  {
    StagedOutput out(dir);
    out.WriteText("certificate.json", "new");
    out.WriteText("report.md", "# report");
    try {
      out.Commit();
      FAIL() << "expected InputError";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("report.md"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(Slurp(dir / "certificate.json"), "old");
  // Nothing staged or set aside is left behind.
  int entries = 0;
  for (const auto& d : std::filesystem::directory_iterator(dir)) entries += d.path().filename().string()[0] == '.' ? 100 : 1;
  EXPECT_EQ(entries, 2);  // certificate.json and the folder
  std::filesystem::remove_all(dir);
}

TEST(StagedOutput, ReplacesAnExistingSetWholeAndKeepsNoBackup) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("fzlmi_staged_replace_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "a.json") << "old a";
  {
    StagedOutput out(dir);
    out.WriteText("a.json", "new a");
    out.WriteText("b.json", "new b");
    out.Commit();
  }
  EXPECT_EQ(Slurp(dir / "a.json"), "new a");
  EXPECT_EQ(Slurp(dir / "b.json"), "new b");
  int entries = 0;
  for (const auto& d : std::filesystem::directory_iterator(dir)) entries += d.path().filename().string()[0] == '.' ? 100 : 1;
  EXPECT_EQ(entries, 2);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fzlmi
