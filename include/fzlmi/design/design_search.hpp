#pragma once
/// @file
/// `fzlmi design`'s search (issue 4, item 5): the start gains, the NLopt phases
/// (fzlmi/design/gain_search.hpp), then rounds of the Ipopt refinement of gains and
/// Lyapunov matrices together (fzlmi/design/bmi_refinement.hpp), each refined point
/// re-evaluated by the LMI core and kept only when its certified value is better.

#include <string>

#include "fzlmi/design/bmi_refinement.hpp"
#include "fzlmi/design/gain_search.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct DesignOptions {
  GainSearchOptions search;
  bool refine = true;           ///< run the Ipopt phase
  int refine_rounds = 2;        ///< refinement rounds (each from the best so far); stops at the first that does not improve
  BmiRefinementOptions refinement;
  bool IsValid(std::string* why) const;
};

/// Runs every phase. The result's `phases` are start, global, local and refine (the last
/// with the rounds' evaluations); `best` is the best certified value found by the LMI
/// core. Throws InputError for invalid options; never for a failed evaluation.
GainSearchResult DesignGains(const Gains& start, const LambdaSet& set, const BoundInputs& bounds,
                             const MarginSolver& solver, const DesignOptions& options);

/// The factor the refinement maximises t at for an evaluation: s* for the scale_margin
/// objective (0 when nothing is certified), the asked scale otherwise.
double RefinementScale(const GainEvaluation& e, const GainSearchOptions& o);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
