#pragma once
/// @file
/// What `fzlmi design` computes, as one library call: the gain search (DesignGains), the
/// chosen gains rounded to the digits design.yaml stores, and the certificate of exactly
/// those gains by design::Certify, so that `fzlmi certify design.yaml` reproduces it. The
/// verdict is certify's (DecideCertificateStatus), never one of design's own.

#include <string>

#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/certify_setup.hpp"
#include "fzlmi/design/design_search.hpp"
#include "fzlmi/design/gain_search.hpp"

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

struct DesignRun {
  DesignOptions options;     ///< as run: the certify section's condition, scale and s* method copied in
  CertifyOptions certify;    ///< the certification's options (setup.options)
  Gains start;               ///< the config's gains
  GainSearchResult search;
  Gains chosen;              ///< the search's best, rounded (RoundedGains); L is the config's for sf
  Certificate certificate;   ///< Certify on `chosen`, with the config's set, bounds and options
  double certify_seconds = 0.0;

  bool UsesObserver() const;
  /// The condition holds on the certified set (condition_holds or scaled_diagnostic).
  bool ConditionHolds() const;
  /// Inner evaluations of every search phase.
  int Evaluations() const;
  /// One line: "STATUS (condition C, objective O, N evaluations): s* = ... (start ...)".
  std::string BriefReport() const;
};

/// A gain as design.yaml stores it: 6 significant digits (what is written is what is certified).
double RoundedGain(double v);
Gains RoundedGains(const Gains& g);

/// Runs the search from setup.gains over setup.set with setup's solver, then certifies the
/// rounded best gains as `fzlmi certify` would. `options.search`'s condition, scale, margin
/// tolerance and s* method are taken from setup.options. InputError when the options are
/// invalid or the scale is not > 0 (naming --scale / certify.scale).
DesignRun RunDesign(const CertifySetup& setup, DesignOptions options);

/// The evaluation's value in the objective's words ("s* = 0.45", "infeasible (why)").
std::string EvaluationValueText(const GainEvaluation& e, DesignObjective objective);

/// certificate.json of `fzlmi design`: the certificate's JSON (CertificateToJson) with a
/// "design" object (objective, start and chosen gains with their evaluations, search box,
/// budget, seed, phases, history).
std::string DesignRunToJson(const DesignRun& run);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
