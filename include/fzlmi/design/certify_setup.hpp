#pragma once
/// @file
/// What `fzlmi certify` and `fzlmi design` read from a config (sections robot, fuzzy,
/// controller, uncertainty_set and certify, strictly) and the flags that override it:
/// the certification options, the bound inputs, the gains, the uncertainty set with its
/// re-check sets and the model's violations of Assumption 2. Both subcommands read the
/// same keys the same way, so a design's config certifies as `fzlmi certify` would.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "fzlmi/design/approximation_error.hpp"
#include "fzlmi/design/certification.hpp"
#include "fzlmi/design/margins.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/design/margin_solvers.hpp"
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Flag values ("" / empty: the config's).
struct CertifyOverrides {
  std::string condition, mode, grid, route, solver;
  std::optional<double> scale;
};

struct CertifySetup {
  std::unique_ptr<robot::Manipulator> model;
  int n = 0;
  CertifyOptions options;
  BoundInputs bounds;
  Gains gains;                          ///< controller.K, controller.L
  MarginSolverKind solver = MarginSolverKind::kBarrier;  ///< certify.solver, --solver
  /// The LMI core's options for the barrier solver (certify.max_iterations).
  lmi::BarrierSolverOptions barrier;
  UncertaintyMode mode = UncertaintyMode::kGrid;  ///< of `set`
  LambdaSet set;                        ///< vertices already taken in vertex mode
  std::vector<LambdaSet> rechecks;
  std::vector<std::string> violations;  ///< make a certificate not certified
  std::vector<std::string> notes;       ///< for reports
  /// Where eps0 came from (fitted: the fit's report), copied into the certificate.
  ApproximationErrorReport approximation;
};

/// Reads the sections and applies the overrides; the caller skips or reads the other
/// sections and then calls Config::RejectUnknownKeys(). InputError naming the key or flag.
CertifySetup ReadCertifySetup(const io::ConfigNode& root, const CertifyOverrides& flags);

/// Certifies what `setup` asks (its set, gains, bounds and options, with the solver it
/// names for the synthesis route): what `fzlmi certify` and `fzlmi verify CONFIG` compute.
Certificate CertifyAsConfigured(const CertifySetup& setup);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
