#pragma once
/// @file
/// The n-joint manipulator of eq. (1) of the paper,
///   M(q) qdd + c(q, qd) + g(q) + tau_c(q, qd) + tau_d(q, qd) = u,
/// and its state-space form (2): qdd = F(q, qd) + G(q) u + d(q, qd) with
/// F = -M^-1 (c + g + tau_c), G = M^-1, d = -M^-1 tau_d.
/// The joint count is a template parameter so that the two-link arm runs on fixed-size
/// Eigen types in the simulation's hot path; `Manipulator` is the run-time-sized interface.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <memory>
#include <string>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

/// Which of the uncertainty terms of (1) act on the arm (section 5: "tau_d effect",
/// "tau_c effect", "tau_d + tau_c effects").
enum class UncertaintySelection { kNone, kTauD, kTauC, kBoth };

const char* ToString(UncertaintySelection s);
/// Parses "none", "tau_d", "tau_c", "both"; false if `text` is none of them.
bool ParseUncertainty(const std::string& text, UncertaintySelection* out);
inline bool HasTauC(UncertaintySelection s) { return s == UncertaintySelection::kTauC || s == UncertaintySelection::kBoth; }
inline bool HasTauD(UncertaintySelection s) { return s == UncertaintySelection::kTauD || s == UncertaintySelection::kBoth; }

class TwoLinkArm;

/// How a model's G, F and d of (2) follow from a TwoLinkArm: the arm's own terms, then G's
/// off-diagonal times `coupling_scale`. A batched evaluator (SIMD across runs,
/// sim/batch_simulator.hpp) reproduces Evaluate's G, F, d from this, bit for bit.
struct TwoLinkForm {
  const TwoLinkArm* arm = nullptr;
  double coupling_scale = 1.0;
  bool inertia_from_g = false;  ///< M is Eigen's inverse of the scaled G (else the arm's M)
};

/// Every term of (1) and (2) at one (q, qd).
template <int N>
struct ModelTerms {
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  Mat M;      ///< inertia M(q)
  Vec c;      ///< centrifugal and Coriolis c(q, qd)
  Vec g;      ///< gravity g(q)
  Vec tau_c;  ///< continuous uncertainty (zero when not selected)
  Vec tau_d;  ///< discontinuous uncertainty (zero when not selected)
  Mat G;      ///< G = M^-1 of (2)
  Vec F;      ///< F = -M^-1 (c + g + tau_c) of (2)
  Vec d;      ///< d = -M^-1 tau_d of (2)
  /// sin q_i and cos q_i as the model computed them, for models whose terms use them
  /// (TwoLinkArm); DriftAtPose reuses them. Unset (size 0 for N = Dynamic) otherwise.
  Vec sin_q, cos_q;

  void Resize(int n) {
    M.resize(n, n);
    G.resize(n, n);
    c.resize(n);
    g.resize(n);
    tau_c.resize(n);
    tau_d.resize(n);
    F.resize(n);
    d.resize(n);
  }
};

/// An n-joint rigid manipulator. Implementations must not allocate in these calls for a
/// fixed N (the simulation relies on it).
template <int N>
class BasicManipulator {
 public:
  using Vec = Eigen::Matrix<double, N, 1>;
  using Mat = Eigen::Matrix<double, N, N>;
  virtual ~BasicManipulator() = default;

  virtual int dof() const = 0;
  /// A short name of the model and its variant ("two_link/lagrangian").
  virtual std::string name() const = 0;

  virtual void Inertia(const Vec& q, Mat* M) const = 0;
  virtual void Coriolis(const Vec& q, const Vec& qd, Vec* c) const = 0;
  virtual void Gravity(const Vec& q, Vec* g) const = 0;
  /// tau_c(q, qd); zero when the continuous uncertainty is not selected.
  virtual void ContinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_c) const = 0;
  /// tau_d(q, qd); zero when the discontinuous uncertainty is not selected.
  virtual void DiscontinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_d) const = 0;
  /// Potential energy whose gradient is g(q).
  virtual double PotentialEnergy(const Vec& q) const = 0;
  virtual UncertaintySelection uncertainty() const = 0;
  virtual void set_uncertainty(UncertaintySelection s) = 0;

  /// 0.5 qd^T M(q) qd.
  double KineticEnergy(const Vec& q, const Vec& qd) const {
    Mat M(dof(), dof());
    Inertia(q, &M);
    return 0.5 * qd.dot(M * qd);
  }

  /// Every term of (1) and F, G, d of (2). The default factorises M by Cholesky;
  /// models override it with closed forms.
  virtual void Evaluate(const Vec& q, const Vec& qd, ModelTerms<N>* t) const {
    Inertia(q, &t->M);
    Coriolis(q, qd, &t->c);
    Gravity(q, &t->g);
    ContinuousUncertainty(q, qd, &t->tau_c);
    DiscontinuousUncertainty(q, qd, &t->tau_d);
    t->G = t->M.inverse();
    t->F.noalias() = -t->G * (t->c + t->g + t->tau_c);
    t->d.noalias() = -t->G * t->tau_d;
  }

  /// F(q, qd) of (2) alone: the same value as Evaluate()'s F, without the other terms.
  /// The default calls Evaluate; models override it with the part of their closed form F
  /// needs (the verification's f* = F at (q, qd-hat) is evaluated at every sample).
  virtual void Drift(const Vec& q, const Vec& qd, Vec* F) const {
    ModelTerms<N> t;
    t.Resize(dof());
    Evaluate(q, qd, &t);
    *F = t.F;
  }

  /// Drift(q, qd) where `at_q` holds Evaluate's terms at the same q (any velocity): models
  /// that can reuse what depends on q alone (TwoLinkArm: sin and cos of q) do, with the same
  /// value as Drift. The verification's f* = F(q, qd-hat) is evaluated at every sample at the
  /// pose of the sample's own terms.
  virtual void DriftAtPose(const ModelTerms<N>& /*at_q*/, const Vec& q, const Vec& qd, Vec* F) const { Drift(q, qd, F); }

  /// True (and *form set) when G, F and d of Evaluate are those of a TwoLinkForm; the
  /// default (false) keeps a model out of batched evaluation (it then runs per run).
  virtual bool AsTwoLinkForm(TwoLinkForm* /*form*/) const { return false; }

  /// qdd of (1) for the torque u: F + G u + d.
  Vec Acceleration(const Vec& q, const Vec& qd, const Vec& u) const {
    ModelTerms<N> t;
    t.Resize(dof());
    Evaluate(q, qd, &t);
    return t.F + t.G * u + t.d;
  }
};

/// The run-time-sized interface (any number of joints).
using Manipulator = BasicManipulator<Eigen::Dynamic>;

/// Wraps a fixed-size model as a run-time-sized one (for code that works on any n).
template <int N>
class DynamicManipulator final : public Manipulator {
 public:
  explicit DynamicManipulator(std::shared_ptr<BasicManipulator<N>> model) : model_(std::move(model)) {}
  int dof() const override { return model_->dof(); }
  std::string name() const override { return model_->name(); }
  void Inertia(const Vec& q, Mat* M) const override {
    typename BasicManipulator<N>::Mat m;
    model_->Inertia(q, &m);
    *M = m;
  }
  void Coriolis(const Vec& q, const Vec& qd, Vec* c) const override { Fixed(c, [&](auto* o) { model_->Coriolis(q, qd, o); }); }
  void Gravity(const Vec& q, Vec* g) const override { Fixed(g, [&](auto* o) { model_->Gravity(q, o); }); }
  void ContinuousUncertainty(const Vec& q, const Vec& qd, Vec* t) const override {
    Fixed(t, [&](auto* o) { model_->ContinuousUncertainty(q, qd, o); });
  }
  void DiscontinuousUncertainty(const Vec& q, const Vec& qd, Vec* t) const override {
    Fixed(t, [&](auto* o) { model_->DiscontinuousUncertainty(q, qd, o); });
  }
  double PotentialEnergy(const Vec& q) const override { return model_->PotentialEnergy(q); }
  UncertaintySelection uncertainty() const override { return model_->uncertainty(); }
  void set_uncertainty(UncertaintySelection s) override { model_->set_uncertainty(s); }
  void Evaluate(const Vec& q, const Vec& qd, ModelTerms<Eigen::Dynamic>* t) const override {
    ModelTerms<N> f;
    model_->Evaluate(q, qd, &f);
    t->M = f.M;
    t->c = f.c;
    t->g = f.g;
    t->tau_c = f.tau_c;
    t->tau_d = f.tau_d;
    t->G = f.G;
    t->F = f.F;
    t->d = f.d;
  }
  void Drift(const Vec& q, const Vec& qd, Vec* F) const override { Fixed(F, [&](auto* o) { model_->Drift(q, qd, o); }); }
  const BasicManipulator<N>& fixed() const { return *model_; }

 private:
  template <class Fn>
  static void Fixed(Vec* out, Fn&& fn) {
    typename BasicManipulator<N>::Vec v;
    fn(&v);
    *out = v;
  }
  std::shared_ptr<BasicManipulator<N>> model_;
};

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
