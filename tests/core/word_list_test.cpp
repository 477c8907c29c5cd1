// fzlmi/core/word_list.hpp: the one "expected a, b or c, got 'text'" of every Parse... and of
// the command line's Choice and OneOf.
#include "fzlmi/core/word_list.hpp"

#include <gtest/gtest.h>

#include <string>

namespace fzlmi::internal {
namespace {

TEST(WordList, ListsOneTwoAndMoreWords) {
  EXPECT_EQ(WordList({}), "");
  EXPECT_EQ(WordList({"a"}), "a");
  EXPECT_EQ(WordList({"a", "b"}), "a or b");
  EXPECT_EQ(WordList({"a", "b", "c"}), "a, b or c");
  EXPECT_EQ(WordList({"sf", "ob57", "obd", "ob_envelope"}), "sf, ob57, obd or ob_envelope");
}

TEST(WordList, QuotesAndCutsALongText) {
  EXPECT_EQ(QuotedText(""), "''");
  EXPECT_EQ(QuotedText("x"), "'x'");
  const std::string forty(40, 'y');
  EXPECT_EQ(QuotedText(forty), "'" + forty + "'");
  EXPECT_EQ(QuotedText(forty + "zz"), "'" + forty + "...'");
}

TEST(WordList, SaysWhatWasExpectedAndWhatCame) {
  EXPECT_EQ(ExpectedWords({"certified", "not_certified", "scaled_diagnostic"}, "x"),
            "expected certified, not_certified or scaled_diagnostic, got 'x'");
  EXPECT_EQ(ExpectedWords({"grid", "vertex"}, "Grid"), "expected grid or vertex, got 'Grid'");
}

}  // namespace
}  // namespace fzlmi::internal
