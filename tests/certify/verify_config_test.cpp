// certify/verify_config: the `verify` section of a config for the scaled-set campaign:
// defaults derived from the scenario (section 5's x(0) +- (0.2 rad, 0.5 rad/s), ...), every key
// read, and every bad value an InputError naming its key.
#include "fzlmi/certify/verify_config.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fzlmi/io/scenario_config.hpp"
#include "support/errors.hpp"
#include "support/files.hpp"

namespace fzlmi::certify {
namespace {

const sim::Scenario& Paper() {
  static const sim::Scenario sc = io::ReadScenario(io::Config::Load(testing::PaperConfig().string()));
  return sc;
}

VerifySettings Read(const std::string& yaml) {
  return ReadVerifySettings(io::Config::Parse(yaml, "v.yaml"), Paper());
}
std::string ErrorOf(const std::string& yaml) {
  return testing::InputErrorOf([&] { Read(yaml); }, "(no error)");
}

std::vector<double> V(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

TEST(VerifyConfig, DefaultsComeFromTheScenario) {
  const VerifySettings s = Read("other: 1\n");  // no verify section
  EXPECT_EQ(s.runs, 1000);
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.t_end, 0.0);  // 0: the simulation's
  EXPECT_EQ(s.dt, 0.0);
  EXPECT_EQ(s.bounds, BoundForms::kCorrected);
  EXPECT_EQ(s.diagnostic_stride, 250);
  const auto& o = s.sampling;
  EXPECT_EQ(o.joints, 2);
  // x(0) = [0.5 2 -0.5 1] +- (0.2 rad, 0.5 rad/s).
  const std::vector<double> lo = {0.3, 1.5, -0.7, 0.5}, hi = {0.7, 2.5, -0.3, 1.5};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(o.state_lower(i), lo[i], 1e-15);
    EXPECT_NEAR(o.state_upper(i), hi[i], 1e-15);
  }
  // x(0) - x_hat(0) = [0 2 0 1] +- (0.05 rad, 0.5 rad/s).
  EXPECT_EQ(V(o.estimation_error_lower), (std::vector<double>{-0.05, 1.5, -0.05, 0.5}));
  EXPECT_EQ(V(o.estimation_error_upper), (std::vector<double>{0.05, 2.5, 0.05, 1.5}));
  EXPECT_EQ(V(o.setpoint_lower), (std::vector<double>{-1.5, -1.5}));
  EXPECT_EQ(V(o.setpoint_upper), (std::vector<double>{1.5, 1.5}));
  EXPECT_EQ(o.mass_tolerance, 0.05);
  EXPECT_EQ(o.length_tolerance, 0.05);
  EXPECT_EQ(V(o.masses), (std::vector<double>{Paper().robot.m1, Paper().robot.m2}));
  EXPECT_EQ(V(o.lengths), (std::vector<double>{Paper().robot.l1, Paper().robot.l2}));
  // DefaultVerifySettings is what an absent section gives.
  const VerifySettings d = DefaultVerifySettings(Paper());
  EXPECT_EQ(V(d.sampling.state_lower), V(o.state_lower));
  EXPECT_EQ(V(d.sampling.estimation_error_upper), V(o.estimation_error_upper));
  std::string why;
  EXPECT_TRUE(s.sampling.IsValid(&why)) << why;
}

TEST(VerifyConfig, ThePaperConfigSpellsOutTheDefaults) {
  // data/two_link_paper.yaml writes every default of the verify section out.
  const VerifySettings s = ReadVerifySettings(io::Config::Load(testing::PaperConfig().string()), Paper());
  const VerifySettings d = DefaultVerifySettings(Paper());
  EXPECT_EQ(s.runs, d.runs);
  EXPECT_EQ(s.seed, d.seed);
  EXPECT_TRUE(s.sampling.state_lower.isApprox(d.sampling.state_lower, 1e-15));
  EXPECT_TRUE(s.sampling.state_upper.isApprox(d.sampling.state_upper, 1e-15));
  EXPECT_EQ(V(s.sampling.estimation_error_lower), V(d.sampling.estimation_error_lower));
  EXPECT_EQ(V(s.sampling.setpoint_upper), V(d.sampling.setpoint_upper));
  EXPECT_EQ(s.sampling.frequency_min, d.sampling.frequency_min);
  EXPECT_EQ(s.sampling.frequency_max, d.sampling.frequency_max);
  EXPECT_EQ(s.sampling.acceleration_fraction_min, d.sampling.acceleration_fraction_min);
  EXPECT_EQ(s.sampling.setpoint_probability, d.sampling.setpoint_probability);
  EXPECT_EQ(s.sampling.uncertainty_cases, d.sampling.uncertainty_cases);
  EXPECT_EQ(s.sampling.mass_tolerance, d.sampling.mass_tolerance);
}

TEST(VerifyConfig, EveryKeyIsRead) {
  const VerifySettings s = Read(
      "verify:\n"
      "  runs: 50\n"
      "  seed: 7\n"
      "  t_end: 0.1\n"
      "  dt: 1.0e-3\n"
      "  bounds: printed\n"
      "  diagnostic_stride: 10\n"
      "  initial_state: {lower: [0, 0, 0, 0], upper: [0.1, 0.2, 0.3, 0.4]}\n"
      "  estimation_error: {lower: [-1, -1, -1, -1], upper: [1, 1, 1, 1]}\n"
      "  set_point: {lower: [-0.5, 0], upper: [0.5, 0]}\n"
      "  reference: {sinusoids: 0, acceleration_fraction: [0.1, 0.5], frequency: [1, 2], setpoint_probability: 1}\n"
      "  uncertainty_cases: [tau_c, both]\n"
      "  perturbation: {masses: 0.1, lengths: 0, coupling_extremes: false}\n");
  EXPECT_EQ(s.runs, 50);
  EXPECT_EQ(s.seed, 7u);
  EXPECT_EQ(s.t_end, 0.1);
  EXPECT_EQ(s.dt, 1e-3);
  EXPECT_EQ(s.bounds, BoundForms::kPrinted);
  EXPECT_EQ(s.diagnostic_stride, 10);
  const auto& o = s.sampling;
  EXPECT_EQ(V(o.state_upper), (std::vector<double>{0.1, 0.2, 0.3, 0.4}));
  EXPECT_EQ(V(o.estimation_error_lower), (std::vector<double>{-1, -1, -1, -1}));
  EXPECT_EQ(V(o.setpoint_lower), (std::vector<double>{-0.5, 0}));
  EXPECT_EQ(o.sinusoids, 0);
  EXPECT_EQ(o.acceleration_fraction_min, 0.1);
  EXPECT_EQ(o.acceleration_fraction_max, 0.5);
  EXPECT_EQ(o.frequency_min, 1.0);
  EXPECT_EQ(o.frequency_max, 2.0);
  EXPECT_EQ(o.setpoint_probability, 1.0);
  EXPECT_EQ(o.uncertainty_cases,
            (std::vector<robot::UncertaintySelection>{robot::UncertaintySelection::kTauC,
                                                      robot::UncertaintySelection::kBoth}));
  EXPECT_EQ(o.mass_tolerance, 0.1);
  EXPECT_EQ(o.length_tolerance, 0.0);
  EXPECT_FALSE(o.coupling_extremes);
  // Keys not given keep their defaults.
  const VerifySettings few = Read("verify:\n  seed: 0\n");
  EXPECT_EQ(few.seed, 0u);
  EXPECT_EQ(few.runs, 1000);
  EXPECT_EQ(few.sampling.frequency_max, 3.0);
}

TEST(VerifyConfig, BadValuesNameTheirKey) {
  struct Case {
    std::string yaml, want;
  };
  const std::vector<Case> cases = {
      {"verify: 3\n", "key 'verify': expected a map"},
      {"verify:\n  run: 5\n", "key 'verify.run': unknown key (known here: bounds, diagnostic_stride, dt, "
                              "estimation_error, initial_state, perturbation, reference, runs, seed, set_point, t_end, "
                              "uncertainty_cases)"},
      {"verify:\n  runs: 0\n", "key 'verify.runs': must be in [1, 1e8]"},
      {"verify:\n  runs: 100000001\n", "key 'verify.runs': must be in [1, 1e8]"},
      {"verify:\n  runs: 2.5\n", "key 'verify.runs': expected an integer"},
      {"verify:\n  seed: -1\n", "key 'verify.seed': must be >= 0"},
      {"verify:\n  t_end: -1\n", "key 'verify.t_end': must be >= 0"},
      {"verify:\n  bounds: exact\n", "key 'verify.bounds'"},
      {"verify:\n  diagnostic_stride: 0\n", "key 'verify.diagnostic_stride': must be an integer in [1, 1000000000]"},
      {"verify:\n  diagnostic_stride: 2000000000\n", "key 'verify.diagnostic_stride': must be an integer in [1, 1000000000]"},
      {"verify:\n  initial_state: {lower: [0, 0, 0], upper: [1, 1, 1]}\n",
       "key 'verify.initial_state.lower': expected 4 numbers, got 3"},
      {"verify:\n  initial_state: {lower: [0, 0, 0, 0], upper: [1, 1, -1, 1]}\n",
       "key 'verify.initial_state': an upper end is below its lower end"},
      {"verify:\n  set_point: {lower: [0, 0], upper: [1, 1], middle: [0, 0]}\n",
       "key 'verify.set_point.middle': unknown key (known here: lower, upper)"},
      {"verify:\n  set_point: {lower: [0, 0]}\n", "verify.set_point.upper"},
      {"verify:\n  reference: {sinusoids: 2}\n",
       "key 'verify.reference.sinusoids': must be 0 or 1 (the simulator's tracking reference has one sinusoid per "
       "joint)"},
      {"verify:\n  reference: {frequency: [2, 1]}\n",
       "key 'verify.reference.frequency': expected [min, max] with min <= max"},
      {"verify:\n  reference: {frequency: [0, 1]}\n", "key 'verify.reference.frequency': frequencies must be > 0"},
      {"verify:\n  reference: {acceleration_fraction: [0.5, 1.5]}\n",
       "key 'verify.reference.acceleration_fraction': must lie in [0, 1]"},
      {"verify:\n  reference: {setpoint_probability: 1.5}\n",
       "key 'verify.reference.setpoint_probability': must be in [0, 1]"},
      {"verify:\n  reference: {phase: 1}\n", "key 'verify.reference.phase': unknown key"},
      {"verify:\n  uncertainty_cases: []\n", "key 'verify.uncertainty_cases': needs at least one case"},
      {"verify:\n  uncertainty_cases: [none, tau_x]\n",
       "key 'verify.uncertainty_cases[1]': expected none, tau_d, tau_c or both"},
      {"verify:\n  perturbation: {masses: 1.0}\n",
       "key 'verify.perturbation.masses': a relative tolerance must be < 1"},
      {"verify:\n  perturbation: {lengths: -0.1}\n", "key 'verify.perturbation.lengths': must be >= 0"},
      {"verify:\n  perturbation: {coupling_extremes: 3}\n", "key 'verify.perturbation.coupling_extremes'"},
  };
  for (const auto& c : cases) {
    const std::string e = ErrorOf(c.yaml);
    EXPECT_EQ(e.rfind("v.yaml:", 0), 0u) << c.yaml << " -> " << e;
    EXPECT_NE(e.find(c.want), std::string::npos) << c.yaml << " -> " << e;
  }
}

}  // namespace
}  // namespace fzlmi::certify
