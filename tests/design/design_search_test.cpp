// The gain search (design/gain_search.hpp, design/design_search.hpp): the NLopt phases
// improve s* over a poor start, penalties never throw, and the search is deterministic.
#include "fzlmi/design/design_search.hpp"

#include <gtest/gtest.h>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "support/gain_box.hpp"

namespace fzlmi::design {
namespace {

using testing_support::Box;

GainSearchOptions Options(Condition c, int budget) {
  GainSearchOptions o;
  o.condition = c;
  o.box = Box(2);
  o.budget = budget;
  o.scale_margin.tolerance = 1e-3;
  return o;
}

Gains PoorStart() {
  Gains g = Gains::Paper(2);
  g.pd << 2.0, 1.0, 2.0, 1.0;  // slow, lightly damped PD loops
  return g;
}

TEST(GainSearch, NloptPhasesImproveTheScaleMarginOverAPoorStart) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("paper:2,2,2"));
  const MarginSolver solver = BarrierMarginSolver(lmi::BarrierSolverOptions());
  const GainEvaluator ev(set, BoundInputs(), solver, Options(Condition::kSf, 16));
  const GainSearchResult r = SearchGains(PoorStart(), ev);
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_EQ(r.phases[0].name, SearchPhase::kStart);
  EXPECT_EQ(r.phases[1].name, SearchPhase::kGlobal);
  EXPECT_EQ(r.phases[2].name, SearchPhase::kLocal);
  EXPECT_EQ(r.phases[1].evaluations + r.phases[2].evaluations, 16);
  EXPECT_EQ(r.history.size(), 17u);
  const double start = r.phases[0].best.scale_margin;
  EXPECT_GT(r.best.scale_margin, start + 0.05) << "start s* " << start;
  // The best is the LMI core's value for its gains (re-evaluated), and in the box.
  EXPECT_NEAR(ev.Evaluate(r.best.gains, SearchPhase::kLocal).scale_margin, r.best.scale_margin, 1e-12);
  EXPECT_TRUE(Box(2).Contains(r.best.gains, false));
}

TEST(GainSearch, NonHurwitzAndBadGainsArePenaltiesNotErrors) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("paper:2,2,2"));
  const MarginSolver solver = BarrierMarginSolver(lmi::BarrierSolverOptions());
  const GainEvaluator ev(set, BoundInputs(), solver, Options(Condition::kObd, 4));
  Gains g = Gains::Paper(2);
  g.observer.row(0) << 1.0, 2.0;  // l1 < kd: A0 = A + B K - L C is not Hurwitz
  const GainEvaluation e = ev.Evaluate(g, SearchPhase::kLocal);
  EXPECT_EQ(e.status, EvaluationStatus::kNotHurwitz);
  EXPECT_LE(e.score, kPenaltyScore);
  EXPECT_GT(e.abscissa, 0.0);
  // A solver that fails is a penalty as well.
  const MarginSolver failing = [](const lmi::SdpProblem&) { return MarginSolution(); };
  const GainEvaluator bad(set, BoundInputs(), failing, Options(Condition::kObd, 4));
  const GainEvaluation f = bad.Evaluate(Gains::Paper(2), SearchPhase::kLocal);
  EXPECT_EQ(f.status, EvaluationStatus::kSolverFailed);
  EXPECT_LE(f.score, kPenaltyScore);
}

TEST(GainSearch, IsDeterministic) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("paper:2,2,2"));
  const MarginSolver solver = BarrierMarginSolver(lmi::BarrierSolverOptions());
  for (const char* global : {"GN_DIRECT_L", "GN_CRS2_LM"}) {
    GainSearchOptions o = Options(Condition::kSf, 6);
    o.global_algorithm = global;
    o.local_algorithm = "LN_SBPLX";
    o.seed = 7;
    const GainEvaluator ev(set, BoundInputs(), solver, o);
    const GainSearchResult a = SearchGains(PoorStart(), ev);
    const GainSearchResult b = SearchGains(PoorStart(), ev);
    ASSERT_EQ(a.history.size(), b.history.size()) << global;
    for (size_t k = 0; k < a.history.size(); ++k) {
      EXPECT_EQ(a.history[k].score, b.history[k].score) << global << " evaluation " << k;
      EXPECT_EQ(a.history[k].gains.pd, b.history[k].gains.pd) << global << " evaluation " << k;
    }
  }
}

TEST(GainSearch, InvalidOptionsAreInputErrors) {
  const LambdaSet set = MakeSpecGrid(ParseGridSpec("paper:2,2,2"));
  const MarginSolver solver = BarrierMarginSolver(lmi::BarrierSolverOptions());
  GainSearchOptions o = Options(Condition::kSf, 0);
  EXPECT_THROW(GainEvaluator(set, BoundInputs(), solver, o), InputError);
  o = Options(Condition::kSf, 4);
  o.box.pd_min(1, 0) = 300.0;  // above pd_max
  try {
    GainEvaluator ev(set, BoundInputs(), solver, o);
    FAIL() << "an inverted box was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("kp of joint 2"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ParseDesignObjective("speed"), InputError);
}

TEST(LogGainMap, RoundTripsAndHoldsFixedGains) {
  GainBox b = Box(2);
  b.pd_min(0, 1) = b.pd_max(0, 1) = 9.0;  // kd of joint 1 fixed
  const LogGainMap map(Gains::Paper(2), b, true);
  EXPECT_EQ(map.size(), 7);
  const Gains g = map.ToGains(map.FromGains(Gains::Paper(2)));
  EXPECT_DOUBLE_EQ(g.pd(0, 1), 9.0);
  EXPECT_NEAR(g.pd(1, 0), 16.0, 1e-12);
  EXPECT_NEAR(g.observer(1, 1), 2500.0, 1e-9);
}

}  // namespace
}  // namespace fzlmi::design
