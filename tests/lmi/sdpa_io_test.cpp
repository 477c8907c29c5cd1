// SDPA sparse reading/writing: the format as SDPA documents it, exact round trips, and every
// kind of malformed input rejected with FILE:LINE:COL.
#include "fzlmi/lmi/sdpa_io.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <unistd.h>

#include "support/errors.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/lmi/random_sdp.hpp"

namespace fzlmi::lmi {
namespace {

using ::testing::HasSubstr;

/// The full symmetric matrix of coefficient `var` on block b (zero when absent).
Eigen::MatrixXd Coef(const SdpProblem& p, int b, int var) {
  const SdpBlock& blk = p.blocks[b];
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(blk.size, blk.size);
  for (const BlockCoefficient& c : blk.coefficients) {
    if (c.var == var) AccumulateCoefficient(blk, c, 1.0, &m);
  }
  return m;
}

void ExpectSameProblem(const SdpProblem& a, const SdpProblem& b) {
  ASSERT_EQ(a.num_vars, b.num_vars);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  EXPECT_EQ(a.c, b.c);  // exact
  for (size_t k = 0; k < a.blocks.size(); ++k) {
    ASSERT_EQ(a.blocks[k].size, b.blocks[k].size);
    ASSERT_EQ(a.blocks[k].diagonal, b.blocks[k].diagonal);
    for (int v = 0; v <= a.num_vars; ++v) {
      EXPECT_TRUE(Coef(a, static_cast<int>(k), v) == Coef(b, static_cast<int>(k), v)) << "block " << k << " var " << v;
    }
  }
}

std::string ErrorOf(const std::string& text) { return testing::InputErrorOf([&] { ParseSdpa(text, "bad.dat-s"); }, "(no error)"); }

// The example of the SDPA manual (sparse format), with its title and "= name" comments.
constexpr const char* kManualExample = R"("Example 1: mDim = 3, nBLOCK = 1, {2}"
   3  =  mDIM
   1  =  nBOLCK
   2  = bLOCKsTRUCT
{48, -8, 20}
0 1 1 1 -11
0 1 2 2 23
1 1 1 1 10
1 1 1 2 4
2 1 2 2 -8
3 1 1 2 -8
3 1 2 2 -2
)";

TEST(SdpaIo, ReadsTheManualExample) {
  SdpProblem p = ParseSdpa(kManualExample, "example");
  ASSERT_EQ(p.num_vars, 3);
  ASSERT_EQ(p.blocks.size(), 1u);
  EXPECT_EQ(p.blocks[0].size, 2);
  EXPECT_FALSE(p.blocks[0].diagonal);
  EXPECT_EQ(p.c, Eigen::Vector3d(48, -8, 20));
  Eigen::Matrix2d f0, f1, f3;
  f0 << -11, 0, 0, 23;
  f1 << 10, 4, 4, 0;
  f3 << 0, -8, -8, -2;
  EXPECT_EQ(Coef(p, 0, 0), Eigen::MatrixXd(f0));
  EXPECT_EQ(Coef(p, 0, 1), Eigen::MatrixXd(f1));
  EXPECT_EQ(Coef(p, 0, 3), Eigen::MatrixXd(f3));
}

TEST(SdpaIo, SeparatorsBracesParenthesesAndLowerTriangle) {
  const std::string text =
      "* a star comment\n\n2 3\n(2, -3, 1)\n{1.5,-2.5e0}\n"
      "1 1 2 1 +0.5\n"   // lower triangle: mirrored
      "1 2 3 3 2\n"      // diagonal block
      "2 3 1 1 1D+01\n"  // Fortran exponent
      "0 2 1 1 0\n";     // explicit zero: dropped
  SdpProblem p = ParseSdpa(text, "t");
  ASSERT_EQ(p.blocks.size(), 3u);
  EXPECT_TRUE(p.blocks[1].diagonal);
  EXPECT_EQ(p.blocks[1].size, 3);
  EXPECT_EQ(p.c(1), -2.5);
  EXPECT_EQ(Coef(p, 0, 1)(0, 1), 0.5);
  EXPECT_EQ(Coef(p, 0, 1)(1, 0), 0.5);
  EXPECT_EQ(Coef(p, 1, 1)(2, 2), 2.0);
  EXPECT_EQ(Coef(p, 2, 2)(0, 0), 10.0);
  for (const auto& c : p.blocks[1].coefficients) EXPECT_NE(c.var, 0);  // the zero was dropped
  // Diagonal blocks store triplets on the diagonal only.
  for (const auto& c : p.blocks[1].coefficients) {
    EXPECT_FALSE(c.IsDense());
    for (const auto& e : c.entries) EXPECT_EQ(e.row, e.col);
  }
}

TEST(SdpaIo, DenseOrSparseByFill) {
  // Block of size 10 (55 upper entries): 20 entries -> dense, 2 entries -> triplets.
  std::string text = "2\n1\n10\n1 1\n";
  for (int i = 1; i <= 10; ++i) {
    for (int j = i; j <= i + 1 && j <= 10; ++j) text += "1 1 " + std::to_string(i) + " " + std::to_string(j) + " 1\n";
  }
  text += "2 1 1 1 1\n2 1 3 7 2\n";
  SdpProblem p = ParseSdpa(text, "t");
  ASSERT_EQ(p.blocks[0].coefficients.size(), 2u);
  EXPECT_TRUE(p.blocks[0].coefficients[0].IsDense());
  EXPECT_FALSE(p.blocks[0].coefficients[1].IsDense());
  EXPECT_EQ(p.blocks[0].coefficients[1].entries.size(), 2u);
}

TEST(SdpaIo, RoundTripIsExact) {
  for (auto kind : {RandomSdpOptions::Kind::kFeasible, RandomSdpOptions::Kind::kInfeasible,
                    RandomSdpOptions::Kind::kUnbounded}) {
    RandomSdpOptions o;
    o.kind = kind;
    o.num_vars = 7;
    o.num_blocks = 15;
    o.max_block_size = 9;
    o.diagonal_fraction = 0.3;
    o.seed = 42;
    o.scale = 1.0 / 3.0;  // values with full 53-bit mantissas
    SdpProblem p = GenerateRandomSdp(o).problem;
    const std::string text = FormatSdpa(p, "random\ntitle");
    SdpProblem q = ParseSdpa(text, "rt");
    ExpectSameProblem(p, q);
    EXPECT_EQ(FormatSdpa(q, "random\ntitle"), text);
  }
}

TEST(SdpaIo, FastAndGeneralEntryPathsReadTheSame) {
  // The reader takes plain entry lines ("1 2 3 4 -0.5") by a fast path and every other form
  // by the general one: rewriting every other entry line of a written file into forms only
  // the general path reads (a '+' sign, a Fortran exponent, braces and commas, CR LF, form
  // feeds) must give the same problem, bit for bit.
  RandomSdpOptions o;
  o.num_vars = 6;
  o.num_blocks = 40;
  o.max_block_size = 7;
  o.diagonal_fraction = 0.3;
  o.seed = 7;
  o.scale = 1.0 / 3.0;
  const SdpProblem p = GenerateRandomSdp(o).problem;
  const std::string text = FormatSdpa(p, "fast and general");
  std::istringstream in(text);
  std::string line, mixed;
  int entry = 0;
  bool header = true;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::vector<std::string> w;
    for (std::string t; ls >> t;) w.push_back(t);
    if (header && w.size() == 5 && line[0] != '"' && line.find('=') == std::string::npos &&
        (w[0] == "0" || w[0] == "1")) {
      header = false;  // the first entry line (matno 0 or 1)
    }
    if (!header && w.size() == 5) {
      std::string v = w[4];
      switch (entry++ % 6) {
        case 0: line = "+" + w[0] + " " + w[1] + " " + w[2] + " " + w[3] + " +" + v; break;
        case 1: {
          const size_t e = v.find('e');
          if (e != std::string::npos) v[e] = 'D';
          line = w[0] + "\t" + w[1] + " " + w[2] + " " + w[3] + " " + v;
          break;
        }
        case 2: line = "{" + w[0] + ", " + w[1] + ", " + w[2] + ", " + w[3] + ", " + v + "}"; break;
        case 3: line = w[0] + " " + w[1] + " " + w[2] + " " + w[3] + " " + v + "\r"; break;
        case 4: line = "\f" + line; break;
        default: break;  // as written: the fast path
      }
    }
    mixed += line + "\n";
  }
  ASSERT_GT(entry, 100);
  const SdpProblem a = ParseSdpa(text, "plain");
  const SdpProblem b = ParseSdpa(mixed, "mixed");
  ExpectSameProblem(a, b);
  EXPECT_EQ(FormatSdpa(a, "t"), FormatSdpa(b, "t"));
  ExpectSameProblem(p, a);
}

TEST(SdpaIo, ReadsEverySdplibProblemAndRoundTrips) {
  const std::filesystem::path dir = std::filesystem::path(FZLMI_SHARED_DIR) / "sdplib";
  if (!std::filesystem::is_directory(dir)) GTEST_SKIP() << "no " << dir;
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".dat-s") continue;
    SCOPED_TRACE(e.path().string());
    SdpProblem p = ReadSdpaFile(e.path());
    std::string why;
    EXPECT_TRUE(IsWellFormed(p, &why)) << why;
    ExpectSameProblem(p, ParseSdpa(FormatSdpa(p), "rt"));
    ++n;
  }
  EXPECT_EQ(n, 32);
}

TEST(SdpaIo, Control1Structure) {
  const std::filesystem::path f = std::filesystem::path(FZLMI_SHARED_DIR) / "sdplib" / "control1.dat-s";
  if (!std::filesystem::exists(f)) GTEST_SKIP() << "no " << f;
  SdpProblem p = ReadSdpaFile(f);
  EXPECT_EQ(p.num_vars, 21);
  ASSERT_EQ(p.blocks.size(), 2u);
  EXPECT_EQ(p.blocks[0].size, 10);
  EXPECT_EQ(p.blocks[1].size, 5);
  EXPECT_EQ(p.c(20), -1.0);
}

TEST(SdpaIo, MissingFileOrDirectoryIsNamed) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path();
  try {
    ReadSdpaFile(dir);
    FAIL() << "a directory was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr(": is a directory"));
  }
  try {
    ReadSdpaFile(dir / "fzlmi_no_such_problem.dat-s");
    FAIL() << "a missing file was read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fzlmi_no_such_problem.dat-s: no such file"));
  }
}

struct BadCase {
  const char* text;
  const char* where;
  const char* what;
};

TEST(SdpaIo, MalformedInputNamesLineAndColumn) {
  const BadCase cases[] = {
      {"", "bad.dat-s:1:1", "unexpected end of file"},
      {"\"title only\n", "bad.dat-s:1:1", "unexpected end of file"},
      {"x\n1\n1\n1\n", "bad.dat-s:1:1", "expected an integer"},
      {"2.5\n1\n1\n1 1\n", "bad.dat-s:1:1", "expected an integer"},
      {"0\n1\n1\n\n", "bad.dat-s:1:1", "m must be >= 1"},
      {"-3\n1\n1\n1\n", "bad.dat-s:1:1", "m must be >= 1"},
      {"1\n0\n1\n1\n", "bad.dat-s:2:1", "number of blocks must be >= 1"},
      {"1\n1\n0\n1\n", "bad.dat-s:3:1", "is zero"},
      {"999999999\n1\n1\n1\n", "bad.dat-s:1:1", "more than the file can hold"},
      {"1\n99999999\n1\n1\n", "bad.dat-s:2:1", "more than the file can hold"},
      {"1\n2\n10000 20000\n1\n", "bad.dat-s:3:7", "too large"},
      {"99999999999999999999999\n", "bad.dat-s:1:1", "out of range"},
      {"2\n1\n2\n1\n", "bad.dat-s:4:2", "unexpected end of file"},
      {"1\n1\n2\n1 2\n", "bad.dat-s:4:3", "after the 1 entries"},
      {"1\n1\n2\nnan\n", "bad.dat-s:4:1", "not finite"},
      {"1\n1\n2\n1e999\n", "bad.dat-s:4:1", "overflows"},
      {"1\n1\n2\n1\n1 1 1 1 inf\n", "bad.dat-s:5:9", "not finite"},
      {"1\n1\n2\n1\n1 1 1 1 abc\n", "bad.dat-s:5:9", "expected a number"},
      {"1\n1\n2\n1\n1 1 1 1\n", "bad.dat-s:5:7", "found 4"},
      {"1\n1\n2\n1\n1 1 1 1 1 1\n", "bad.dat-s:5:11", "found 6"},
      {"1\n1\n2\n1\n2 1 1 1 1\n", "bad.dat-s:5:1", "matrix number 2 out of range"},
      {"1\n1\n2\n1\n-1 1 1 1 1\n", "bad.dat-s:5:1", "matrix number -1 out of range"},
      {"1\n1\n2\n1\n1 2 1 1 1\n", "bad.dat-s:5:3", "block number 2 out of range"},
      {"1\n1\n2\n1\n1 1 3 1 1\n", "bad.dat-s:5:5", "row index 3 out of range"},
      {"1\n1\n2\n1\n1 1 1 0 1\n", "bad.dat-s:5:7", "column index 0 out of range"},
      {"1\n1\n-2\n1\n1 1 1 2 1\n", "bad.dat-s:5:5", "off-diagonal entry (1, 2) in diagonal block 1"},
      {"1\n1\n2\n1\n1 1 1 2 1\n1 1 2 1 1\n", "bad.dat-s:6:1", "already given at line 5"},
      {"1\n1\n2\n1\n1 1 1 1 1\n1 1 1 1 1\n", "bad.dat-s:6:1", "duplicate entry"},
      {"1\n1\n2\n1\n1 1 1.0 1 1\n", "bad.dat-s:5:5", "expected an integer"},
  };
  for (const BadCase& c : cases) {
    const std::string msg = ErrorOf(c.text);
    EXPECT_THAT(msg, HasSubstr(c.where)) << "input: " << c.text;
    EXPECT_THAT(msg, HasSubstr(c.what)) << "input: " << c.text;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(SdpaIo, TruncatedFilesAreErrorsNeverCrashes) {
  const std::string full = FormatSdpa(GenerateRandomSdp(RandomSdpOptions()).problem);
  // Every prefix that cuts the header is an error; every prefix is either an error or a
  // problem with fewer entries (a cut at a line end), never a crash.
  for (size_t len = 0; len < full.size(); len += 7) {
    const std::string cut = full.substr(0, len);
    try {
      SdpProblem p = ParseSdpa(cut, "cut");
      std::string why;
      EXPECT_TRUE(IsWellFormed(p, &why)) << why;
    } catch (const InputError& e) {
      EXPECT_THAT(std::string(e.what()), HasSubstr("cut:"));
    }
  }
}

TEST(SdpaIo, MutatedFilesAreErrorsOrValidProblemsNeverCrashes) {
  RandomSdpOptions o;
  o.num_blocks = 6;
  const std::string full = FormatSdpa(GenerateRandomSdp(o).problem, "mutate me");
  const std::string alphabet = "0123456789-+.eE,{}() \n\t\"*=xnaif";
  std::mt19937_64 g(2024);
  int errors = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string t = full;
    const int edits = 1 + static_cast<int>(g() % 4);
    for (int k = 0; k < edits; ++k) {
      const size_t pos = g() % t.size();
      switch (g() % 3) {
        case 0: t[pos] = alphabet[g() % alphabet.size()]; break;
        case 1: t.erase(pos, 1 + g() % 8); break;
        default: t = t.substr(0, pos) + std::string(1, alphabet[g() % alphabet.size()]) + t.substr(pos); break;
      }
      if (t.empty()) t.push_back('x');
    }
    try {
      SdpProblem p = ParseSdpa(t, "m");
      std::string why;
      EXPECT_TRUE(IsWellFormed(p, &why)) << why;
    } catch (const InputError& e) {
      ++errors;
      EXPECT_EQ(std::string(e.what()).rfind("m:", 0), 0u) << e.what();
    }
  }
  EXPECT_GT(errors, 1000);  // most mutations are caught
}

TEST(SdpaIo, WriterRejectsIllFormedProblems) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = Eigen::VectorXd::Ones(1);
  SdpBlock b;
  b.size = 2;
  BlockCoefficient c;
  c.var = 2;  // out of range
  c.entries.push_back({0, 0, 1.0});
  b.coefficients.push_back(c);
  p.blocks.push_back(b);
  EXPECT_THROW(FormatSdpa(p), InputError);
  p.blocks[0].coefficients[0].var = 1;
  p.blocks[0].coefficients[0].entries[0].value = std::nan("");
  EXPECT_THROW(FormatSdpa(p), InputError);
  p.blocks[0].coefficients[0].entries[0] = {1, 0, 1.0};  // below the diagonal
  EXPECT_THROW(FormatSdpa(p), InputError);
}

TEST(SdpaIo, WriteIsAtomic) {
  // One folder per process: two test runs (two build folders) on one machine must not share it.
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("fzlmi_sdpa_io_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto f = dir / "p.dat-s";
  SdpProblem p = GenerateRandomSdp(RandomSdpOptions()).problem;
  WriteSdpaFile(p, f);
  ExpectSameProblem(p, ReadSdpaFile(f));
  EXPECT_THROW(WriteSdpaFile(p, dir / "no" / "such" / "p.dat-s"), InputError);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace fzlmi::lmi
