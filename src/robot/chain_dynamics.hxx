#pragma once
/// @file
/// The chain dynamics of robot/chain_dynamics.hpp written once for any scalar S with + - *,
/// construction from double and ChainScalar<S>::SinCos (double, Eigen's AutoDiffScalar, Arb
/// balls), as Pinocchio's rnea.hxx / crba.hxx are templated on the scalar. Spatial vectors are
/// kept as pairs of 3-vectors in body coordinates (R. Featherstone, "Rigid Body Dynamics
/// Algorithms", 2008, ch. 2): a motion (w, v) is the angular velocity and the velocity of the
/// body frame's origin, a force (n, f) the moment about that origin and the force; a spatial
/// inertia is (m, h = m c, Io), Io the rotational inertia about the origin.
///
/// Internal (src/robot): included by the files that instantiate it.

#include <array>
#include <cmath>
#include <vector>

#include "fzlmi/robot/chain_model.hpp"

namespace fzlmi::robot::internal {

/// Scalar hooks: the default uses sin and cos found by ADL or std (double, AutoDiffScalar).
template <class S>
struct ChainScalar {
  static void SinCos(const S& x, S* s, S* c) {
    using std::cos;
    using std::sin;
    *s = sin(x);
    *c = cos(x);
  }
};

template <class S>
using V3 = std::array<S, 3>;
/// Row-major 3x3.
template <class S>
using M3 = std::array<S, 9>;

template <class S>
V3<S> Add(const V3<S>& a, const V3<S>& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
template <class S>
V3<S> Sub(const V3<S>& a, const V3<S>& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
template <class S>
V3<S> Scale(const S& s, const V3<S>& a) {
  return {s * a[0], s * a[1], s * a[2]};
}
template <class S>
V3<S> Cross(const V3<S>& a, const V3<S>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
template <class S>
S Dot(const V3<S>& a, const V3<S>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
/// R a.
template <class S>
V3<S> Mul(const M3<S>& R, const V3<S>& a) {
  return {R[0] * a[0] + R[1] * a[1] + R[2] * a[2], R[3] * a[0] + R[4] * a[1] + R[5] * a[2],
          R[6] * a[0] + R[7] * a[1] + R[8] * a[2]};
}
/// R^T a.
template <class S>
V3<S> MulT(const M3<S>& R, const V3<S>& a) {
  return {R[0] * a[0] + R[3] * a[1] + R[6] * a[2], R[1] * a[0] + R[4] * a[1] + R[7] * a[2],
          R[2] * a[0] + R[5] * a[1] + R[8] * a[2]};
}
/// A B.
template <class S>
M3<S> MatMul(const M3<S>& A, const M3<S>& B) {
  M3<S> C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[3 * i + j] = A[3 * i] * B[j] + A[3 * i + 1] * B[3 + j] + A[3 * i + 2] * B[6 + j];
  return C;
}
template <class S>
M3<S> Transpose(const M3<S>& A) {
  return {A[0], A[3], A[6], A[1], A[4], A[7], A[2], A[5], A[8]};
}
/// [a]x [b]x (the product of two cross-product matrices) = b a^T - (a . b) I.
template <class S>
M3<S> CrossCross(const V3<S>& a, const V3<S>& b) {
  const S d = Dot(a, b);
  M3<S> C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) C[3 * i + j] = b[i] * a[j];
  C[0] = C[0] - d;
  C[4] = C[4] - d;
  C[8] = C[8] - d;
  return C;
}

template <class S>
V3<S> ToV3(const Eigen::Vector3d& a) {
  return {S(a(0)), S(a(1)), S(a(2))};
}
template <class S>
M3<S> ToM3(const Eigen::Matrix3d& A) {
  M3<S> m;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) m[3 * i + j] = S(A(i, j));
  return m;
}

/// A spatial inertia about a body frame's origin: mass, first moment h = m c, rotational
/// inertia Io about the origin.
template <class S>
struct SpatialInertia {
  S m;
  V3<S> h;
  M3<S> Io;
};

/// The constants of one body in S, computed once per call.
template <class S>
struct ChainBody {
  M3<S> R0;  ///< origin rotation (joint frame at q = 0 -> parent)
  V3<S> p0;  ///< origin translation in the parent
  V3<S> axis;
  bool revolute = true;
  SpatialInertia<S> inertia;
  V3<S> com;
};

template <class S>
std::vector<ChainBody<S>> ChainBodies(const ChainModel& model) {
  std::vector<ChainBody<S>> bodies(model.joints.size());
  for (std::size_t i = 0; i < bodies.size(); ++i) {
    const ChainJoint& j = model.joints[i];
    ChainBody<S>& b = bodies[i];
    b.R0 = ToM3<S>(j.origin.linear());
    b.p0 = ToV3<S>(j.origin.translation());
    b.axis = ToV3<S>(j.axis);
    b.revolute = j.type == ChainJointType::kRevolute;
    // Io = Ic + m (|c|^2 I - c c^T) (parallel axes), in S so that balls enclose it exactly.
    const S m(j.mass);
    const V3<S> c = ToV3<S>(j.com);
    M3<S> Io = ToM3<S>(j.inertia);
    const M3<S> cc = CrossCross(c, c);  // c c^T - |c|^2 I
    for (int k = 0; k < 9; ++k) Io[k] = Io[k] - m * cc[k];
    b.inertia = {m, Scale(m, c), Io};
    b.com = ToV3<S>(j.com);
  }
  return bodies;
}

/// The transform of body i at q_i: x_parent = R x_child + r.
template <class S>
void JointTransform(const ChainBody<S>& b, const S& q, M3<S>* R, V3<S>* r) {
  if (b.revolute) {
    // Rodrigues: Rot(a, q) = c I + s [a]x + (1 - c) a a^T.
    S s, c;
    ChainScalar<S>::SinCos(q, &s, &c);
    const S one_c = S(1.0) - c;
    const V3<S>& a = b.axis;
    const M3<S> Rq = {c + one_c * a[0] * a[0],        one_c * a[0] * a[1] - s * a[2], one_c * a[0] * a[2] + s * a[1],
                      one_c * a[1] * a[0] + s * a[2], c + one_c * a[1] * a[1],        one_c * a[1] * a[2] - s * a[0],
                      one_c * a[2] * a[0] - s * a[1], one_c * a[2] * a[1] + s * a[0], c + one_c * a[2] * a[2]};
    *R = MatMul(b.R0, Rq);
    *r = b.p0;
  } else {
    *R = b.R0;
    *r = Add(b.p0, Mul(b.R0, Scale(q, b.axis)));
  }
}

/// A motion vector (w, v) of the parent in the child's coordinates.
template <class S>
void MotionToChild(const M3<S>& R, const V3<S>& r, const V3<S>& w, const V3<S>& v, V3<S>* wc, V3<S>* vc) {
  *wc = MulT(R, w);
  *vc = MulT(R, Add(v, Cross(w, r)));
}

/// A force (n, f) of the child in the parent's coordinates, added to (np, fp).
template <class S>
void AddForceToParent(const M3<S>& R, const V3<S>& r, const V3<S>& n, const V3<S>& f, V3<S>* np, V3<S>* fp) {
  const V3<S> fr = Mul(R, f);
  *fp = Add(*fp, fr);
  *np = Add(*np, Add(Mul(R, n), Cross(r, fr)));
}

/// I (w, v) = (Io w + h x v, m v - h x w).
template <class S>
void ApplyInertia(const SpatialInertia<S>& I, const V3<S>& w, const V3<S>& v, V3<S>* n, V3<S>* f) {
  *n = Add(Mul(I.Io, w), Cross(I.h, v));
  *f = Sub(Scale(I.m, v), Cross(I.h, w));
}

/// The inertia of a child body in its parent's frame, added to `parent`:
/// m' = m, h' = R h + m r, Io' = R Io R^T - [r]x[Rh]x - [Rh]x[r]x - m [r]x[r]x.
template <class S>
void AddInertiaToParent(const M3<S>& R, const V3<S>& r, const SpatialInertia<S>& I, SpatialInertia<S>* parent) {
  const V3<S> Rh = Mul(R, I.h);
  const M3<S> rot = MatMul(MatMul(R, I.Io), Transpose(R));
  const M3<S> a = CrossCross(r, Rh), b = CrossCross(Rh, r), c = CrossCross(r, r);
  parent->m = parent->m + I.m;
  parent->h = Add(parent->h, Add(Rh, Scale(I.m, r)));
  for (int k = 0; k < 9; ++k) parent->Io[k] = parent->Io[k] + (rot[k] - a[k] - b[k] - I.m * c[k]);
}

/// Motion subspace S_i: (axis, 0) for a revolute joint, (0, axis) for a prismatic one.
template <class S>
void MotionSubspace(const ChainBody<S>& b, V3<S>* w, V3<S>* v) {
  const V3<S> zero{S(0.0), S(0.0), S(0.0)};
  *w = b.revolute ? b.axis : zero;
  *v = b.revolute ? zero : b.axis;
}

/// RNEA (Featherstone, table 5.1): tau = M qdd + C qd + (with_gravity ? g : 0). `qd` or
/// `qdd` may be null (zero). Gravity enters as the base's acceleration -gravity.
template <class S>
void Rnea(const ChainModel& model, const S* q, const S* qd, const S* qdd, bool with_gravity, S* tau) {
  const std::vector<ChainBody<S>> bodies = ChainBodies<S>(model);
  const int n = model.dof();
  std::vector<M3<S>> R(n);
  std::vector<V3<S>> r(n), w(n), v(n), aw(n), av(n), fn(n), ff(n);
  const V3<S> zero{S(0.0), S(0.0), S(0.0)};
  V3<S> w_parent = zero, v_parent = zero, aw_parent = zero;
  V3<S> av_parent = with_gravity ? ToV3<S>(-model.gravity) : zero;
  for (int i = 0; i < n; ++i) {
    JointTransform(bodies[i], q[i], &R[i], &r[i]);
    V3<S> sw, sv;
    MotionSubspace(bodies[i], &sw, &sv);
    MotionToChild(R[i], r[i], w_parent, v_parent, &w[i], &v[i]);
    MotionToChild(R[i], r[i], aw_parent, av_parent, &aw[i], &av[i]);
    if (qd) {
      const V3<S> jw = Scale(qd[i], sw), jv = Scale(qd[i], sv);
      w[i] = Add(w[i], jw);
      v[i] = Add(v[i], jv);
      // v_i x_m (S qd): (w x jw, w x jv + v x jw).
      aw[i] = Add(aw[i], Cross(w[i], jw));
      av[i] = Add(av[i], Add(Cross(w[i], jv), Cross(v[i], jw)));
    }
    if (qdd) {
      aw[i] = Add(aw[i], Scale(qdd[i], sw));
      av[i] = Add(av[i], Scale(qdd[i], sv));
    }
    // f = I a + v x* (I v), with (w, v) x* (n, f) = (w x n + v x f, w x f).
    ApplyInertia(bodies[i].inertia, aw[i], av[i], &fn[i], &ff[i]);
    V3<S> hn, hf;
    ApplyInertia(bodies[i].inertia, w[i], v[i], &hn, &hf);
    fn[i] = Add(fn[i], Add(Cross(w[i], hn), Cross(v[i], hf)));
    ff[i] = Add(ff[i], Cross(w[i], hf));
    w_parent = w[i];
    v_parent = v[i];
    aw_parent = aw[i];
    av_parent = av[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    V3<S> sw, sv;
    MotionSubspace(bodies[i], &sw, &sv);
    tau[i] = Dot(sw, fn[i]) + Dot(sv, ff[i]);
    if (i > 0) AddForceToParent(R[i], r[i], fn[i], ff[i], &fn[i - 1], &ff[i - 1]);
  }
}

/// CRBA (Featherstone, table 6.2): M (n x n, row-major), symmetric by construction.
template <class S>
void Crba(const ChainModel& model, const S* q, S* M) {
  const std::vector<ChainBody<S>> bodies = ChainBodies<S>(model);
  const int n = model.dof();
  std::vector<M3<S>> R(n);
  std::vector<V3<S>> r(n);
  std::vector<SpatialInertia<S>> Ic(n);
  for (int i = 0; i < n; ++i) {
    JointTransform(bodies[i], q[i], &R[i], &r[i]);
    Ic[i] = bodies[i].inertia;
  }
  for (int i = n - 1; i > 0; --i) AddInertiaToParent(R[i], r[i], Ic[i], &Ic[i - 1]);
  for (int i = 0; i < n; ++i) {
    V3<S> sw, sv, fn, ff;
    MotionSubspace(bodies[i], &sw, &sv);
    ApplyInertia(Ic[i], sw, sv, &fn, &ff);
    M[i * n + i] = Dot(sw, fn) + Dot(sv, ff);
    for (int j = i; j > 0; --j) {
      V3<S> pn{S(0.0), S(0.0), S(0.0)}, pf = pn;
      AddForceToParent(R[j], r[j], fn, ff, &pn, &pf);
      fn = pn;
      ff = pf;
      V3<S> tw, tv;
      MotionSubspace(bodies[j - 1], &tw, &tv);
      M[i * n + (j - 1)] = Dot(tw, fn) + Dot(tv, ff);
      M[(j - 1) * n + i] = M[i * n + (j - 1)];
    }
  }
}

/// V(q) = -sum_i m_i gravity . p_i (p_i the centre of mass of body i in the base frame).
template <class S>
S PotentialEnergy(const ChainModel& model, const S* q) {
  const std::vector<ChainBody<S>> bodies = ChainBodies<S>(model);
  const V3<S> g = ToV3<S>(model.gravity);
  M3<S> Rw = ToM3<S>(Eigen::Matrix3d::Identity());
  V3<S> pw{S(0.0), S(0.0), S(0.0)};
  S V(0.0);
  for (int i = 0; i < model.dof(); ++i) {
    M3<S> R;
    V3<S> r;
    JointTransform(bodies[i], q[i], &R, &r);
    pw = Add(pw, Mul(Rw, r));
    Rw = MatMul(Rw, R);
    const V3<S> com = Add(pw, Mul(Rw, bodies[i].com));
    V = V - bodies[i].inertia.m * Dot(g, com);
  }
  return V;
}

}  // namespace fzlmi::robot::internal
