#include "fzlmi/sim/closed_loop.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "fzlmi/core/error.hpp"
#include "sim/redux_order.hpp"

namespace fzlmi::sim {

const char* ToString(ControlMode m) { return m == ControlMode::kState ? "state" : "observer"; }

template <int N>
ClosedLoop<N>::ClosedLoop(std::shared_ptr<robot::BasicManipulator<N>> robot, fuzzy::FuzzyRuleBases fuzzy,
                          control::ControllerConfig controller, Reference reference, ControlMode mode)
    : robot_(std::move(robot)),
      fuzzy_(std::move(fuzzy)),
      controller_(std::move(controller)),
      reference_(std::move(reference)),
      mode_(mode) {
  if (!robot_) throw InputError("closed loop: no robot model");
  n_ = robot_->dof();
  if (N != Eigen::Dynamic && n_ != N) throw InputError("closed loop: the robot's joint count differs from N");
  if (fuzzy_.joints() != n_) throw InputError("closed loop: the fuzzy rule bases are for another joint count");
  if (controller_.n != n_) throw InputError("closed loop: the controller is for another joint count");
  std::string why;
  if (!reference_.IsValid(&why) || reference_.joints() != n_) throw InputError("closed loop: reference: " + why);
  matrices_ = control::BuildControllerMatrices(controller_, mode_ == ControlMode::kObserver);
  if (controller_.theta_g_bound == control::ThetaGBound::kFrobenius) {
    const double rules = fuzzy_.total_g_rules();
    if (!(controller_.g_m * controller_.g_m * rules < controller_.g_M * controller_.g_M)) {
      std::ostringstream os;
      os << "controller: with theta_g_bound = frobenius the set {every element >= g_m, |Theta_g| <= g_M} is "
            "empty or a point: g_m sqrt("
         << rules << ") = " << controller_.g_m * std::sqrt(rules) << " >= g_M = " << controller_.g_M
         << " (paper-notes 3b; use theta_g_bound: elementwise)";
      throw InputError(os.str());
    }
  }
  size_ = 4 * n_ + fuzzy_.total_f_rules() + fuzzy_.total_g_rules();
  btp_ = matrices_.BtP;
  K_ = controller_.K;
  L_ = controller_.L;
  auto& s = sample_;
  s.x.resize(2 * n_);
  s.x_hat.resize(2 * n_);
  s.x_r.resize(2 * n_);
  s.e.resize(2 * n_);
  s.e_hat.resize(2 * n_);
  for (Vec* v : {&s.qdd_r, &s.u, &s.f_hat, &s.g_hat_raw, &s.g_hat, &s.s}) v->setZero(n_);
  s.basis = fuzzy_.MakeValues();
  s.robot.Resize(n_);
  s.theta_f_size = fuzzy_.total_f_rules();
  s.theta_g_size = fuzzy_.total_g_rules();
  z_.setZero(2 * n_);
  wf_.setZero(fuzzy_.total_f_rules());
  wg_.setZero(fuzzy_.total_g_rules());
  qr_.setZero(n_);
  qdr_.setZero(n_);
  qddr_.setZero(n_);
  q_.setZero(n_);
  qd_.setZero(n_);
  qdd_.setZero(n_);
  for (Vec* v : {&g_lo_, &g_hi_, &box_lo_, &box_hi_}) v->setZero(n_);
  for (int i = 0; i < n_; ++i) {
    g_lo_(i) = controller_.GLower(i);
    g_hi_(i) = controller_.GUpper(i);
    box_lo_(i) = g_lo_(i) * (1.0 + control::kBoundaryTolerance);
    box_hi_(i) = g_hi_(i) * (1.0 - control::kBoundaryTolerance);
  }
  specialisable_ = N == 2 && fuzzy_.two_joint_layout();
  specialised_ = specialisable_;
}

template <int N>
Eigen::VectorXd ClosedLoop<N>::MakeState(const Eigen::VectorXd& x0, const Eigen::VectorXd& x_hat0,
                                         const Eigen::VectorXd& theta_f0, const Eigen::VectorXd& theta_g0) const {
  if (x0.size() != 2 * n_ || x_hat0.size() != 2 * n_) throw InputError("initial state: x(0) and x_hat(0) need 2n entries");
  if (theta_f0.size() != fuzzy_.total_f_rules() || theta_g0.size() != fuzzy_.total_g_rules())
    throw InputError("initial state: theta_f(0), theta_g(0) have the wrong size");
  if (!x0.allFinite() || !x_hat0.allFinite() || !theta_f0.allFinite() || !theta_g0.allFinite())
    throw InputError("initial state: values must be finite");
  Eigen::VectorXd y(size_);
  y << x0, x_hat0, theta_f0, theta_g0;
  if (!ParametersInSet(y)) {
    std::ostringstream os;
    const auto& c = controller_;
    os << "initial parameters outside the projection's set: |Theta_f(0)| = " << theta_f0.norm() << " (f_M = " << c.f_M
       << "), theta_g(0) in [" << theta_g0.minCoeff() << ", " << theta_g0.maxCoeff() << "], |Theta_g(0)| = "
       << theta_g0.norm() << " (";
    if (c.PerJointGBounds()) {
      const auto& go = fuzzy_.g_offsets();
      for (int i = 0; i < n_; ++i) {
        const auto seg = theta_g0.segment(go[i], go[i + 1] - go[i]);
        os << "joint " << i + 1 << ": theta_g,i(0) in [" << seg.minCoeff() << ", " << seg.maxCoeff() << "], box ["
           << g_lo_(i) << ", " << g_hi_(i) << "]; ";
      }
    } else {
      os << "g_m = " << c.g_m << ", g_M = " << c.g_M << ", ";
    }
    os << "reading: " << control::ToString(c.theta_g_bound) << ")";
    throw InputError(os.str());
  }
  return y;
}

template <int N>
bool ClosedLoop<N>::ParametersInSet(const Eigen::VectorXd& y, double tol) const {
  const auto& c = controller_;
  const auto tf = y.segment(theta_f_offset(), fuzzy_.total_f_rules());
  const auto tg = y.segment(theta_g_offset(), fuzzy_.total_g_rules());
  if (tf.norm() > c.f_M * (1.0 + tol)) return false;
  if (c.theta_g_bound == control::ThetaGBound::kElementwise) {
    const auto& go = fuzzy_.g_offsets();
    for (int i = 0; i < n_; ++i) {
      const auto tgi = tg.segment(go[i], go[i + 1] - go[i]);
      if (tgi.size() == 0) continue;
      if (tgi.minCoeff() < g_lo_(i) * (1.0 - tol) || tgi.maxCoeff() > g_hi_(i) * (1.0 + tol)) return false;
    }
    return true;
  }
  if (tg.minCoeff() < c.g_m * (1.0 - tol)) return false;
  return tg.norm() <= c.g_M * (1.0 + tol);
}

template <int N>
double ClosedLoop<N>::Restore(Eigen::VectorXd* y) const {
  const auto& c = controller_;
  if (specialised_ && c.theta_g_bound == control::ThetaGBound::kElementwise) {
    // RestoreNormBall and RestoreBox with the sizes known: |theta_f| summed in Eigen's order,
    // the box as a clamp (y is finite here: Simulate checks divergence first, and for finite
    // values max/min give exactly the branches' results), joint by joint.
    constexpr int kF = 54, kG = 9;
    double* tf = y->data() + 8;
    const double norm = std::sqrt(internal::SquaredNormInEigenOrder<kF>(tf));
    double worst = 0.0;
    if (norm > c.f_M) {
      const double scale = c.f_M / norm;
      for (int k = 0; k < kF; ++k) tf[k] *= scale;
      worst = norm - c.f_M;
    }
    for (int i = 0; i < 2; ++i) {
      Eigen::Map<Eigen::Array<double, kG, 1>> tg(y->data() + 8 + kF + kG * i);
      const double lo = g_lo_(i), hi = g_hi_(i);
      worst = std::max(worst, (lo - tg).max(tg - hi).maxCoeff());
      tg = tg.max(lo).min(hi);
    }
    return worst;
  }
  auto tf = y->segment(theta_f_offset(), fuzzy_.total_f_rules());
  auto tg = y->segment(theta_g_offset(), fuzzy_.total_g_rules());
  double worst = control::RestoreNormBall(c.f_M, tf);
  if (c.theta_g_bound == control::ThetaGBound::kElementwise) {
    const auto& go = fuzzy_.g_offsets();
    for (int i = 0; i < n_; ++i)
      worst = std::max(worst, control::RestoreBox(g_lo_(i), g_hi_(i), tg.segment(go[i], go[i + 1] - go[i])));
  } else {
    worst = std::max(worst, control::RestoreFrobeniusWithLowerBound(c.g_m, c.g_M, tg));
  }
  return worst;
}

template <int N>
void ClosedLoop<N>::Derivative(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
  if (specialised_)
    DerivativeTwoLink(t, y, dy);
  else
    DerivativeGeneral(t, y, dy);
}

template <int N>
void ClosedLoop<N>::DerivativeGeneral(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
  auto& s = sample_;
  const int n = n_;
  const auto& c = controller_;
  const auto& rb = fuzzy_;
  s.t = t;
  s.x = y.head(2 * n);
  s.x_hat = y.segment(2 * n, 2 * n);
  s.theta_f = y.data() + theta_f_offset();
  s.theta_g = y.data() + theta_g_offset();
  if (t != ref_t_) {  // RK4's two midpoint stages share t
    reference_.Evaluate(t, qr_.data(), qdr_.data(), qddr_.data());
    ref_t_ = t;
  }
  for (int i = 0; i < n; ++i) {
    s.x_r(2 * i) = qr_[i];
    s.x_r(2 * i + 1) = qdr_[i];
    s.qdd_r(i) = qddr_[i];
  }
  s.e = s.x_r - s.x;
  s.e_hat = s.x_r - s.x_hat;
  const bool observer = mode_ == ControlMode::kObserver;
  // Fuzzy inputs: measured positions; velocities from the observer in (37), true ones in (9).
  for (int i = 0; i < n; ++i) {
    z_[i] = s.x(2 * i);
    z_[n + i] = observer ? s.x_hat(2 * i + 1) : s.x(2 * i + 1);
  }
  rb.Evaluate(z_.data(), &s.basis);
  const StateVec& e_used = observer ? s.e_hat : s.e;
  const auto& fo = rb.f_offsets();
  const auto& go = rb.g_offsets();
  const double* __restrict theta_f = s.theta_f;
  const double* __restrict theta_g = s.theta_g;
  const double* __restrict phi = s.basis.phi.data();
  const double* __restrict psi = s.basis.psi.data();
  s.s.noalias() = btp_ * e_used;  // s = B^T P e: W_f,i = s_i phi_i^T, W_g,i = s_i u_i psi_i^T
  auto& d = *dy;
  double* __restrict dtf = d.data() + theta_f_offset();
  double* __restrict dtg = d.data() + theta_g_offset();
  // One pass over theta_f: f_hat_i = theta_f,i . phi_i, |Theta_f|^2, and the unprojected update
  // -gamma1 W_f. tr[W_f Theta_f^T] = sum_i s_i theta_f,i . phi_i = sum_i s_i f_hat_i needs no pass.
  double nf2 = 0.0, wf_theta = 0.0;
  s.g_hat_clamped = 0;
  for (int i = 0; i < n; ++i) {
    const double cf = -c.gamma1 * s.s(i);
    // Eigen's reductions are vectorised (a plain loop is not, without -ffast-math).
    const int fl = fo[i + 1] - fo[i], gl = go[i + 1] - go[i];
    const Eigen::Map<const Eigen::VectorXd> tfi(theta_f + fo[i], fl), phii(phi + fo[i], fl);
    const double acc = tfi.dot(phii);
    nf2 += tfi.squaredNorm();
    Eigen::Map<Eigen::VectorXd>(dtf + fo[i], fl) = cf * phii;
    s.f_hat(i) = acc;
    wf_theta += s.s(i) * acc;
    const double g =
        Eigen::Map<const Eigen::VectorXd>(theta_g + go[i], gl).dot(Eigen::Map<const Eigen::VectorXd>(psi + go[i], gl));
    s.g_hat_raw(i) = g;
    // Keep the estimate in joint i's [g_m,i, g_M,i] so the inverse of (9)/(37) exists (with
    // the normalised basis and the element-wise bound it already is, up to the rounding of
    // sum psi = 1; the clamp guards the other readings).
    s.g_hat(i) = std::clamp(g, g_lo_(i), g_hi_(i));
    if (s.g_hat(i) != g) ++s.g_hat_clamped;
    // (9)/(37): u_i = [theta_g,i^T psi_i]^-1 (-theta_f,i^T phi_i + qdd_r,i + K_i e_i).
    s.u(i) = (-acc + s.qdd_r(i) + K_(i, 0) * e_used(2 * i) + K_(i, 1) * e_used(2 * i + 1)) / s.g_hat(i);
  }
  // (11): the second line on the boundary, when the update points outwards.
  const double fcoef = control::NormBallCorrection(nf2, wf_theta, c.gamma1, c.f_M, c.projection);
  s.f_projection_active = fcoef != 0.0;
  if (s.f_projection_active)
    for (int k = 0; k < s.theta_f_size; ++k) dtf[k] += fcoef * theta_f[k];
  // Theta_g: -gamma2 W_g, then the element-wise box, or (12) and (14).
  s.g_clipped = 0;
  if (c.theta_g_bound == control::ThetaGBound::kElementwise) {
    for (int i = 0; i < n; ++i) {
      const double lo = box_lo_(i), hi = box_hi_(i);  // joint i's box
      const double cg = -c.gamma2 * s.s(i) * s.u(i);
      for (int k = go[i]; k < go[i + 1]; ++k) {
        const double v = cg * psi[k];
        const bool held = (theta_g[k] <= lo && v < 0.0) || (theta_g[k] >= hi && v > 0.0);
        dtg[k] = held ? 0.0 : v;
        s.g_clipped += held;
      }
    }
  } else {
    double ng2 = 0.0, wg_theta = 0.0;
    for (int i = 0; i < n; ++i) {
      const double su = s.s(i) * s.u(i);
      for (int k = go[i]; k < go[i + 1]; ++k) {
        wg_[k] = su * psi[k];
        ng2 += theta_g[k] * theta_g[k];
        dtg[k] = -c.gamma2 * wg_[k];
      }
      wg_theta += su * s.g_hat_raw(i);
    }
    const double gcoef = control::NormBallCorrection(ng2, wg_theta, c.gamma2, c.g_M, c.projection);
    if (gcoef != 0.0) {
      ++s.g_clipped;
      for (int k = 0; k < s.theta_g_size; ++k) dtg[k] += gcoef * theta_g[k];
    }
    s.g_clipped += control::ApplyLowerBound14(Eigen::Map<const Eigen::VectorXd>(theta_g, s.theta_g_size), wg_,
                                              c.gamma2, c.g_m, d.segment(theta_g_offset(), s.theta_g_size));
  }

  // Robot (2): qdd = F + G u + d at the true state.
  Vec& q = q_;
  Vec& qd = qd_;
  Vec& qdd = qdd_;
  for (int i = 0; i < n; ++i) {
    q(i) = s.x(2 * i);
    qd(i) = s.x(2 * i + 1);
  }
  robot_->Evaluate(q, qd, &s.robot);
  qdd.noalias() = s.robot.G * s.u;
  qdd += s.robot.F + s.robot.d;
  for (int i = 0; i < n; ++i) {
    d(2 * i) = s.x(2 * i + 1);
    d(2 * i + 1) = qdd(i);
    // Observer (33)-(34): x_hat_dot = A x_hat + L (q - q_hat).
    const double qbar = s.x(2 * i) - s.x_hat(2 * i);
    d(2 * n + 2 * i) = s.x_hat(2 * i + 1) + L_(i, 0) * qbar;
    d(2 * n + 2 * i + 1) = L_(i, 1) * qbar;
  }
}

// The general path for N = 2 and the two-joint layout of the rule bases (27 + 27 + 9 + 9
// rules): every size is a constant, the reductions sum in Eigen's order (redux_order.hpp), and
// every other operation is the general path's, in its order, so the values are the same bit
// for bit. The robot model is evaluated first: it needs only x, so the latency of its sin/cos
// overlaps the fuzzy systems.
template <int N>
void ClosedLoop<N>::DerivativeTwoLink(double t, const Eigen::VectorXd& y, Eigen::VectorXd* dy) {
  if constexpr (N != 2) {
    DerivativeGeneral(t, y, dy);
  } else {
    constexpr int kF = 27, kG = 9;  // rules of f_i and g_ii
    constexpr int kTf = 8, kTg = 8 + 2 * kF;  // offsets of theta_f, theta_g in y
    auto& s = sample_;
    const auto& c = controller_;
    const double* yp = y.data();
    s.t = t;
    s.x = Eigen::Map<const Eigen::Vector4d>(yp);
    s.x_hat = Eigen::Map<const Eigen::Vector4d>(yp + 4);
    s.theta_f = yp + kTf;
    s.theta_g = yp + kTg;
    if (t != ref_t_) {  // RK4's two midpoint stages share t
      reference_.Evaluate(t, qr_.data(), qdr_.data(), qddr_.data());
      ref_t_ = t;
    }
    s.x_r << qr_[0], qdr_[0], qr_[1], qdr_[1];
    s.qdd_r << qddr_[0], qddr_[1];
    s.e = s.x_r - s.x;
    s.e_hat = s.x_r - s.x_hat;
    q_ << s.x(0), s.x(2);
    qd_ << s.x(1), s.x(3);
    robot_->Evaluate(q_, qd_, &s.robot);

    const bool observer = mode_ == ControlMode::kObserver;
    const double z[4] = {s.x(0), s.x(2), observer ? s.x_hat(1) : s.x(1), observer ? s.x_hat(3) : s.x(3)};
    fuzzy_.Evaluate(z, &s.basis);
    const StateVec& e_used = observer ? s.e_hat : s.e;
    const double* __restrict theta_f = yp + kTf;
    const double* __restrict theta_g = yp + kTg;
    const double* __restrict phi = s.basis.phi.data();
    const double* __restrict psi = s.basis.psi.data();
    s.s.noalias() = btp_ * e_used;
    double* __restrict d = dy->data();
    double* __restrict dtf = d + kTf;
    double* __restrict dtg = d + kTg;
    double nf2 = 0.0, wf_theta = 0.0;
    s.g_hat_clamped = 0;
    for (int i = 0; i < 2; ++i) {
      const double cf = -c.gamma1 * s.s(i);
      // f_hat_i = theta_f,i . phi_i, |theta_f,i|^2 and -gamma1 s_i phi_i in one pass.
      const double acc = internal::DotNormScale<kF>(theta_f + kF * i, phi + kF * i, cf, dtf + kF * i, &nf2);
      s.f_hat(i) = acc;
      wf_theta += s.s(i) * acc;
      const double g = internal::DotInEigenOrder<kG>(theta_g + kG * i, psi + kG * i);
      s.g_hat_raw(i) = g;
      s.g_hat(i) = std::clamp(g, g_lo_(i), g_hi_(i));
      if (s.g_hat(i) != g) ++s.g_hat_clamped;
      s.u(i) = (-acc + s.qdd_r(i) + K_(i, 0) * e_used(2 * i) + K_(i, 1) * e_used(2 * i + 1)) / s.g_hat(i);
    }
    const double fcoef = control::NormBallCorrection(nf2, wf_theta, c.gamma1, c.f_M, c.projection);
    s.f_projection_active = fcoef != 0.0;
    if (s.f_projection_active)
      for (int k = 0; k < 2 * kF; ++k) dtf[k] += fcoef * theta_f[k];
    s.g_clipped = 0;
    if (c.theta_g_bound == control::ThetaGBound::kElementwise) {
      int clipped = 0;
      for (int i = 0; i < 2; ++i) {
        const double cg = -c.gamma2 * s.s(i) * s.u(i);
        clipped += internal::BoxHeldUpdate<kG>(theta_g + kG * i, psi + kG * i, cg, box_lo_(i), box_hi_(i), dtg + kG * i);
      }
      s.g_clipped = clipped;
    } else {
      double ng2 = 0.0, wg_theta = 0.0;
      for (int i = 0; i < 2; ++i) {
        const double su = s.s(i) * s.u(i);
        for (int k = kG * i; k < kG * (i + 1); ++k) {
          wg_[k] = su * psi[k];
          ng2 += theta_g[k] * theta_g[k];
          dtg[k] = -c.gamma2 * wg_[k];
        }
        wg_theta += su * s.g_hat_raw(i);
      }
      const double gcoef = control::NormBallCorrection(ng2, wg_theta, c.gamma2, c.g_M, c.projection);
      if (gcoef != 0.0) {
        ++s.g_clipped;
        for (int k = 0; k < 2 * kG; ++k) dtg[k] += gcoef * theta_g[k];
      }
      s.g_clipped += control::ApplyLowerBound14(Eigen::Map<const Eigen::VectorXd>(theta_g, 2 * kG), wg_, c.gamma2,
                                                c.g_m, dy->segment(kTg, 2 * kG));
    }

    // Robot (2): qdd = F + G u + d at the true state; the observer (33)-(34).
    qdd_.noalias() = s.robot.G * s.u;
    qdd_ += s.robot.F + s.robot.d;
    for (int i = 0; i < 2; ++i) {
      d[2 * i] = s.x(2 * i + 1);
      d[2 * i + 1] = qdd_(i);
      const double qbar = s.x(2 * i) - s.x_hat(2 * i);
      d[4 + 2 * i] = s.x_hat(2 * i + 1) + L_(i, 0) * qbar;
      d[4 + 2 * i + 1] = L_(i, 1) * qbar;
    }
  }
}

// Explicit instantiations of public templates: exported like the header that declares them
// (include/fzlmi/core/export.hpp; an instantiation takes the visibility in force where it is).
FZLMI_PUBLIC_BEGIN
template class ClosedLoop<2>;
template class ClosedLoop<Eigen::Dynamic>;
FZLMI_PUBLIC_END

}  // namespace fzlmi::sim
