// The digest a certificate is bound to: SHA-256 against FIPS 180-4's test vectors, and the
// canonical text it is taken of: blind to comments, key order, spacing and the spelling of
// numbers, sensitive to every value (and to a quoted number, which is a string).
#include <gtest/gtest.h>

#include "fzlmi/io/config.hpp"
#include "fzlmi/io/digest.hpp"

namespace fzlmi::io {
namespace {

TEST(Sha256, FipsVectors) {
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

std::string Canon(const std::string& yaml) {
  return Config::Parse(yaml, "t.yaml").CanonicalText({"robot", "controller", "envelope"});
}

TEST(CanonicalText, BlindToFormSensitiveToValues) {
  const std::string a = "robot: {masses: [1.0, 1.0], model: two_link}\ncontroller:\n  f_M: 2\n  g_m: 0.5\n";
  const std::string b = "# a comment\ncontroller:\n  g_m: 5e-1    # spelled otherwise\n  f_M: 2.000\nrobot:\n  model: two_link\n  masses:\n    - 1\n    - 1.0\n";
  EXPECT_EQ(Canon(a), Canon(b));
  EXPECT_EQ(Sha256Hex(Canon(a)), Sha256Hex(Canon(b)));
  EXPECT_NE(Canon(a), Canon("robot: {masses: [1.0, 1.01], model: two_link}\ncontroller:\n  f_M: 2\n  g_m: 0.5\n"));
  EXPECT_NE(Canon(a), Canon("robot: {masses: [1.0, 1.0], model: two_link}\ncontroller:\n  f_M: '2'\n  g_m: 0.5\n"));
  EXPECT_NE(Canon(a), Canon("robot: {masses: [1.0, 1.0], model: two_link}\ncontroller:\n  f_M: 2\n  g_m: 0.5\n  extra: 1\n"));
  // Sections not listed do not count; an absent listed one is null.
  EXPECT_EQ(Canon(a), Canon(a + "verify: {runs: 5}\n"));
  EXPECT_NE(Canon(a).find("\"envelope\":null"), std::string::npos);
}

}  // namespace
}  // namespace fzlmi::io
