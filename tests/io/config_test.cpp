#include "fzlmi/io/config.hpp"

#include <gtest/gtest.h>

#include "support/errors.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::io {
namespace {

std::string ErrorOf(const std::function<void()>& f) { return testing::InputErrorOf(f); }

TEST(Config, ReadsTypedValues) {
  const Config c = Config::Parse("a: 1.5\nb: [1, 2, 3]\nm: [[1, 2], [3, 4]]\ns: rk4\nsub:\n  k: 3\n", "t.yaml");
  const ConfigNode r = c.Root();
  EXPECT_DOUBLE_EQ(r.Number("a"), 1.5);
  EXPECT_EQ(r.Vector("b", 3).size(), 3);
  EXPECT_DOUBLE_EQ(r.Matrix("m", 2, 2)(1, 0), 3.0);
  EXPECT_EQ(r.Choice("s", {"rk4", "dopri5"}), "rk4");
  EXPECT_EQ(r["sub"].Integer("k"), 3);
  EXPECT_NO_THROW(c.RejectUnknownKeys());
}

TEST(Config, SkippedSectionsAreNotChecked) {
  const Config c = Config::Parse("a: 1\nother:\n  anything: [1, 2]\n  more: {x: 1}\n", "t.yaml");
  c.Root().Number("a");
  c.Root().Skip("other");
  EXPECT_NO_THROW(c.RejectUnknownKeys());
}

TEST(Config, KeysReadNormalisesListIndices) {
  const Config c = Config::Parse("a: [{x: 1}, {x: 2}]\nb: [1, 2]\n", "t.yaml");
  for (const auto& e : c.Root()["a"].Elements()) e.Number("x");
  c.Root().Vector("b");
  const std::vector<std::string> expected = {"a", "a[].x", "b"};
  EXPECT_EQ(c.KeysRead(), expected);
}

TEST(Config, MissingKeyNamesPath) {
  const Config c = Config::Parse("sub:\n  k: 3\n", "t.yaml");
  const std::string msg = ErrorOf([&] { c.Root()["sub"].Number("x"); });
  EXPECT_NE(msg.find("missing required key 'sub.x'"), std::string::npos) << msg;
}

TEST(Config, UnknownKeyIsReportedWithLine) {
  const Config c = Config::Parse("a: 1\nbogus: 2\n", "t.yaml");
  c.Root().Number("a");
  const std::string msg = ErrorOf([&] { c.RejectUnknownKeys(); });
  EXPECT_NE(msg.find("t.yaml:2:1: unknown key 'bogus'"), std::string::npos) << msg;
}

TEST(Config, RejectsNonFiniteAndWrongTypes) {
  const Config c = Config::Parse("a: .nan\nb: .inf\nc: hello\nd: [1, x]\ne: -1\n", "t.yaml");
  const ConfigNode r = c.Root();
  EXPECT_NE(ErrorOf([&] { r.Number("a"); }).find("finite"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Number("b"); }).find("finite"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Number("c"); }).find("expected a number"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Vector("d"); }).find("d[1]"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Positive("e"); }).find("must be > 0"), std::string::npos);
  EXPECT_NE(ErrorOf([&] { r.Vector("d", 3); }).find("expected 3 numbers"), std::string::npos);
}

TEST(Config, MalformedYamlHasLineAndColumn) {
  const std::string msg = ErrorOf([] { Config::Parse("a: [1, 2\nb: 3\n", "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("malformed YAML"), std::string::npos) << msg;
}

TEST(Config, UnreadableFile) {
  const std::string msg = ErrorOf([] { Config::Load("/nonexistent/dir/x.yaml"); });
  EXPECT_NE(msg.find("cannot read"), std::string::npos) << msg;
}

// Strictness (issue 15 item 7): a key written twice, a second document, quoted numbers and
// booleans other than plain true/false are errors with the exact one-line message.

TEST(ConfigStrict, AKeyWrittenTwiceIsAnError) {
  EXPECT_EQ(ErrorOf([] { Config::Parse("a:\n  b: 1\n  c: 2\n  b: 3\n", "t.yaml"); }),
            "t.yaml:4:3: key 'a.b' is written twice (first at line 2)");
  EXPECT_EQ(ErrorOf([] { Config::Parse("x: 1\nx: 1\n", "t.yaml"); }),
            "t.yaml:2:1: key 'x' is written twice (first at line 1)");
  // In a map inside a list, and a quoted spelling of the same key.
  EXPECT_EQ(ErrorOf([] { Config::Parse("l:\n  - {u: 1}\n  - {u: 1, 'u': 2}\n", "t.yaml"); }),
            "t.yaml:3:12: key 'l[1].u' is written twice (first at line 3)");
  // The same key in different maps is fine.
  EXPECT_EQ(ErrorOf([] { Config::Parse("a: {b: 1}\nc: {b: 2}\nl: [{u: 1}, {u: 2}]\n", "t.yaml"); }), "");
}

TEST(ConfigStrict, DeepNestingIsNamedAsSuch) {
  // yaml-cpp's own message for this is "bad file".
  const std::string deep = "a: " + std::string(5000, '[') + std::string(5000, ']') + "\n";
  const std::string e = ErrorOf([&] { Config::Parse(deep, "t.yaml"); });
  EXPECT_EQ(e.rfind("t.yaml:1:", 0), 0u) << e;
  EXPECT_NE(e.find("levels deep or more"), std::string::npos) << e;
  EXPECT_EQ(e.find("bad file"), std::string::npos) << e;
  // A config's few levels are fine.
  EXPECT_EQ(ErrorOf([] { Config::Parse("a: {b: {c: [[1, 2], [3]]}}\n", "t.yaml"); }), "");
}

// An alias inside its own anchor's node makes a cycle: an error naming it, never a stack
// overflow (the second input is the one the fuzz smoke found, crash-30e07c9a).
TEST(ConfigStrict, ARecursiveAliasIsAnErrorNotAStackOverflow) {
  for (const std::string& text : {std::string("a: &x [1, *x]\n"),
                                 std::string("a: [2& 2, {\273: .yan}]\nc: &x\n 1 }{d:e: *x\n")}) {
    const std::string e = ErrorOf([&] { Config::Parse(text, "t.yaml"); });
    EXPECT_EQ(e.rfind("t.yaml:", 0), 0u) << e;
  }
  const std::string e = ErrorOf([] { Config::Parse("a: &x [1, *x]\n", "t.yaml"); });
  EXPECT_NE(e.find("levels deep"), std::string::npos) << e;
}

TEST(ConfigStrict, ASecondDocumentIsAnErrorAtItsLine) {
  const std::string msg = "t.yaml:3:1: a second YAML document starts here (a config file holds one YAML document)";
  EXPECT_EQ(ErrorOf([] { Config::Parse("a: 1\nb: 2\n---\nc: 3\n", "t.yaml"); }), msg);
  // An empty trailing document (a lone '---', or one holding only a comment) is refused too.
  EXPECT_EQ(ErrorOf([] { Config::Parse("a: 1\nb: 2\n---\n", "t.yaml"); }), msg);
  EXPECT_EQ(ErrorOf([] { Config::Parse("a: 1\nb: 2\n---\n# more\n", "t.yaml"); }), msg);
  // A leading '---' and a closing '...' delimit the one document: accepted.
  EXPECT_EQ(ErrorOf([] { Config::Parse("---\na: 1\n...\n", "t.yaml").Root().Number("a"); }), "");
  // What follows is not parsed once a second document starts: still this error, not a syntax one.
  EXPECT_EQ(ErrorOf([] { Config::Parse("a: 1\nb: 2\n--- [\n", "t.yaml"); }), msg);
}

TEST(ConfigStrict, AQuotedNumberIsAnError) {
  const Config c = Config::Parse(
      "x: \"1.5\"\ny: '3'\nv: [1, \"2\"]\nm: [[1, 2], [3, '4']]\nt: !!str 5\nf: !!float 6\nn: 7\n", "t.yaml");
  const ConfigNode r = c.Root();
  EXPECT_EQ(ErrorOf([&] { r.Number("x"); }), "t.yaml:1:4: key 'x': expected a number, got the quoted string \"1.5\"");
  EXPECT_EQ(ErrorOf([&] { r.Positive("x"); }), "t.yaml:1:4: key 'x': expected a number, got the quoted string \"1.5\"");
  EXPECT_EQ(ErrorOf([&] { r.Integer("y"); }), "t.yaml:2:4: key 'y': expected an integer, got the quoted string \"3\"");
  EXPECT_EQ(ErrorOf([&] { r.Vector("v", 2); }), "t.yaml:3:8: key 'v[1]': expected a number, got the quoted string \"2\"");
  EXPECT_EQ(ErrorOf([&] { r.Matrix("m", 2, 2); }),
            "t.yaml:4:17: key 'm[1][1]': expected a number, got the quoted string \"4\"");
  EXPECT_EQ(ErrorOf([&] { r.Number("t"); }), "t.yaml:5:4: key 't': expected a number, got a value tagged !!str");
  EXPECT_DOUBLE_EQ(r.Number("f"), 6.0);
  EXPECT_EQ(r.Integer("n"), 7);
  // Strings may be quoted.
  EXPECT_EQ(Config::Parse("s: \"rk4\"\n", "t.yaml").Root().Choice("s", {"rk4", "dopri5"}), "rk4");
}

TEST(ConfigStrict, OnlyPlainTrueAndFalseAreBooleans) {
  const Config c = Config::Parse("a: true\nb: false\nc: yes\nd: \"true\"\ne: True\nf: off\ng: 1\n", "t.yaml");
  const ConfigNode r = c.Root();
  EXPECT_TRUE(r.Bool("a", false));
  EXPECT_FALSE(r.Bool("b", true));
  EXPECT_EQ(ErrorOf([&] { r.Bool("c", false); }), "t.yaml:3:4: key 'c': expected true or false, got 'yes'");
  EXPECT_EQ(ErrorOf([&] { r.Bool("d", false); }),
            "t.yaml:4:4: key 'd': expected true or false, got the quoted string \"true\"");
  EXPECT_EQ(ErrorOf([&] { r.Bool("e", false); }), "t.yaml:5:4: key 'e': expected true or false, got 'True'");
  EXPECT_EQ(ErrorOf([&] { r.Bool("f", false); }), "t.yaml:6:4: key 'f': expected true or false, got 'off'");
  EXPECT_EQ(ErrorOf([&] { r.Bool("g", false); }), "t.yaml:7:4: key 'g': expected true or false, got '1'");
}

}  // namespace
}  // namespace fzlmi::io
