// design::ReadCertifySetup: how the config's sections and the flags become the set a
// scaled-set condition is imposed on. Vertex mode is the default for the multi-affine sf and
// obd (issue 12 item 4: a grid proves nothing between its points), grid for ob57; a mode
// written in the config or given as a flag wins.
#include "fzlmi/design/certify_setup.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"

namespace fzlmi::design {
namespace {

std::string PaperConfig() {
  std::ifstream in(std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The paper's config without its `uncertainty_set.mode` line.
std::string WithoutMode() {
  const std::string text = std::regex_replace(PaperConfig(), std::regex("\\n  mode: grid[^\\n]*"), "");
  EXPECT_NE(text, PaperConfig());
  return text;
}

bool Noted(const CertifySetup& s, const std::string& what) {
  for (const auto& n : s.notes)
    if (n.find(what) != std::string::npos) return true;
  return false;
}

TEST(CertifySetup, VertexIsTheDefaultForTheMultiAffineConditions) {
  const io::Config cfg = io::Config::Parse(WithoutMode(), "no_mode.yaml");
  for (const char* condition : {"sf", "obd"}) {
    CertifyOverrides f;
    f.condition = condition;
    const CertifySetup s = ReadCertifySetup(cfg.Root(), f);
    EXPECT_EQ(s.mode, UncertaintyMode::kVertex) << condition;
    EXPECT_EQ(s.set.mode, UncertaintyMode::kVertex) << condition;
    EXPECT_TRUE(Noted(s, "uncertainty_set.mode not given: vertex")) << condition;
  }
  CertifyOverrides f;
  f.condition = "ob57";
  const CertifySetup s = ReadCertifySetup(cfg.Root(), f);
  EXPECT_EQ(s.mode, UncertaintyMode::kGrid);
  EXPECT_TRUE(Noted(s, "uncertainty_set.mode not given: grid"));
}

TEST(CertifySetup, AWrittenOrFlaggedModeWins) {
  // The shipped config writes `mode: grid`.
  const io::Config paper = io::Config::Parse(PaperConfig(), "paper.yaml");
  CertifyOverrides f;
  f.condition = "sf";
  CertifySetup s = ReadCertifySetup(paper.Root(), f);
  EXPECT_EQ(s.mode, UncertaintyMode::kGrid);
  EXPECT_FALSE(Noted(s, "uncertainty_set.mode not given"));
  // --mode over the config's default.
  const io::Config cfg = io::Config::Parse(WithoutMode(), "no_mode.yaml");
  f.mode = "grid";
  s = ReadCertifySetup(cfg.Root(), f);
  EXPECT_EQ(s.mode, UncertaintyMode::kGrid);
  f.mode = "simplex";
  try {
    ReadCertifySetup(cfg.Root(), f);
    ADD_FAILURE() << "--mode simplex was taken";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), "--mode: expected grid or vertex, got 'simplex'");
  }
}

}  // namespace
}  // namespace fzlmi::design
