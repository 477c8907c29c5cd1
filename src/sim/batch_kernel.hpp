#pragma once
/// @file
/// The batched right-hand side of the two-link closed loop (ClosedLoop<2>::DerivativeTwoLink)
/// and RK4's stages 2-4 on W = 4 runs at once, one run per lane, states in structure-of-arrays
/// layout (y[k] holds element k of every lane). Every lane performs the scalar kernel's IEEE
/// operations in its order: the reductions keep one accumulator per element of Eigen's packet
/// (redux_order.hpp) per lane, so they round as the scalar path's; exp, sin, cos are the
/// libmvec variant of vector_math.hpp the scalar path uses (element-wise); branches are lane
/// selects of values computed as the branches compute them. Hence each lane is bit for bit the
/// scalar path (tests/sim/batch_simulator_test.cpp). The functions are always inlined into the
/// per-target functions of batch_simulator.cpp (baseline and AVX2, no FMA).

#include <Eigen/Core>
#include <cmath>
#include <cstring>

#include "core/simd_lanes.hpp"
#include "fzlmi/control/projection.hpp"
#include "fzlmi/fuzzy/gaussian_partition.hpp"
#include "fzlmi/sim/reference.hpp"
#include "robot/two_link_lanes.hpp"

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"  // always-inline helpers (simd_lanes.hpp)

namespace fzlmi::sim::internal {

using fzlmi::internal::kLanes;
using fzlmi::internal::M4;
using fzlmi::internal::V4;

constexpr int kBatchF = 27, kBatchG = 9;              // rules of f_i and g_ii
constexpr int kBatchTf = 8, kBatchTg = 8 + 2 * kBatchF;  // offsets of theta_f, theta_g in y
constexpr int kBatchState = kBatchTg + 2 * kBatchG;   // 80

/// Per-lane constants of W closed loops (same layout: N = 2, the two-joint rule bases,
/// normalised regular partitions of three sets, the element-wise theta_g bound).
struct BatchLanes {
  robot::internal::TwoLinkLanes arm;
  // Fuzzy inputs z = (q1, q2, v3, v4): the regular-path constants per variable.
  V4 c0[4], delta[4], inv_delta[4], b_scale[4], sf0[4], sf1[4];
  const fuzzy::GaussianPartition* partition[4][kLanes];  // the general path, for a non-finite z
  M4 f_extra_is_qd2[2];  // f_i's third input is qd2 (variable 3), else qd1 (variable 2)
  M4 observer;           // (37): the controller sees qd-hat
  V4 neg_gamma1, neg_gamma2, gamma1, f_M, f_ball;
  // Joint i's box [g_m[i], g_M[i]] (ControllerConfig::GLower/GUpper) and its boundary tests.
  V4 g_m[2], g_M[2], box_lo[2], box_hi[2];
  M4 standard;  // ProjectionForm::kStandard
  V4 K[2][2], L[2][2], btp[2][4];
};

/// What the sampled stage computes besides dy, per lane (ClosedLoopSample's fields; x, x_hat
/// and theta are the state's own).
struct BatchSample {
  V4 x_r[4], e[4], e_hat[4], qdd_r[2], u[2], f_hat[2], g_hat_raw[2], g_hat[2], s[2];
  V4 mu[12], phi[2 * kBatchF], psi[2 * kBatchG];
  robot::internal::TwoLinkLaneTerms terms;
  V4 G[4], F[2], d[2];
  M4 f_projection_active;
  V4 g_clipped, g_hat_clamped;  // counts, as doubles
};

/// Reference values of each lane at one time.
struct BatchRef {
  V4 q[2], qd[2], qdd[2];
};

/// The references of W loops (two joints each): per lane, a set point, or tracking
/// q_r,i = offset_i + a_i sin(w_i t + p_i), with the products Reference::Evaluate forms (a w and
/// (-a w) w, precomputed: the same roundings). A lane without a phase takes w_i t as it stands
/// (Reference::Evaluate adds no 0 there either).
struct BatchReference {
  M4 tracking, phased;
  bool any_tracking = false, any_phase = false;
  V4 set_point[2], frequency[2], amplitude[2], offset[2], phase[2], aw[2], naww[2];
};

inline BatchReference MakeBatchReference(const Reference* const* refs) {
  BatchReference p{};
  for (int l = 0; l < kLanes; ++l) {
    const Reference& r = *refs[l];
    const bool tracking = r.kind == Reference::Kind::kTracking;
    p.tracking[l] = tracking ? -1 : 0;
    p.any_tracking |= tracking;
    p.phased[l] = tracking && r.HasPhase() ? -1 : 0;
    p.any_phase |= tracking && r.HasPhase();
    for (int i = 0; i < 2; ++i) {
      p.set_point[i][l] = r.set_point[i];
      const double w = tracking ? r.frequency[i] : 0.0, a = tracking ? r.amplitude[i] : 0.0;
      p.frequency[i][l] = w;
      p.amplitude[i][l] = a;
      p.offset[i][l] = tracking ? r.offset[i] : 0.0;
      p.phase[i][l] = tracking && r.HasPhase() ? r.phase[i] : 0.0;
      p.aw[i][l] = a * w;
      p.naww[i][l] = -a * w * w;
    }
  }
  return p;
}

/// Reference::Evaluate of every lane at time t (the same operations per lane, sin and cos by
/// the scalar path's variant: simd_lanes.hpp).
template <bool kAvx2>
FZLMI_LANES_INLINE void EvaluateReferenceLanes(const BatchReference& p, double t, BatchRef* r) {
  const V4 zero = {0.0, 0.0, 0.0, 0.0};
  if (!p.any_tracking) {
    for (int i = 0; i < 2; ++i) {
      r->q[i] = p.set_point[i];
      r->qd[i] = zero;
      r->qdd[i] = zero;
    }
    return;
  }
  const V4 tv = fzlmi::internal::Splat(t);
  for (int i = 0; i < 2; ++i) {
    V4 sn, cs;
    V4 arg = p.frequency[i] * tv;
    if (p.any_phase) arg = p.phased ? arg + p.phase[i] : arg;
    fzlmi::internal::SinCosLanes<kAvx2>(arg, &sn, &cs);
    r->q[i] = p.tracking ? p.offset[i] + p.amplitude[i] * sn : p.set_point[i];
    r->qd[i] = p.tracking ? p.aw[i] * cs : zero;
    r->qdd[i] = p.tracking ? p.naww[i] * sn : zero;
  }
}

/// Sum_i a_i b_i over L elements per lane in Eigen's order for packets of P doubles
/// (redux_order.hpp's ReduxProductSum): accumulator j of packet p is element j of Eigen's.
template <int L, int P>
FZLMI_LANES_INLINE V4 ReduxLanes(const V4* a, const V4* b) {
  constexpr int size1 = (L / P) * P;
  constexpr int size2 = (L / (2 * P)) * (2 * P);
  if constexpr (size1 == 0) {
    V4 r = a[0] * b[0];
    for (int i = 1; i < L; ++i) r += a[i] * b[i];
    return r;
  } else {
    V4 p0[P], p1[P];
    for (int j = 0; j < P; ++j) p0[j] = a[j] * b[j];
    if constexpr (size1 > P) {
      for (int j = 0; j < P; ++j) p1[j] = a[P + j] * b[P + j];
      for (int i = 2 * P; i < size2; i += 2 * P)
        for (int j = 0; j < P; ++j) {
          p0[j] += a[i + j] * b[i + j];
          p1[j] += a[i + P + j] * b[i + P + j];
        }
      for (int j = 0; j < P; ++j) p0[j] += p1[j];
      if constexpr (size1 > size2)
        for (int j = 0; j < P; ++j) p0[j] += a[size2 + j] * b[size2 + j];
    }
    // predux: halves added pairwise until one element remains (SSE2, AVX, AVX-512).
    for (int w = P / 2; w >= 1; w /= 2)
      for (int j = 0; j < w; ++j) p0[j] = p0[j] + p0[j + w];
    V4 r = p0[0];
    for (int i = size1; i < L; ++i) r += a[i] * b[i];
    return r;
  }
}

/// NormBallCorrection (projection.cpp) per lane; `ball` is bound * bound * (1 - tol).
FZLMI_LANES_INLINE V4 NormBallLanes(V4 norm2, V4 wt, V4 gamma, V4 bound, V4 ball, M4 standard) {
  const V4 zero = {0.0, 0.0, 0.0, 0.0};
  const M4 none = (norm2 < ball) | (wt >= zero);
  V4 value = gamma * wt / norm2;
  if (fzlmi::internal::Any(~standard & ~none)) {
    V4 root;
    for (int l = 0; l < kLanes; ++l) root[l] = std::sqrt(norm2[l]);
    const V4 f = (fzlmi::internal::Splat(1.0) + root) / bound;
    value = standard ? value : gamma * wt * f * f;
  }
  return none ? zero : value;
}

/// dy/dt of DerivativeTwoLink on every lane (SoA y, dy of kBatchState), and the sample into
/// `out` when it is not null (one copy of the code for the four stages of a step: the kernel is
/// bound by its instruction fetch, docs/performance.md).
template <int P, bool kAvx2>
FZLMI_LANES_INLINE void RhsLanes(const BatchLanes& c, const BatchRef& r, const V4* __restrict y, V4* __restrict d,
                                 BatchSample* __restrict out) {
  const bool with_sample = out != nullptr;
  using fzlmi::internal::Sel;
  using fzlmi::internal::Splat;
  const V4 zero = {0.0, 0.0, 0.0, 0.0}, one = Splat(1.0);
  const V4 x[4] = {y[0], y[1], y[2], y[3]}, xh[4] = {y[4], y[5], y[6], y[7]};
  const V4 xr[4] = {r.q[0], r.qd[0], r.q[1], r.qd[1]};
  V4 e[4], eh[4], eu[4];
  for (int k = 0; k < 4; ++k) {
    e[k] = xr[k] - x[k];
    eh[k] = xr[k] - xh[k];
    eu[k] = Sel(c.observer, eh[k], e[k]);
  }
  // The robot at the true state.
  const V4 q[2] = {x[0], x[2]}, qd[2] = {x[1], x[3]};
  V4 G[4], F[2], dr[2];
  robot::internal::EvaluateLanes<kAvx2>(c.arm, q, qd, G, F, dr, with_sample ? &out->terms : nullptr);

  // The fuzzy bases: memberships of the four inputs (GaussianPartition::RegularExponent and
  // RegularMemberships<3>, the branches on the nearest centre as selects).
  const V4 z[4] = {x[0], x[2], Sel(c.observer, xh[1], x[1]), Sel(c.observer, xh[3], x[3])};
  V4 mu[4][3];
  M4 nonfinite = {0, 0, 0, 0};
  M4 k0[4], k1[4];
  V4 b[4];
  for (int v = 0; v < 4; ++v) {
    const M4 finite = (z[v] - z[v]) == zero;
    nonfinite |= ~finite;
    const V4 pos = (z[v] - c.c0[v]) * c.inv_delta[v];
    const V4 w = pos + Splat(0.5);
    const V4 two = Splat(2.0);
    // pos <= 0: 0; pos >= 2: 2; else (int)(pos + 0.5), which is 0, 1 or 2 for 0 < pos < 2.
    const V4 kd = Sel(pos <= zero, zero, Sel(pos >= two, two, Sel(w >= two, two, Sel(w >= one, one, zero))));
    k0[v] = kd == zero;
    k1[v] = kd == one;
    const V4 u = z[v] - (c.c0[v] + kd * c.delta[v]);
    b[v] = c.b_scale[v] * u;
  }
  V4 rr[4];
  for (int v = 0; v < 4; ++v) rr[v] = fzlmi::internal::ExpLanes<kAvx2>(b[v]);
  for (int v = 0; v < 4; ++v) {
    const V4 rv = rr[v], rinv = one / rv;
    const V4 A = rv * c.sf0[v], B = rinv * c.sf0[v];
    const V4 C0 = A * (rv * c.sf1[v]), C2 = B * (rinv * c.sf1[v]);
    const M4 is2 = ~(k0[v] | k1[v]);
    const V4 first = Sel(is2, B, A);
    const V4 second = Sel(k1[v], B, Sel(k0[v], C0, C2));
    const V4 sum = (one + first) + second;
    const V4 inv = one / sum;
    // ks == 1: (B, 1, A); ks == 0: (1, A, C0); ks == 2: (C2, B, 1), each times inv.
    mu[v][0] = Sel(k1[v], B, Sel(k0[v], one, C2)) * inv;
    mu[v][1] = Sel(k1[v], one, Sel(k0[v], A, B)) * inv;
    mu[v][2] = Sel(k1[v], A, Sel(k0[v], C0, one)) * inv;
  }
  if (fzlmi::internal::Any(nonfinite)) {  // the general path of EvaluateNormalized, per lane
    for (int l = 0; l < kLanes; ++l) {
      if (!nonfinite[l]) continue;
      for (int v = 0; v < 4; ++v) {
        double m[3];
        c.partition[v][l]->EvaluateNormalized(z[v][l], m);
        for (int k = 0; k < 3; ++k) mu[v][k][l] = m[k];
      }
    }
  }
  V4 psi[kBatchG];
  for (int a = 0; a < 3; ++a)
    for (int bb = 0; bb < 3; ++bb) psi[3 * a + bb] = mu[0][a] * mu[1][bb];
  V4 phi[2][kBatchF];
  for (int i = 0; i < 2; ++i) {
    const V4 m[3] = {Sel(c.f_extra_is_qd2[i], mu[3][0], mu[2][0]), Sel(c.f_extra_is_qd2[i], mu[3][1], mu[2][1]),
                     Sel(c.f_extra_is_qd2[i], mu[3][2], mu[2][2])};
    // phi_i[3 a + b] = psi[a] m[b], unrolled (an index k / 3, k % 3 cost GCC ~16 instructions
    // per product).
#pragma GCC unroll 9
    for (int a = 0; a < kBatchG; ++a)
#pragma GCC unroll 3
      for (int bb = 0; bb < 3; ++bb) phi[i][3 * a + bb] = psi[a] * m[bb];
  }

  // s = B^T P e_used (left to right, as the fixed-size product sums).
  V4 s[2];
  for (int i = 0; i < 2; ++i) s[i] = ((c.btp[i][0] * eu[0] + c.btp[i][1] * eu[1]) + c.btp[i][2] * eu[2]) + c.btp[i][3] * eu[3];
  V4 clamped = zero;
  const V4* tf = y + kBatchTf;
  const V4* tg = y + kBatchTg;
  V4* dtf = d + kBatchTf;
  V4* dtg = d + kBatchTg;
  V4 nf2 = zero, wf_theta = zero, u[2];
  for (int i = 0; i < 2; ++i) {
    const V4 cf = c.neg_gamma1 * s[i];
#pragma GCC unroll 27
    for (int k = 0; k < kBatchF; ++k) dtf[kBatchF * i + k] = cf * phi[i][k];
    const V4 acc = ReduxLanes<kBatchF, P>(tf + kBatchF * i, phi[i]);
    nf2 += ReduxLanes<kBatchF, P>(tf + kBatchF * i, tf + kBatchF * i);
    wf_theta += s[i] * acc;
    const V4 g = ReduxLanes<kBatchG, P>(tg + kBatchG * i, psi);
    const V4 gh = Sel(g < c.g_m[i], c.g_m[i], Sel(c.g_M[i] < g, c.g_M[i], g));  // std::clamp
    u[i] = (((-acc + r.qdd[i]) + c.K[i][0] * eu[2 * i]) + c.K[i][1] * eu[2 * i + 1]) / gh;
    if (with_sample) {
      out->f_hat[i] = acc;
      out->g_hat_raw[i] = g;
      out->g_hat[i] = gh;
      clamped += Sel(gh != g, one, zero);
    }
  }
  const V4 fcoef = NormBallLanes(nf2, wf_theta, c.gamma1, c.f_M, c.f_ball, c.standard);
  const M4 active = fcoef != zero;
  if (fzlmi::internal::Any(active))
    for (int k = 0; k < 2 * kBatchF; ++k) dtf[k] = Sel(active, dtf[k] + fcoef * tf[k], dtf[k]);
  // The element-wise box of the Theta_g law (BoxHeldUpdate).
  V4 held_count = zero;
  for (int i = 0; i < 2; ++i) {
    const V4 cg = c.neg_gamma2 * s[i] * u[i];
    for (int k = 0; k < kBatchG; ++k) {
      const V4 v = cg * psi[k];
      const V4 th = tg[kBatchG * i + k];
      const M4 held = ((th <= c.box_lo[i]) & (v < zero)) | ((th >= c.box_hi[i]) & (v > zero));
      dtg[kBatchG * i + k] = Sel(held, zero, v);
      if (with_sample) held_count += Sel(held, one, zero);
    }
  }
  // Robot (2) and the observer (33)-(34).
  for (int i = 0; i < 2; ++i) {
    const V4 qdd = (G[2 * i] * u[0] + G[2 * i + 1] * u[1]) + (F[i] + dr[i]);
    d[2 * i] = x[2 * i + 1];
    d[2 * i + 1] = qdd;
    const V4 qbar = x[2 * i] - xh[2 * i];
    d[4 + 2 * i] = xh[2 * i + 1] + c.L[i][0] * qbar;
    d[4 + 2 * i + 1] = c.L[i][1] * qbar;
  }
  if (with_sample) {
    for (int k = 0; k < 4; ++k) {
      out->x_r[k] = xr[k];
      out->e[k] = e[k];
      out->e_hat[k] = eh[k];
      out->G[k] = G[k];
    }
    for (int i = 0; i < 2; ++i) {
      out->qdd_r[i] = r.qdd[i];
      out->u[i] = u[i];
      out->s[i] = s[i];
      out->F[i] = F[i];
      out->d[i] = dr[i];
    }
    for (int v = 0; v < 4; ++v)
      for (int k = 0; k < 3; ++k) out->mu[3 * v + k] = mu[v][k];
    for (int k = 0; k < kBatchG; ++k) out->psi[k] = out->psi[kBatchG + k] = psi[k];
    for (int i = 0; i < 2; ++i)
      for (int k = 0; k < kBatchF; ++k) out->phi[kBatchF * i + k] = phi[i][k];
    out->f_projection_active = active;
    out->g_clipped = held_count;
    out->g_hat_clamped = clamped;
  }
}

/// Rows a[0..3] (four lanes' elements i..i+3) to columns (element i + j of every lane), and
/// back (the transpose is its own inverse).
FZLMI_LANES_INLINE void Transpose4(V4* a) {
  const V4 t0 = __builtin_shufflevector(a[0], a[1], 0, 4, 2, 6), t1 = __builtin_shufflevector(a[0], a[1], 1, 5, 3, 7);
  const V4 t2 = __builtin_shufflevector(a[2], a[3], 0, 4, 2, 6), t3 = __builtin_shufflevector(a[2], a[3], 1, 5, 3, 7);
  a[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5);
  a[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5);
  a[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7);
  a[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7);
}

/// lanes[l][0..kBatchState) (one state per lane) to SoA out[k][l].
FZLMI_LANES_INLINE void ToLanes(const double* const* lanes, V4* __restrict out) {
  for (int i = 0; i < kBatchState; i += 4) {
    V4 a[4];
    for (int l = 0; l < kLanes; ++l) a[l] = fzlmi::internal::Load4(lanes[l] + i);
    Transpose4(a);
    for (int j = 0; j < 4; ++j) out[i + j] = a[j];
  }
}
/// SoA in[k][l], k < L, to lanes[l][0..L) (4 x 4 transposes, then the tail element-wise).
template <int L>
FZLMI_LANES_INLINE void ScatterLanes(const V4* __restrict in, double* const* lanes) {
  int i = 0;
  for (; i + 4 <= L; i += 4) {
    V4 a[4] = {in[i], in[i + 1], in[i + 2], in[i + 3]};
    Transpose4(a);
    for (int l = 0; l < kLanes; ++l) fzlmi::internal::Store4(lanes[l] + i, a[l]);
  }
  for (; i < L; ++i)
    for (int l = 0; l < kLanes; ++l) lanes[l][i] = in[i][l];
}
FZLMI_LANES_INLINE void FromLanes(const V4* __restrict in, double* const* lanes) {
  ScatterLanes<kBatchState>(in, lanes);
}

/// The sample's bases into each lane's Values (mu, phi, psi arrays per lane).
struct BasisLanes {
  double* mu[kLanes];
  double* phi[kLanes];
  double* psi[kLanes];
};

/// One RK4 step of every lane, stage 1 included: y_lanes[l] (each lane's whole state, read
/// only) to SoA, k1 = f(t, y) with the sample, then RK4's stages 2-4 and combination (Simulate's
/// Rk4Stage and Rk4Final, element for element); r_now, r_mid, r_end are the references at t,
/// t + h / 2 and t + h. The new y stays in work[0..kBatchState) (StoreLanes writes it back), so
/// that the sample's theta pointers into y_lanes still see the old state. With advance false,
/// only stage 1. `work` holds 5 * kBatchState. rhs(c, r, y, dy, out) is RhsLanes, one
/// out-of-line copy (batch_simulator.cpp).
template <class Rhs>
FZLMI_LANES_INLINE void Rk4StepLanes(Rhs rhs, const BatchLanes& c, const BatchRef& r_now, const BatchRef& r_mid,
                                     const BatchRef& r_end, double h, bool advance, const double* const* y_lanes,
                                     BatchSample* __restrict sample, const BasisLanes& basis, V4* __restrict work) {
  using fzlmi::internal::Splat;
  V4* __restrict y = work;
  V4* __restrict k1 = work + kBatchState;
  V4* __restrict tmp = work + 2 * kBatchState;
  V4* __restrict acc = work + 3 * kBatchState;
  V4* __restrict k = work + 4 * kBatchState;
  ToLanes(y_lanes, y);
  rhs(c, r_now, y, k1, sample);
  ScatterLanes<12>(sample->mu, basis.mu);
  ScatterLanes<2 * kBatchF>(sample->phi, basis.phi);
  ScatterLanes<2 * kBatchG>(sample->psi, basis.psi);
  if (!advance) return;
  const V4 hh = Splat(0.5 * h), hv = Splat(h), h6 = Splat(h / 6.0), two = Splat(2.0);
  for (int i = 0; i < kBatchState; ++i) tmp[i] = y[i] + hh * k1[i];
  rhs(c, r_mid, tmp, k, nullptr);
  for (int i = 0; i < kBatchState; ++i) {
    tmp[i] = y[i] + hh * k[i];
    acc[i] = k1[i] + two * k[i];
  }
  rhs(c, r_mid, tmp, k, nullptr);
  for (int i = 0; i < kBatchState; ++i) {
    tmp[i] = y[i] + hv * k[i];
    acc[i] += two * k[i];
  }
  rhs(c, r_end, tmp, k, nullptr);
  for (int i = 0; i < kBatchState; ++i) y[i] = y[i] + h6 * (acc[i] + k[i]);
}

/// Writes work's y back to y_lanes; returns the lanes that diverged (bit l): a value not
/// finite, or |x|, |x_hat| beyond `limit` (Simulate's probe and DivergedAfterProbe). The
/// other lanes are restored first, as ClosedLoop::Restore's specialised branch does (the
/// element-wise bound): |theta_f| in Eigen's order, scaled back onto the ball, theta_g
/// clamped to the box; restored[l] receives Restore's return value (0 for a diverged lane).
template <int P>
FZLMI_LANES_INLINE int StoreLanes(const BatchLanes& c, V4* __restrict work, double limit, double* const* y_lanes,
                                  double* restored) {
  using fzlmi::internal::Splat;
  const V4 zero = Splat(0.0), lim = Splat(limit);
  M4 bad = {0, 0, 0, 0};
  // x - x is NaN exactly when x is not finite (else 0): the sum of those is NaN exactly when
  // some element is not finite (two operations per element, one compare at the end).
  V4 nan_sum = zero;
#pragma GCC unroll 8
  for (int i = 0; i < kBatchState; ++i) nan_sum += work[i] - work[i];
  bad |= nan_sum != zero;
  for (int i = 0; i < 8; ++i) {
    const V4 a = work[i] < zero ? -work[i] : work[i];
    bad |= a > lim;
  }
  V4* tf = work + kBatchTf;
  V4* tg = work + kBatchTg;
  const V4 n2 = ReduxLanes<2 * kBatchF, P>(tf, tf);
  V4 norm;
  for (int l = 0; l < kLanes; ++l) norm[l] = std::sqrt(n2[l]);
  const M4 scale_back = ~bad & (norm > c.f_M);
  V4 worst = zero;
  if (fzlmi::internal::Any(scale_back)) {
    const V4 scale = c.f_M / norm;
    for (int k = 0; k < 2 * kBatchF; ++k) tf[k] = scale_back ? tf[k] * scale : tf[k];
    worst = scale_back ? norm - c.f_M : zero;
  }
  // The boxes: max over k of max(g_m,i - theta, theta - g_M,i) with i joint k's, then the
  // clamp (finite values: max and min are exact, in any order).
  V4 box = c.g_m[0] - tg[0];
  for (int i = 0; i < 2; ++i) {
    const V4 gm = c.g_m[i], gM = c.g_M[i];
    for (int k = kBatchG * i; k < kBatchG * (i + 1); ++k) {
      const V4 lo = gm - tg[k], hi = tg[k] - gM;
      const V4 e = lo > hi ? lo : hi;
      box = e > box ? e : box;
      const V4 up = tg[k] < gm ? gm : tg[k];
      const V4 clamped = up > gM ? gM : up;
      tg[k] = bad ? tg[k] : clamped;
    }
  }
  const V4 result = worst > box ? worst : box;
  FromLanes(work, y_lanes);
  int mask = 0;
  for (int l = 0; l < kLanes; ++l) {
    mask |= bad[l] ? 1 << l : 0;
    restored[l] = bad[l] ? 0.0 : result[l];
  }
  return mask;
}

}  // namespace fzlmi::sim::internal

#pragma GCC diagnostic pop
