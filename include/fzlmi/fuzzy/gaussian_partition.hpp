#pragma once
/// @file
/// The fuzzy sets of one input variable: Gaussian membership functions (6) of the paper,
///   mu_k(z) = exp(-(z - c_k)^2 / (2 sigma_k^2)),  k = 1..m.

#include <Eigen/Core>
#include <cmath>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::fuzzy {

class GaussianPartition {
 public:
  GaussianPartition() = default;
  /// Throws InputError when the sizes differ, a list is empty, a value is not finite or a
  /// width is not > 0. `what` names the variable in messages.
  GaussianPartition(Eigen::VectorXd centers, Eigen::VectorXd widths, const std::string& what = "fuzzy set");

  int size() const { return static_cast<int>(centers_.size()); }
  const Eigen::VectorXd& centers() const { return centers_; }
  const Eigen::VectorXd& widths() const { return widths_; }

  /// The memberships mu_k(z) of (6), k = 0..size()-1, into mu[0..size()).
  void Evaluate(double z, double* mu) const;
  /// The memberships divided by their sum (they then sum to one). Computed from the
  /// exponents shifted by their minimum, so it never divides 0 by 0 far from every centre.
  /// For evenly spaced centres with one width (a "regular distribution", as the paper's)
  /// it needs a single exp(): with k* the nearest centre, u = z - c_k*, a = D^2 / (2 s^2) and
  /// b = D u / s^2, neighbour k* + j has the relative weight exp(j b - j^2 a), built as a
  /// product of exp(+-b) and precomputed exp(-(2j - 1) a).
  void EvaluateNormalized(double z, double* mu) const;
  /// EvaluateNormalized for a partition of exactly M sets (precondition: M == size()), inline
  /// so that a caller evaluating several variables overlaps their latencies. The same
  /// operations in the same order as EvaluateNormalized, hence the same values, bit for bit
  /// (tests/fuzzy/fuzzy_basis_test.cpp).
  template <int M>
  void EvaluateNormalizedFixed(double z, double* mu) const;
  /// The one-exp path of EvaluateNormalizedFixed split at its exp(), for a caller that takes
  /// several variables' exponentials in one vector call: RegularExponent gives the nearest
  /// centre ks and the exponent b (false, and nothing set, when the path does not apply: the
  /// sets are not regular or z is not finite), RegularMemberships the normalised memberships
  /// from r = exp(b) computed as Exp() computes it. Together the same values as
  /// EvaluateNormalized, bit for bit.
  template <int M>
  bool RegularExponent(double z, int* ks, double* b) const;
  template <int M>
  void RegularMemberships(int ks, double r, double* mu) const;
  /// The exp() of the one-exp path: glibc's vector exp (lane 0) where available
  /// (src/core/vector_math.hpp), so that one value and a vector call of two give the same bits.
  static double Exp(double b);
  /// True when EvaluateNormalized takes the one-exp path.
  bool regular() const { return regular_; }
  /// The constants of the one-exp path (meaningful when regular()), for an evaluator of
  /// several variables or runs at once that must reproduce RegularExponent and
  /// RegularMemberships bit for bit (src/sim/batch_kernel.hpp).
  struct RegularForm {
    double c0, delta, inv_delta, b_scale;
    const double* step_factor;  ///< exp(-(2j - 1) a), j = 1..size()-1
  };
  RegularForm regular_form() const { return {c0_, delta_, inv_delta_, b_scale_, step_factor_.data()}; }

 private:
  void EvaluateNormalizedGeneral(double z, double* mu) const;
  bool regular_ = false;
  double c0_ = 0, delta_ = 0, inv_delta_ = 0, b_scale_ = 0;
  Eigen::VectorXd step_factor_;  // exp(-(2j - 1) a), j = 1..m-1
  Eigen::VectorXd centers_;
  Eigen::VectorXd inv_two_var_;  // 1 / (2 sigma^2)
  Eigen::VectorXd widths_;
};

template <int M>
inline bool GaussianPartition::RegularExponent(double z, int* ks, double* b) const {
  static_assert(M >= 1, "at least one set");
  if (!regular_ || !std::isfinite(z)) return false;
  // The arithmetic of EvaluateNormalized (gaussian_partition.cpp) with the set count known.
  const double pos = (z - c0_) * inv_delta_;
  const int k = pos <= 0.0 ? 0 : (pos >= M - 1 ? M - 1 : static_cast<int>(pos + 0.5));
  const double u = z - (c0_ + k * delta_);
  *ks = k;
  *b = b_scale_ * u;
  return true;
}

template <int M>
inline void GaussianPartition::RegularMemberships(int ks, double r, double* mu) const {
  const double rinv = 1.0 / r;
  const double* sf = step_factor_.data();
  if constexpr (M == 3) {  // the loops below, unrolled for each nearest centre (w = 1 * f is f)
    double sum;
    if (ks == 1) {
      const double up = r * sf[0], down = rinv * sf[0];
      sum = (1.0 + up) + down;
      const double inv = 1.0 / sum;
      mu[0] = down * inv;
      mu[1] = 1.0 * inv;
      mu[2] = up * inv;
    } else if (ks == 0) {
      const double w1 = r * sf[0], w2 = w1 * (r * sf[1]);
      sum = (1.0 + w1) + w2;
      const double inv = 1.0 / sum;
      mu[0] = 1.0 * inv;
      mu[1] = w1 * inv;
      mu[2] = w2 * inv;
    } else {
      const double w1 = rinv * sf[0], w2 = w1 * (rinv * sf[1]);
      sum = (1.0 + w1) + w2;
      const double inv = 1.0 / sum;
      mu[0] = w2 * inv;
      mu[1] = w1 * inv;
      mu[2] = 1.0 * inv;
    }
    return;
  }
  mu[ks] = 1.0;
  double sum = 1.0, w = 1.0;
  for (int j = 1; j < M && ks + j < M; ++j) {
    w *= r * sf[j - 1];
    mu[ks + j] = w;
    sum += w;
  }
  w = 1.0;
  for (int j = 1; j < M && ks - j >= 0; ++j) {
    w *= rinv * sf[j - 1];
    mu[ks - j] = w;
    sum += w;
  }
  const double inv = 1.0 / sum;
  for (int k = 0; k < M; ++k) mu[k] *= inv;
}

template <int M>
inline void GaussianPartition::EvaluateNormalizedFixed(double z, double* mu) const {
  int ks;
  double b;
  if (!RegularExponent<M>(z, &ks, &b)) {
    EvaluateNormalizedGeneral(z, mu);
    return;
  }
  RegularMemberships<M>(ks, Exp(b), mu);
}

}  // namespace fzlmi::fuzzy

FZLMI_PUBLIC_END
