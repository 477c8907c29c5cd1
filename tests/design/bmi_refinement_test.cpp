// The Ipopt refinement of gains and Lyapunov matrices (design/bmi_refinement.hpp): the
// barrier's gradient against central differences, and a refinement that never reports a
// worse certified value than its start once re-evaluated by the LMI core.
#include "fzlmi/design/bmi_refinement.hpp"

#include <gtest/gtest.h>

#include "fzlmi/design/design_search.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "fzlmi/design/spec_family.hpp"
#include "support/gain_box.hpp"

namespace fzlmi::design {
namespace {

GainBox WideBox(int n) { return testing_support::Box(n, 500.0); }

// A strictly feasible interior point: the maximum-margin certificate at a small factor,
// pulled inside, t well below its margin.
Eigen::VectorXd InteriorPoint(Condition c, const LambdaSet& set, const BmiBarrierProblem& p, const Gains& g,
                              double scale) {
  MarginProblemOptions mo;
  mo.scale = scale;
  mo.nominal_block = true;
  const MarginSolution sol = SolveMarginOverSet(c, set, g, mo, BarrierMarginSolver(lmi::BarrierSolverOptions()), {});
  EXPECT_EQ(sol.status, MarginSolution::Status::kSolved);
  const SpecVariables v = UnpackSpecVariables(c, set.n, sol.x);
  return p.Pack(g, 0.9 * v.P, UsesObserver(c) ? Eigen::MatrixXd(0.9 * v.P0) : Eigen::MatrixXd(0.9 * v.P), 0.5 * v.t);
}

class BmiGradient : public ::testing::TestWithParam<Condition> {};

TEST_P(BmiGradient, MatchesCentralDifferences) {
  const Condition c = GetParam();
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("paper:2,2,2"));
  Gains g = Gains::Paper(2);
  g.pd.row(1) << 20.0, 9.0;  // joints differ, so a wrong index shows
  g.observer.row(1) << 60.0, 3000.0;
  const LogGainMap map(g, WideBox(2), UsesObserver(c));
  const BmiBarrierProblem p(c, set, map, 0.1);
  const Eigen::VectorXd z = InteriorPoint(c, set, p, g, 0.1);
  ASSERT_GT(p.MinBlockEigenvalue(z), 0.0);
  const double mu = 1e-2;
  double f = 0.0;
  Eigen::VectorXd grad;
  ASSERT_TRUE(p.Value(z, mu, &f, &grad));
  ASSERT_EQ(grad.size(), p.num_vars());
  // Steps well inside the distance to the boundary (the barrier's third derivative grows
  // like 1 / lambda_min^3 near it).
  const double lmin = p.MinBlockEigenvalue(z);
  for (int k = 0; k < p.num_vars(); ++k) {
    const double h = 1e-3 * std::min(1.0, lmin) * std::max(1.0, std::abs(z(k)));
    // Central differences with one Richardson step (error O(h^4)).
    auto central = [&](double step) {
      Eigen::VectorXd zp = z, zm = z;
      zp(k) += step;
      zm(k) -= step;
      double fp = 0.0, fm = 0.0;
      EXPECT_TRUE(p.Value(zp, mu, &fp, nullptr));
      EXPECT_TRUE(p.Value(zm, mu, &fm, nullptr));
      return (fp - fm) / (2 * step);
    };
    const double fd = (4.0 * central(0.5 * h) - central(h)) / 3.0;
    EXPECT_NEAR(grad(k), fd, 1e-5 * std::max(1.0, std::abs(fd))) << ConditionName(c) << " variable " << k;
  }
  // The exact Hessian against central differences of the gradient (Richardson).
  Eigen::MatrixXd H;
  ASSERT_TRUE(p.Value(z, mu, &f, &grad, &H));
  EXPECT_LT((H - H.transpose()).norm(), 1e-12 * std::max(1.0, H.norm()));
  for (int k = 0; k < p.num_vars(); ++k) {
    const double h = 1e-3 * std::min(1.0, lmin) * std::max(1.0, std::abs(z(k)));
    auto central = [&](double step) {
      Eigen::VectorXd zp = z, zm = z, gp, gm;
      zp(k) += step;
      zm(k) -= step;
      double fp = 0.0, fm = 0.0;
      EXPECT_TRUE(p.Value(zp, mu, &fp, &gp));
      EXPECT_TRUE(p.Value(zm, mu, &fm, &gm));
      return Eigen::VectorXd((gp - gm) / (2 * step));
    };
    const Eigen::VectorXd fd = (4.0 * central(0.5 * h) - central(h)) / 3.0;
    for (int j = 0; j < p.num_vars(); ++j)
      EXPECT_NEAR(H(j, k), fd(j), 1e-5 * std::max(1.0, std::abs(fd(j))) + 1e-6 * H.cwiseAbs().maxCoeff())
          << ConditionName(c) << " H(" << j << ", " << k << ")";
  }
  // Outside the feasible set the barrier is +inf (Value says false).
  Eigen::VectorXd bad = z;
  bad(bad.size() - 1) = 10.0;  // t above every eigenvalue
  EXPECT_FALSE(p.Value(bad, mu, &f, nullptr));
}

INSTANTIATE_TEST_SUITE_P(Conditions, BmiGradient, ::testing::Values(Condition::kSf, Condition::kObd),
                         [](const auto& info) { return ConditionName(info.param); });

TEST(BmiRefinement, NeverReportsAWorseCertifiedValue) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("paper:3,2,2"));
  DesignOptions o;
  o.search.condition = Condition::kSf;
  o.search.box = WideBox(2);
  o.search.budget = 4;  // a poor start, barely searched: the refinement has room
  o.search.global_fraction = 0.5;
  o.search.scale_margin.tolerance = 1e-3;
  o.refine_rounds = 1;
  o.refinement.max_iterations = 40;
  Gains start = Gains::Paper(2);
  start.pd << 4.0, 2.0, 4.0, 2.0;
  const MarginSolver solver = BarrierMarginSolver(lmi::BarrierSolverOptions());
  const GainSearchResult r = DesignGains(start, set, BoundInputs(), solver, o);
  ASSERT_EQ(r.phases.back().name, SearchPhase::kRefine);
  const PhaseSummary& refine = r.phases.back();
  // The best reported is never below the best before the refinement, and it is the LMI
  // core's value for the gains reported.
  double before = -1e300;
  for (const auto& e : r.history)
    if (e.phase != SearchPhase::kRefine) before = std::max(before, e.score);
  EXPECT_GE(r.best.score, before);
  const GainEvaluator ev(set, BoundInputs(), solver, o.search);
  EXPECT_NEAR(ev.Evaluate(r.best.gains, SearchPhase::kLocal).score, r.best.score, 1e-9);
  EXPECT_FALSE(refine.termination.empty());
}

}  // namespace
}  // namespace fzlmi::design
