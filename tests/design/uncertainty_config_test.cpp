// The configured uncertainty set with per-joint bounds [g_m,i, g_M,i] (paper-notes 8):
// d_i = 1/g-hat_i in [1/g_M,i, 1/g_m,i], g*_i in [g_m,i, g_M,i] (bounds source), Assumption 2
// per joint, and the shared bounds exactly as before.
#include "fzlmi/design/uncertainty_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::design {
namespace {

std::unique_ptr<robot::Manipulator> PaperArm() {
  const io::Config c = io::Config::Parse("robot: {model: two_link, masses: [1, 1], lengths: [1, 1]}\n", "arm.yaml");
  return io::ReadManipulator(c.Root()["robot"]);
}

UncertaintySetConfig ModelConfig() {
  UncertaintySetConfig cfg;
  cfg.coupling_source = CouplingSource::kModel;
  cfg.q_min = Eigen::Vector2d(0.0, 0.0);
  cfg.q_max = Eigen::Vector2d(M_PI, 0.0);
  cfg.coupling_samples = 9;
  cfg.eps0 = Eigen::Vector2d(0.1, 0.1);
  return cfg;
}

UncertaintySetConfig BoundsConfig() {
  UncertaintySetConfig cfg;
  cfg.coupling_source = CouplingSource::kBounds;
  cfg.h_min = -1.0;
  cfg.h_max = 1.0;
  cfg.coupling_samples = 3;
  cfg.eps0 = Eigen::Vector2d(0.1, 0.1);
  return cfg;
}

// The range of each d_i and g*_i over the set's points.
struct Ranges {
  Eigen::Vector2d d_min = Eigen::Vector2d::Constant(1e300), d_max = Eigen::Vector2d::Constant(-1e300);
  Eigen::Vector2d g_min = Eigen::Vector2d::Constant(1e300), g_max = Eigen::Vector2d::Constant(-1e300);
  std::set<double> d2_values;
};
Ranges RangesOf(const LambdaSet& s) {
  Ranges r;
  for (const auto& p : s.points) {
    r.d_min = r.d_min.cwiseMin(Eigen::Vector2d(p.d));
    r.d_max = r.d_max.cwiseMax(Eigen::Vector2d(p.d));
    r.g_min = r.g_min.cwiseMin(Eigen::Vector2d(p.g_star));
    r.g_max = r.g_max.cwiseMax(Eigen::Vector2d(p.g_star));
    r.d2_values.insert(p.d(1));
  }
  return r;
}

const Eigen::Vector2d kLower(0.5, 1.0), kUpper(1.0, 2.0);  // around g_11 in [0.5, 1], g_22 in [1, 2]

TEST(ConfiguredSet, EachJointsInverseGainSpansItsOwnBox) {
  const auto arm = PaperArm();
  ModelCheck check;
  const LambdaSet s = BuildConfiguredSet(ModelConfig(), 2, arm.get(), kLower, kUpper, 1, &check);
  EXPECT_EQ(s.points.size(), 9u * 9u * 9u);
  const Ranges r = RangesOf(s);
  EXPECT_EQ(r.d_min, Eigen::Vector2d(1.0, 0.5));  // 1 / g_M,i
  EXPECT_EQ(r.d_max, Eigen::Vector2d(2.0, 1.0));  // 1 / g_m,i
  EXPECT_TRUE(check.violations.empty());           // the arm's g_ii lie in these boxes
  EXPECT_NE(s.description.find("d_1 in [1, 2], d_2 in [0.5, 1]"), std::string::npos) << s.description;
  // The shared box [0.5, 2] would give every d_i in [0.5, 2].
  const Ranges h = RangesOf(BuildConfiguredSet(ModelConfig(), 2, arm.get(), 0.5, 2.0, 1, nullptr));
  EXPECT_EQ(h.d_min, Eigen::Vector2d(0.5, 0.5));
  EXPECT_EQ(h.d_max, Eigen::Vector2d(2.0, 2.0));
  // Random samples stay in each joint's range.
  const Ranges rr = RangesOf(RandomConfiguredSet(ModelConfig(), 2, arm.get(), kLower, kUpper, 500, 3));
  EXPECT_GE(rr.d_min(0), 1.0);
  EXPECT_LE(rr.d_max(0), 2.0);
  EXPECT_GE(rr.d_min(1), 0.5);
  EXPECT_LE(rr.d_max(1), 1.0);
}

TEST(ConfiguredSet, SharedBoundsGivenPerJointAreTheScalarSetExactly) {
  const auto arm = PaperArm();
  for (const UncertaintySetConfig& cfg : {ModelConfig(), BoundsConfig()}) {
    const LambdaSet a = BuildConfiguredSet(cfg, 2, arm.get(), 0.5, 2.5, 2, nullptr);
    const LambdaSet b = BuildConfiguredSet(cfg, 2, arm.get(), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(2.5, 2.5), 2, nullptr);
    ASSERT_EQ(a.points.size(), b.points.size());
    for (size_t k = 0; k < a.points.size(); ++k) {
      ASSERT_EQ(a.points[k].d, b.points[k].d) << k;
      ASSERT_EQ(a.points[k].g_star, b.points[k].g_star) << k;
      ASSERT_EQ(a.points[k].H, b.points[k].H) << k;
    }
    EXPECT_EQ(a.description, b.description);
    const LambdaSet ra = RandomConfiguredSet(cfg, 2, arm.get(), 0.5, 2.5, 50, 9);
    const LambdaSet rb = RandomConfiguredSet(cfg, 2, arm.get(), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(2.5, 2.5), 50, 9);
    for (size_t k = 0; k < ra.points.size(); ++k) ASSERT_EQ(ra.points[k].coords, rb.points[k].coords) << k;
  }
}

TEST(ConfiguredSet, AssumptionTwoIsCheckedAgainstEachJointsBounds) {
  const auto arm = PaperArm();
  ModelCheck check;
  // g_22 reaches 2 > g_M,2 = 1.8, g_11 goes down to 0.5 < g_m,1 = 0.6; the hull [0.6, 1.8]
  // would flag both too, but joint 1's upper 1.0 and joint 2's lower 1.0 are met.
  BuildConfiguredSet(ModelConfig(), 2, arm.get(), Eigen::Vector2d(0.6, 1.0), Eigen::Vector2d(1.0, 1.8), 1, &check);
  ASSERT_EQ(check.violations.size(), 2u);
  EXPECT_NE(check.violations[0].find("g_11(q) = 0.5 < g_m,1 = 0.6"), std::string::npos) << check.violations[0];
  EXPECT_NE(check.violations[1].find("g_22(q) = 2 > g_M,2 = 1.8"), std::string::npos) << check.violations[1];
  // Joint 2's box [1.1, 2]: g_22 = 1 < 1.1 is a violation the shared bounds [0.5, 2] do not see.
  check = ModelCheck();
  BuildConfiguredSet(ModelConfig(), 2, arm.get(), Eigen::Vector2d(0.5, 1.1), Eigen::Vector2d(1.0, 2.0), 1, &check);
  ASSERT_EQ(check.violations.size(), 1u);
  EXPECT_NE(check.violations[0].find("g_22(q) = 1 < g_m,2 = 1.1"), std::string::npos) << check.violations[0];
  check = ModelCheck();
  BuildConfiguredSet(ModelConfig(), 2, arm.get(), 0.5, 2.0, 1, &check);
  EXPECT_TRUE(check.violations.empty());
}

TEST(ConfiguredSet, AFixedEstimateHasOneInverseGain) {
  const auto arm = PaperArm();
  const LambdaSet s =
      BuildConfiguredSet(ModelConfig(), 2, arm.get(), Eigen::Vector2d(0.5, 1.5), Eigen::Vector2d(1.0, 1.5), 1, nullptr);
  EXPECT_EQ(s.points.size(), 9u * 9u * 3u);  // d_2 has one value
  const Ranges r = RangesOf(s);
  ASSERT_EQ(r.d2_values.size(), 1u);
  EXPECT_EQ(*r.d2_values.begin(), 1.0 / 1.5);
  // The bounds source: g*_2 has its one value too.
  const LambdaSet b =
      BuildConfiguredSet(BoundsConfig(), 2, arm.get(), Eigen::Vector2d(0.5, 1.5), Eigen::Vector2d(1.0, 1.5), 1, nullptr);
  const Ranges rb = RangesOf(b);
  EXPECT_EQ(rb.g_min(1), 1.5);
  EXPECT_EQ(rb.g_max(1), 1.5);
  EXPECT_EQ(rb.g_min(0), 0.5);
  EXPECT_EQ(rb.g_max(0), 1.0);
}

TEST(ConfiguredSet, BadBoundsAreRefused) {
  const auto arm = PaperArm();
  EXPECT_THROW(BuildConfiguredSet(ModelConfig(), 2, arm.get(), Eigen::Vector2d(0.5, 1.5), Eigen::Vector2d(1.0, 1.4), 1,
                                  nullptr),
               InputError);
  EXPECT_THROW(BuildConfiguredSet(ModelConfig(), 2, arm.get(), Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector2d(1, 1), 1,
                                  nullptr),
               InputError);
  EXPECT_THROW(RandomConfiguredSet(ModelConfig(), 2, arm.get(), Eigen::Vector2d(0.0, 0.5), Eigen::Vector2d(1, 1), 5, 1),
               InputError);
  EXPECT_THROW(BuildConfiguredSet(ModelConfig(), 2, arm.get(), 2.5, 0.5, 1, nullptr), InputError);
}

// The point count is known before any point is made: it is exactly the size of the set built
// (both coupling sources, refined too), and a config asking for more than the limit is
// refused at uncertainty_set.coupling.samples, with the count.
TEST(ConfiguredSet, PointCountIsKnownUpFrontAndBounded) {
  const auto arm = PaperArm();
  for (UncertaintySetConfig cfg : {ModelConfig(), BoundsConfig()}) {
    for (int refine : {1, 2}) {
      const LambdaSet s = BuildConfiguredSet(cfg, 2, arm.get(), kLower, kUpper, refine, nullptr);
      EXPECT_EQ(ConfiguredSetPointCount(cfg, 2, refine), static_cast<long double>(s.points.size()))
          << ToString(cfg.coupling_source) << " refine " << refine;
    }
  }
  const std::string big =
      "uncertainty_set:\n"
      "  coupling: {source: model, q_min: [0, 0], q_max: [3, 3], samples: 10000}\n"
      "  approximation_error: {source: given, eps0: [0.1, 0.1], samples: 3}\n"
      "  inverse_gain_samples: 3\n";
  const io::Config c = io::Config::Parse(big, "big.yaml");
  try {
    ReadUncertaintySetConfig(c.Root()["uncertainty_set"], 2);
    FAIL() << "not refused";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind("big.yaml:2:", 0), 0u) << m;
    EXPECT_NE(m.find("uncertainty_set.coupling.samples"), std::string::npos) << m;
    EXPECT_NE(m.find("8.1e+09 points"), std::string::npos) << m;
  }
  // Within the limit, the re-check's refinement is bounded too.
  const std::string refined =
      "uncertainty_set:\n"
      "  coupling: {source: model, q_min: [0, 0], q_max: [3, 3], samples: 100}\n"
      "  approximation_error: {source: given, eps0: [0.1, 0.1], samples: 3}\n"
      "  inverse_gain_samples: 3\n"
      "  recheck: {refine: 16}\n";
  const io::Config r = io::Config::Parse(refined, "refined.yaml");
  EXPECT_THROW(ReadUncertaintySetConfig(r.Root()["uncertainty_set"], 2), InputError);
}

}  // namespace
}  // namespace fzlmi::design
