#pragma once
// Files for tests: read a file whole, a fresh scratch folder, a variant of a config.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fzlmi::testing {

/// The whole file (binary), or "" when it cannot be read.
inline std::string Slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// An empty folder <tmp>/fzlmi_<prefix>_<pid>_<name>, created afresh.
inline std::filesystem::path Scratch(const std::string& prefix, const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path p = fs::temp_directory_path() / ("fzlmi_" + prefix + "_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

/// data/two_link_paper.yaml of the source tree.
inline std::filesystem::path PaperConfig() {
  return std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml";
}

/// `source` with every match of the regex `pattern` replaced, written to dir/variant.yaml.
inline std::filesystem::path Variant(const std::filesystem::path& source, const std::filesystem::path& dir,
                                     const std::string& pattern, const std::string& replacement) {
  const std::string text = std::regex_replace(Slurp(source), std::regex(pattern), replacement);
  const std::filesystem::path p = dir / "variant.yaml";
  std::ofstream(p) << text;
  return p;
}

}  // namespace fzlmi::testing
