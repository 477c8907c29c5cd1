#pragma once
/// @file
/// The one form of "expected a, b or c, got 'text'": what every Parse... of a typed word
/// (design::ParseVerdict, design::ParseCondition, ...) and the command line's Choice and OneOf
/// (apps/fzlmi/command.hpp) say of a word that is not one of theirs. Header-only, in
/// `internal`: the library and the command line each compile it (not part of the API).

#include <string>
#include <vector>

namespace fzlmi::internal {

/// "a", "a or b", "a, b or c".
inline std::string WordList(const std::vector<std::string>& words) {
  std::string s;
  for (std::size_t k = 0; k < words.size(); ++k) {
    if (k > 0) s += k + 1 == words.size() ? " or " : ", ";
    s += words[k];
  }
  return s;
}

/// `text` in single quotes, cut to its first 40 characters and "..." when longer (a
/// message stays one readable line whatever it was given).
inline std::string QuotedText(const std::string& text) {
  std::string s = "'";
  s += text.size() > 40 ? text.substr(0, 40) + "..." : text;
  s += "'";
  return s;
}

/// "expected a, b or c, got 'text'".
inline std::string ExpectedWords(const std::vector<std::string>& words, const std::string& text) {
  return "expected " + WordList(words) + ", got " + QuotedText(text);
}

}  // namespace fzlmi::internal
