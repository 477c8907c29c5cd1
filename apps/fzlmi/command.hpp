#pragma once
/// @file
/// Subcommands register themselves here (one file per subcommand under apps/fzlmi/),
/// so that main.cpp never changes when one is added.

#include <CLI/CLI.hpp>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "fzlmi/core/word_list.hpp"

namespace fzlmi::app {

/// Exit statuses shared by every subcommand.
enum ExitStatus : int {
  kExitOk = 0,         ///< success (certified, no violation, ...)
  kExitNegative = 1,   ///< the answer is "no" (not certified, a violation found)
  kExitBadInput = 2,   ///< bad config, file or flag
  kExitNumerical = 3,  ///< numerical failure
};

/// Adds a subcommand to `parent` and returns the function that runs it once parsed.
using CommandSetup = std::function<std::function<int()>(CLI::App& parent)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& CommandRegistry();

/// Static registration: `static fzlmi::app::RegisterCommand reg("simulate", SetupSimulate);`
struct RegisterCommand {
  RegisterCommand(std::string name, CommandSetup setup) {
    CommandRegistry().push_back({std::move(name), std::move(setup)});
  }
};

namespace internal {
inline std::string Shown(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}
}  // namespace internal

/// A flag's number: finite, in [lo, hi] (lo excluded when `lo_open`). CLI11's own Range and
/// PositiveNumber print double's bounds with 309 digits and call a non-number "not in
/// range"; this one says what was expected and what it got (CLI11 prefixes the flag).
inline CLI::Validator Number(double lo, double hi = std::numeric_limits<double>::infinity(), bool lo_open = false) {
  std::string want = "a finite number";
  if (std::isinf(hi)) want += lo_open ? " > " + internal::Shown(lo) : " >= " + internal::Shown(lo);
  else want += std::string(" in ") + (lo_open ? "(" : "[") + internal::Shown(lo) + ", " + internal::Shown(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        const char* b = text.c_str();
        char* end = nullptr;
        errno = 0;
        const double v = text.empty() ? 0.0 : std::strtod(b, &end);
        const bool parsed = !text.empty() && end && *end == '\0' && errno != ERANGE && std::isfinite(v);
        if (!parsed || v < lo || (lo_open && v == lo) || v > hi) return "expected " + want + ", got " + fzlmi::internal::QuotedText(text);
        return std::string();
      },
      want);
}

/// A flag's integer, in [lo, hi] (written in digits: 1e6 is not an integer here).
inline CLI::Validator Integer(long long lo, long long hi) {
  const std::string want = "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        long long v = 0;
        const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
        if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size() || v < lo || v > hi)
          return "expected " + want + ", got " + fzlmi::internal::QuotedText(text);
        return std::string();
      },
      want);
}

/// A flag that names one of `words`, bound to an enum: a CLI11 transformer that replaces the
/// word by the enum's value (so the option can be `add_option("--schur", options.schur)`), and
/// refuses any other text with "expected a, b or c, got 'text'" (CLI11 prefixes the flag).
template <class Enum>
CLI::Validator Choice(std::vector<std::pair<std::string, Enum>> words) {
  std::vector<std::string> names;
  for (const auto& w : words) names.push_back(w.first);
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        for (const auto& [word, value] : words)
          if (text == word) {
            text = std::to_string(static_cast<long long>(value));
            return std::string();
          }
        return fzlmi::internal::ExpectedWords(names, text);
      },
      fzlmi::internal::WordList(names));
}

/// A flag that must be one of `words` (kept as text, for the library to read).
inline CLI::Validator OneOf(std::vector<std::string> words) {
  return CLI::Validator(
      [=](std::string& text) -> std::string {
        for (const auto& w : words)
          if (text == w) return std::string();
        return fzlmi::internal::ExpectedWords(words, text);
      },
      fzlmi::internal::WordList(words));
}

/// True when standard error is a terminal (progress bars are shown only then).
bool StderrIsTerminal();

/// The command line as given, for reports: "fzlmi NAME POSITIONAL --flag value ...", every
/// option that was set, a flag without its value.
inline std::string RecordedCommand(const std::string& name, const std::string& positional, const CLI::App& cmd) {
  std::string s = "fzlmi " + name + " " + positional;
  for (const auto* opt : cmd.get_options()) {
    if (opt->count() == 0 || opt->get_lnames().empty() || opt->get_lnames()[0] == "help") continue;
    s += " --" + opt->get_lnames()[0];
    if (opt->get_expected_max() != 0)  // flags expect no value
      for (const auto& r : opt->results()) s += " " + r;
  }
  return s;
}

}  // namespace fzlmi::app
