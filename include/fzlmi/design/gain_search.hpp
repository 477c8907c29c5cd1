#pragma once
/// @file
/// The search of the PD gains K (kp, kd per joint) and observer gains L (l1, l2 per
/// joint) of the controller (9)/(37) and observer (33)-(34) that maximise a certified
/// value of the stability condition over an uncertainty set (issue 4, item 5):
///
/// - `scale_margin`: s*, the largest factor on the set that one (P, P0) certifies
///   (fzlmi/design/margins.hpp, ComputeScaleMargin);
/// - `margin`: t*, the SPEC margin at the asked factor (SolveMarginOverSet);
/// - `bound`: the corrected ultimate bound on |e| (docs/derivation.md, step 8) at the
///   asked factor, from the maximum-margin certificate (minimised).
///
/// Every evaluation solves the inner problem with the LMI core; gains that make
/// Ac = A - B K or A0 = A + B K - L C (eq. (10), (39)) non-Hurwitz, or whose inner solve
/// fails, get a penalty score (never an exception). The search runs in log-gain
/// coordinates with NLopt: a global method (GN_DIRECT_L or GN_CRS2_LM, seeded by
/// nlopt::srand) on part of the budget, then a local derivative-free one (LN_BOBYQA or
/// LN_SBPLX) from the best point found. Deterministic: the same options give the same
/// evaluations in the same order.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/design/margins.hpp"
#include "fzlmi/design/nlopt_termination.hpp"
#include "fzlmi/design/ultimate_bounds.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

enum class DesignObjective { kScaleMargin, kMargin, kBound };
const char* ToString(DesignObjective o);
/// "scale_margin" | "margin" | "bound"; InputError otherwise.
DesignObjective ParseDesignObjective(const std::string& text);

/// The search box of the gains: element-wise bounds of the n x 2 matrices of `Gains`
/// (rows [kp kd] and [l1 l2]); 0 < min <= max; min == max holds a gain fixed.
struct GainBox {
  Eigen::MatrixXd pd_min, pd_max;
  Eigen::MatrixXd observer_min, observer_max;
  /// Says why not when the sizes differ from n x 2, an entry is not finite and > 0, or
  /// min > max (naming the gain: "kp of joint 1").
  bool IsValid(int n, std::string* why) const;
  /// True when `g` lies in the box (the observer gains only when `observer`).
  bool Contains(const Gains& g, bool observer) const;
};

struct GainSearchOptions {
  Condition condition = Condition::kObd;
  DesignObjective objective = DesignObjective::kScaleMargin;
  /// Factor on the set asked to be certified (the `margin` and `bound` objectives
  /// evaluate at it; `scale_margin` is certified when s* >= scale).
  double scale = 1.0;
  GainBox box;
  /// Inner evaluations of the NLopt phases in all (global and local).
  int budget = 60;
  /// Share of the budget the global phase gets (the local one has the rest).
  double global_fraction = 0.4;
  std::string global_algorithm = "GN_DIRECT_L";  ///< GN_DIRECT_L | GN_CRS2_LM
  std::string local_algorithm = "LN_BOBYQA";     ///< LN_BOBYQA | LN_SBPLX
  unsigned seed = 1;                             ///< nlopt::srand(seed) before each phase
  /// Relative tolerance of the local phase on the log gains.
  double x_tolerance = 1e-4;
  /// The inner s* search (its tolerance may be looser than the final certificate's).
  ScaleMarginOptions scale_margin;
  /// A margin t* <= this is "not strictly feasible".
  double margin_tolerance = 1e-7;
  bool IsValid(std::string* why) const;
};

/// How an evaluation of the inner problem ended.
enum class EvaluationStatus {
  kOk,            ///< the inner problem was solved; `score` is its value
  kNotHurwitz,    ///< Ac (or A0) is not Hurwitz: no Lyapunov function exists; a penalty score
  kSolverFailed,  ///< the LMI core did not solve the inner problem; a penalty score
};
const char* ToString(EvaluationStatus s);  ///< "ok" | "not_hurwitz" | "solver_failed"

/// A phase of the gain search: the start evaluation, the NLopt phases (SearchGains) and the
/// BMI refinement (DesignGains, design_search.hpp).
enum class SearchPhase { kStart, kGlobal, kLocal, kRefine };
const char* ToString(SearchPhase p);  ///< "start" | "global" | "local" | "refine" (design.json's words)
/// The inverse of ToString; InputError naming `what` otherwise.
SearchPhase ParseSearchPhase(const std::string& text, const std::string& what);

/// One evaluation of the inner problem.
struct GainEvaluation {
  Gains gains;
  SearchPhase phase = SearchPhase::kStart;
  EvaluationStatus status = EvaluationStatus::kOk;
  std::string message;       ///< why not ok
  double score = 0.0;        ///< the value maximised (penalties are <= kPenaltyScore)
  double scale_margin = 0.0; ///< s* (scale_margin objective)
  double margin = 0.0;       ///< t* (margin and bound objectives; t*(0) for s* = 0)
  double bound = 0.0;        ///< |e| bound (bound objective; inf when not available)
  double abscissa = 0.0;     ///< largest real part of the eigenvalues of Ac and A0 (Ac only for sf)
  double seconds = 0.0;
};

/// Scores at or below this are penalties (non-Hurwitz loops, failed solves).
inline constexpr double kPenaltyScore = -1e9;

/// Evaluates gains: the inner problem of the objective, solved by the LMI core.
class GainEvaluator {
 public:
  GainEvaluator(const LambdaSet& set, const BoundInputs& bounds, const MarginSolver& solver,
                const GainSearchOptions& options);
  /// Never throws for gains of the right size: a failure is a penalty score.
  GainEvaluation Evaluate(const Gains& gains, SearchPhase phase) const;
  /// Score of a certified value (objective's own units) as the evaluator ranks it.
  const GainSearchOptions& options() const { return o_; }

 private:
  const LambdaSet& set_;
  BoundInputs bounds_;
  MarginSolver solver_;
  GainSearchOptions o_;
};

/// Largest real part of the eigenvalues of Ac (and A0 when `observer`).
double SpectralAbscissa(const LoopMatrices& m, bool observer);

/// The coordinates the NLopt phases search: log of every gain whose box is not a point
/// (observer gains only for observer conditions), in the order kp_1, kd_1, [l1_1, l2_1,]
/// kp_2, ...
struct LogGainMap {
  Gains base;  ///< the gains held (fixed entries and, for sf, L)
  std::vector<std::pair<int, int>> entries;  ///< (matrix 0 = pd / 1 = observer, flat index row * 2 + col)
  std::vector<double> lower, upper;          ///< log bounds
  LogGainMap(const Gains& start, const GainBox& box, bool observer);
  int size() const { return static_cast<int>(entries.size()); }
  Gains ToGains(const std::vector<double>& x) const;
  std::vector<double> FromGains(const Gains& g) const;  ///< clamped into the box
};

struct PhaseSummary {
  SearchPhase name = SearchPhase::kStart;
  std::string algorithm;   ///< e.g. "GN_DIRECT_L"
  int evaluations = 0;
  GainEvaluation best;     ///< best of the phase (score); the start for kStart
  double seconds = 0.0;
  /// How an NLopt phase (kGlobal, kLocal) that ran ended; empty for the others and for one
  /// that did not run (no budget, no free gain).
  std::optional<NloptTermination> nlopt;
  std::string termination; ///< how the phase ended, in words (NLopt's: ToString(*nlopt), with details)
};

struct GainSearchResult {
  GainEvaluation best;                  ///< best of all phases
  std::vector<PhaseSummary> phases;
  std::vector<GainEvaluation> history;  ///< every evaluation, in order
};

/// Runs the start evaluation, the global phase, then the local one from the best point.
/// Throws InputError for invalid options or a start outside the box's sizes; never
/// throws for an evaluation's failure.
GainSearchResult SearchGains(const Gains& start, const GainEvaluator& evaluator);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
