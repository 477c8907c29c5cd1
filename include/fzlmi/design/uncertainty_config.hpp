#pragma once
/// @file
/// The uncertainty set of a configuration (section `uncertainty_set`, docs/config.md):
///
///   uncertainty_set:
///     mode: grid                  # grid | vertex (the box bounding the grid's entries)
///     coupling:                   # off-diagonal entries g_ij of M^-1
///       source: model             # model: sampled over the operating region; bounds: given
///       q_min: [0.0, 0.0]         # model: operating region (a joint with q_min = q_max
///       q_max: [3.14159, 0.0]     #        is held there)
///       samples: 9                # model: per joint; bounds: per entry
///       # bounds: h_min: -1.0, h_max: 1.0  (every off-diagonal entry, symmetric H)
///     approximation_error:        # diagonal of H: the errors eps_i of the estimates of g_ii
///       source: given             # given (eps0 below) | fitted (minimax fit, approximation_fit.hpp)
///       eps0: [0.1, 0.1]          # given: |eps_i| <= eps0_i
///       # fitted: region: {q_min: [..], q_max: [..], samples: 17}, recheck_refine: 4
///       samples: 3
///     inverse_gain_samples: 3     # d_i in [1/g_M,i, 1/g_m,i]; also g*_i in [g_m,i, g_M,i] (bounds)
///     recheck: {refine: 2, random_samples: 1000, seed: 1}
///
/// Points are the product, in this order, of the region's samples (joint 1 slowest), the
/// eps_i (eps_1 first), the d_i; for the section-5 arm with q1 in [0, pi], q2 = 0 and
/// 9, 3, 3 samples this is SPEC's paper:9,3,3 point for point.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "fzlmi/design/approximation_error.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// Where the coupling entries' ranges come from: the robot model over q_min..q_max, or the
/// config's h_min/h_max (uncertainty_set.coupling.source).
enum class CouplingSource { kModel, kBounds };
const char* ToString(CouplingSource s);  ///< model | bounds

struct UncertaintySetConfig {
  std::optional<UncertaintyMode> mode;  ///< not written: vertex for sf and obd, grid for ob57
  CouplingSource coupling_source = CouplingSource::kModel;
  Eigen::VectorXd q_min, q_max;
  int coupling_samples = 9;
  double h_min = 0.0, h_max = 0.0;  ///< bounds source
  /// kGiven: eps0 from the config; kFitted: eps0 filled in by FitApproximationError over
  /// the fit region (ReadCertifySetup does it; approximation_fit.hpp). No other value.
  ApproximationSource eps_source = ApproximationSource::kGiven;
  Eigen::VectorXd eps0;
  Eigen::VectorXd fit_q_min, fit_q_max;  ///< fitted: the region Omega_g of q
  int fit_samples = 17;                  ///< fitted: samples per joint of the fit grid
  int fit_recheck_refine = 4;            ///< fitted: the re-measure grid's refinement
  int eps_samples = 3;
  int d_samples = 3;
  int refine = 2;
  int random_samples = 1000;
  unsigned seed = 1;
};

/// Reads the section strictly for n joints (InputError naming the key).
UncertaintySetConfig ReadUncertaintySetConfig(const io::ConfigNode& node, int n);

/// The most points a configured set may have (the primary set and its re-check alike); the
/// reader refuses more, naming uncertainty_set.coupling.samples.
inline constexpr long double kMaxConfiguredSetPoints = 1'000'000.0L;

/// How many points BuildConfiguredSet makes at `refine` (an upper bound: an axis of zero width
/// is counted at full size), computed before any is made.
long double ConfiguredSetPointCount(const UncertaintySetConfig& cfg, int n, int refine);

/// What the model says about the bounds (Assumption 2): the range of g_ii(q) and g_ij(q)
/// over the region, and every sample where g_ii leaves joint i's [g_m,i, g_M,i].
struct ModelCheck {
  Eigen::VectorXd g_diag_min, g_diag_max;
  Eigen::MatrixXd g_min, g_max;
  std::vector<std::string> violations;
};

/// The set from the config at resolution `refine` (1: as configured; r > 1: r (k - 1) + 1
/// samples per coordinate), with joint i's estimate bounded by [g_lower(i), g_upper(i)]
/// (paper-notes 8): d_i in [1/g_upper(i), 1/g_lower(i)] (one value when they are equal, a
/// fixed estimate), g*_i in [g_lower(i), g_upper(i)] for the bounds source, and Assumption 2
/// checked joint by joint. `model` is needed for the model source (may be null otherwise).
/// `check` (optional) receives the model ranges and violations. InputError unless
/// 0 < g_lower(i) <= g_upper(i) for every joint.
LambdaSet BuildConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model,
                             const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper, int refine,
                             ModelCheck* check);
/// Every joint in [g_m, g_M] (0 < g_m < g_M).
LambdaSet BuildConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model, double g_m,
                             double g_M, int refine, ModelCheck* check);

/// `count` points drawn uniformly (std::mt19937 with `seed`, deterministic) from the
/// continuous set the configuration describes (joint i's bounds as in BuildConfiguredSet).
LambdaSet RandomConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model,
                              const Eigen::VectorXd& g_lower, const Eigen::VectorXd& g_upper, int count,
                              unsigned seed);
/// Every joint in [g_m, g_M].
LambdaSet RandomConfiguredSet(const UncertaintySetConfig& cfg, int n, const robot::Manipulator* model, double g_m,
                              double g_M, int count, unsigned seed);

/// The same kinds of set for a SPEC grid: the grid refined (paper: 2k - 1 points per
/// coordinate; halton: 4N points) and uniform random samples of the grid's ranges.
LambdaSet RefineSpecGrid(const GridSpec& spec);
LambdaSet RandomSpecSamples(const GridSpec& spec, int count, unsigned seed);

/// The box bounding the entries (H_ij i<j with H_ji = H_ij when every point is
/// symmetric, H_ii, d_i, and g*_i when the condition is obd) of `set`, as its vertices.
/// Exact for conditions multi-affine in those entries (docs/derivation.md). InputError
/// when the box has more than 2^20 vertices.
LambdaSet BoundingBoxVertices(const LambdaSet& set, Condition c);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
