#include "fzlmi/certify/verifier.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "fzlmi/core/error.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/design/loop_matrices.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/batch_simulator.hpp"
#include "fzlmi/sim/simulator.hpp"

namespace fzlmi::certify {

const char* ToString(BoundForms f) { return f == BoundForms::kPrinted ? "printed" : "corrected"; }

// ---- the scaled plant ----

CouplingScaledArm::CouplingScaledArm(std::shared_ptr<robot::TwoLinkArm> arm, double scale)
    : arm_(std::move(arm)), scale_(scale) {
  if (!arm_) throw InputError("CouplingScaledArm: no arm");
  if (!(scale >= 0.0) || !std::isfinite(scale)) throw InputError("CouplingScaledArm: scale must be finite and >= 0");
}

std::string CouplingScaledArm::name() const { return arm_->name() + "/coupling_x" + std::to_string(scale_); }

void CouplingScaledArm::Inertia(const Vec& q, Mat* M) const {
  robot::ModelTerms<2> t;
  Evaluate(q, Vec::Zero(), &t);
  *M = t.M;
}

void CouplingScaledArm::Evaluate(const Vec& q, const Vec& qd, robot::ModelTerms<2>* t) const {
  arm_->Evaluate(q, qd, t);  // F, d with the arm's own M^-1
  t->G(0, 1) *= scale_;
  t->G(1, 0) *= scale_;
  t->M = t->G.inverse();
}

// ---- settings and claims ----

bool VerifySettings::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (runs < 1) return fail("runs must be >= 1");
  if (jobs < 0) return fail("jobs must be >= 0 (0: every hardware thread)");
  if (!(t_end >= 0.0) || !std::isfinite(t_end)) return fail("t_end must be >= 0 (0: the config's)");
  if (!(dt >= 0.0) || !std::isfinite(dt)) return fail("dt must be >= 0 (0: the config's)");
  if (diagnostic_stride < 1) return fail("diagnostic_stride must be >= 1");
  if (!(trace_interval >= 0.0) || !std::isfinite(trace_interval)) return fail("trace_interval must be >= 0");
  return true;
}

CertifiedClaims ClaimsFromCertificate(const CertificateView& c, BoundForms forms) {
  if (!design::ConditionHoldsOnItsSet(c.status)) {
    std::string why;
    for (const auto& r : c.reasons) why += (why.empty() ? "" : "; ") + r;
    throw InputError("the condition does not hold on the certificate's set (status '" + std::string(design::ToString(c.status)) + "'" +
                     (why.empty() ? "" : ": " + why) + "): there is nothing to verify");
  }
  const auto& b = c.bounds;
  if (!b.available)
    throw InputError("the certificate (condition " + design::ConditionName(c.condition) + ") gives no bounds to check" +
                     (b.note.empty() ? std::string() : ": " + b.note));
  const bool observer = c.observer();
  const int n = static_cast<int>(c.P.rows()) / 2;
  if (c.P.rows() != 2 * n || c.P.cols() != 2 * n || n < 1) throw InputError("certificate: P must be 2n x 2n");
  if (observer && (c.P0.rows() != 2 * n || c.P0.cols() != 2 * n)) throw InputError("certificate: P0 must be 2n x 2n");
  CertifiedClaims k;
  k.observer = observer;
  if (forms == BoundForms::kCorrected) {
    k.e_bound = b.e;
    k.z_bound = observer ? b.z : b.e;
    k.u_bound = b.u;
  } else {
    // (30)/(51) are radii of the region where dV/dt may be >= 0, printed as bounds.
    k.e_bound = b.printed_e;
    k.z_bound = b.printed_e;
    k.u_bound = b.printed_u;
  }
  const auto& in = c.bound_inputs;
  k.f_M = in.f_M;
  k.g_m = in.g_m;
  k.g_M = in.g_M;
  k.g_m_joint = in.g_m_joint;
  k.g_M_joint = in.g_M_joint;
  k.theta_g_elementwise = in.elementwise;
  k.rate_a = b.lambda / 2.0;
  if (observer) {
    k.rate_b = b.forcing;
    k.rate_c = 0.0;
    k.P_z = Eigen::MatrixXd::Zero(4 * n, 4 * n);
    k.P_z.topLeftCorner(2 * n, 2 * n) = c.P0;
    k.P_z.bottomRightCorner(2 * n, 2 * n) = c.P;
  } else {
    k.rate_b = 0.0;
    k.rate_c = 0.5 * b.forcing * b.forcing;
    k.P_z = c.P;
  }
  k.v_theta_max = b.v_theta_max;
  std::string why;
  if (!k.IsValid(&why)) throw InputError("certificate: " + why);
  return k;
}

namespace {

using Vec2 = Eigen::Vector2d;
using Vec4 = Eigen::Vector4d;
using Mat4 = Eigen::Matrix4d;

// Watches one run: the checks at every sample, the diagnostics every `stride` samples,
// the trace on a time grid.
class CheckObserver final : public sim::SampleObserver<2> {
 public:
  CheckObserver(const CertifiedClaims& claims, const Eigen::VectorXd& z0, const CertificateView& cert,
                const design::LoopMatrices& loop, const robot::BasicManipulator<2>* plant, bool observer, int stride,
                RunTrace* trace, double trace_interval, const std::vector<int>& g_offsets)
      : checker_(claims, z0),
        claims_(claims),
        cert_(cert),
        loop_(loop),
        plant_(plant),
        observer_(observer),
        stride_(stride),
        trace_(trace),
        trace_interval_(trace_interval),
        g_offsets_(g_offsets) {
    // Each joint's range of theta_g,i, when the claims' boxes differ between joints (sized
    // once: no allocation per sample). With one box for every joint the overall range gives
    // the same ratio exactly (division is monotonic), so it is not computed.
    bool per_joint = false;
    for (Eigen::Index i = 0; i < claims.g_m_joint.size(); ++i)
      per_joint |= claims.g_m_joint(i) != claims.g_m || claims.g_M_joint(i) != claims.g_M;
    if (per_joint && claims.theta_g_elementwise) {
      const Eigen::Index joints = static_cast<Eigen::Index>(g_offsets_.size()) - 1;
      sample_.theta_g_min_joint.resize(joints);
      sample_.theta_g_max_joint.resize(joints);
    }
    P_ = cert.P;
    if (observer) P0_ = cert.P0;
    for (int i = 0; i < 2; ++i) {
      L_(2 * i) = cert.L(i, 0);
      L_(2 * i + 1) = cert.L(i, 1);
    }
    terms_.Resize(2);
  }

  void OnSample(const sim::ClosedLoopSample<2>& s) override {
    const Vec4 e = s.e;
    const Vec4 xbar = s.x - s.x_hat;
    CheckSample& c = sample_;
    c.t = s.t;
    c.e_norm = e.norm();
    c.z_norm = observer_ ? std::sqrt(e.squaredNorm() + xbar.squaredNorm()) : c.e_norm;
    c.u_norm = s.u.norm();
    const auto tf = s.ThetaF();
    const auto tg = s.ThetaG();
    c.theta_f_norm = tf.norm();
    c.theta_g_norm = tg.norm();
    c.theta_g_min = tg.minCoeff();
    c.theta_g_max = tg.maxCoeff();
    for (Eigen::Index i = 0; i < c.theta_g_min_joint.size(); ++i) {
      const int begin = g_offsets_[static_cast<std::size_t>(i)], end = g_offsets_[static_cast<std::size_t>(i) + 1];
      double lo = s.theta_g[begin], hi = lo;
      for (int k = begin + 1; k < end; ++k) {
        lo = std::min(lo, s.theta_g[k]);
        hi = std::max(hi, s.theta_g[k]);
      }
      c.theta_g_min_joint(i) = lo;
      c.theta_g_max_joint(i) = hi;
    }

    // f* at the controller's inputs: F of the plant at (q, qd-hat) (observer) or (q, qd).
    Vec2 f_star;
    if (observer_) {
      const Vec2 q(s.x(0), s.x(2)), qdh(s.x_hat(1), s.x_hat(3));
      plant_->DriftAtPose(s.robot, q, qdh, &f_star);  // the sample's terms are at the same q
    } else {
      f_star = s.robot.F;
    }
    const Vec2 qdd = s.robot.F + s.robot.G * s.u + s.robot.d;
    Vec4 xdot, xrdot;
    xdot << s.x(1), qdd(0), s.x(3), qdd(1);
    xrdot << s.x_r(1), s.qdd_r(0), s.x_r(3), s.qdd_r(1);
    const Vec4 edot = xrdot - xdot;
    double dv = e.dot(P_ * edot);
    if (observer_) {
      Vec4 xhatdot;
      const double qb1 = xbar(0), qb2 = xbar(2);
      xhatdot << s.x_hat(1) + L_(0) * qb1, L_(1) * qb1, s.x_hat(3) + L_(2) * qb2, L_(3) * qb2;
      dv += xbar.dot(P0_ * (xdot - xhatdot));
    }
    const Vec2 g_star = s.robot.G.diagonal();
    dv += s.s.dot((f_star - s.f_hat) + (g_star - s.g_hat_raw).cwiseProduct(s.u));
    c.dvdt = dv;
    checker_.Observe(c);

    if (count_ % stride_ == 0) Diagnose(s, f_star);
    ++count_;
    if (trace_ && s.t >= next_trace_ - 1e-12) {
      trace_->t.push_back(s.t);
      trace_->e_norm.push_back(c.e_norm);
      trace_->z_norm.push_back(c.z_norm);
      trace_->u_norm.push_back(c.u_norm);
      trace_->dvdt.push_back(dv);
      trace_->rate_margin.push_back(checker_.last_rate_margin());
      trace_->rate_bound.push_back(-claims_.rate_a * c.z_norm * c.z_norm + claims_.rate_b * c.z_norm + claims_.rate_c);
      next_trace_ = s.t + trace_interval_;
    }
  }

  // The certified matrix inequality and the bound on the forcing term at the run's actual
  // (Lambda, Delta): the two ingredients of the decrease inequality (docs/verification.md).
  void Diagnose(const sim::ClosedLoopSample<2>& s, const Vec2& f_star) {
    const Eigen::MatrixXd G = s.robot.G;
    const Eigen::Vector2d D = s.g_hat.cwiseInverse();
    Eigen::MatrixXd H = G;
    H(0, 0) = H(1, 1) = 0.0;  // g* = diag G: the approximation errors are zero
    const Eigen::MatrixXd Lambda = H * D.asDiagonal();
    const Eigen::VectorXd w = -s.f_hat + s.qdd_r;
    double lmin = 0.0, forcing = 0.0;
    if (observer_) {
      Eigen::MatrixXd Delta = Eigen::MatrixXd(G.diagonal().cwiseProduct(D).asDiagonal()) - Eigen::MatrixXd::Identity(2, 2);
      const Eigen::MatrixXd M = design::MakeConditionForm(design::Condition::kObd, loop_, Lambda, Delta).Evaluate(cert_.P, cert_.P0);
      lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues()(0);
      const Eigen::VectorXd zeta = (s.robot.F - f_star) + s.robot.d;
      const Eigen::VectorXd rf = f_star - s.f_hat;
      const Eigen::VectorXd qddr = s.qdd_r;
      forcing = design::ObserverLinearTerm(loop_, cert_.P, cert_.P0, Lambda, Delta, qddr, w, zeta, rf).norm();
    } else {
      const Eigen::MatrixXd Q1 = design::StateFeedbackQ1(loop_, cert_.P, Lambda);
      lmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q1, Eigen::EigenvaluesOnly).eigenvalues()(0);
      forcing = (Lambda * w + Eigen::VectorXd(s.robot.d)).norm();
    }
    const double lambda = 2.0 * claims_.rate_a;
    const double cr = lmin > 0.0 ? lambda / lmin : std::numeric_limits<double>::infinity();
    const double certified_forcing = observer_ ? claims_.rate_b : std::sqrt(2.0 * claims_.rate_c);
    const double gr = Ratio(forcing, certified_forcing);
    auto& d = diagnostics_;
    if (d.samples == 0 || cr > d.condition_ratio) {
      d.condition_ratio = cr;
      d.condition_time = s.t;
    }
    if (d.samples == 0 || gr > d.gamma_ratio) {
      d.gamma_ratio = gr;
      d.gamma_time = s.t;
    }
    ++d.samples;
  }

  const RunChecker& checker() const { return checker_; }
  const RunDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  RunChecker checker_;
  CertifiedClaims claims_;
  const CertificateView& cert_;
  const design::LoopMatrices& loop_;
  const robot::BasicManipulator<2>* plant_;
  bool observer_;
  int stride_;
  RunTrace* trace_;
  double trace_interval_;
  std::vector<int> g_offsets_;  // theta_g,i = theta_g[g_offsets_[i], g_offsets_[i + 1])
  CheckSample sample_;
  double next_trace_ = 0.0;
  long long count_ = 0;
  Mat4 P_ = Mat4::Zero(), P0_ = Mat4::Zero();
  Vec4 L_ = Vec4::Zero();
  robot::ModelTerms<2> terms_;
  RunDiagnostics diagnostics_;
};

}  // namespace

Verifier::Verifier(const sim::Scenario& scenario, const CertificateView& certificate, const VerifySettings& settings)
    : scenario_(scenario), certificate_(certificate), settings_(settings) {
  std::string why;
  if (!settings_.IsValid(&why)) throw InputError("verify: " + why);
  claims_ = ClaimsFromCertificate(certificate_, settings_.bounds);
  observer_ = claims_.observer;
  const int n = scenario_.controller.n;
  if (n != 2 || certificate_.P.rows() != 4) throw InputError("verify: the campaign runs the two-link arm (n = 2); the certificate has n = " + std::to_string(certificate_.P.rows() / 2));
  if (certificate_.K.rows() != n || certificate_.K.cols() != 2 || certificate_.L.rows() != n || certificate_.L.cols() != 2)
    throw InputError("verify: the certificate's K and L must be n x 2");

  // The loop must be the one the certificate speaks of.
  const auto& in = certificate_.bound_inputs;
  auto& ctl = scenario_.controller;
  auto same = [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(b)); };
  auto mismatch = [&](const std::string& key, double cfg, double cert) {
    throw InputError("verify: controller." + key + " = " + std::to_string(cfg) + " in the config but " +
                     std::to_string(cert) + " in the certificate: they must describe the same loop");
  };
  if (!same(ctl.f_M, in.f_M)) mismatch("f_M", ctl.f_M, in.f_M);
  if (!same(ctl.g_m, in.g_m)) mismatch("g_m", ctl.g_m, in.g_m);
  if (!same(ctl.g_M, in.g_M)) mismatch("g_M", ctl.g_M, in.g_M);
  // Joint by joint (a certificate without per-joint bounds has [g_m, g_M] for every joint).
  for (int i = 0; i < n; ++i) {
    const double lo = control::JointBound(in.g_m_joint, in.g_m, i), hi = control::JointBound(in.g_M_joint, in.g_M, i);
    if (in.g_m_joint.size() != 0 && in.g_m_joint.size() != n)
      throw InputError("verify: the certificate's per-joint bounds g_m_joint, g_M_joint are not for " +
                       std::to_string(n) + " joints");
    if (!same(ctl.GLower(i), lo))
      mismatch("g_m (joint " + std::to_string(i + 1) + ")", ctl.GLower(i), lo);
    if (!same(ctl.GUpper(i), hi))
      mismatch("g_M (joint " + std::to_string(i + 1) + ")", ctl.GUpper(i), hi);
  }
  if (!same(ctl.gamma1, in.gamma1)) mismatch("gamma1", ctl.gamma1, in.gamma1);
  if (!same(ctl.gamma2, in.gamma2)) mismatch("gamma2", ctl.gamma2, in.gamma2);
  if ((ctl.theta_g_bound == control::ThetaGBound::kElementwise) != in.elementwise)
    throw InputError("verify: controller.theta_g_bound differs from the certificate's reading");
  ctl.K = certificate_.K;
  ctl.L = certificate_.L;
  // Q such that (13) gives back the certificate's P: the laws then use V's P.
  const design::LoopMatrices lm = design::LoopMatrices::From(design::Gains{certificate_.K, certificate_.L});
  const Eigen::MatrixXd Q = -(lm.Ac.transpose() * certificate_.P + certificate_.P * lm.Ac);
  const Eigen::MatrixXd Qs = 0.5 * (Q + Q.transpose());
  const double qmin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Qs, Eigen::EigenvaluesOnly).eigenvalues()(0);
  if (!(qmin > 0.0))
    throw InputError("verify: -(Ac^T P + P Ac) is not positive definite for the certificate's P (smallest eigenvalue " +
                     std::to_string(qmin) + "): the adaptive laws (13) cannot use it");
  ctl.Q = Qs;
  scenario_.simulation.mode = observer_ ? sim::ControlMode::kObserver : sim::ControlMode::kState;
  if (settings_.t_end > 0.0) scenario_.simulation.options.t_end = settings_.t_end;
  if (settings_.dt > 0.0) scenario_.simulation.options.dt = settings_.dt;
  if (!scenario_.simulation.options.FitsStepBudget(&why)) throw InputError("verify: simulation options: " + why);
  coupling_scale_ = std::min(1.0, certificate_.scale);
  if (!(coupling_scale_ >= 0.0)) throw InputError("verify: the certificate's scale must be >= 0");

  // Sampling: q0 from the certificate; nominal masses and lengths from the config.
  settings_.sampling.joints = n;
  settings_.sampling.q0 = in.q0;
  settings_.sampling.masses = Eigen::Vector2d(scenario_.robot.m1, scenario_.robot.m2);
  settings_.sampling.lengths = Eigen::Vector2d(scenario_.robot.l1, scenario_.robot.l2);
  settings_.sampling.envelope = ModelEnvelope{};
  std::shared_ptr<const design::LambdaSet> set = settings_.certified_set;
  if (!set) {
    try {
      set = std::make_shared<design::LambdaSet>(design::MakeSpecGrid(design::ParseGridSpec(certificate_.set)));
    } catch (const InputError&) {
      envelope_note_ = "the certificate's set '" + certificate_.set +
                       "' is not a SPEC grid and the config's set was not given: model draws are not restricted";
    }
  }
  if (set) {
    if (set->n != 2 || set->points.empty()) {
      envelope_note_ = "the certificate's set '" + set->description + "' is not a two-joint set: model draws are not restricted";
    } else {
      // The set's coupling (off-diagonal of H) and, for obd, its g* (Delta = diag(g*) D - I).
      ModelEnvelope& e = settings_.sampling.envelope;
      e.available = true;
      e.source = set->description;
      e.coupling_lower = std::numeric_limits<double>::infinity();
      e.coupling_upper = -std::numeric_limits<double>::infinity();
      e.input_gain = certificate_.condition == design::Condition::kObd;
      e.g_lower.setConstant(std::numeric_limits<double>::infinity());
      e.g_upper.setConstant(-std::numeric_limits<double>::infinity());
      for (const auto& p : set->points) {
        for (const double h : {p.H(0, 1), p.H(1, 0)}) {
          e.coupling_lower = std::min(e.coupling_lower, h);
          e.coupling_upper = std::max(e.coupling_upper, h);
        }
        if (e.input_gain)
          for (int i = 0; i < 2; ++i) {
            e.g_lower(i) = std::min(e.g_lower(i), p.g_star(i));
            e.g_upper(i) = std::max(e.g_upper(i), p.g_star(i));
          }
      }
      // Scaled up, the set covers a proportionally stronger coupling; scaled down, the plant's
      // coupling is scaled with it (CouplingScaledArm), so the arm's own range is compared.
      const double grow = std::max(1.0, certificate_.scale);
      e.coupling_lower *= grow;
      e.coupling_upper *= grow;
    }
  }
  if (!settings_.sampling.IsValid(&why)) throw InputError("verify sampling: " + why);
}

RunScenario Verifier::Draw(int index) const { return SampleRun(settings_.sampling, settings_.seed, index); }

sim::Scenario Verifier::ReplayScenario(int index) const {
  const RunScenario rs = Draw(index);
  sim::Scenario sc = scenario_;
  sc.robot.m1 = rs.masses(0);
  sc.robot.m2 = rs.masses(1);
  sc.robot.l1 = rs.lengths(0);
  sc.robot.l2 = rs.lengths(1);
  sc.simulation.uncertainty = rs.uncertainty;
  sc.simulation.reference = rs.reference.ToSimulatorReference();
  sc.simulation.initial.x = rs.x0;
  sc.simulation.initial.x_hat = rs.xhat0;
  return sc;
}

struct Verifier::Prepared {
  RunSummary out;
  sim::Scenario sc;
  std::shared_ptr<robot::BasicManipulator<2>> plant;
  std::unique_ptr<sim::ClosedLoop<2>> loop;
  Eigen::VectorXd y0;
  design::LoopMatrices lm;
  std::unique_ptr<CheckObserver> obs;
  std::unique_ptr<sim::TrajectoryRecorder<2>> rec;
  std::vector<sim::SampleObserver<2>*> observers;
};

std::unique_ptr<Verifier::Prepared> Verifier::Prepare(int index, RunTrace* trace, bool trajectory) const {
  auto p = std::make_unique<Prepared>();
  p->out.scenario = Draw(index);
  p->sc = ReplayScenario(index);
  const sim::Scenario& sc = p->sc;
  robot::TwoLinkArmOptions ro = sc.robot;
  ro.uncertainty = sc.simulation.uncertainty;
  auto arm = std::make_shared<robot::TwoLinkArm>(ro);
  p->plant = arm;
  if (coupling_scale_ < 1.0) p->plant = std::make_shared<CouplingScaledArm>(arm, coupling_scale_);
  p->loop = std::make_unique<sim::ClosedLoop<2>>(p->plant, fuzzy::FuzzyRuleBases(sc.fuzzy), sc.controller,
                                                 sc.simulation.reference, sc.simulation.mode);
  const auto& fz = p->loop->fuzzy();
  p->y0 = p->loop->MakeState(sc.simulation.initial.x, sc.simulation.initial.x_hat,
                             Eigen::VectorXd::Constant(fz.total_f_rules(), sc.simulation.initial.theta_f),
                             sc.simulation.initial.StackedThetaG(fz));
  // z(0) = (x-bar(0), e(0)) or e(0).
  double qr[2], qdr[2], qddr[2];
  sc.simulation.reference.Evaluate(0.0, qr, qdr, qddr);
  Eigen::Vector4d xr0(qr[0], qdr[0], qr[1], qdr[1]);
  const Eigen::Vector4d e0 = xr0 - sc.simulation.initial.x;
  Eigen::VectorXd z0(observer_ ? 8 : 4);
  if (observer_) {
    z0 << sc.simulation.initial.x - sc.simulation.initial.x_hat, e0;
  } else {
    z0 = e0;
  }
  p->lm = design::LoopMatrices::From(design::Gains{certificate_.K, certificate_.L});
  p->obs = std::make_unique<CheckObserver>(claims_, z0, certificate_, p->lm, p->plant.get(), observer_,
                                           settings_.diagnostic_stride, trace, settings_.trace_interval,
                                           fz.g_offsets());
  p->observers.push_back(p->obs.get());
  if (trajectory) {
    p->rec = std::make_unique<sim::TrajectoryRecorder<2>>(2, sc.simulation.options.output_dt);
    p->observers.push_back(p->rec.get());
  }
  return p;
}

RunSummary Verifier::Collect(Prepared& p, const sim::SimulationSummary& sum, std::string* trajectory_csv) const {
  if (p.rec && trajectory_csv) {
    p.rec->Finish();
    *trajectory_csv = p.rec->Csv();
  }
  RunSummary& out = p.out;
  out.termination = sum.termination;
  out.t_final = sum.t_final;
  out.completed = sum.termination == sim::Termination::kCompleted;
  out.transient = p.obs->checker().transient();
  out.worst = p.obs->checker().worst();
  out.diagnostics = p.obs->diagnostics();
  out.violated = p.obs->checker().violated();
  return std::move(out);
}

RunSummary Verifier::RunOne(int index, RunTrace* trace, std::string* trajectory_csv) const {
  auto p = Prepare(index, trace, trajectory_csv != nullptr);
  const sim::SimulationSummary sum = sim::Simulate<2>(*p->loop, p->y0, p->sc.simulation.options, p->observers);
  return Collect(*p, sum, trajectory_csv);
}

std::vector<RunSummary> Verifier::RunGroup(int first, int count) const {
  std::vector<std::unique_ptr<Prepared>> runs;
  std::vector<sim::ClosedLoop<2>*> loops;
  std::vector<Eigen::VectorXd> y0;
  std::vector<std::vector<sim::SampleObserver<2>*>> observers;
  for (int i = first; i < first + count; ++i) {
    runs.push_back(Prepare(i, nullptr, false));
    loops.push_back(runs.back()->loop.get());
    y0.push_back(runs.back()->y0);
    observers.push_back(runs.back()->observers);
  }
  // Every run has the scenario's options (only the drawn model, reference and state differ).
  const auto sums = sim::SimulateBatch<2>(loops, y0, scenario_.simulation.options, observers);
  std::vector<RunSummary> out;
  for (std::size_t k = 0; k < runs.size(); ++k) out.push_back(Collect(*runs[k], sums[k], nullptr));
  return out;
}

CampaignResult Verifier::Run(const RunnerOptions& options) const {
  CampaignResult r;
  r.seed = settings_.seed;
  r.jobs = ResolveJobs(options.jobs, settings_.runs);
  const auto start = std::chrono::steady_clock::now();
  std::vector<std::optional<RunSummary>> slots(static_cast<std::size_t>(settings_.runs));
  RunGrouped(settings_.runs, kGroup, options, [&](int first, int count) {
    auto group = RunGroup(first, count);
    for (int k = 0; k < count; ++k) slots[static_cast<std::size_t>(first + k)].emplace(std::move(group[static_cast<std::size_t>(k)]));
  });
  r.per_run.reserve(slots.size());
  for (auto& s : slots) r.per_run.push_back(std::move(*s));
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  Reduce(&r);
  return r;
}

}  // namespace fzlmi::certify
