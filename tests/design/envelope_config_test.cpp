// The envelope section (docs/config.md, envelope): the shipped example reads as written; every
// required bound missing, every inverted, non-finite or inconsistent box is an error naming
// the key (never a silent default).
#include <gtest/gtest.h>

#include <regex>

#include "support/errors.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/design/envelope_config.hpp"
#include "fzlmi/io/config.hpp"
#include "support/files.hpp"

namespace fzlmi::design {
namespace {

const char* kEnvelope = R"(envelope:
  position: {lower: [-0.5, -0.5], upper: [0.5, 0.5]}
  velocity: [4.0, 4.0]
  reference:
    class: set_point
    set_point: {lower: [-0.3, -0.3], upper: [0.3, 0.3]}
  initial:
    tracking_error: {lower: [-0.02, 0.0, -0.02, 0.0], upper: [0.02, 0.0, 0.02, 0.0]}
    estimation_error: {lower: [0.0, 0.0, 0.0, 0.0], upper: [0.0, 0.0, 0.0, 0.0]}
  parameters:
    masses: {lower: [0.98, 0.98], upper: [1.02, 1.02]}
    payload: [0.0, 0.05]
  disturbances:
    terms: tau_d
    tau_d:
      coulomb: {lower: [1.8, 0.9], upper: [2.2, 1.1]}
)";

OperatingEnvelope Read(const std::string& text) {
  const io::Config c = io::Config::Parse(text, "test.yaml");
  return ReadOperatingEnvelope(c.Root()["envelope"], robot::TwoLinkArmOptions());
}

std::string ErrorOf(const std::string& text) { return testing::InputErrorOf([&] { Read(text); }); }

TEST(EnvelopeConfig, ReadsEveryValue) {
  const OperatingEnvelope e = Read(kEnvelope);
  EXPECT_EQ(e.q_max(1), 0.5);
  EXPECT_EQ(e.qd_max(0), 4.0);
  EXPECT_EQ(e.reference, ReferenceClass::kSetPoint);
  EXPECT_EQ(e.r_min(0), -0.3);
  EXPECT_EQ(e.rd_max.norm(), 0.0);
  EXPECT_EQ(e.e0_max(2), 0.02);
  EXPECT_EQ(e.parameters.m1.lo, 0.98);
  EXPECT_EQ(e.parameters.m2.hi, 1.02);
  EXPECT_EQ(e.parameters.l1.lo, 1.0);  // lengths default to the robot's, exactly
  EXPECT_EQ(e.parameters.payload.hi, 0.05);
  EXPECT_EQ(e.parameters.uncertainty, robot::UncertaintySelection::kTauD);
  EXPECT_EQ(e.parameters.coulomb[1].lo, 0.9);
  EXPECT_EQ(e.parameters.viscous[0].lo, 1.0);  // the robot's tau_c coefficient, exactly
  EXPECT_EQ(e.AccelerationBound(), 0.0);
}

TEST(EnvelopeConfig, BoundedReferences) {
  std::string t = std::regex_replace(std::string(kEnvelope), std::regex("class: set_point\n    set_point:"),
                                     "class: bounded\n    velocity: [1.0, 2.0]\n    acceleration: [3.0, 4.0]\n    position:");
  const OperatingEnvelope e = Read(t);
  EXPECT_EQ(e.reference, ReferenceClass::kBounded);
  EXPECT_DOUBLE_EQ(e.AccelerationBound(), 5.0);
  EXPECT_EQ(e.rd_max(1), 2.0);
}

TEST(EnvelopeConfig, TheShippedExamplesRead) {
  for (const char* f : {"two_link_certified.yaml", "two_link_paper.yaml"}) {
    const io::Config c = io::Config::Load((std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / f).string());
    EXPECT_NO_THROW(ReadOperatingEnvelope(c.Root()["envelope"], robot::TwoLinkArmOptions())) << f;
  }
}

struct Bad {
  std::string pattern, replacement, expect;
};

TEST(EnvelopeConfig, EveryBadValueIsNamed) {
  const std::vector<Bad> cases = {
      {"  position: \\{lower: \\[-0.5, -0.5\\], upper: \\[0.5, 0.5\\]\\}\n", "", "envelope.position"},
      {"  velocity: \\[4.0, 4.0\\]\n", "", "envelope.velocity"},
      {"    class: set_point\n", "", "envelope.reference.class"},
      {"class: set_point", "class: sinusoid", "envelope.reference.class"},
      {"    set_point: .*\n", "", "envelope.reference.set_point"},
      {"    tracking_error: .*\n", "", "envelope.initial.tracking_error"},
      {"    estimation_error: .*\n", "", "envelope.initial.estimation_error"},
      {"upper: \\[0.5, 0.5\\]\\}", "upper: [0.5, -0.6]}", "inverted"},
      {"velocity: \\[4.0, 4.0\\]", "velocity: [4.0, .nan]", "envelope.velocity"},
      {"velocity: \\[4.0, 4.0\\]", "velocity: [4.0, 0.0]", "envelope.velocity"},
      {"velocity: \\[4.0, 4.0\\]", "velocity: [4.0]", "envelope.velocity"},
      {"upper: \\[0.3, 0.3\\]\\}", "upper: [0.7, 0.3]}", "not inside envelope.position"},
      {"    set_point: ", "    velocity: [1.0, 1.0]\n    set_point: ", "not a key of the set_point class"},
      {"payload: \\[0.0, 0.05\\]", "payload: [-0.1, 0.05]", "payload"},
      {"payload: \\[0.0, 0.05\\]", "payload: [0.1, 0.05]", "payload"},
      {"masses: \\{lower: \\[0.98, 0.98\\]", "masses: {lower: [0.0, 0.98]", "masses"},
      {"tracking_error: \\{lower: \\[-0.02, 0.0, -0.02, 0.0\\]", "tracking_error: {lower: [-0.02, 0.0, -0.02]",
       "envelope.initial.tracking_error.lower"},
      {"terms: tau_d", "terms: all", "envelope.disturbances.terms"},
  };
  for (const auto& c : cases) {
    const std::string t = std::regex_replace(std::string(kEnvelope), std::regex(c.pattern), c.replacement);
    ASSERT_NE(t, kEnvelope) << c.pattern;
    const std::string err = ErrorOf(t);
    EXPECT_NE(err.find(c.expect), std::string::npos) << c.pattern << " -> '" << err << "'";
    EXPECT_NE(err.find("test.yaml:"), std::string::npos) << err;  // FILE:LINE:COL
  }
}

}  // namespace
}  // namespace fzlmi::design
