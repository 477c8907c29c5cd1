#include "fzlmi/fuzzy/gaussian_partition.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/vector_math.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::fuzzy {

GaussianPartition::GaussianPartition(Eigen::VectorXd centers, Eigen::VectorXd widths, const std::string& what)
    : centers_(std::move(centers)), widths_(std::move(widths)) {
  if (centers_.size() == 0) throw InputError(what + ": needs at least one fuzzy set");
  if (centers_.size() != widths_.size())
    throw InputError(what + ": " + std::to_string(centers_.size()) + " centres but " +
                     std::to_string(widths_.size()) + " widths");
  if (!centers_.allFinite() || !widths_.allFinite()) throw InputError(what + ": centres and widths must be finite");
  if (!(widths_.array() > 0.0).all()) throw InputError(what + ": widths must be > 0");
  inv_two_var_ = (2.0 * widths_.array().square()).inverse().matrix();
  const Eigen::Index m = centers_.size();
  if (m >= 2) {
    const double delta = (centers_(m - 1) - centers_(0)) / static_cast<double>(m - 1);
    const double scale = std::max(1.0, centers_.cwiseAbs().maxCoeff());
    bool even = delta > 0.0;
    for (Eigen::Index k = 0; k < m && even; ++k)
      even = std::abs(centers_(k) - (centers_(0) + static_cast<double>(k) * delta)) <= 1e-12 * scale &&
             widths_(k) == widths_(0);
    const double a = even ? delta * delta * inv_two_var_(0) : 0.0;
    // Far-apart narrow sets would overflow exp(b) inside the range: keep the general path.
    if (even && a <= 300.0) {
      regular_ = true;
      c0_ = centers_(0);
      delta_ = delta;
      inv_delta_ = 1.0 / delta;
      b_scale_ = delta / (widths_(0) * widths_(0));
      step_factor_.resize(m - 1);
      for (Eigen::Index j = 1; j < m; ++j) step_factor_(j - 1) = std::exp(-static_cast<double>(2 * j - 1) * a);
    }
  }
}

double GaussianPartition::Exp(double b) { return internal::Exp1(b); }

void GaussianPartition::Evaluate(double z, double* mu) const {
  const Eigen::Index m = centers_.size();
  for (Eigen::Index k = 0; k < m; ++k) {
    const double d = z - centers_[k];
    mu[k] = std::exp(-d * d * inv_two_var_[k]);
  }
}

void GaussianPartition::EvaluateNormalized(double z, double* mu) const {
  if (!regular_ || !std::isfinite(z)) {
    EvaluateNormalizedGeneral(z, mu);
    return;
  }
  const int m = static_cast<int>(centers_.size());
  const double pos = (z - c0_) * inv_delta_;
  const int ks = pos <= 0.0 ? 0 : (pos >= m - 1 ? m - 1 : static_cast<int>(pos + 0.5));  // nearest centre
  const double u = z - (c0_ + ks * delta_);
  const double b = b_scale_ * u;
  const double r = Exp(b);  // |b| <= a <= 300 inside the range; outside, only one side is used
  const double rinv = 1.0 / r;
  mu[ks] = 1.0;
  double sum = 1.0, w = 1.0;
  for (int j = 1; ks + j < m; ++j) {  // towards larger centres: factor exp(b - (2j - 1) a)
    w *= r * step_factor_[j - 1];
    mu[ks + j] = w;
    sum += w;
  }
  w = 1.0;
  for (int j = 1; ks - j >= 0; ++j) {  // towards smaller centres: factor exp(-b - (2j - 1) a)
    w *= rinv * step_factor_[j - 1];
    mu[ks - j] = w;
    sum += w;
  }
  const double inv = 1.0 / sum;
  for (int k = 0; k < m; ++k) mu[k] *= inv;
}

void GaussianPartition::EvaluateNormalizedGeneral(double z, double* mu) const {
  const Eigen::Index m = centers_.size();
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < m; ++k) {
    const double d = z - centers_[k];
    mu[k] = d * d * inv_two_var_[k];
    smallest = std::min(smallest, mu[k]);
  }
  double sum = 0.0;
  for (Eigen::Index k = 0; k < m; ++k) {
    mu[k] = std::exp(smallest - mu[k]);  // the largest is exp(0) = 1, so sum >= 1
    sum += mu[k];
  }
  const double inv = 1.0 / sum;
  for (Eigen::Index k = 0; k < m; ++k) mu[k] *= inv;
}

}  // namespace fzlmi::fuzzy
