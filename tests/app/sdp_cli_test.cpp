// `fzlmi sdp export`: the file is the design module's SPEC problem exactly, in SPEC's
// convention; bad flags exit 2 and leave no file.
#include <gtest/gtest.h>

#include <filesystem>

#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::lmi {
namespace {

namespace fs = std::filesystem;
using fzlmi::testing::CliResult;
using fzlmi::testing::RunCli;

class SdpCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("fzlmi_sdp_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

Eigen::MatrixXd Dense(const SdpBlock& b, int var) {
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(b.size, b.size);
  for (const auto& c : b.coefficients) {
    if (c.var == var) AccumulateCoefficient(b, c, 1.0, &m);
  }
  return m;
}

void ExpectSame(const SdpProblem& a, const SdpProblem& b) {
  ASSERT_EQ(a.num_vars, b.num_vars);
  ASSERT_EQ(a.blocks.size(), b.blocks.size());
  EXPECT_EQ(a.c, b.c);
  for (size_t k = 0; k < a.blocks.size(); ++k) {
    ASSERT_EQ(a.blocks[k].size, b.blocks[k].size);
    for (int v = 0; v <= a.num_vars; ++v) ASSERT_TRUE(Dense(a.blocks[k], v) == Dense(b.blocks[k], v)) << k << " " << v;
  }
}

TEST_F(SdpCli, ExportIsTheSpecFamilyExactly) {
  struct Case {
    const char* family;
    design::Condition cond;
    const char* grid;
    double scale;
  };
  for (const Case& c : {Case{"sf", design::Condition::kSf, "paper:5,2,2", 0.3},
                        Case{"ob57", design::Condition::kOb57, "paper:5,2,2", 1.0},
                        Case{"obd", design::Condition::kObd, "halton:3,20", 0.3}}) {
    SCOPED_TRACE(c.family);
    const fs::path f = dir_ / (std::string(c.family) + ".dat-s");
    CliResult r = RunCli({"sdp", "export", "--family", c.family, "--grid", c.grid, "--scale", std::to_string(c.scale),
                          "-o", f.string()});
    ASSERT_EQ(r.status, 0) << r.err;
    SdpProblem got = ReadSdpaFile(f);
    const design::LambdaSet set = design::MakeSpecGrid(design::ParseGridSpec(c.grid));
    const design::Gains gains = design::Gains::Paper(set.n);
    SdpProblem want = design::BuildSpecFamily(c.cond, set, gains, std::stod(std::to_string(c.scale)));
    ExpectSame(got, want);
    // SPEC's convention: c = (0, ..., 0, -1), the margin t last.
    const int n = set.n;
    EXPECT_EQ(got.num_vars, design::SpecNumVars(c.cond, n));
    Eigen::VectorXd e = Eigen::VectorXd::Zero(got.num_vars);
    e(got.num_vars - 1) = -1.0;
    EXPECT_EQ(got.c, e);
  }
}

TEST_F(SdpCli, ExportSfPaperSizes) {
  const fs::path f = dir_ / "sfS.dat-s";
  CliResult r = RunCli({"sdp", "export", "--family", "sf", "--grid", "paper:5,2,2", "-o", f.string(), "--kp", "20",
                        "--kd", "9"});
  ASSERT_EQ(r.status, 0) << r.err;
  SdpProblem p = ReadSdpaFile(f);
  EXPECT_EQ(p.num_vars, 11);            // n(2n+1) + 1, n = 2
  EXPECT_EQ(p.blocks.size(), 2u + 80u);  // P - tI, I - P, then N = 5*2^2*2^2 points
  EXPECT_EQ(p.blocks[0].size, 4);
  EXPECT_EQ(p.blocks[2].size, 6);
  design::Gains g = design::Gains::Paper(2);
  g.pd.col(0).setConstant(20.0);
  g.pd.col(1).setConstant(9.0);
  ExpectSame(p, design::BuildSpecFamily(design::Condition::kSf,
                                        design::MakeSpecGrid(design::ParseGridSpec("paper:5,2,2")), g, 1.0));
}

TEST_F(SdpCli, ExportBadFlagsExit2WithoutFile) {
  const fs::path f = dir_ / "bad.dat-s";
  const std::vector<std::vector<std::string>> bad = {
      {"--family", "xx", "--grid", "S"},
      {"--family", "sf", "--grid", "paper:0,1,1"},
      {"--family", "sf", "--grid", "halton:2,1000000000"},
      {"--family", "sf", "--grid", "S", "--scale", "nan"},
      {"--family", "sf", "--grid", "S", "--scale", "-1"},
      {"--family", "sf", "--grid", "S", "--kp", "inf"},
      {"--family", "sf", "--grid", "S", "--kp", "abc"},
      {"--grid", "S"},
  };
  for (auto args : bad) {
    args.insert(args.begin(), {"sdp", "export"});
    args.push_back("-o");
    args.push_back(f.string());
    CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << args[3] << ": " << r.err;
    EXPECT_FALSE(r.err.empty());
    EXPECT_FALSE(fs::exists(f));
  }
  CliResult r = RunCli({"sdp", "export", "--family", "sf", "--grid", "S", "-o", (dir_ / "no" / "x.dat-s").string()});
  EXPECT_EQ(r.status, 2);
}

}  // namespace
}  // namespace fzlmi::lmi
