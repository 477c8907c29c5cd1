// The minimax fit of the fuzzy g-hat_ii to the model (design/approximation_fit.hpp).
#include "fzlmi/design/approximation_fit.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/fuzzy_config.hpp"
#include "fzlmi/io/robot_config.hpp"

namespace fzlmi::design {
namespace {

std::unique_ptr<robot::Manipulator> PaperArm() {
  const io::Config c = io::Config::Parse("robot: {model: two_link, masses: [1, 1], lengths: [1, 1]}\n", "arm.yaml");
  return io::ReadManipulator(c.Root()["robot"]);
}

fuzzy::FuzzyRuleBases Bases(const std::string& fuzzy_yaml) {
  const io::Config c = io::Config::Parse(fuzzy_yaml, "fuzzy.yaml");
  return fuzzy::FuzzyRuleBases(io::ReadFuzzyRuleBases(c.Root().Find("fuzzy"), 2));
}

// One set per position: the normalised basis is the constant 1, so the fit is the
// Chebyshev constant (max + min) / 2 with error (max - min) / 2.
const char* kOneRule =
    "fuzzy: {sets: {position: {centers: [0], widths: [1]}}, g_inputs: [[q1, q2], [q1, q2]]}\n";
const char* kPaperRules = "fuzzy: {}\n";  // three sets per variable, 9 rules per g_ii

ApproximationFitOptions Options(double q1_max, double q2_lo, double q2_hi, int samples) {
  ApproximationFitOptions o;
  o.q_min = Eigen::Vector2d(0.0, q2_lo);
  o.q_max = Eigen::Vector2d(q1_max, q2_hi);
  o.samples = samples;
  o.recheck_refine = 4;
  o.g_m = 0.5;
  o.g_M = 2.5;
  return o;
}

// The section-5 arm: g11 = 1 / (2 - cos^2 d), g22 = 2 / (2 - cos^2 d), d = q1 - q2.
TEST(ApproximationFit, OneRuleIsTheChebyshevConstant) {
  const auto arm = PaperArm();
  const auto bases = Bases(kOneRule);
  // q1 in [0, pi] with 17 samples holds d = 0, pi/2, pi: g11 in [0.5, 1], g22 in [1, 2].
  const ApproximationErrorReport r = FitApproximationError(*arm, bases, Options(M_PI, 0.0, 0.0, 17));
  EXPECT_EQ(r.source, ApproximationSource::kFitted);
  EXPECT_EQ(r.fit_points, 17);
  EXPECT_EQ(r.recheck_points, 65);
  ASSERT_EQ(r.theta.size(), 2u);
  EXPECT_NEAR(r.theta[0](0), 0.75, 1e-6);
  EXPECT_NEAR(r.theta[1](0), 1.5, 1e-6);
  EXPECT_NEAR(r.eps_fit(0), 0.25, 1e-6);
  EXPECT_NEAR(r.eps_fit(1), 0.5, 1e-6);
  // The extremes are on the fit grid: re-measuring finds nothing larger.
  EXPECT_NEAR(r.eps0(0), 0.25, 1e-6);
  EXPECT_NEAR(r.eps0(1), 0.5, 1e-6);
  EXPECT_NEAR(r.eps_unconstrained(1), 0.5, 1e-6);
}

TEST(ApproximationFit, ProjectionBoundActiveAgainstThePrintedArgmin) {
  const auto arm = PaperArm();
  const auto bases = Bases(kOneRule);
  ApproximationFitOptions o = Options(M_PI, 0.0, 0.0, 17);
  o.g_M = 1.2;  // below (1 + 2) / 2: theta_2 sits on g_M, error 2 - 1.2
  const ApproximationErrorReport r = FitApproximationError(*arm, bases, o);
  EXPECT_NEAR(r.theta[1](0), 1.2, 1e-7);
  EXPECT_LE(r.theta[1](0), 1.2);
  EXPECT_NEAR(r.eps_fit(1), 0.8, 1e-6);
  EXPECT_NEAR(r.eps_unconstrained(1), 0.5, 1e-6);  // the paper's argmin ignores Omega_g
  EXPECT_NEAR(r.eps_fit(0), 0.25, 1e-6);           // joint 1 is not affected
}

// Per-joint boxes (paper-notes 8): each joint's theta in its own box, closed forms with one rule.
TEST(ApproximationFit, EachJointIsFittedInItsOwnBox) {
  const auto arm = PaperArm();
  const auto bases = Bases(kOneRule);
  ApproximationFitOptions o = Options(M_PI, 0.0, 0.0, 17);
  o.g_m_joint = Eigen::Vector2d(0.5, 1.6);  // joint 2 above (1 + 2) / 2: theta_2 = 1.6, error 1.6 - 1
  o.g_M_joint = Eigen::Vector2d(0.6, 2.5);  // joint 1 below (0.5 + 1) / 2: theta_1 = 0.6, error 1 - 0.6
  o.g_M = 2.5;
  const ApproximationErrorReport r = FitApproximationError(*arm, bases, o);
  EXPECT_NEAR(r.theta[0](0), 0.6, 1e-7);
  EXPECT_LE(r.theta[0](0), 0.6);
  EXPECT_NEAR(r.theta[1](0), 1.6, 1e-7);
  EXPECT_GE(r.theta[1](0), 1.6);
  EXPECT_NEAR(r.eps0(0), 0.4, 1e-6);
  EXPECT_NEAR(r.eps0(1), 0.6, 1e-6);
  EXPECT_NEAR(r.eps_unconstrained(1), 0.5, 1e-6);
  EXPECT_NE(r.method.find("per-joint"), std::string::npos) << r.method;
  // The shared box given per joint is the scalar fit exactly.
  ApproximationFitOptions a = Options(M_PI, -M_PI / 2, M_PI / 2, 5), b = a;
  b.g_m_joint = Eigen::Vector2d(0.5, 0.5);
  b.g_M_joint = Eigen::Vector2d(2.5, 2.5);
  const auto pb = Bases(kPaperRules);
  const ApproximationErrorReport ra = FitApproximationError(*arm, pb, a), rb = FitApproximationError(*arm, pb, b);
  EXPECT_EQ(ra.eps0, rb.eps0);
  EXPECT_EQ(ra.theta[1], rb.theta[1]);
  // Nine rules in joint 2's box [1.2, 1.8]: every element inside.
  ApproximationFitOptions c = Options(M_PI, -M_PI / 2, M_PI / 2, 5);
  c.g_m_joint = Eigen::Vector2d(0.5, 1.2);
  c.g_M_joint = Eigen::Vector2d(2.5, 1.8);
  const ApproximationErrorReport rc = FitApproximationError(*arm, pb, c);
  EXPECT_GE(rc.theta[1].minCoeff(), 1.2);
  EXPECT_LE(rc.theta[1].maxCoeff(), 1.8);
  EXPECT_GE(rc.eps_fit(1), ra.eps_fit(1) - 1e-7);  // a smaller box cannot fit the grid better
}

TEST(ApproximationFit, AFixedEstimateHasItsOneThetaAndNoFit) {
  const auto arm = PaperArm();
  const auto bases = Bases(kOneRule);
  ApproximationFitOptions o = Options(M_PI, 0.0, 0.0, 17);
  o.g_m_joint = Eigen::Vector2d(0.5, 1.2);
  o.g_M_joint = Eigen::Vector2d(2.5, 1.2);
  const ApproximationErrorReport r = FitApproximationError(*arm, bases, o);
  EXPECT_EQ(r.theta[1](0), 1.2);           // exactly, not by a solver
  EXPECT_NEAR(r.eps0(1), 0.8, 1e-12);      // max(|1 - 1.2|, |2 - 1.2|)
  EXPECT_NEAR(r.theta[0](0), 0.75, 1e-6);  // joint 1 fitted as before
  EXPECT_NE(r.method.find("no fit"), std::string::npos) << r.method;
  // Nine rules: every element at the point.
  const ApproximationErrorReport n = FitApproximationError(*arm, Bases(kPaperRules), o);
  EXPECT_EQ(n.theta[1], Eigen::VectorXd::Constant(9, 1.2));
}

TEST(ApproximationFit, NineRulesIsTheMinimaxOptimum) {
  const auto arm = PaperArm();
  const auto bases = Bases(kPaperRules);
  const ApproximationFitOptions o = Options(M_PI, -M_PI / 2, M_PI / 2, 9);
  const ApproximationErrorReport r = FitApproximationError(*arm, bases, o);
  ASSERT_EQ(r.theta[0].size(), 9);
  EXPECT_EQ(r.fit_points, 81);
  EXPECT_EQ(r.recheck_points, 33 * 33);
  // A convex problem: no feasible perturbation of the fitted theta lowers the max error on
  // the fit grid (beyond the solver's tolerance).
  std::vector<Eigen::VectorXd> grid;
  for (int a = 0; a < 9; ++a)
    for (int b = 0; b < 9; ++b) grid.push_back(Eigen::Vector2d(M_PI * a / 8, -M_PI / 2 + M_PI * b / 8));
  std::mt19937_64 gen(7);
  std::normal_distribution<double> N(0.0, 1.0);
  for (int joint = 0; joint < 2; ++joint) {
    const Eigen::VectorXd& th = r.theta[joint];
    EXPECT_GE(th.minCoeff(), o.g_m);
    EXPECT_LE(th.maxCoeff(), o.g_M);
    auto max_err = [&](const Eigen::VectorXd& t) {
      double m = 0;
      for (const auto& q : grid) m = std::max(m, std::abs(ApproximationError(*arm, bases, joint, t, q)));
      return m;
    };
    EXPECT_NEAR(max_err(th), r.eps_fit(joint), 1e-12);
    for (int trial = 0; trial < 200; ++trial) {
      Eigen::VectorXd d(9);
      for (int k = 0; k < 9; ++k) d(k) = N(gen);
      const double step = 1e-3 * (1 + trial % 5);
      const Eigen::VectorXd t = (th + step * d.normalized()).cwiseMax(o.g_m).cwiseMin(o.g_M);
      EXPECT_GE(max_err(t), r.eps_fit(joint) - 1e-7) << "joint " << joint << " trial " << trial;
    }
    // The re-measure grid holds the fit grid; eps0 is its maximum, attained at worst_q.
    EXPECT_GE(r.eps_recheck(joint), r.eps_fit(joint));
    EXPECT_EQ(r.eps0(joint), r.eps_recheck(joint));
    EXPECT_NEAR(std::abs(ApproximationError(*arm, bases, joint, th, r.worst_q[joint])), r.eps0(joint), 1e-14);
    EXPECT_LE(r.eps_unconstrained(joint), r.eps_fit(joint) + 1e-7);
  }
  EXPECT_EQ(r.solver_status, "optimal");
}

TEST(ApproximationFit, FrobeniusReadingCouplesTheJoints) {
  const auto arm = PaperArm();
  const auto bases = Bases(kPaperRules);
  ApproximationFitOptions o = Options(M_PI, -M_PI / 2, M_PI / 2, 9);
  const ApproximationErrorReport elem = FitApproximationError(*arm, bases, o);
  o.theta_g_bound = control::ThetaGBound::kFrobenius;
  const ApproximationErrorReport frob = FitApproximationError(*arm, bases, o);
  EXPECT_EQ(frob.theta_g_bound, "frobenius");
  const double norm = std::sqrt(frob.theta[0].squaredNorm() + frob.theta[1].squaredNorm());
  EXPECT_LE(norm, o.g_M);
  EXPECT_GE(std::min(frob.theta[0].minCoeff(), frob.theta[1].minCoeff()), o.g_m);
  // A smaller set of theta cannot fit better.
  EXPECT_GE(std::max(frob.eps_fit(0), frob.eps_fit(1)), std::max(elem.eps_fit(0), elem.eps_fit(1)) - 1e-7);
  o.g_m = 0.6;  // 18 * 0.36 > 2.5^2: no theta satisfies both
  EXPECT_THROW(FitApproximationError(*arm, bases, o), InputError);
}

TEST(ApproximationFit, IsDeterministic) {
  const auto arm = PaperArm();
  const auto bases = Bases(kPaperRules);
  const ApproximationFitOptions o = Options(M_PI, -1.0, 1.0, 7);
  const ApproximationErrorReport a = FitApproximationError(*arm, bases, o);
  const ApproximationErrorReport b = FitApproximationError(*arm, bases, o);
  EXPECT_EQ(a.eps0, b.eps0);
  EXPECT_EQ(a.theta[0], b.theta[0]);
  EXPECT_EQ(a.theta[1], b.theta[1]);
}

TEST(ApproximationFit, BadOptions) {
  const auto arm = PaperArm();
  const auto bases = Bases(kPaperRules);
  ApproximationFitOptions o = Options(M_PI, 0.0, 0.0, 9);
  o.q_max(0) = -1.0;
  EXPECT_THROW(FitApproximationError(*arm, bases, o), InputError);
  o = Options(M_PI, 0.0, 0.0, 1);
  EXPECT_THROW(FitApproximationError(*arm, bases, o), InputError);
  o = Options(M_PI, 0.0, 0.0, 9);
  o.q_min = Eigen::VectorXd::Zero(3);
  o.q_max = Eigen::VectorXd::Ones(3);
  EXPECT_THROW(FitApproximationError(*arm, bases, o), InputError);
  // Per-joint boxes: sizes, order, and the Frobenius reading's one set.
  std::string why;
  o = Options(M_PI, 0.0, 0.0, 9);
  o.g_m_joint = Eigen::Vector2d(0.5, 1.0);
  EXPECT_FALSE(o.IsValid(&why));  // g_M_joint missing
  o.g_M_joint = Eigen::Vector2d(2.5, 0.9);
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("joint 2"), std::string::npos) << why;
  o.g_M_joint = Eigen::Vector2d(2.5, 2.0);
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.theta_g_bound = control::ThetaGBound::kFrobenius;
  EXPECT_FALSE(o.IsValid(&why));
}

// The config path: source fitted fills the set's eps axis with the fit and the report.
std::string PaperConfig() {
  std::ifstream in(std::filesystem::path(FZLMI_SOURCE_DIR) / "data" / "two_link_paper.yaml");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

const char* kFitted =
    "approximation_error:\n"
    "    source: fitted\n"
    "    region: {q_min: [0.0, -1.5707963267948966], q_max: [3.141592653589793, 1.5707963267948966], samples: 9}\n"
    "    recheck_refine: 2\n";

TEST(ApproximationFitConfig, FittedSourceSetsTheEpsAxis) {
  const std::string text =
      std::regex_replace(PaperConfig(), std::regex("approximation_error:\\n    source: given[^\\n]*\\n    eps0: \\[0\\.1, 0\\.1\\][^\\n]*\\n"), kFitted);
  ASSERT_NE(text, PaperConfig());
  const io::Config cfg = io::Config::Parse(text, "fitted.yaml");
  const CertifySetup s = ReadCertifySetup(cfg.Root(), {});
  ASSERT_EQ(s.approximation.source, ApproximationSource::kFitted);
  const Eigen::VectorXd eps0 = s.approximation.eps0;
  EXPECT_GT(eps0.minCoeff(), 0.0);
  // The set's diagonal H_ii spans exactly [-eps0_i, eps0_i].
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(1e9), hi = -lo;
  for (const auto& p : s.set.points) {
    lo = lo.cwiseMin(p.H.diagonal());
    hi = hi.cwiseMax(p.H.diagonal());
  }
  EXPECT_NEAR(lo(0), -eps0(0), 1e-15);
  EXPECT_NEAR(hi(1), eps0(1), 1e-15);
  bool noted = false;
  for (const auto& n : s.notes) noted = noted || n.find("computed: minimax fit") != std::string::npos;
  EXPECT_TRUE(noted);
  // The record survives certificate.json.
  Certificate c;
  c.status = CertificateStatus::kConditionHolds;
  c.condition = Condition::kSf;
  c.approximation_error = s.approximation;
  c.P = c.P0 = c.K = c.L = Eigen::MatrixXd::Identity(2, 2);
  const Certificate back = CertificateFromJson(CertificateToJson(c));
  EXPECT_EQ(back.approximation_error.source, ApproximationSource::kFitted);
  EXPECT_EQ(back.approximation_error.eps0, eps0);
  EXPECT_EQ(back.approximation_error.theta[1], s.approximation.theta[1]);
  EXPECT_EQ(back.approximation_error.worst_q[0], s.approximation.worst_q[0]);
  EXPECT_EQ(back.approximation_error.eps_unconstrained, s.approximation.eps_unconstrained);
  EXPECT_EQ(back.approximation_error.fit_points, 81);
}

TEST(ApproximationFitConfig, BadKeysNameThemselves) {
  const std::string base = PaperConfig();
  const auto variant = [&](const std::string& replacement) {
    return std::regex_replace(base, std::regex("approximation_error:\\n    source: given[^\\n]*\\n    eps0: \\[0\\.1, 0\\.1\\][^\\n]*\\n"),
                              replacement);
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"approximation_error:\n    source: fitted\n    eps0: [0.1, 0.1]\n    region: {q_min: [0, 0], q_max: [1, 1]}\n",
       "eps0"},
      {"approximation_error:\n    source: fitted\n", "region"},
      {"approximation_error:\n    source: fitted\n    region: {q_min: [0, 0], q_max: [1, -1]}\n", "q_max"},
      {"approximation_error:\n    source: fitted\n    region: {q_min: [0, 0], q_max: [1, 1], samples: 1}\n", "samples"},
      {"approximation_error:\n    source: guessed\n    eps0: [0.1, 0.1]\n", "source"},
      {"approximation_error:\n    source: given\n", "eps0"},
  };
  for (const auto& [yaml, key] : cases) {
    const std::string text = variant(yaml);
    ASSERT_NE(text, base) << yaml;
    try {
      const io::Config cfg = io::Config::Parse(text, "bad.yaml");
      ReadCertifySetup(cfg.Root(), {});
      ADD_FAILURE() << "accepted: " << yaml;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace fzlmi::design
