#pragma once
/// @file
/// The bounded varying terms of the stability conditions (paper-notes item 6):
/// Lambda1 = H(q) [Theta_g Psi(q)]^-1 and zeta1 = Lambda1 K, with H the coupling entries
/// g_ij(q) of M^-1(q) off the diagonal and the approximation errors eps_i of the fuzzy
/// estimates of g_ii on it, and [Theta_g Psi]^-1 = diag(d_i), d_i in [1/g_M,i, 1/g_m,i]
/// (joint i's bounds of the projection; one shared [g_m, g_M] unless given per joint).
/// The re-derived observer condition (docs/derivation.md) also needs
/// Delta = Theta_g-bar Psi [Theta_g Psi]^-1 = diag(g*_i d_i - 1), with g*_i = theta*_gi^T psi_i
/// = g_ii - eps_i the optimal fuzzy estimate of g_ii.
///
/// A point of the set is (H, d, g*); a set is a list of points (a grid, or the vertices
/// of a box). The SPEC grids (../shared/bench/SPEC.md) are built here exactly as SPEC
/// defines them, in SPEC's point order (which fixes the block order of SDPA exports).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::design {

/// One point of the uncertainty set.
struct UncertaintyPoint {
  Eigen::MatrixXd H;       ///< n x n: coupling off the diagonal, approximation errors on it
  Eigen::VectorXd d;       ///< diagonal of [Theta_g Psi]^-1
  Eigen::VectorXd g_star;  ///< diagonal of Theta_g^* Psi (used by the obd condition only)
  Eigen::VectorXd coords;  ///< the coordinates that generated the point (named by the set)
};

/// Lambda1 at a point, scaled: s H diag(d).
Eigen::MatrixXd ScaledLambda(const UncertaintyPoint& p, double s);
/// Delta at a point, scaled: s (diag(g*) diag(d) - I).
Eigen::MatrixXd ScaledDelta(const UncertaintyPoint& p, double s);

/// How a set's points stand for the box they come from: a grid (the condition imposed at
/// the points and re-checked on finer sets), the vertices of the bounding box (exact over
/// the box for conditions multi-affine in its entries) or random samples (re-checks only).
enum class UncertaintyMode { kGrid, kVertex, kRandom };
const char* ToString(UncertaintyMode m);  ///< "grid" | "vertex" | "random"
/// Parses "grid" or "vertex" (the modes a certificate can be made in); `what` names the
/// key or flag for the InputError otherwise.
UncertaintyMode ParseUncertaintyMode(const std::string& text, const std::string& what);

/// A finite uncertainty set: the points a condition is imposed at.
struct LambdaSet {
  int n = 0;                                   ///< joints
  UncertaintyMode mode = UncertaintyMode::kGrid;
  std::string description;                     ///< e.g. "paper:9,3,3" or "vertex box, 7 entries"
  std::vector<std::string> coordinate_names;   ///< names of UncertaintyPoint::coords
  std::vector<UncertaintyPoint> points;
};

/// A grid named as in SPEC: `paper:ND,NE,NDD`, `halton:n,N`, or one of SPEC's sizes
/// S, M, L, XL (paper:5,2,2 / 9,3,3 / 17,3,5 / 33,3,10).
struct GridSpec {
  enum class Kind { kPaper, kHalton };
  Kind kind = Kind::kPaper;
  int nd = 0, ne = 0, ndd = 0;  ///< paper grid sizes
  int joints = 0, count = 0;    ///< halton: n and N
  std::string text;             ///< canonical form ("paper:9,3,3")

  /// Number of points.
  long long Size() const;
};

/// Parses a grid name. Throws InputError naming the text and the problem.
GridSpec ParseGridSpec(const std::string& text);

/// The SPEC grid. `paper`: n = 2, points ordered as the Cartesian product of
/// (delta, eps1, eps2, d1, d2) with delta varying slowest and d2 fastest; g*_i =
/// g_ii(delta) - eps_i from the section-5 arm (m1 = m2 = l1 = l2 = 1).
/// `halton`: SPEC's coordinates (H_ij i<j row-major in [-h0, h0], h0 = 1/(n-1); H_ii in
/// [-0.1, 0.1]; d_i in [0.4, 2]) followed, for the obd condition, by g*_1..g*_n in
/// [0.5, 2.5] on the next primes (an extension of SPEC, which does not define g*; the
/// first p coordinates are SPEC's, so sf and ob57 problems are SPEC's exactly).
LambdaSet MakeSpecGrid(const GridSpec& spec);

/// Radical inverse of k in base b (van der Corput), the Halton coordinate.
double RadicalInverse(long long k, int base);
/// The first `count` primes.
std::vector<int> FirstPrimes(int count);
/// `count` points uniformly spread over [lo, hi], both ends included; one point: the middle.
std::vector<double> UniformGrid(double lo, double hi, int count);
/// The product of per-joint UniformGrid(lo_i, hi_i, count) (a joint with lo_i = hi_i has
/// the one point lo_i), joint 1 slowest: the sampled operating region of q.
std::vector<Eigen::VectorXd> RegionGrid(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int count);

}  // namespace fzlmi::design

FZLMI_PUBLIC_END
