// lmi::SolveAndVerify and its reports (the library side of `fzlmi sdp solve`).
#include "fzlmi/lmi/verified_solve.hpp"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "fzlmi/core/error.hpp"

namespace fzlmi::lmi {
namespace {

// One scalar block a x - b >= 0 (F_a = [a], F_0 = [b]) per row of (a, b), over one variable.
SdpProblem Scalar(double c, const std::vector<std::pair<double, double>>& rows) {
  SdpProblem p;
  p.num_vars = 1;
  p.c = Eigen::VectorXd::Constant(1, c);
  for (const auto& [a, b] : rows) {
    SdpBlock blk;
    blk.size = 1;
    BlockCoefficient f0, f1;
    f0.var = 0;
    f0.dense = Eigen::MatrixXd::Constant(1, 1, b);
    f1.var = 1;
    f1.dense = Eigen::MatrixXd::Constant(1, 1, a);
    blk.coefficients = {f0, f1};
    p.blocks.push_back(blk);
  }
  return p;
}

TEST(VerifiedSolve, OptimalAnswerIsVerifiedAsAPrimalPointWithItsDual) {
  // minimise x s.t. x >= 1 and 3 - x >= 0: optimum 1.
  const SdpProblem p = Scalar(1.0, {{1.0, 1.0}, {-1.0, -3.0}});
  const VerifiedSolve v = SolveAndVerify(p, SolveMode::kMinimiseObjective, BarrierSolverOptions());
  ASSERT_EQ(v.result.summary.status, SolverStatus::kOptimal);
  EXPECT_NEAR(v.result.x(0), 1.0, 1e-6);
  EXPECT_EQ(v.statement, VerifiedStatement::kPrimalPoint);
  ASSERT_TRUE(v.primal.has_value());
  ASSERT_TRUE(v.dual.has_value());
  EXPECT_FALSE(v.ray.has_value());
  EXPECT_EQ(v.Certified(), v.primal->feasible);
  EXPECT_LE(v.primal->objective_lower, v.result.x(0));
  EXPECT_GE(v.primal->objective_upper, v.result.x(0));
  EXPECT_NE(v.VerificationReport().find("; dual: Y >= 0"), std::string::npos) << v.VerificationReport();

  const nlohmann::json j = nlohmann::json::parse(v.ToJson("f.dat-s", 1, 2, 0.25, 7));
  EXPECT_EQ(j["file"], "f.dat-s");
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["mode"], "minimise");
  EXPECT_EQ(j["exit_status"], 7);
  EXPECT_EQ(j["read_s"], 0.25);
  EXPECT_EQ(j["num_blocks"], 2);
  EXPECT_EQ(j["verification"]["kind"], "primal_point");
  EXPECT_EQ(j["verification"]["certified"], v.primal->feasible);
  EXPECT_EQ(j["verification"]["blocks"].size(), 2u);
  EXPECT_TRUE(j["verification"].contains("dual"));
  EXPECT_FALSE(j.contains("margin"));
  ASSERT_EQ(j["x"].size(), 1u);
  EXPECT_EQ(j["x"][0].get<double>(), v.result.x(0));

  const std::string text = v.FullReport("f.dat-s", 1, 2);
  EXPECT_EQ(text.rfind("file: f.dat-s (1 variables, 2 blocks)\nstatus: optimal", 0), 0u) << text;
  EXPECT_NE(text.find("\nverification: " + v.VerificationReport() + "\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("margin:"), std::string::npos);
}

TEST(VerifiedSolve, InfeasibleAnswerIsVerifiedAsAFarkasCertificate) {
  // x >= 1 and -x >= 0 have no common point.
  const SdpProblem p = Scalar(1.0, {{1.0, 1.0}, {-1.0, 0.0}});
  VerificationOptions vo;
  vo.min_infeasibility_radius = 10.0;
  const VerifiedSolve v = SolveAndVerify(p, SolveMode::kMinimiseObjective, BarrierSolverOptions(), vo);
  ASSERT_EQ(v.result.summary.status, SolverStatus::kInfeasible);
  EXPECT_EQ(v.statement, VerifiedStatement::kFarkasCertificate);
  ASSERT_TRUE(v.dual.has_value());
  EXPECT_FALSE(v.primal.has_value());
  EXPECT_TRUE(v.Certified());
  const nlohmann::json j = nlohmann::json::parse(v.ToJson("g", 1, 2, 0.0, 1));
  EXPECT_EQ(j["verification"]["kind"], "farkas_certificate");
  EXPECT_EQ(j["verification"]["certified"], true);
  EXPECT_EQ(j["verification"]["min_radius_asked"], 10.0);
}

TEST(VerifiedSolve, UnboundedAnswerIsVerifiedAsARay) {
  // minimise -x s.t. x >= 0: the ray x -> inf.
  const SdpProblem p = Scalar(-1.0, {{1.0, 0.0}});
  const VerifiedSolve v = SolveAndVerify(p, SolveMode::kMinimiseObjective, BarrierSolverOptions());
  ASSERT_EQ(v.result.summary.status, SolverStatus::kUnbounded);
  EXPECT_EQ(v.statement, VerifiedStatement::kPrimalRay);
  ASSERT_TRUE(v.ray.has_value());
  EXPECT_TRUE(v.Certified());
  EXPECT_EQ(nlohmann::json::parse(v.ToJson("h", 1, 1, 0.0, 1))["verification"]["kind"], "primal_ray");
}

TEST(VerifiedSolve, MarginModeNeedsMinusUnitCostAndReportsTheMargin) {
  EXPECT_TRUE(IsMarginObjective(Scalar(-1.0, {{1.0, 0.0}})));
  EXPECT_FALSE(IsMarginObjective(Scalar(1.0, {{1.0, 0.0}})));
  EXPECT_FALSE(IsMarginObjective(Scalar(-2.0, {{1.0, 0.0}})));
  SdpProblem two = Scalar(-1.0, {{1.0, 0.0}});
  two.num_vars = 2;
  two.c = Eigen::Vector2d(-1.0, -1.0);
  EXPECT_FALSE(IsMarginObjective(two));
  two.c = Eigen::Vector2d(0.0, -1.0);
  EXPECT_TRUE(IsMarginObjective(two));
  EXPECT_THROW(SolveAndVerify(Scalar(1.0, {{1.0, 0.0}}), SolveMode::kMaximiseMargin, BarrierSolverOptions()),
               InputError);

  // maximise t s.t. 2 - t >= 0: t* = 2.
  const VerifiedSolve v = SolveAndVerify(Scalar(-1.0, {{-1.0, -2.0}}), SolveMode::kMaximiseMargin, BarrierSolverOptions());
  ASSERT_EQ(v.result.summary.status, SolverStatus::kOptimal);
  const nlohmann::json j = nlohmann::json::parse(v.ToJson("m", 1, 1, 0.0, 0));
  EXPECT_EQ(j["mode"], "maximise_margin");
  ASSERT_TRUE(j["margin"].is_number());
  EXPECT_NEAR(j["margin"].get<double>(), 2.0, 1e-6);
  EXPECT_NE(v.FullReport("m", 1, 1).find("\nmargin: "), std::string::npos);
}

TEST(VerifiedSolve, InvalidOptionsAreInputErrors) {
  BarrierSolverOptions o;
  o.gap_tolerance = 0.0;
  EXPECT_THROW(SolveAndVerify(Scalar(1.0, {{1.0, 1.0}}), SolveMode::kMinimiseObjective, o), InputError);
  VerificationOptions vo;
  vo.min_infeasibility_radius = -1.0;
  EXPECT_THROW(SolveAndVerify(Scalar(1.0, {{1.0, 1.0}}), SolveMode::kMinimiseObjective, BarrierSolverOptions(), vo),
               InputError);
}

TEST(VerifiedSolve, StatementNames) {
  EXPECT_STREQ(ToString(VerifiedStatement::kPrimalPoint), "primal_point");
  EXPECT_STREQ(ToString(VerifiedStatement::kFarkasCertificate), "farkas_certificate");
  EXPECT_STREQ(ToString(VerifiedStatement::kPrimalRay), "primal_ray");
  EXPECT_STREQ(ToString(VerifiedStatement::kNone), "none");
}

}  // namespace
}  // namespace fzlmi::lmi
