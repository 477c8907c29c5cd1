#include "fzlmi/robot/two_link_arm.hpp"

#include <cmath>

#include "core/vector_math.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::robot {

const char* ToString(UncertaintySelection s) {
  switch (s) {
    case UncertaintySelection::kNone: return "none";
    case UncertaintySelection::kTauD: return "tau_d";
    case UncertaintySelection::kTauC: return "tau_c";
    case UncertaintySelection::kBoth: return "both";
  }
  return "none";
}

bool ParseUncertainty(const std::string& text, UncertaintySelection* out) {
  for (auto s : {UncertaintySelection::kNone, UncertaintySelection::kTauD, UncertaintySelection::kTauC,
                 UncertaintySelection::kBoth})
    if (text == ToString(s)) {
      *out = s;
      return true;
    }
  return false;
}

const char* ToString(TwoLinkVariant v) { return v == TwoLinkVariant::kPaper ? "paper" : "lagrangian"; }

bool TwoLinkArmOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  const double pos[] = {m1, m2, l1, l2};
  const char* names[] = {"m1", "m2", "l1", "l2"};
  for (int i = 0; i < 4; ++i)
    if (!std::isfinite(pos[i]) || !(pos[i] > 0.0)) return fail(std::string(names[i]) + " must be a finite number > 0");
  if (!std::isfinite(gravity) || gravity < 0.0) return fail("gravity must be a finite number >= 0");
  if (!viscous.allFinite() || !amplitude.allFinite() || !frequency.allFinite() || !coulomb.allFinite())
    return fail("uncertainty coefficients must be finite");
  if (!std::isfinite(sign_smoothing) || sign_smoothing < 0.0) return fail("sign_smoothing must be >= 0");
  return true;
}

namespace {
/// k when w is an integer in [1, 8] (section 5's w = 3, 2), else 0.
inline int SmallInteger(double w) {
  return (w >= 1.0 && w <= 8.0 && w == std::floor(w)) ? static_cast<int>(w) : 0;
}
}  // namespace

TwoLinkArm::TwoLinkArm(const TwoLinkArmOptions& options) : options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("two-link arm: " + why);
  const auto& o = options_;
  m11_ = (o.m1 + o.m2) * o.l1 * o.l1;
  m12_ = o.m2 * o.l1 * o.l2;
  neg_m12_ = -o.m2 * o.l1 * o.l2;
  m22_ = o.m2 * o.l2 * o.l2;
  g1_ = -o.gravity * (o.m1 + o.m2) * o.l1;
  g2_ = -o.gravity * o.m2 * o.l2;
  for (int i = 0; i < 2; ++i) tau_c_multiple_[i] = SmallInteger(o.frequency(i));
}

std::string TwoLinkArm::name() const { return std::string("two_link/") + ToString(options_.variant); }

void TwoLinkArm::Inertia(const Vec& q, Mat* M) const {
  const auto& o = options_;
  const double m12 = o.m2 * o.l1 * o.l2 * std::cos(q(0) - q(1));  // (s1 s2 + c1 c2) = cos(q1 - q2)
  *M << (o.m1 + o.m2) * o.l1 * o.l1, m12, m12, o.m2 * o.l2 * o.l2;
}

void TwoLinkArm::Coriolis(const Vec& q, const Vec& qd, Vec* c) const {
  const auto& o = options_;
  const double h = o.m2 * o.l1 * o.l2 * std::sin(q(1) - q(0));  // (c1 s2 - s1 c2) = sin(q2 - q1)
  (*c)(0) = -h * qd(1) * qd(1);
  (*c)(1) = (o.variant == TwoLinkVariant::kPaper ? -h : h) * qd(0) * qd(0);
}

void TwoLinkArm::Gravity(const Vec& q, Vec* g) const {
  const auto& o = options_;
  (*g)(0) = -o.gravity * (o.m1 + o.m2) * std::sin(q(0)) * o.l1;
  (*g)(1) = -o.gravity * o.m2 * o.l2 * std::sin(q(1));
}

void TwoLinkArm::ContinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_c) const {
  if (!HasTauC(options_.uncertainty)) {
    tau_c->setZero();
    return;
  }
  const auto& o = options_;
  for (int i = 0; i < 2; ++i) (*tau_c)(i) = o.viscous(i) * qd(i) + o.amplitude(i) * std::sin(o.frequency(i) * q(i));
}

namespace {
inline double Sign(double v, double smoothing) {
  if (smoothing > 0.0) return std::tanh(v / smoothing);
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}
}  // namespace

void TwoLinkArm::DiscontinuousUncertainty(const Vec& /*q*/, const Vec& qd, Vec* tau_d) const {
  if (!HasTauD(options_.uncertainty)) {
    tau_d->setZero();
    return;
  }
  for (int i = 0; i < 2; ++i) (*tau_d)(i) = options_.coulomb(i) * Sign(qd(i), options_.sign_smoothing);
}

double TwoLinkArm::PotentialEnergy(const Vec& q) const {
  // V = g [(m1 + m2) l1 cos q1 + m2 l2 cos q2]; dV/dq is the printed g(q).
  const auto& o = options_;
  return o.gravity * ((o.m1 + o.m2) * o.l1 * std::cos(q(0)) + o.m2 * o.l2 * std::cos(q(1)));
}

namespace {

/// sin(k x) from s = sin x, c = cos x for a small integer k (angle addition, k steps).
inline double SinMultiple(int k, double s, double c) {
  double sk = s, ck = c;
  for (int j = 1; j < k; ++j) {
    const double sn = sk * c + ck * s;
    ck = ck * c - sk * s;
    sk = sn;
  }
  return sk;
}

}  // namespace

void TwoLinkArm::InertialTerms(const Vec& q, const Vec& qd, Mat* M, Vec* c, Vec* g, Vec* tau_c, Mat* G) const {
  // One sin and one cos per joint angle, both angles in one vector call (core/vector_math.hpp);
  // everything else follows by angle addition (the hot path of the simulation). The constant
  // factors are precomputed with the grouping of the expressions they replace
  // ((m1 + m2) l1 l1 = ((m1 + m2) l1) l1, ...), so precomputing them changes no value.
  const double angles[2] = {q(0), q(1)};
  double sn[2], cs[2];
  internal::SinCos2(angles, sn, cs);
  InertialTermsAt(sn, cs, q, qd, M, c, g, tau_c, G);
}

void TwoLinkArm::InertialTermsAt(const double* sn, const double* cs, const Vec& q, const Vec& qd, Mat* M, Vec* c,
                                 Vec* g, Vec* tau_c, Mat* G) const {
  const auto& o = options_;
  const double s1 = sn[0], c1 = cs[0], s2 = sn[1], c2 = cs[1];
  const double cd = s1 * s2 + c1 * c2;  // cos(q1 - q2), as printed
  const double sd = s1 * c2 - c1 * s2;  // sin(q1 - q2)
  const double a = m11_, b = m12_ * cd, dd = m22_;
  *M << a, b, b, dd;
  const double h = neg_m12_ * sd;  // m2 l1 l2 sin(q2 - q1) = m2 l1 l2 (c1 s2 - s1 c2)
  (*c)(0) = -h * qd(1) * qd(1);
  (*c)(1) = (o.variant == TwoLinkVariant::kPaper ? -h : h) * qd(0) * qd(0);
  (*g)(0) = g1_ * s1;
  (*g)(1) = g2_ * s2;
  if (HasTauC(o.uncertainty)) {
    for (int i = 0; i < 2; ++i) {
      const int k = tau_c_multiple_[i];
      const double sw = k ? SinMultiple(k, sn[i], cs[i]) : std::sin(o.frequency(i) * q(i));
      (*tau_c)(i) = o.viscous(i) * qd(i) + o.amplitude(i) * sw;
    }
  } else {
    tau_c->setZero();
  }
  const double inv_det = 1.0 / (a * dd - b * b);  // det = l1^2 l2^2 m2 (m1 + m2 sin^2 delta) > 0
  *G << dd * inv_det, -b * inv_det, -b * inv_det, a * inv_det;
}

void TwoLinkArm::Evaluate(const Vec& q, const Vec& qd, ModelTerms<2>* t) const {
  const auto& o = options_;
  const double angles[2] = {q(0), q(1)};
  internal::SinCos2(angles, t->sin_q.data(), t->cos_q.data());
  InertialTermsAt(t->sin_q.data(), t->cos_q.data(), q, qd, &t->M, &t->c, &t->g, &t->tau_c, &t->G);
  if (HasTauD(o.uncertainty)) {
    for (int i = 0; i < 2; ++i) t->tau_d(i) = o.coulomb(i) * Sign(qd(i), o.sign_smoothing);
  } else {
    t->tau_d.setZero();
  }
  t->F.noalias() = -t->G * (t->c + t->g + t->tau_c);
  t->d.noalias() = -t->G * t->tau_d;
}

void TwoLinkArm::Drift(const Vec& q, const Vec& qd, Vec* F) const {
  Mat M, G;
  Vec c, g, tau_c;
  InertialTerms(q, qd, &M, &c, &g, &tau_c, &G);
  F->noalias() = -G * (c + g + tau_c);
}

void TwoLinkArm::DriftAtPose(const ModelTerms<2>& at_q, const Vec& q, const Vec& qd, Vec* F) const {
  Mat M, G;
  Vec c, g, tau_c;
  InertialTermsAt(at_q.sin_q.data(), at_q.cos_q.data(), q, qd, &M, &c, &g, &tau_c, &G);
  F->noalias() = -G * (c + g + tau_c);
}

}  // namespace fzlmi::robot
