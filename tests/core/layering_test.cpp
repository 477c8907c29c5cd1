// The layering of docs/architecture.md holds: the table under its diagram says which modules
// each module may include; every #include under include/fzlmi/<m>/, src/<m>/ and apps/ must
// name one of them (or <m> itself), in the public form "fzlmi/x/..." and the private form
// "x/..." (src/'s internal headers). The table must be a layer order (acyclic, closed under
// "includes what it includes") and list every module directory, so a new module cannot slip
// past it.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <functional>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "support/files.hpp"

namespace fzlmi {
namespace {
namespace fs = std::filesystem;

/// Module -> the modules it may include (itself not listed: always allowed).
using Layers = std::map<std::string, std::set<std::string>>;

std::string Trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t`");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t`");
  return s.substr(b, e - b + 1);
}

/// The markdown table headed "| module | may include |": one row per module, the second cell
/// a comma-separated list ("-" or empty: none). Problems go to `errors`.
Layers ParseLayerTable(const std::string& doc, std::vector<std::string>* errors) {
  Layers layers;
  std::istringstream in(doc);
  std::string line;
  bool header = false, rule = false;
  while (std::getline(in, line)) {
    if (!header) {
      header = std::regex_match(line, std::regex(R"(\s*\|\s*module\s*\|\s*may include\s*\|\s*)"));
      continue;
    }
    if (!rule) {  // the |---|---| line
      rule = true;
      continue;
    }
    if (Trim(line).empty() || Trim(line)[0] != '|') break;
    std::vector<std::string> cells;
    std::string cell;
    std::istringstream row(Trim(line).substr(1));
    while (std::getline(row, cell, '|')) cells.push_back(Trim(cell));
    if (cells.size() < 2 || cells[0].empty()) {
      errors->push_back("docs/architecture.md: a layer table row is not '| module | may include |': " + line);
      continue;
    }
    if (layers.count(cells[0])) errors->push_back("docs/architecture.md: module '" + cells[0] + "' listed twice");
    std::set<std::string>& allowed = layers[cells[0]];
    std::istringstream list(cells[1]);
    std::string m;
    while (std::getline(list, m, ',')) {
      m = Trim(m);
      if (!m.empty() && m != "-" && m != cells[0]) allowed.insert(m);
    }
  }
  if (layers.empty()) errors->push_back("docs/architecture.md: no table headed '| module | may include |'");
  return layers;
}

/// The table's problems: a module it allows that has no row, a cycle (names it), a module
/// that may include B but not what B may include (the table would hide a transitive include).
std::vector<std::string> CheckLayerOrder(const Layers& layers) {
  std::vector<std::string> errors;
  for (const auto& [m, allowed] : layers)
    for (const std::string& a : allowed)
      if (!layers.count(a)) errors.push_back("module '" + m + "' may include '" + a + "', which has no row");
  std::map<std::string, int> state;  // 0 unvisited, 1 on the path, 2 done
  std::vector<std::string> path;
  std::function<void(const std::string&)> visit = [&](const std::string& m) {
    state[m] = 1;
    path.push_back(m);
    for (const std::string& a : layers.at(m)) {
      if (!layers.count(a)) continue;
      if (state[a] == 1) {
        std::string cycle;
        for (auto it = std::find(path.begin(), path.end(), a); it != path.end(); ++it) cycle += *it + " -> ";
        errors.push_back("the layer table has a cycle: " + cycle + a);
      } else if (state[a] == 0) {
        visit(a);
      }
    }
    path.pop_back();
    state[m] = 2;
  };
  for (const auto& [m, allowed] : layers)
    if (state[m] == 0) visit(m);
  for (const auto& [m, allowed] : layers)
    for (const std::string& a : allowed) {
      if (!layers.count(a)) continue;
      for (const std::string& b : layers.at(a))
        if (b != m && !allowed.count(b))
          errors.push_back("module '" + m + "' may include '" + a + "', which may include '" + b + "', but '" + m +
                           "' may not");
    }
  return errors;
}

/// One violation per #include in `content` (the file `name` of `module`) that names a module
/// `module` may not include: "fzlmi/x/..." always names module x; "x/..." does when x is a
/// module of the table (src/'s private headers, e.g. "core/json_eigen.hpp").
std::vector<std::string> CheckIncludes(const std::string& module, const std::string& name, const std::string& content,
                                       const Layers& layers) {
  static const std::regex kInclude(R"(^\s*#\s*include\s*["<]([^">]+)[">])");
  static const std::regex kPublic(R"(^fzlmi/([A-Za-z0-9_]+)/)");
  static const std::regex kPrivate(R"(^([A-Za-z0-9_]+)/)");
  std::vector<std::string> violations;
  const auto row = layers.find(module);
  std::istringstream in(content);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    std::smatch inc, m;
    if (!std::regex_search(line, inc, kInclude)) continue;
    const std::string path = inc[1];
    std::string target;
    if (std::regex_search(path, m, kPublic)) {
      target = m[1];
    } else if (std::regex_search(path, m, kPrivate) && layers.count(m[1])) {
      target = m[1];
    } else {
      continue;  // the standard library, a dependency, or a header beside the file
    }
    if (target == module || (row != layers.end() && row->second.count(target))) continue;
    std::string allowed;
    if (row != layers.end())
      for (const std::string& a : row->second) allowed += (allowed.empty() ? "" : ", ") + a;
    violations.push_back(name + ":" + std::to_string(number) + ": #include \"" + path + "\": module '" + module +
                         "' may not include '" + target + "' (docs/architecture.md: it may include " +
                         (allowed.empty() ? std::string("nothing else") : allowed) + ")");
  }
  return violations;
}

Layers DocumentedLayers(std::vector<std::string>* errors) {
  const std::string doc = testing::Slurp(fs::path(FZLMI_SOURCE_DIR) / "docs" / "architecture.md");
  if (doc.empty()) errors->push_back("docs/architecture.md is missing");
  return ParseLayerTable(doc, errors);
}

TEST(Layering, TheTableIsALayerOrderOverEveryModule) {
  std::vector<std::string> errors;
  const Layers layers = DocumentedLayers(&errors);
  for (const std::string& e : CheckLayerOrder(layers)) errors.push_back(e);
  const fs::path root(FZLMI_SOURCE_DIR);
  for (const fs::path& parent : {root / "include" / "fzlmi", root / "src"})
    for (const auto& d : fs::directory_iterator(parent))
      if (d.is_directory() && !layers.count(d.path().filename().string()))
        errors.push_back(fs::relative(d.path(), root).string() + ": module '" + d.path().filename().string() +
                         "' is not in the layer table of docs/architecture.md");
  for (const auto& [m, allowed] : layers)
    if (m == "apps" ? !fs::is_directory(root / "apps")
                    : !fs::is_directory(root / "include" / "fzlmi" / m) && !fs::is_directory(root / "src" / m))
      errors.push_back("docs/architecture.md: module '" + m + "' has no directory");
  for (const std::string& e : errors) ADD_FAILURE() << e;
}

TEST(Layering, NoIncludeGoesUp) {
  std::vector<std::string> errors;
  const Layers layers = DocumentedLayers(&errors);
  ASSERT_TRUE(errors.empty()) << errors.front();
  const fs::path root(FZLMI_SOURCE_DIR);
  // (folder, module): each module's public and private folder, and the command line.
  std::vector<std::pair<fs::path, std::string>> trees = {{root / "apps", "apps"}};
  for (const fs::path& parent : {root / "include" / "fzlmi", root / "src"})
    for (const auto& d : fs::directory_iterator(parent))
      if (d.is_directory()) trees.emplace_back(d.path(), d.path().filename().string());
  int files = 0;
  for (const auto& [dir, module] : trees)
    for (const auto& f : fs::recursive_directory_iterator(dir)) {
      if (!f.is_regular_file()) continue;
      ++files;
      for (const std::string& v :
           CheckIncludes(module, fs::relative(f.path(), root).string(), testing::Slurp(f.path()), layers))
        ADD_FAILURE() << v;
    }
  EXPECT_GT(files, 100);  // the scan saw the tree, not an empty folder
}

// The checker itself: an upward include in a file is found and named, in both forms, and a
// table with a cycle or a hidden transitive include is refused.
TEST(Layering, TheCheckerFindsAnUpwardInclude) {
  std::vector<std::string> errors;
  const Layers layers = DocumentedLayers(&errors);
  ASSERT_TRUE(errors.empty()) << errors.front();
  const std::string robot_file =
      "#include \"fzlmi/robot/manipulator.hpp\"\n"
      "#include <Eigen/Core>\n"
      "#include \"fzlmi/core/error.hpp\"\n"
      "#include \"fzlmi/io/config.hpp\"\n"
      "// #include \"fzlmi/sim/scenario.hpp\" (a comment, not an include)\n"
      "  #  include \"sim/batch_kernel.hpp\"\n"
      "#include \"core/ball.hpp\"\n";
  const std::vector<std::string> v = CheckIncludes("robot", "src/robot/synthetic.cpp", robot_file, layers);
  ASSERT_EQ(v.size(), 2u) << ::testing::PrintToString(v);
  EXPECT_EQ(v[0].rfind("src/robot/synthetic.cpp:4: #include \"fzlmi/io/config.hpp\": module 'robot' may not include "
                       "'io'",
                       0),
            0u)
      << v[0];
  EXPECT_EQ(v[1].rfind("src/robot/synthetic.cpp:6: #include \"sim/batch_kernel.hpp\": module 'robot' may not include "
                       "'sim'",
                       0),
            0u)
      << v[1];
  // The same includes from a module above them pass.
  EXPECT_TRUE(CheckIncludes("design", "src/design/synthetic.cpp", robot_file, layers).empty());
  // A module the table does not know may include nothing but itself.
  EXPECT_EQ(CheckIncludes("newmodule", "src/newmodule/a.cpp", "#include \"fzlmi/core/error.hpp\"\n", layers).size(), 1u);

  // A synthetic table: a cycle, and a module that may include b but not b's c.
  std::vector<std::string> parse_errors;
  const Layers cyclic = ParseLayerTable(
      "text\n\n| module | may include |\n|---|---|\n| a | b |\n| b | `c` |\n| c | a, b |\n| d | - |\n\nmore\n",
      &parse_errors);
  ASSERT_TRUE(parse_errors.empty()) << parse_errors.front();
  ASSERT_EQ(cyclic.size(), 4u);
  EXPECT_TRUE(cyclic.at("d").empty());
  const std::vector<std::string> order = CheckLayerOrder(cyclic);
  bool cycle = false, hidden = false;
  for (const std::string& e : order) {
    cycle = cycle || e.find("cycle: a -> b -> c -> a") != std::string::npos;
    hidden = hidden || e.find("module 'a' may include 'b', which may include 'c', but 'a' may not") != std::string::npos;
  }
  EXPECT_TRUE(cycle) << ::testing::PrintToString(order);
  EXPECT_TRUE(hidden) << ::testing::PrintToString(order);
  EXPECT_TRUE(CheckLayerOrder(layers).empty());
}

}  // namespace
}  // namespace fzlmi
