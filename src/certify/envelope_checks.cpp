#include "fzlmi/certify/envelope_checks.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "design/envelope_internal.hpp"
#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {

namespace {

struct CheckInfo {
  const char* name;
  const char* meaning;
};

constexpr CheckInfo kInfo[kEnvelopeCheckCount] = {
    {"invariant_set", "V1(z(t)) = z^T P1 z against 1 (the invariant ellipsoid), every t"},
    {"invariant_e", "|e(t)| / invariant.e_bound, every t"},
    {"invariant_z", "|z(t)| / invariant.z_bound, z = (x-bar, e), every t (observer loop)"},
    {"invariant_reach", "max_i of |e_q,i| / invariant.e_q_reach_i and |e_qd,i| / invariant.e_qd_reach_i, every t"},
    {"invariant_u", "|u(t)| / invariant.u_bound, every t"},
    {"ultimate_set", "V2(z(t)) / c(t), c(t) = 1 + max(V2(z(0)) - 1, 0) exp(-alpha2 t), every t"},
    {"ultimate_e", "|e(t)| / (ultimate.e_bound sqrt(c(t))), every t"},
    {"ultimate_u", "|u(t)| / (d_max (q0 + f_M + ultimate.k_reach sqrt(c(t)))), every t"},
    {"position", "max_i |q_i(t) - centre_i| / half-width_i of envelope.position, every t"},
    {"velocity", "max_i |qd_i(t)| / envelope.velocity_i, every t"},
    {"premise_G11", "[M^-1(q(t))]_11 in the hull of the cells' enclosures: |G11 - mid| / radius"},
    {"premise_G12", "[M^-1(q(t))]_12 in the hull of the cells' enclosures: |G12 - mid| / radius"},
    {"premise_G22", "[M^-1(q(t))]_22 in the hull of the cells' enclosures: |G22 - mid| / radius"},
    {"premise_G_cell",
     "G(q(t)) in the enclosure of the cell holding q(t): max_ij |G_ij - mid| / radius (best cell on a face; inf: "
     "no cell holds q)"},
    {"premise_drift", "|F + d| at the run's state and parameters / the drift premise sup |F + d|"},
    {"premise_input_gain_norm", "|G D|_2 / the input_gain_norm premise, D = diag(1/g-hat_i)"},
    {"premise_reference_acceleration", "|qdd_r(t)| / q0"},
    {"premise_fuzzy_estimate", "|f-hat(t)| / f_M"},
    {"premise_g_hat", "max_i max(g-hat_i / g_M,i, g_m,i / g-hat_i), g-hat_i = theta_g,i^T psi_i before the clamp"},
    {"premise_disturbance", "|a(t)| / a0, a = F + d + G D (qdd_r - f-hat) from the run's actual values"},
    {"premise_fit_f",
     "max_i |F_i - theta_f,i*^T phi_i(x)| / eps_f,i at the true state (the certificate's approximation fits; "
     "informational premise)"},
    {"premise_fit_g",
     "max_i |g_ii - theta_g,i*^T psi_i(q)| / eps_g,i at the true state (the certificate's approximation fits; "
     "informational premise)"},
    {"invariant_decrease",
     "(dV1/dt + alpha1 V1) / (beta_a1 |a|^2 / a0^2 + beta_r1 |r|^2 / q0^2), dV1/dt = 2 z^T P1 z-dot from the loop's "
     "derivatives, every t"},
    {"ultimate_decrease",
     "(dV2/dt + alpha2 V2) / (beta_a2 |a|^2 / a0^2 + beta_r2 |r|^2 / q0^2), dV2/dt = 2 z^T P2 z-dot from the loop's "
     "derivatives, every t"},
};

double SpectralNorm2(const Eigen::Matrix2d& m) {
  // sqrt of the largest eigenvalue of m^T m, in closed form.
  const Eigen::Matrix2d s = m.transpose() * m;
  const double tr = s(0, 0) + s(1, 1), det = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
  const double disc = std::sqrt(std::max(0.25 * tr * tr - det, 0.0));
  return std::sqrt(std::max(0.5 * tr + disc, 0.0));
}

// Ratio of checks.hpp, inlined here (called 20 times per sample).
inline double R(double observed, double bound) {
  if (bound > 0.0) return observed / bound;
  return observed > 0.0 ? std::numeric_limits<double>::infinity() : 0.0;
}

template <int N>
struct ModelOf {
  Eigen::Matrix<double, N, N> P1, P2, A0;  // the ellipsoids; the error model's A_cl(0)
  Eigen::Matrix<double, N, 2> Ba, Br;      // A_cl(E) z = A_cl(0) z + B_a E (K_u z): B_a is [B; -B] or -B
  Eigen::Matrix<double, 2, N> Ku;          // z -> K e-hat
};

// What the checks need of z: V1, dV1/dt, V2, dV2/dt, |z| and the error model's residual.
struct ZValues {
  double v1, dv1, v2, dv2, z_norm, residual;
};

template <int N>
ZValues Evaluate(const ModelOf<N>& m, const Eigen::Matrix<double, N, 1>& z, const Eigen::Matrix<double, N, 1>& zdot,
                 const Eigen::Matrix2d& E, const Eigen::Vector2d& a, const Eigen::Vector2d& r) {
  ZValues v;
  const Eigen::Matrix<double, N, 1> p1z = m.P1 * z, p2z = m.P2 * z;
  v.v1 = z.dot(p1z);
  v.dv1 = 2.0 * p1z.dot(zdot);
  v.v2 = z.dot(p2z);
  v.dv2 = 2.0 * p2z.dot(zdot);
  v.z_norm = z.norm();
  // The certificate's error model at the actual E = G D - I against the loop's z-dot, relative
  // to the size of the model's terms.
  const Eigen::Matrix<double, N, 1> t0 = m.A0 * z, t1 = m.Ba * (E * (m.Ku * z)), t2 = m.Ba * a, t3 = m.Br * r;
  const double scale = std::max(t0.norm() + t1.norm() + t2.norm() + t3.norm(), zdot.norm());
  v.residual = scale > 0 ? (zdot - (t0 + t1 + t2 + t3)).norm() / scale : 0.0;
  return v;
}

}  // namespace

struct EnvelopeRunChecker::Model {
  ModelOf<4> sf;  // state feedback: z = e
  ModelOf<8> ob;  // observer: z = (x-bar, e)
};

EnvelopeRunChecker::~EnvelopeRunChecker() = default;
EnvelopeRunChecker::EnvelopeRunChecker(EnvelopeRunChecker&&) noexcept = default;

const char* ToString(EnvelopeCheck c) { return kInfo[static_cast<int>(c)].name; }
const char* Meaning(EnvelopeCheck c) { return kInfo[static_cast<int>(c)].meaning; }
EnvelopeCheck EnvelopeCheckFromIndex(int i) { return static_cast<EnvelopeCheck>(i); }

EnvelopeClaims EnvelopeClaims::From(const design::EnvelopeCertificate& c) {
  if (c.verdict != design::Verdict::kCertified) {
    std::string why;
    for (const auto& r : c.reasons) why += (why.empty() ? "" : "; ") + r;
    throw InputError("not certified: nothing to verify" + (why.empty() ? std::string() : " (" + why + ")"));
  }
  EnvelopeClaims k;
  k.loop = c.loop;
  k.n = c.envelope.n;
  if (k.n != 2) throw InputError("verify: the envelope campaign runs the two-link arm (n = 2)");
  k.invariant = c.invariant;
  k.ultimate = c.ultimate;
  k.envelope = c.envelope;
  k.cells = c.cells;
  if (k.cells.empty()) throw InputError("verify: the certificate has no cells of G");
  robot::HullOfCells(k.cells, k.hull);
  k.g_m = c.controller.g_m;
  k.g_M = c.controller.g_M;
  k.f_M = c.controller.f_M;
  k.a0 = c.a0;
  k.q0 = c.q0;
  k.K = c.controller.gains.pd;
  k.L = c.controller.gains.observer;
  bool drift = false, gd = false;
  for (const auto& p : c.premises) {
    if (p.name == "drift") {
      k.drift = p.value;
      drift = true;
    }
    if (p.name == "input_gain_norm") {
      k.input_gain_norm = p.value;
      gd = true;
    }
  }
  if (!drift || !gd) throw InputError("verify: the certificate lacks the drift or input_gain_norm premise");
  const int N = k.z_size();
  for (const auto* e : {&k.invariant, &k.ultimate})
    if (e->P.rows() != N || e->P.cols() != N || e->e_q_reach.size() != k.n || e->e_qd_reach.size() != k.n)
      throw InputError("verify: the certificate's ellipsoids do not fit its loop (z of size " + std::to_string(N) + ")");
  if (k.K.rows() != k.n || k.K.cols() != 2 || k.L.rows() != k.n || k.L.cols() != 2 || k.g_m.size() != k.n ||
      k.g_M.size() != k.n)
    throw InputError("verify: the certificate's controller does not fit two joints");
  if (!(k.a0 > 0)) throw InputError("verify: the certificate's a0 must be > 0");
  k.fits = c.fits;
  return k;
}

double EnvelopeClaims::UltimateLevel(double v0, double t) const {
  return 1.0 + std::max(v0 - 1.0, 0.0) * std::exp(-ultimate.alpha * t);
}

EnvelopeRunChecker::EnvelopeRunChecker(const EnvelopeClaims& claims, const Eigen::VectorXd& z0)
    : claims_(claims), zn_(claims.z_size()) {
  if (z0.size() != zn_) throw InputError("verify: z(0) has the wrong size");
  if (claims.HasFits()) {
    const auto& f = claims.fits->f;
    const auto& g = claims.fits->g;
    bool fit = claims.bases->joints() == 2 && f.theta.size() == 2 && g.theta.size() == 2 && f.eps.size() == 2 &&
               g.eps.size() == 2;
    for (int i = 0; fit && i < 2; ++i)
      fit = f.theta[static_cast<size_t>(i)].size() == claims.bases->f_rules(i) &&
            g.theta[static_cast<size_t>(i)].size() == claims.bases->g_rules(i);
    if (!fit) throw InputError("verify: the certificate's approximation fits do not fit the config's rule bases");
    fit_values_ = claims.bases->MakeValues();
  }
  last_.fill(std::numeric_limits<double>::quiet_NaN());
  v2_0_ = z0.dot(claims.ultimate.P * z0);
  const design::internal::ErrorDynamics dyn =
      design::internal::ErrorDynamics::Make(claims.loop, design::Gains{claims.K, claims.L});
  auto model = std::make_unique<Model>();
  auto fill = [&](auto& m) {
    m.P1 = claims.invariant.P;
    m.P2 = claims.ultimate.P;
    m.A0 = dyn.Closed(Eigen::MatrixXd::Zero(claims.n, claims.n));
    m.Ba = dyn.Ba;
    m.Br = dyn.Br;
    m.Ku = dyn.Ku;
  };
  if (zn_ == 8) fill(model->ob);
  else fill(model->sf);
  model_ = std::move(model);
  // The cells as a grid: distinct q intervals per joint, and the cell of each pair.
  for (int j = 0; j < 2; ++j) {
    for (const auto& c : claims.cells) {
      const auto& iv = c.q[j];
      if (std::none_of(grid_[j].begin(), grid_[j].end(), [&](const robot::Interval& g) { return g.lo == iv.lo && g.hi == iv.hi; }))
        grid_[j].push_back(iv);
    }
    std::sort(grid_[j].begin(), grid_[j].end(), [](const auto& a, const auto& b) { return a.lo < b.lo; });
  }
  const size_t m1 = grid_[0].size(), m2 = grid_[1].size();
  cell_of_.assign(m1 * m2, -1);
  grid_ok_ = m1 * m2 == claims.cells.size();
  for (size_t c = 0; c < claims.cells.size() && grid_ok_; ++c) {
    size_t idx[2];
    for (int j = 0; j < 2; ++j) {
      const auto& iv = claims.cells[c].q[j];
      idx[j] = static_cast<size_t>(std::find_if(grid_[j].begin(), grid_[j].end(), [&](const auto& g) {
                                     return g.lo == iv.lo && g.hi == iv.hi;
                                   }) - grid_[j].begin());
    }
    int& slot = cell_of_[idx[0] * m2 + idx[1]];
    if (slot >= 0) grid_ok_ = false;
    slot = static_cast<int>(c);
  }
}

void EnvelopeRunChecker::Record(EnvelopeCheck c, double ratio, double t) {
  auto& w = worst_[static_cast<size_t>(c)];
  ++w.samples;
  if (!(ratio <= 1.0 + claims_.tolerance)) ++w.violations;  // NaN counts as a violation
  if (ratio > w.ratio || (std::isnan(ratio) && !std::isnan(w.ratio))) {
    w.ratio = ratio;
    w.time = t;
  }
  last_[static_cast<size_t>(c)] = ratio;
}

void EnvelopeRunChecker::Observe(const EnvelopeSample& s) {
  const EnvelopeClaims& k = claims_;
  const bool observer = zn_ == 8;
  const double t = s.t;
  const Eigen::Vector4d e = s.x_r - s.x;
  const Eigen::Vector4d xbar = s.x - s.x_hat;
  // The loop's own derivatives: x-dot from the plant (2), x-hat-dot from the observer (33)-(34),
  // x_r-dot from the reference.
  const Eigen::Vector2d qdd = s.F + s.G * s.u + s.d;
  Eigen::Vector4d xdot, xrdot, xhatdot;
  xdot << s.x(1), qdd(0), s.x(3), qdd(1);
  xrdot << s.x_r(1), s.qdd_r(0), s.x_r(3), s.qdd_r(1);
  for (int i = 0; i < 2; ++i) {
    const double qbar = xbar(2 * i);
    xhatdot(2 * i) = s.x_hat(2 * i + 1) + k.L(i, 0) * qbar;
    xhatdot(2 * i + 1) = k.L(i, 1) * qbar;
  }
  // a = F + d + G D (qdd_r - f-hat) with D = diag(1/g-hat_i), the clamped g-hat of the law.
  const Eigen::Vector2d Fd = s.F + s.d;
  const Eigen::Vector2d dvec = s.g_hat.cwiseInverse();
  const Eigen::Matrix2d GD = s.G * dvec.asDiagonal();
  const Eigen::Vector2d a = Fd + GD * (s.qdd_r - s.f_hat);
  const Eigen::Matrix2d E = GD - Eigen::Matrix2d::Identity();
  ZValues zv;
  if (observer) {
    Eigen::Matrix<double, 8, 1> z, zdot;
    z << xbar, e;
    zdot << xdot - xhatdot, xrdot - xdot;
    zv = Evaluate<8>(model_->ob, z, zdot, E, a, s.qdd_r);
  } else {
    zv = Evaluate<4>(model_->sf, e, Eigen::Vector4d(xrdot - xdot), E, a, s.qdd_r);
  }
  v1_ = zv.v1;
  v2_ = zv.v2;

  // The invariant ellipsoid and what it bounds.
  const double e_norm = e.norm(), u_norm = s.u.norm();
  Record(EnvelopeCheck::kInvariantSet, v1_, t);
  Record(EnvelopeCheck::kInvariantError, R(e_norm, k.invariant.e_bound), t);
  if (observer) Record(EnvelopeCheck::kInvariantState, R(zv.z_norm, k.invariant.z_bound), t);
  double reach = 0.0;
  for (int i = 0; i < 2; ++i) {
    reach = std::max(reach, R(std::fabs(e(2 * i)), k.invariant.e_q_reach(i)));
    reach = std::max(reach, R(std::fabs(e(2 * i + 1)), k.invariant.e_qd_reach(i)));
  }
  Record(EnvelopeCheck::kInvariantReach, reach, t);
  Record(EnvelopeCheck::kInvariantInput, R(u_norm, k.invariant.u_bound), t);

  // The ultimate ellipsoid at the level it guarantees at t.
  level_ = k.UltimateLevel(v2_0_, t);
  const double root = std::sqrt(level_);
  // At t = 0 with V2(z(0)) > 1 the level is V2(z(0)) itself: the ratio is 1 by definition, not
  // an observation, and would hide every later one.
  if (t > 0 || v2_0_ <= 1.0) Record(EnvelopeCheck::kUltimateSet, R(v2_, level_), t);
  Record(EnvelopeCheck::kUltimateError, R(e_norm, k.ultimate.e_bound * root), t);
  Record(EnvelopeCheck::kUltimateInput, R(u_norm, k.ultimate.d_max * (k.q0 + k.f_M + k.ultimate.k_reach * root)), t);

  // The envelope.
  const Eigen::Vector2d q(s.x(0), s.x(2)), qd(s.x(1), s.x(3));
  double pos = 0.0, vel = 0.0;
  for (int i = 0; i < 2; ++i) {
    pos = std::max(pos, IntervalRatio(q(i), {k.envelope.q_min(i), k.envelope.q_max(i)}));
    vel = std::max(vel, R(std::fabs(qd(i)), k.envelope.qd_max(i)));
  }
  Record(EnvelopeCheck::kPosition, pos, t);
  Record(EnvelopeCheck::kVelocity, vel, t);

  // The premises at the run's actual values.
  Record(EnvelopeCheck::kPremiseG11, IntervalRatio(s.G(0, 0), k.hull[0][0]), t);
  Record(EnvelopeCheck::kPremiseG12,
         std::max(IntervalRatio(s.G(0, 1), k.hull[0][1]), IntervalRatio(s.G(1, 0), k.hull[1][0])), t);
  Record(EnvelopeCheck::kPremiseG22, IntervalRatio(s.G(1, 1), k.hull[1][1]), t);
  {
    auto cell_ratio = [&](const robot::InputMatrixCell& c) {
      double r = 0.0;
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) r = std::max(r, IntervalRatio(s.G(i, j), c.G[i][j]));
      return r;
    };
    double best = std::numeric_limits<double>::infinity();
    if (grid_ok_) {
      // The one or two grid intervals of each joint holding q_j (two on a face).
      int lo[2], hi[2];
      for (int j = 0; j < 2; ++j) {
        const auto& g = grid_[j];
        const auto it = std::lower_bound(g.begin(), g.end(), q(j), [](const robot::Interval& a, double x) { return a.hi < x; });
        lo[j] = static_cast<int>(it - g.begin());
        hi[j] = lo[j];
        while (hi[j] + 1 < static_cast<int>(g.size()) && g[static_cast<size_t>(hi[j] + 1)].lo <= q(j)) ++hi[j];
      }
      const int m2 = static_cast<int>(grid_[1].size());
      for (int a = lo[0]; a <= hi[0] && a < static_cast<int>(grid_[0].size()); ++a) {
        if (!grid_[0][static_cast<size_t>(a)].Contains(q(0))) continue;
        for (int b = lo[1]; b <= hi[1] && b < m2; ++b) {
          if (!grid_[1][static_cast<size_t>(b)].Contains(q(1))) continue;
          best = std::min(best, cell_ratio(k.cells[static_cast<size_t>(cell_of_[static_cast<size_t>(a * m2 + b)])]));
        }
      }
    } else {
      for (const auto& c : k.cells)
        if (c.q[0].Contains(q(0)) && c.q[1].Contains(q(1))) best = std::min(best, cell_ratio(c));
    }
    Record(EnvelopeCheck::kPremiseGCell, best, t);
  }
  Record(EnvelopeCheck::kPremiseDrift, R(Fd.norm(), k.drift), t);
  Record(EnvelopeCheck::kPremiseInputGainNorm, R(SpectralNorm2(GD), k.input_gain_norm), t);
  const double a2 = a.squaredNorm(), r2 = s.qdd_r.squaredNorm();
  Record(EnvelopeCheck::kPremiseReferenceAcceleration, R(std::sqrt(r2), k.q0), t);
  Record(EnvelopeCheck::kPremiseFuzzyEstimate, R(s.f_hat.norm(), k.f_M), t);
  double gh = 0.0;
  for (int i = 0; i < 2; ++i) gh = std::max({gh, R(s.g_hat_raw(i), k.g_M(i)), R(k.g_m(i), s.g_hat_raw(i))});
  Record(EnvelopeCheck::kPremiseGHat, gh, t);
  Record(EnvelopeCheck::kPremiseDisturbance, R(std::sqrt(a2), k.a0), t);
  if (k.HasFits()) {
    // The basis at the true state z = (q1, q2, qd1, qd2) (x is interleaved).
    const double z[4] = {s.x(0), s.x(2), s.x(1), s.x(3)};
    k.bases->Evaluate(z, &fit_values_);
    const auto& fo = k.bases->f_offsets();
    const auto& go = k.bases->g_offsets();
    double rf = 0.0, rg = 0.0;
    for (int i = 0; i < 2; ++i) {
      const size_t j = static_cast<size_t>(i);
      const double ef = s.F(i) - k.fits->f.theta[j].dot(fit_values_.phi.segment(fo[j], fo[j + 1] - fo[j]));
      const double eg = s.G(i, i) - k.fits->g.theta[j].dot(fit_values_.psi.segment(go[j], go[j + 1] - go[j]));
      rf = std::max(rf, R(std::abs(ef), k.fits->f.eps[j].upper));
      rg = std::max(rg, R(std::abs(eg), k.fits->g.eps[j].upper));
    }
    Record(EnvelopeCheck::kPremiseFitF, rf, t);
    Record(EnvelopeCheck::kPremiseFitG, rg, t);
  }

  // The decrease inequalities, pointwise.
  const bool with_r = k.q0 > 0;
  auto forcing = [&](const design::EllipsoidClaim& c) {
    return c.beta_a * a2 / (k.a0 * k.a0) + (with_r ? c.beta_r * r2 / (k.q0 * k.q0) : 0.0);
  };
  Record(EnvelopeCheck::kInvariantDecrease, R(zv.dv1 + k.invariant.alpha * v1_, forcing(k.invariant)), t);
  Record(EnvelopeCheck::kUltimateDecrease, R(zv.dv2 + k.ultimate.alpha * v2_, forcing(k.ultimate)), t);

  // Diagnostic: the certificate's error model against the loop.
  if (!(zv.residual <= residual_.worst)) {
    residual_.worst = zv.residual;
    residual_.time = t;
  }
}

bool EnvelopeRunChecker::violated() const {
  for (const auto& w : worst_)
    if (w.violations > 0) return true;
  return false;
}

}  // namespace fzlmi::certify
