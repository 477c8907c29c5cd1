// design::ReadEnvelopeSetup and ResolveCondition: how the config's envelope sections and the
// flags become what CertifyEnvelope is asked.
#include "fzlmi/design/envelope_setup.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>

#include "fzlmi/io/config.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"

namespace fzlmi::design {
namespace {

std::string Certified() {
  return testing::Slurp(std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / "two_link_certified.yaml");
}

io::Config Parse(const std::string& text) { return io::Config::Parse(text, "cfg.yaml"); }

TEST(EnvelopeSetup, TheConditionIsTheFlagsThenTheConfigsThenByTheEnvelope) {
  const io::Config shipped = Parse(Certified());  // certify.condition: sf_envelope
  EXPECT_EQ(ResolveCondition(shipped.Root(), ""), "sf_envelope");
  EXPECT_EQ(ResolveCondition(shipped.Root(), "ob_envelope"), "ob_envelope");
  const std::string unnamed = std::regex_replace(Certified(), std::regex("\\n  condition: sf_envelope"), "");
  ASSERT_NE(unnamed, Certified());
  EXPECT_EQ(ResolveCondition(Parse(unnamed).Root(), ""), "ob_envelope");  // an envelope: its condition
  const io::Config paper = io::Config::Load(testing::PaperConfig().string());
  EXPECT_EQ(ResolveCondition(paper.Root(), ""), "obd");  // no envelope, no condition
  EXPECT_NE(testing::InputErrorOf([] {
              ResolveCondition(Parse("certify:\n  condition: ob_everywhere\n").Root(), "");
            }).find("certify.condition"),
            std::string::npos);
}

TEST(EnvelopeSetup, TheShippedConfigAndItsOverrides) {
  const io::Config cfg = Parse(Certified());
  const EnvelopeSetup s = ReadEnvelopeSetup(cfg.Root(), EnvelopeOverrides{});
  EXPECT_EQ(s.options.loop, EnvelopeLoop::kStateFeedback);
  EXPECT_EQ(s.options.scale, 1.0);
  EXPECT_EQ(s.options.enclosure.cells_per_joint, 12);
  EXPECT_EQ(s.options.enclosure.relative_gap, 0.02);
  EXPECT_EQ(s.options.margin_quantities.size(), 3u);
  EXPECT_TRUE(s.fits);
  EnvelopeOverrides ov;
  ov.condition = "ob_envelope";
  ov.scale = 0.5;
  ov.no_margins = true;
  ov.no_fits = true;
  const EnvelopeSetup o = ReadEnvelopeSetup(Parse(Certified()).Root(), ov);
  EXPECT_EQ(o.options.loop, EnvelopeLoop::kObserver);
  EXPECT_EQ(o.options.scale, 0.5);
  EXPECT_TRUE(o.options.margin_quantities.empty());
  EXPECT_FALSE(o.fits);
  // The sections a certificate's digest covers.
  EXPECT_EQ(CertifiedSections(), (std::vector<std::string>{"controller", "envelope", "fuzzy", "robot"}));
}

TEST(EnvelopeSetup, BadValuesNameTheirKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"enclosure: {cells_per_joint: 12, relative_gap: 0.02}", "enclosure: {cells_per_joint: 65, relative_gap: 0.02}"},
      {"enclosure: {cells_per_joint: 12, relative_gap: 0.02}", "enclosure: {cells_per_joint: 12, relative_gap: 1.5}"},
      {"margin_bisections: 4", "margin_bisections: -1"},
  };
  const std::vector<std::string> keys = {"certify.enclosure.cells_per_joint", "certify.enclosure.relative_gap",
                                         "certify.margin_bisections"};
  for (size_t k = 0; k < cases.size(); ++k) {
    std::string text = Certified();
    const auto at = text.find(cases[k].first);
    ASSERT_NE(at, std::string::npos) << cases[k].first;
    text.replace(at, cases[k].first.size(), cases[k].second);
    const std::string e = testing::InputErrorOf([&] { ReadEnvelopeSetup(Parse(text).Root(), EnvelopeOverrides{}); });
    EXPECT_NE(e.find(keys[k]), std::string::npos) << e;
  }
  EXPECT_EQ(testing::InputErrorOf([] {
              EnvelopeOverrides f;
              f.condition = "obd";
              ReadEnvelopeSetup(Parse(Certified()).Root(), f);
            }),
            "condition 'obd' is not an envelope condition (ob_envelope, sf_envelope)");
}

}  // namespace
}  // namespace fzlmi::design
