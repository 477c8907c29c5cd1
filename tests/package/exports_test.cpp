// The shared library exports its public API only (issue 15 item 4): what a header under
// include/fzlmi declares is exported; what only a private header under src/ declares is not
// (include/fzlmi/core/export.hpp). Read from the built library with nm, as a consumer's
// linker sees it.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Demangled names of the dynamic symbols the library defines.
std::vector<std::string> ExportedSymbols(const std::string& library) {
  const std::string command = "nm -D -C --defined-only '" + library + "' 2>/dev/null";
  std::vector<std::string> out;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return out;
  char line[8192];
  while (std::fgets(line, sizeof line, pipe)) {
    std::string s(line);
    if (!s.empty() && s.back() == '\n') s.pop_back();
    // "<address> <type> <name>"
    const size_t a = s.find(' '), b = a == std::string::npos ? a : s.find(' ', a + 1);
    if (b != std::string::npos) out.push_back(s.substr(b + 1));
  }
  pclose(pipe);
  return out;
}

std::set<std::string> WordsOf(const std::string& text) {
  std::set<std::string> words;
  static const std::regex word(R"([A-Za-z_][A-Za-z0-9_]*)");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), word); it != std::sregex_iterator(); ++it)
    words.insert(it->str());
  return words;
}

// Classes and free functions that only private headers (src/**/*.hpp) declare.
std::set<std::string> PrivateNames(const fs::path& root) {
  std::string public_text;
  for (const auto& e : fs::recursive_directory_iterator(root / "include" / "fzlmi"))
    if (e.is_regular_file()) public_text += Slurp(e.path());
  const std::set<std::string> public_words = WordsOf(public_text);
  static const std::regex type(R"(^(?:class|struct)\s+([A-Za-z_]\w*))");
  static const std::regex function(R"(^[A-Za-z_][\w:<>,]*(?:\s+[\w:<>,]+)*[\s\*&]+([A-Z]\w*)\()");
  std::set<std::string> names;
  for (const auto& e : fs::recursive_directory_iterator(root / "src")) {
    if (!e.is_regular_file() || e.path().extension() != ".hpp") continue;
    std::istringstream in(Slurp(e.path()));
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (std::regex_search(line, m, type) || std::regex_search(line, m, function))
        if (!public_words.count(m[1].str())) names.insert(m[1].str());
    }
  }
  return names;
}

// The exported symbols that name one of `names` as a class or a function.
std::vector<std::string> Leaks(const std::vector<std::string>& symbols, const std::set<std::string>& names) {
  std::vector<std::string> leaks;
  for (const auto& s : symbols) {
    if (s.find("fzlmi::") == std::string::npos) continue;
    for (const auto& n : names)
      if (s.find("::" + n + "(") != std::string::npos || s.find("::" + n + "::") != std::string::npos ||
          s.find("::" + n + "<") != std::string::npos) {
        leaks.push_back(s);
        break;
      }
  }
  return leaks;
}

TEST(Exports, OnlyThePublicApiIsExported) {
  const std::vector<std::string> symbols = ExportedSymbols(FZLMI_SHARED_LIBRARY);
  ASSERT_FALSE(symbols.empty()) << "nm read nothing from " << FZLMI_SHARED_LIBRARY;
  // The public API is there.
  for (const char* api : {"fzlmi::design::Certify(", "fzlmi::lmi::BarrierSolver::Solve(", "fzlmi::io::Config::Load(",
                          "fzlmi::design::DecideCertificateStatus(", "typeinfo for fzlmi::InputError"}) {
    bool found = false;
    for (const auto& s : symbols) found = found || s.rfind(api, 0) == 0;
    EXPECT_TRUE(found) << api << " is not exported";
  }
  // The private units are not.
  const std::set<std::string> names = PrivateNames(FZLMI_SOURCE_DIR);
  for (const auto& leak : Leaks(symbols, names)) ADD_FAILURE() << "exported but private: " << leak;
}

TEST(Exports, TheCheckFindsAPrivateSymbol) {
  // The private names include the interior-point engine and the ball type; a symbol of
  // either would be reported (the check cannot pass vacuously).
  const std::set<std::string> names = PrivateNames(FZLMI_SOURCE_DIR);
  EXPECT_TRUE(names.count("PdEngine"));
  EXPECT_TRUE(names.count("SupAbs"));
  EXPECT_EQ(Leaks({"fzlmi::lmi::internal::PdEngine::RunPrimalDual()", "fzlmi::design::Certify(int)"}, names).size(),
            1u);
}

}  // namespace
