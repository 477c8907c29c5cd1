#pragma once
/// @file
/// A verification campaign: the closed loop of a configuration run under the gains and
/// Lyapunov matrices of a certificate, over runs drawn from what the certificate covers
/// (run_sampling.hpp), each checked at every sample against the certificate's claims
/// (checks.hpp). docs/verification.md explains every choice.
///
/// How the loop is made to match the certificate:
///  - K and L are the certificate's; the controller's Q is set to -(Ac^T P + P Ac), so that
///    the P the simulator solves from (13) -- the P of the adaptive laws W = B^T P e-hat -- is
///    the certificate's P (the derivation's cancellations need the same P in V and in the laws);
///  - the mode follows the condition: sf -> state feedback (9), ob57/obd -> observer (37);
///  - a certificate at scale s < 1 covers the loop whose coupling is s times the arm's:
///    the plant's input matrix is diag(G) + s offdiag(G) (CouplingScaledArm), F and d unchanged.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fzlmi/certify/campaign.hpp"
#include "fzlmi/certify/campaign_result.hpp"
#include "fzlmi/certify/checks.hpp"
#include "fzlmi/certify/run_sampling.hpp"
#include "fzlmi/certify/certificate_view.hpp"
#include "fzlmi/design/uncertainty_set.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

/// Which printed or corrected bounds the checks use.
enum class BoundForms { kCorrected, kPrinted };
const char* ToString(BoundForms f);

/// The two-link arm with its input coupling scaled: G_s = diag(G) + s offdiag(G),
/// M_s = G_s^-1, F and d those of the arm (docs/verification.md, "Scaled certificates").
class CouplingScaledArm final : public robot::BasicManipulator<2> {
 public:
  CouplingScaledArm(std::shared_ptr<robot::TwoLinkArm> arm, double scale);
  int dof() const override { return 2; }
  std::string name() const override;
  void Inertia(const Vec& q, Mat* M) const override;
  void Coriolis(const Vec& q, const Vec& qd, Vec* c) const override { arm_->Coriolis(q, qd, c); }
  void Gravity(const Vec& q, Vec* g) const override { arm_->Gravity(q, g); }
  void ContinuousUncertainty(const Vec& q, const Vec& qd, Vec* t) const override { arm_->ContinuousUncertainty(q, qd, t); }
  void DiscontinuousUncertainty(const Vec& q, const Vec& qd, Vec* t) const override {
    arm_->DiscontinuousUncertainty(q, qd, t);
  }
  double PotentialEnergy(const Vec& q) const override { return arm_->PotentialEnergy(q); }
  robot::UncertaintySelection uncertainty() const override { return arm_->uncertainty(); }
  void set_uncertainty(robot::UncertaintySelection s) override { arm_->set_uncertainty(s); }
  bool AsTwoLinkForm(robot::TwoLinkForm* form) const override {
    *form = robot::TwoLinkForm{arm_.get(), scale_, true};
    return true;
  }
  void Evaluate(const Vec& q, const Vec& qd, robot::ModelTerms<2>* t) const override;
  /// The arm's F (the scale changes G only).
  void Drift(const Vec& q, const Vec& qd, Vec* F) const override { arm_->Drift(q, qd, F); }
  void DriftAtPose(const robot::ModelTerms<2>& at_q, const Vec& q, const Vec& qd, Vec* F) const override {
    arm_->DriftAtPose(at_q, q, qd, F);
  }
  double scale() const { return scale_; }

 private:
  std::shared_ptr<robot::TwoLinkArm> arm_;
  double scale_;
};

/// Settings of a campaign (the `verify` config section and the flags).
struct VerifySettings {
  int runs = 1000;
  std::uint64_t seed = 1;
  int jobs = 0;                 ///< 0: every hardware thread
  double t_end = 0.0;           ///< s; 0: the config's simulation.t_end
  double dt = 0.0;              ///< s; 0: the config's simulation.dt
  BoundForms bounds = BoundForms::kCorrected;
  SamplingOptions sampling;     ///< q0, masses and lengths are filled from the certificate/config
  /// Samples between two evaluations of the diagnostics (eigenvalues at the actual point).
  int diagnostic_stride = 250;
  double trace_interval = 0.01; ///< s between points of the worst run's trace
  /// The certificate's set, when the caller has it (the config's uncertainty_set); without
  /// it the set is rebuilt from the certificate's `set` when that names a SPEC grid. It gives
  /// the envelope the model draws are kept in (ModelEnvelope).
  std::shared_ptr<const design::LambdaSet> certified_set;
  bool IsValid(std::string* why) const;
};

/// A run's time series, for the report's plots (kept only for replayed runs).
struct RunTrace {
  std::vector<double> t, e_norm, z_norm, u_norm, rate_margin, dvdt, rate_bound;
};

class Verifier {
 public:
  /// Throws InputError when the certificate is not certified, gives no bounds, does not
  /// fit the config (joints, gains sizes, projection bounds), or settings are invalid.
  Verifier(const sim::Scenario& scenario, const CertificateView& certificate, const VerifySettings& settings);

  /// One run (thread-safe: every call builds its own loop). `trace` receives its time series.
  RunSummary RunOne(int index, RunTrace* trace = nullptr, std::string* trajectory_csv = nullptr) const;
  /// Runs first..first+count-1 integrated together (sim::SimulateBatch: the same results as
  /// RunOne for each, bit for bit). Thread-safe like RunOne.
  std::vector<RunSummary> RunGroup(int first, int count) const;
  /// Runs per RunGroup in a campaign: the groups are fixed by index (runs 4k..4k+3), so the
  /// results do not depend on --jobs.
  static constexpr int kGroup = 4;
  /// The campaign, deterministic for a seed whatever `options.jobs`.
  CampaignResult Run(const RunnerOptions& options) const;

  /// The scenario `fzlmi simulate` replays for run `index` (same loop, same initial values).
  sim::Scenario ReplayScenario(int index) const;
  /// The scenario drawn for run `index`.
  RunScenario Draw(int index) const;

  const CertifiedClaims& claims() const { return claims_; }
  const VerifySettings& settings() const { return settings_; }
  const CertificateView& certificate() const { return certificate_; }
  const sim::Scenario& scenario() const { return scenario_; }
  double coupling_scale() const { return coupling_scale_; }
  /// Why the model draws are not restricted (empty when settings().sampling.envelope is available).
  const std::string& envelope_note() const { return envelope_note_; }

 private:
  struct Prepared;  // one run's plant, loop, initial state and observers (verifier.cpp)
  std::unique_ptr<Prepared> Prepare(int index, RunTrace* trace, bool trajectory) const;
  RunSummary Collect(Prepared& p, const sim::SimulationSummary& sum, std::string* trajectory_csv) const;
  sim::Scenario scenario_;      ///< the config's loop with the certificate's gains and P
  CertificateView certificate_;
  VerifySettings settings_;
  CertifiedClaims claims_;
  double coupling_scale_ = 1.0;
  bool observer_ = true;
  std::string envelope_note_;
};

/// The claims of a certificate: bounds (corrected or printed forms), decrease inequality,
/// P_z, projection bounds. InputError when the certificate gives no bounds.
CertifiedClaims ClaimsFromCertificate(const CertificateView& c, BoundForms forms);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
