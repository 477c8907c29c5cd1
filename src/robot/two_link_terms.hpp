#pragma once
/// @file
/// The section-5 arm's terms of (1) and (2) written once, on a scalar type S: `double` (a
/// point; tests check it against TwoLinkArm::Evaluate) and `fzlmi::internal::Ball` (Arb's
/// balls: an enclosure over a box of states and parameters, robot/two_link_enclosure.hpp).
///
/// Model (section 5 of the paper, two_link_arm.hpp): point masses, absolute angles from the
/// upward vertical, a payload at the tip of link 2 that adds to m2 everywhere (m2' = m2 +
/// payload), delta = q1 - q2:
///   M = [[(m1 + m2') l1^2, m2' l1 l2 cos delta], [m2' l1 l2 cos delta, m2' l2^2]],
///   c1 = -m2' l1 l2 sin(q2 - q1) qd2^2, c2 = +-m2' l1 l2 sin(q2 - q1) qd1^2 (+ lagrangian,
///   - paper), g = [-(m1 + m2') grav l1 sin q1, -m2' grav l2 sin q2],
///   tau_c,i = b_i qd_i + a_i sin(w_i q_i), tau_d,i = f_i sign(qd_i) (sign(0) = 0) or
///   f_i tanh(qd_i / s) when sign_smoothing s > 0;  F + d = -M^-1 (c + g + tau_c + tau_d).
///
/// Interval form. det M = a d - b^2 subtracts two nearly equal products, whose interval
/// difference is far wider than the determinant; the closed form
///   det = l1^2 l2^2 m2' (m1 + m2' sin^2 delta) = l1^2 l2^2 m2' D
/// has no cancellation, and the adjugate's common factors cancel against it:
///   G11 = 1 / (l1^2 D), G12 = G21 = -cos delta / (l1 l2 D), G22 = (m1 + m2') / (m2' l2^2 D),
/// each parameter appearing fewer times (in ball arithmetic every repeated occurrence of a
/// quantity widens the result: the dependency problem). F + d is then -(1/D) [N1, N2] with
/// N = D G r (one division by D, not three).

#include <cmath>

#include "core/ball.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/robot/two_link_arm.hpp"

namespace fzlmi::robot {
struct TwoLinkParameterBox;
}

namespace fzlmi::robot::internal {

// The double forms of the elementary functions the template calls (the Ball forms are found
// by argument-dependent lookup in fzlmi::internal).
inline double Sqr(double x) { return x * x; }
inline double Sin(double x) { return std::sin(x); }
inline double Tanh(double x) { return std::tanh(x); }
inline void SinCos(double x, double* s, double* c) {
  *s = std::sin(x);
  *c = std::cos(x);
}
inline double MulPositive(double x, double y) { return x * y; }
inline double NonnegativePart(double x) { return x; }
/// sign(v) with sign(0) = 0 (TwoLinkArm's tau_d).
inline double SignEnclosure(double v) { return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0); }

/// The arm's parameters as scalars S (points or balls). Uncertainty terms that `uncertainty`
/// does not select are zero whatever their coefficients.
template <class S>
struct TwoLinkParams {
  TwoLinkVariant variant = TwoLinkVariant::kLagrangian;
  UncertaintySelection uncertainty = UncertaintySelection::kNone;
  double gravity = 9.81;
  double sign_smoothing = 0.0;  ///< 0: sign() with sign(0) = 0; s > 0: tanh(qd / s)
  /// Leave M, G, c and g unset (they are outputs only: F + d takes its own form and det,
  /// D are still computed), for callers that need F + d alone at many boxes.
  bool drift_only = false;
  S m1{1.0}, m2{1.0}, l1{1.0}, l2{1.0};
  S payload{0.0};  ///< point mass at the tip of link 2 (adds to m2)
  S viscous[2] = {S(1.0), S(1.2)};
  S amplitude[2] = {S(10.0), S(5.0)};
  S frequency[2] = {S(3.0), S(2.0)};
  S coulomb[2] = {S(2.0), S(1.0)};
};

/// Every term at one point (S = double) or enclosures over a box (S = Ball).
template <class S>
struct TwoLinkTerms {
  S M[2][2];
  S det;  ///< det M by the closed form l1^2 l2^2 m2' D
  S D;    ///< m1 + m2' sin^2(q1 - q2) (det / (l1^2 l2^2 m2'))
  S G[2][2];
  S c[2], g[2], tau_c[2], tau_d[2];
  S drift[2];  ///< F + d of (2)
};

/// What the terms of q alone leave for the rest: sin and cos of delta = q1 - q2, m2', and
/// D G (G without its factor 1/D).
template <class S>
struct InertiaParts {
  S sd, cd, m2p, m12, l1l2, dg00, dg01, dg11, inv_d;
};

/// M, det, D and G at q (what G needs; q alone), and the parts the drift reuses.
template <class S>
void EvaluateInertia(const TwoLinkParams<S>& p, const S q[2], TwoLinkTerms<S>* t, InertiaParts<S>* parts) {
  InertiaParts<S>& x = *parts;
  x.m2p = p.m2 + p.payload;
  SinCos(q[0] - q[1], &x.sd, &x.cd);
  const S l1l1 = Sqr(p.l1), l2l2 = Sqr(p.l2);
  x.l1l2 = p.l1 * p.l2;
  x.m12 = p.m1 + x.m2p;
  if (!p.drift_only) {
    t->M[0][0] = x.m12 * l1l1;
    t->M[0][1] = x.m2p * x.l1l2 * x.cd;
    t->M[1][0] = t->M[0][1];
    t->M[1][1] = x.m2p * l2l2;
  }
  t->D = p.m1 + NonnegativePart(x.m2p * Sqr(x.sd));  // m2' sin^2 >= 0: D >= m1
  // Every factor is positive: their product from the ends (a ball product of wide positive
  // balls may reach 0 though the determinant does not).
  t->det = MulPositive(l1l1 * l2l2, x.m2p * t->D);
  x.inv_d = 1.0 / t->D;
  // D G = [[1 / l1^2, -cos delta / (l1 l2)], [same, (m1 + m2') / (m2' l2^2)]].
  x.dg00 = 1.0 / l1l1;
  x.dg01 = -x.cd / x.l1l2;
  x.dg11 = x.m12 / (x.m2p * l2l2);
  if (p.drift_only) return;
  t->G[0][0] = x.dg00 * x.inv_d;
  t->G[0][1] = x.dg01 * x.inv_d;
  t->G[1][0] = t->G[0][1];
  t->G[1][1] = x.dg11 * x.inv_d;
}

/// M, det, D and G at q.
template <class S>
void EvaluateInertia(const TwoLinkParams<S>& p, const S q[2], TwoLinkTerms<S>* t) {
  InertiaParts<S> parts;
  EvaluateInertia(p, q, t, &parts);
}

/// Every term at (q, qd). `sign_qd`, when given, replaces sign(qd_i) in tau_d of the
/// unsmoothed model (a caller that knows the box of qd exactly, e.g. [0, w], passes its
/// sign's enclosure, which a ball of that box may lose to rounding); nullptr: SignEnclosure.
template <class S>
void EvaluateTerms(const TwoLinkParams<S>& p, const S q[2], const S qd[2], TwoLinkTerms<S>* t,
                   const S* sign_qd = nullptr) {
  InertiaParts<S> x;
  EvaluateInertia(p, q, t, &x);
  const S& m2p = x.m2p;
  // c with k = m2' l1 l2 sin(q1 - q2) = -m2' l1 l2 sin(q2 - q1).
  S s1, c1, s2, c2;
  SinCos(q[0], &s1, &c1);
  SinCos(q[1], &s2, &c2);
  if (!p.drift_only) {
    const S k = m2p * x.l1l2 * x.sd;
    t->c[0] = k * Sqr(qd[1]);
    t->c[1] = (p.variant == TwoLinkVariant::kPaper ? k : -k) * Sqr(qd[0]);
    t->g[0] = (-p.gravity) * (x.m12 * p.l1) * s1;
    t->g[1] = (-p.gravity) * (m2p * p.l2) * s2;
  }
  for (int i = 0; i < 2; ++i) {
    t->tau_c[i] = HasTauC(p.uncertainty) ? p.viscous[i] * qd[i] + p.amplitude[i] * Sin(p.frequency[i] * q[i]) : S(0.0);
    if (!HasTauD(p.uncertainty)) {
      t->tau_d[i] = S(0.0);
    } else if (p.sign_smoothing > 0.0) {
      t->tau_d[i] = p.coulomb[i] * Tanh(qd[i] / p.sign_smoothing);
    } else {
      t->tau_d[i] = p.coulomb[i] * (sign_qd ? sign_qd[i] : SignEnclosure(qd[i]));
    }
  }
  // F + d = -G (c + g) - G (tau_c + tau_d). The first part in the reduced form of the file
  // comment (the trig identities cancel the large, nearly equal gravity and Coriolis terms
  // that -G (c + g) subtracts); the second as printed.
  const double sigma = p.variant == TwoLinkVariant::kPaper ? -1.0 : 1.0;
  const S qd1_sq = Sqr(qd[0]), qd2_sq = Sqr(qd[1]);
  const S x0 = p.l2 * qd2_sq + sigma * (p.l1 * x.cd * qd1_sq) - p.gravity * c2;
  const S x1 = sigma * (p.l1 * x.m12 * qd1_sq) + m2p * p.l2 * x.cd * qd2_sq - p.gravity * (x.m12 * c1);
  const S t0 = t->tau_c[0] + t->tau_d[0], t1 = t->tau_c[1] + t->tau_d[1];
  t->drift[0] = -((m2p * x.sd * x0 - p.gravity * (p.m1 * s1)) / (p.l1 * t->D)) - (x.dg00 * t0 + x.dg01 * t1) * x.inv_d;
  t->drift[1] = x.sd * x1 / (p.l2 * t->D) - (x.dg01 * t0 + x.dg11 * t1) * x.inv_d;
}

/// The point parameters of an arm (payload 0).
TwoLinkParams<double> PointParams(const TwoLinkArmOptions& o);
/// Balls holding the parameter box's intervals (FromInterval).
TwoLinkParams<fzlmi::internal::Ball> BallParams(const TwoLinkParameterBox& box);

extern template void EvaluateInertia<double>(const TwoLinkParams<double>&, const double[2], TwoLinkTerms<double>*);
extern template void EvaluateTerms<double>(const TwoLinkParams<double>&, const double[2], const double[2],
                                           TwoLinkTerms<double>*, const double*);
extern template void EvaluateInertia<fzlmi::internal::Ball>(const TwoLinkParams<fzlmi::internal::Ball>&,
                                                            const fzlmi::internal::Ball[2],
                                                            TwoLinkTerms<fzlmi::internal::Ball>*);
extern template void EvaluateTerms<fzlmi::internal::Ball>(const TwoLinkParams<fzlmi::internal::Ball>&,
                                                          const fzlmi::internal::Ball[2],
                                                          const fzlmi::internal::Ball[2],
                                                          TwoLinkTerms<fzlmi::internal::Ball>*,
                                                          const fzlmi::internal::Ball*);

}  // namespace fzlmi::robot::internal
