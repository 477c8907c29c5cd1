#pragma once
/// @file
/// G, F and d of (2) for W two-link arms at once, one arm per lane (SIMD across simulation
/// runs, sim/batch_simulator.hpp): TwoLinkArm::Evaluate's operations in its order on every lane
/// (and the G scaling of a TwoLinkForm), so each lane is bit for bit that arm's Evaluate.
/// The arms may differ in every option; the parts that are not lane arithmetic (sin(w q) for a
/// non-integer w, tanh for a smoothed sign) are evaluated per lane by the scalar functions.

#include <cmath>

#include "core/simd_lanes.hpp"
#include "fzlmi/robot/two_link_arm.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // always-inline helpers (simd_lanes.hpp)

namespace fzlmi::robot::internal {

using fzlmi::internal::kLanes;
using fzlmi::internal::M4;
using fzlmi::internal::V4;

/// The per-lane constants of W arms (built once per batch).
struct TwoLinkLanes {
  V4 m11, m12, neg_m12, m22, g1, g2, coupling;
  M4 paper, tau_c, tau_d;
  int multiple[2][kLanes];  ///< k of sin(k q) (0: the direct sine)
  int max_multiple[2];
  V4 viscous[2], amplitude[2], frequency[2], coulomb[2];
  double smoothing[kLanes];
  bool direct_sine[2] = {false, false};  ///< some lane with tau_c needs sin(w q) directly
  bool smoothed = false;                 ///< some lane with tau_d has a smoothed sign
};

/// Lane l from forms[l] (arm non-null).
inline TwoLinkLanes MakeTwoLinkLanes(const TwoLinkForm* forms) {
  TwoLinkLanes p{};
  for (int i = 0; i < 2; ++i) p.max_multiple[i] = 0;
  for (int l = 0; l < kLanes; ++l) {
    const TwoLinkArm& arm = *forms[l].arm;
    const auto f = arm.factors();
    const auto& o = arm.options();
    p.m11[l] = f.m11;
    p.m12[l] = f.m12;
    p.neg_m12[l] = f.neg_m12;
    p.m22[l] = f.m22;
    p.g1[l] = f.g1;
    p.g2[l] = f.g2;
    p.coupling[l] = forms[l].coupling_scale;
    p.paper[l] = o.variant == TwoLinkVariant::kPaper ? -1 : 0;
    const bool tc = HasTauC(o.uncertainty), td = HasTauD(o.uncertainty);
    p.tau_c[l] = tc ? -1 : 0;
    p.tau_d[l] = td ? -1 : 0;
    for (int i = 0; i < 2; ++i) {
      p.multiple[i][l] = f.tau_c_multiple[i];
      if (tc && f.tau_c_multiple[i] > p.max_multiple[i]) p.max_multiple[i] = f.tau_c_multiple[i];
      if (tc && f.tau_c_multiple[i] == 0) p.direct_sine[i] = true;
      p.viscous[i][l] = o.viscous(i);
      p.amplitude[i][l] = o.amplitude(i);
      p.frequency[i][l] = o.frequency(i);
      p.coulomb[i][l] = o.coulomb(i);
    }
    p.smoothing[l] = o.sign_smoothing;
    if (td && o.sign_smoothing > 0.0) p.smoothed = true;
  }
  return p;
}

/// Evaluate's other terms, for a caller that needs them (the sampled stage): M of the arm
/// (row-major), c, g, tau_c, tau_d, sin q and cos q.
struct TwoLinkLaneTerms {
  V4 M[4], c[2], g[2], tau_c[2], tau_d[2], sin_q[2], cos_q[2];
};

/// G (row-major G[0..3]), F and d of W arms at q, qd (TwoLinkArm::Evaluate and, for a
/// coupling scale, CouplingScaledArm's G); `terms`, when given, receives the others. kAvx2:
/// the caller is an AVX2 function (simd_lanes.hpp's SinCosLanes).
template <bool kAvx2>
FZLMI_LANES_INLINE void EvaluateLanes(const TwoLinkLanes& p, const V4* q, const V4* qd, V4* G, V4* F, V4* d,
                                      TwoLinkLaneTerms* terms = nullptr) {
  V4 sn[2], cs[2];
  fzlmi::internal::SinCosLanes<kAvx2>(q[0], &sn[0], &cs[0]);
  fzlmi::internal::SinCosLanes<kAvx2>(q[1], &sn[1], &cs[1]);
  const V4 s1 = sn[0], c1 = cs[0], s2 = sn[1], c2 = cs[1];
  const V4 cd = s1 * s2 + c1 * c2;
  const V4 sd = s1 * c2 - c1 * s2;
  const V4 a = p.m11, b = p.m12 * cd, dd = p.m22;
  const V4 h = p.neg_m12 * sd;
  const V4 c0 = -h * qd[1] * qd[1];
  const V4 c1v = (p.paper ? -h : h) * qd[0] * qd[0];
  const V4 g0 = p.g1 * s1, g1 = p.g2 * s2;
  V4 tc[2];
  for (int i = 0; i < 2; ++i) {
    // sin(k q) by angle addition, k steps per lane (SinMultiple of two_link_arm.cpp).
    V4 sk = sn[i], ck = cs[i];
    for (int j = 1; j < p.max_multiple[i]; ++j) {
      M4 more;
      for (int l = 0; l < kLanes; ++l) more[l] = j < p.multiple[i][l] ? -1 : 0;
      const V4 snew = sk * cs[i] + ck * sn[i];
      const V4 cnew = ck * cs[i] - sk * sn[i];
      sk = more ? snew : sk;
      ck = more ? cnew : ck;
    }
    if (p.direct_sine[i])
      for (int l = 0; l < kLanes; ++l)
        if (p.multiple[i][l] == 0) sk[l] = std::sin(p.frequency[i][l] * q[i][l]);
    const V4 zero = {0.0, 0.0, 0.0, 0.0};
    tc[i] = p.tau_c ? p.viscous[i] * qd[i] + p.amplitude[i] * sk : zero;
  }
  const V4 one = fzlmi::internal::Splat(1.0);
  const V4 inv_det = one / (a * dd - b * b);
  const V4 G00 = dd * inv_det, G01 = -b * inv_det, G10 = -b * inv_det, G11 = a * inv_det;
  V4 td[2];
  for (int i = 0; i < 2; ++i) {
    const V4 zero = {0.0, 0.0, 0.0, 0.0};
    const V4 v = qd[i];
    V4 sgn = (v > zero) ? one : ((v < zero) ? -one : zero);
    if (p.smoothed)
      for (int l = 0; l < kLanes; ++l)
        if (p.tau_d[l] && p.smoothing[l] > 0.0) sgn[l] = std::tanh(v[l] / p.smoothing[l]);
    td[i] = p.tau_d ? p.coulomb[i] * sgn : zero;
  }
  // F = -G (c + g + tau_c), d = -G tau_d (two-term sums: one order).
  const V4 v0 = (c0 + g0) + tc[0], v1 = (c1v + g1) + tc[1];
  F[0] = (-G00) * v0 + (-G01) * v1;
  F[1] = (-G10) * v0 + (-G11) * v1;
  d[0] = (-G00) * td[0] + (-G01) * td[1];
  d[1] = (-G10) * td[0] + (-G11) * td[1];
  if (terms) {
    terms->M[0] = a;
    terms->M[1] = b;
    terms->M[2] = b;
    terms->M[3] = dd;
    terms->c[0] = c0;
    terms->c[1] = c1v;
    terms->g[0] = g0;
    terms->g[1] = g1;
    for (int i = 0; i < 2; ++i) {
      terms->tau_c[i] = tc[i];
      terms->tau_d[i] = td[i];
      terms->sin_q[i] = sn[i];
      terms->cos_q[i] = cs[i];
    }
  }
  G[0] = G00;
  G[1] = G01 * p.coupling;
  G[2] = G10 * p.coupling;
  G[3] = G11;
}

}  // namespace fzlmi::robot::internal

#pragma GCC diagnostic pop
