// design/gain_search's own contract (the NLopt search's improvement and determinism are in
// design_search_test.cpp): the words of its enums, the box and option checks with their
// messages, the spectral abscissa by hand, the evaluator's scores for each objective and
// failure (with a stand-in SDP solver whose answers are known), and the bookkeeping of
// SearchGains: budget split, phases, history, best.
#include "fzlmi/design/gain_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"
#include "support/gain_box.hpp"

namespace fzlmi::design {
namespace {

using testing::InputErrorOf;

using testing_support::Box;

GainSearchOptions Options(Condition c, DesignObjective obj, int budget) {
  GainSearchOptions o;
  o.condition = c;
  o.objective = obj;
  o.box = Box(2);
  o.budget = budget;
  o.scale_margin.active_set.enabled = false;  // the stand-in solvers' t is the answer, unchecked
  return o;
}

const LambdaSet& Set() {
  static const LambdaSet s = MakeSpecGrid(ParseGridSpec("paper:2,2,2"));
  return s;
}

// A stand-in solver that answers t = `t` for every problem.
MarginSolver Constant(double t) {
  return [t](const lmi::SdpProblem& p) {
    MarginSolution s;
    s.status = MarginSolution::Status::kSolved;
    s.t = t;
    s.x = Eigen::VectorXd::Zero(p.num_vars);
    return s;
  };
}

// A stand-in solver whose t depends on the problem (thus on the gains): 1 / (1 + sum |F_0|).
MarginSolution DataDependent(const lmi::SdpProblem& p) {
  double sum = 0.0;
  for (const auto& b : p.blocks)
    for (const auto& k : b.coefficients) {
      sum += k.dense.cwiseAbs().sum();
      for (const auto& e : k.entries) sum += std::abs(e.value);
    }
  MarginSolution s;
  s.status = MarginSolution::Status::kSolved;
  s.t = 1.0 / (1.0 + 1e-3 * sum);
  s.x = Eigen::VectorXd::Zero(p.num_vars);
  return s;
}

TEST(GainSearchWords, StatusAndObjectiveRoundTrip) {
  EXPECT_STREQ(ToString(EvaluationStatus::kOk), "ok");
  EXPECT_STREQ(ToString(EvaluationStatus::kNotHurwitz), "not_hurwitz");
  EXPECT_STREQ(ToString(EvaluationStatus::kSolverFailed), "solver_failed");
  for (const DesignObjective o : {DesignObjective::kScaleMargin, DesignObjective::kMargin, DesignObjective::kBound})
    EXPECT_EQ(ParseDesignObjective(ToString(o)), o) << ToString(o);
  EXPECT_STREQ(ToString(DesignObjective::kScaleMargin), "scale_margin");
  const std::string e = InputErrorOf([] { ParseDesignObjective("Margin"); });  // case matters
  EXPECT_NE(e.find("'Margin'"), std::string::npos) << e;
  EXPECT_NE(e.find("scale_margin, margin or bound"), std::string::npos) << e;
}

TEST(GainSearchWords, PhasesRoundTripAndABadWordIsNamed) {
  EXPECT_STREQ(ToString(SearchPhase::kStart), "start");
  EXPECT_STREQ(ToString(SearchPhase::kGlobal), "global");
  EXPECT_STREQ(ToString(SearchPhase::kLocal), "local");
  EXPECT_STREQ(ToString(SearchPhase::kRefine), "refine");
  for (const SearchPhase p : {SearchPhase::kStart, SearchPhase::kGlobal, SearchPhase::kLocal, SearchPhase::kRefine})
    EXPECT_EQ(ParseSearchPhase(ToString(p), "phase"), p) << ToString(p);
  EXPECT_EQ(InputErrorOf([] { ParseSearchPhase("Local", "design.json: key 'phase'"); }),
            "design.json: key 'phase': expected start, global, local or refine, got 'Local'");
}

TEST(GainBox, IsValidNamesTheGainAndJoint) {
  std::string why;
  EXPECT_TRUE(Box(2).IsValid(2, &why));
  EXPECT_FALSE(Box(2).IsValid(3, &why));
  EXPECT_EQ(why, "the search box of K must be 3 x 2");
  GainBox b = Box(2);
  b.observer_max.resize(2, 1);
  EXPECT_FALSE(b.IsValid(2, &why));
  EXPECT_EQ(why, "the search box of L must be 2 x 2");
  b = Box(2);
  b.pd_min(0, 1) = 0.0;
  EXPECT_FALSE(b.IsValid(2, &why));
  EXPECT_EQ(why, "the search box of kd of joint 1 must be finite and > 0");
  b = Box(2);
  b.observer_max(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(b.IsValid(2, &why));
  EXPECT_EQ(why, "the search box of l1 of joint 2 must be finite and > 0");
  b = Box(2);
  b.observer_min(1, 1) = 2e5;
  EXPECT_FALSE(b.IsValid(2, &why));
  EXPECT_EQ(why, "the search box of l2 of joint 2 is inverted (min > max)");
  b = Box(2);
  b.pd_min(1, 0) = b.pd_max(1, 0) = 7.0;  // a point: allowed
  EXPECT_TRUE(b.IsValid(2, nullptr));
}

TEST(GainBox, ContainsIsInclusiveAndChecksTheObserverOnlyWhenAsked) {
  const GainBox b = Box(2);
  Gains g = Gains::Paper(2);  // K = [16 8], L = [50 2500]: inside
  EXPECT_TRUE(b.Contains(g, true));
  g.pd(1, 1) = 200.0;  // on the upper edge
  g.pd(0, 0) = 0.5;    // on the lower edge
  EXPECT_TRUE(b.Contains(g, true));
  g.pd(1, 1) = 200.0000001;
  EXPECT_FALSE(b.Contains(g, false));
  g = Gains::Paper(2);
  g.observer(0, 1) = 2e5;  // L outside
  EXPECT_FALSE(b.Contains(g, true));
  EXPECT_TRUE(b.Contains(g, false));
  EXPECT_FALSE(b.Contains(Gains::Paper(3), false));  // other sizes are never inside
}

TEST(GainSearchOptions, IsValidSaysWhy) {
  const GainSearchOptions ok = Options(Condition::kSf, DesignObjective::kMargin, 4);
  std::string why;
  EXPECT_TRUE(ok.IsValid(&why)) << why;
  struct Case {
    void (*edit)(GainSearchOptions*);
    const char* says;
  };
  const Case cases[] = {
      {[](GainSearchOptions* o) { o->scale = 0.0; }, "scale must be finite and > 0"},
      {[](GainSearchOptions* o) { o->scale = std::nan(""); }, "scale must be finite and > 0"},
      {[](GainSearchOptions* o) { o->budget = 0; }, "budget must be >= 1"},
      {[](GainSearchOptions* o) { o->global_fraction = 1.01; }, "global_fraction must be in [0, 1]"},
      {[](GainSearchOptions* o) { o->global_algorithm = "LN_BOBYQA"; },
       "global algorithm 'LN_BOBYQA': expected GN_DIRECT_L or GN_CRS2_LM"},
      {[](GainSearchOptions* o) { o->local_algorithm = "GN_DIRECT_L"; },
       "local algorithm 'GN_DIRECT_L': expected LN_BOBYQA or LN_SBPLX"},
      {[](GainSearchOptions* o) { o->x_tolerance = 0.0; }, "x_tolerance must be > 0"},
      {[](GainSearchOptions* o) { o->margin_tolerance = -1e-9; }, "margin tolerance must be >= 0"},
  };
  for (const Case& c : cases) {
    GainSearchOptions o = ok;
    c.edit(&o);
    why.clear();
    EXPECT_FALSE(o.IsValid(&why)) << c.says;
    EXPECT_EQ(why, c.says);
  }
}

TEST(GainEvaluator, RefusesWhatItCannotEvaluate) {
  const GainSearchOptions o = Options(Condition::kSf, DesignObjective::kMargin, 4);
  LambdaSet empty = Set();
  empty.points.clear();
  EXPECT_EQ(InputErrorOf([&] { GainEvaluator(empty, BoundInputs(), Constant(1.0), o); }),
            "design: the uncertainty set is empty");
  EXPECT_EQ(InputErrorOf([&] { GainEvaluator(Set(), BoundInputs(), MarginSolver(), o); }), "design: no margin solver");
  GainSearchOptions three = o;
  three.box = Box(3);  // the set is of two joints
  EXPECT_EQ(InputErrorOf([&] { GainEvaluator(Set(), BoundInputs(), Constant(1.0), three); }),
            "design: the search box of K must be 2 x 2");
  GainSearchOptions bad = o;
  bad.budget = -3;
  EXPECT_EQ(InputErrorOf([&] { GainEvaluator(Set(), BoundInputs(), Constant(1.0), bad); }),
            "design: budget must be >= 1");
}

TEST(SpectralAbscissa, LargestRealPartByHand) {
  LoopMatrices m;
  m.Ac = (Eigen::MatrixXd(2, 2) << 0, 1, -2, -3).finished();  // eigenvalues -1, -2
  m.A0 = (Eigen::MatrixXd(2, 2) << 0.5, 0, 0, -4).finished();
  EXPECT_NEAR(SpectralAbscissa(m, false), -1.0, 1e-12);
  EXPECT_NEAR(SpectralAbscissa(m, true), 0.5, 1e-12);
  m.Ac = (Eigen::MatrixXd(2, 2) << -1, 5, -5, -1).finished();  // -1 +- 5i
  m.A0 = m.Ac;
  EXPECT_NEAR(SpectralAbscissa(m, true), -1.0, 1e-12);
  // The loops of the gains: each joint's PD loop is s^2 + kd s + kp.
  Gains g = Gains::Paper(2);
  g.pd << 2.0, 3.0, 6.0, 5.0;  // (s + 1)(s + 2), (s + 2)(s + 3)
  EXPECT_NEAR(SpectralAbscissa(LoopMatrices::From(g), false), -1.0, 1e-9);
}

TEST(GainEvaluator, MarginObjectiveScoresTheSolversMargin) {
  const GainEvaluator ev(Set(), BoundInputs(), Constant(0.3), Options(Condition::kSf, DesignObjective::kMargin, 4));
  const GainEvaluation e = ev.Evaluate(Gains::Paper(2), SearchPhase::kLocal);
  EXPECT_EQ(e.status, EvaluationStatus::kOk);
  EXPECT_EQ(e.phase, SearchPhase::kLocal);
  EXPECT_EQ(e.gains.pd, Gains::Paper(2).pd);
  EXPECT_EQ(e.margin, 0.3);
  EXPECT_EQ(e.score, 0.3);
  EXPECT_TRUE(std::isinf(e.bound));  // not the bound objective
  EXPECT_NEAR(e.abscissa, -4.0, 1e-6);  // (s + 4)^2 per joint
  EXPECT_TRUE(e.message.empty()) << e.message;
  EXPECT_GE(e.seconds, 0.0);
  // A very negative margin is clamped so that it still ranks above the penalties.
  const GainEvaluator low(Set(), BoundInputs(), Constant(-5e6), Options(Condition::kSf, DesignObjective::kMargin, 4));
  const GainEvaluation l = low.Evaluate(Gains::Paper(2), SearchPhase::kLocal);
  EXPECT_EQ(l.score, -1e6);
  EXPECT_EQ(l.margin, -5e6);
  EXPECT_GT(l.score, kPenaltyScore);
}

TEST(GainEvaluator, BoundObjectiveWithoutAStrictMarginScoresBelowAnyBound) {
  const GainEvaluator ev(Set(), BoundInputs(), Constant(-0.25), Options(Condition::kSf, DesignObjective::kBound, 4));
  const GainEvaluation e = ev.Evaluate(Gains::Paper(2), SearchPhase::kLocal);
  EXPECT_EQ(e.status, EvaluationStatus::kOk);
  EXPECT_EQ(e.score, -1e3 - 0.25);
  EXPECT_TRUE(std::isinf(e.bound));
}

TEST(GainEvaluator, SolverFailuresAndNonFiniteMarginsArePenalties) {
  MarginSolver nan_solver = [](const lmi::SdpProblem& p) {
    MarginSolution s;
    s.status = MarginSolution::Status::kSolved;
    s.t = std::nan("");
    s.x = Eigen::VectorXd::Zero(p.num_vars);
    return s;
  };
  MarginSolver failed = [](const lmi::SdpProblem&) {
    MarginSolution s;
    s.message = "stand-in failure";
    return s;
  };
  MarginSolver throwing = [](const lmi::SdpProblem&) -> MarginSolution { throw std::runtime_error("boom"); };
  for (auto [solver, says] : {std::pair{nan_solver, "the SDP solver failed"},
                              std::pair{failed, "stand-in failure"}, std::pair{throwing, "boom"}}) {
    const GainEvaluator ev(Set(), BoundInputs(), solver, Options(Condition::kSf, DesignObjective::kMargin, 4));
    const GainEvaluation e = ev.Evaluate(Gains::Paper(2), SearchPhase::kLocal);
    EXPECT_EQ(e.status, EvaluationStatus::kSolverFailed) << says;
    EXPECT_EQ(e.score, kPenaltyScore) << says;
    EXPECT_NE(e.message.find(says), std::string::npos) << e.message;
  }
}

TEST(GainEvaluator, NotHurwitzIsAPenaltyGradedByTheAbscissa) {
  Gains g = Gains::Paper(2);
  g.observer.row(0) << 1.0, 2.0;  // l1 < kd: A0 is not Hurwitz, Ac is
  int calls = 0;
  MarginSolver counting = [&calls](const lmi::SdpProblem& p) {
    ++calls;
    return Constant(0.5)(p);
  };
  const GainEvaluator obd(Set(), BoundInputs(), counting, Options(Condition::kObd, DesignObjective::kMargin, 4));
  const GainEvaluation e = obd.Evaluate(g, SearchPhase::kLocal);
  EXPECT_EQ(e.status, EvaluationStatus::kNotHurwitz);
  EXPECT_EQ(calls, 0);  // no solve
  EXPECT_DOUBLE_EQ(e.abscissa, SpectralAbscissa(LoopMatrices::From(g), true));
  EXPECT_GT(e.abscissa, 0.0);
  EXPECT_DOUBLE_EQ(e.score, kPenaltyScore * (1.0 + e.abscissa));
  EXPECT_NE(e.message.find("Ac or A0 is not Hurwitz"), std::string::npos) << e.message;
  // sf has no observer: the same gains are a stable loop there.
  const GainEvaluator sf(Set(), BoundInputs(), counting, Options(Condition::kSf, DesignObjective::kMargin, 4));
  const GainEvaluation s = sf.Evaluate(g, SearchPhase::kLocal);
  EXPECT_EQ(s.status, EvaluationStatus::kOk);
  EXPECT_EQ(s.score, 0.5);
  EXPECT_EQ(calls, 1);
}

TEST(SearchGains, BudgetSplitPhasesHistoryAndBest) {
  GainSearchOptions o = Options(Condition::kSf, DesignObjective::kMargin, 7);
  o.global_fraction = 0.3;  // lround(2.1) = 2 global, 5 local
  const GainEvaluator ev(Set(), BoundInputs(), DataDependent, o);
  const GainSearchResult r = SearchGains(Gains::Paper(2), ev);
  ASSERT_EQ(r.phases.size(), 3u);
  EXPECT_EQ(r.phases[0].name, SearchPhase::kStart);
  EXPECT_EQ(r.phases[0].evaluations, 1);
  EXPECT_EQ(r.phases[0].termination, "ok");
  EXPECT_EQ(r.phases[1].algorithm, "GN_DIRECT_L");
  EXPECT_EQ(r.phases[2].algorithm, "LN_BOBYQA");
  EXPECT_LE(r.phases[1].evaluations, 2);
  EXPECT_FALSE(r.phases[0].nlopt.has_value());  // the start is no NLopt phase
  for (int k : {1, 2}) {
    ASSERT_TRUE(r.phases[k].nlopt.has_value()) << k;
    EXPECT_EQ(r.phases[k].termination, ToString(*r.phases[k].nlopt)) << k;
  }
  EXPECT_LE(r.phases[2].evaluations, 5);
  EXPECT_GE(r.phases[1].evaluations, 1);
  ASSERT_EQ(int(r.history.size()), 1 + r.phases[1].evaluations + r.phases[2].evaluations);
  EXPECT_EQ(r.history[0].phase, SearchPhase::kStart);
  EXPECT_EQ(r.history[0].gains.pd, Gains::Paper(2).pd);
  double best = -std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < r.history.size(); ++k) {
    const GainEvaluation& e = r.history[k];
    const SearchPhase want = k == 0                               ? SearchPhase::kStart
                             : int(k) <= r.phases[1].evaluations ? SearchPhase::kGlobal
                                                                 : SearchPhase::kLocal;
    EXPECT_EQ(e.phase, want) << k;
    if (k > 0) {
      EXPECT_TRUE(o.box.Contains(e.gains, false)) << k;
    }
    best = std::max(best, e.score);
  }
  EXPECT_EQ(r.best.score, best);
  for (int p = 1; p < 3; ++p) {
    double pbest = -std::numeric_limits<double>::infinity();
    for (const auto& e : r.history)
      if (e.phase == r.phases[p].name) pbest = std::max(pbest, e.score);
    EXPECT_EQ(r.phases[p].best.score, pbest) << ToString(r.phases[p].name);
  }
  // The best's score is the stand-in's answer for its gains.
  EXPECT_EQ(ev.Evaluate(r.best.gains, SearchPhase::kLocal).score, r.best.score);
}

TEST(SearchGains, NoFreeGainOrNoBudgetRunsNoPhase) {
  GainSearchOptions o = Options(Condition::kSf, DesignObjective::kMargin, 5);
  o.box.pd_min = o.box.pd_max = Gains::Paper(2).pd;  // every searched gain fixed
  const GainSearchResult fixed = SearchGains(Gains::Paper(2), GainEvaluator(Set(), BoundInputs(), Constant(0.1), o));
  ASSERT_EQ(fixed.phases.size(), 3u);
  EXPECT_EQ(fixed.phases[1].termination, "no free gain");
  EXPECT_EQ(fixed.phases[2].termination, "no free gain");
  EXPECT_EQ(fixed.phases[1].evaluations + fixed.phases[2].evaluations, 0);
  EXPECT_EQ(fixed.history.size(), 1u);
  EXPECT_EQ(fixed.best.score, 0.1);
  o = Options(Condition::kSf, DesignObjective::kMargin, 3);
  o.global_fraction = 0.0;
  const GainSearchResult local = SearchGains(Gains::Paper(2), GainEvaluator(Set(), BoundInputs(), DataDependent, o));
  EXPECT_EQ(local.phases[1].termination, "no budget");
  EXPECT_EQ(local.phases[1].evaluations, 0);
  EXPECT_GE(local.phases[2].evaluations, 1);
}

TEST(SearchGains, InvalidStartGainsAreInputErrors) {
  const GainEvaluator ev(Set(), BoundInputs(), Constant(0.1), Options(Condition::kSf, DesignObjective::kMargin, 3));
  Gains g = Gains::Paper(2);
  g.pd(0, 0) = std::nan("");
  const std::string e = InputErrorOf([&] { SearchGains(g, ev); });
  EXPECT_EQ(e.rfind("design: start gains: ", 0), 0u) << e;
}

}  // namespace
}  // namespace fzlmi::design
