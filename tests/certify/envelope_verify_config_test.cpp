// certify/envelope_verify_config: the `verify` section for an envelope certificate: its keys
// read, the scaled-set campaign's keys refused with the reason, unknown keys and bad values
// InputErrors naming the key.
#include "fzlmi/certify/envelope_verify_config.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/errors.hpp"
#include "support/files.hpp"

namespace fzlmi::certify {
namespace {

EnvelopeVerifySettings Read(const std::string& yaml) {
  return ReadEnvelopeVerifySettings(io::Config::Parse(yaml, "e.yaml").Root());
}
std::string ErrorOf(const std::string& yaml) { return testing::InputErrorOf([&] { Read(yaml); }, "(no error)"); }

TEST(EnvelopeVerifyConfig, AbsentSectionGivesTheDefaults) {
  const EnvelopeVerifySettings s = Read("robot: {}\n");
  const EnvelopeVerifySettings d;
  EXPECT_EQ(s.runs, 1000);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.t_end, 0.0);
  EXPECT_EQ(s.dt, 0.0);
  EXPECT_EQ(s.tolerance, 1e-9);
  EXPECT_EQ(s.sampling.frequency_min, d.sampling.frequency_min);
  EXPECT_EQ(s.sampling.frequency_max, d.sampling.frequency_max);
  EXPECT_EQ(s.sampling.amplitude_fraction_min, d.sampling.amplitude_fraction_min);
  EXPECT_EQ(s.sampling.amplitude_fraction_max, d.sampling.amplitude_fraction_max);
}

TEST(EnvelopeVerifyConfig, EveryKeyIsRead) {
  const EnvelopeVerifySettings s = Read(
      "verify:\n"
      "  runs: 12\n"
      "  seed: 0\n"
      "  t_end: 0.2\n"
      "  dt: 5.0e-5\n"
      "  tolerance: 1.0e-6\n"
      "  reference_frequency: [0.5, 4]\n"
      "  amplitude_fraction: [0.25, 0.75]\n");
  EXPECT_EQ(s.runs, 12);
  EXPECT_EQ(s.seed, 0u);
  EXPECT_EQ(s.t_end, 0.2);
  EXPECT_EQ(s.dt, 5e-5);
  EXPECT_EQ(s.tolerance, 1e-6);
  EXPECT_EQ(s.sampling.frequency_min, 0.5);
  EXPECT_EQ(s.sampling.frequency_max, 4.0);
  EXPECT_EQ(s.sampling.amplitude_fraction_min, 0.25);
  EXPECT_EQ(s.sampling.amplitude_fraction_max, 0.75);
  // A single frequency and the full amplitude are allowed.
  const EnvelopeVerifySettings edge = Read("verify: {reference_frequency: [3, 3], amplitude_fraction: [1, 1]}\n");
  EXPECT_EQ(edge.sampling.frequency_min, 3.0);
  EXPECT_EQ(edge.sampling.amplitude_fraction_min, 1.0);
}

TEST(EnvelopeVerifyConfig, TheScaledSetCampaignsKeysAreRefusedWithTheReason) {
  for (const std::string key : {"initial_state", "estimation_error", "set_point", "reference", "uncertainty_cases",
                                "perturbation", "bounds", "diagnostic_stride"}) {
    const std::string e = ErrorOf("verify:\n  " + key + ": 1\n");
    EXPECT_EQ(e.rfind("e.yaml:", 0), 0u) << e;
    EXPECT_NE(e.find("key 'verify." + key +
                     "': not used for an envelope certificate: its runs are drawn from the certificate's envelope "
                     "only (remove the key; docs/verification.md, \"Envelope certificates\")"),
              std::string::npos)
        << e;
  }
  // The paper config's verify section is the scaled-set campaign's: refused here.
  const std::string paper = testing::InputErrorOf(
      [] { ReadEnvelopeVerifySettings(io::Config::Load(testing::PaperConfig().string()).Root()); });
  EXPECT_NE(paper.find("not used for an envelope certificate"), std::string::npos) << paper;
}

TEST(EnvelopeVerifyConfig, BadValuesNameTheirKey) {
  struct Case {
    std::string yaml, want;
  };
  const std::vector<Case> cases = {
      {"verify: [1, 2]\n", "key 'verify': expected a map"},
      {"verify:\n  runz: 3\n",
       "key 'verify.runz': unknown key (known here: amplitude_fraction, dt, reference_frequency, runs, seed, t_end, "
       "tolerance)"},
      {"verify:\n  runs: 0\n", "key 'verify.runs': must be in [1, 1e8]"},
      {"verify:\n  seed: -3\n", "key 'verify.seed': must be >= 0"},
      {"verify:\n  dt: -1.0e-4\n", "key 'verify.dt': must be >= 0"},
      {"verify:\n  tolerance: 1\n", "key 'verify.tolerance': must be < 1 (a relative tolerance)"},
      {"verify:\n  tolerance: -1\n", "key 'verify.tolerance': must be >= 0"},
      {"verify:\n  reference_frequency: [4, 2]\n",
       "key 'verify.reference_frequency': expected [min, max] with min <= max"},
      {"verify:\n  reference_frequency: [0, 2]\n", "key 'verify.reference_frequency': frequencies must be > 0"},
      {"verify:\n  reference_frequency: [1, 2, 3]\n", "key 'verify.reference_frequency': expected 2 numbers, got 3"},
      {"verify:\n  amplitude_fraction: [0, 1]\n", "key 'verify.amplitude_fraction': must lie in (0, 1]"},
      {"verify:\n  amplitude_fraction: [0.5, 1.5]\n", "key 'verify.amplitude_fraction': must lie in (0, 1]"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf(c.yaml);
    EXPECT_EQ(e.rfind("e.yaml:", 0), 0u) << c.yaml << " -> " << e;
    EXPECT_NE(e.find(c.want), std::string::npos) << c.yaml << " -> " << e;
  }
}

}  // namespace
}  // namespace fzlmi::certify
