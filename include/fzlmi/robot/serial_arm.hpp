#pragma once
/// @file
/// A serial manipulator of any joint count from a ChainModel (a URDF chain:
/// robot/urdf_chain.hpp), behind the run-time-sized Manipulator interface. Its rigid-body
/// terms M, c = C qd and g are the chain dynamics (robot/chain_dynamics.hpp). The joints'
/// damping b and Coulomb friction f (URDF <dynamics damping friction>) enter eq. (1) of the
/// paper as its two uncertainty terms, as the section-5 arm's viscous and Coulomb terms do
/// (robot/two_link_arm.hpp):
///   tau_c,i = b_i qd_i                 (continuous: the controller does not know it),
///   tau_d,i = f_i sign(qd_i)           (discontinuous; tanh(qd_i / s) for a width s > 0),
/// each acting only when `simulation.uncertainty` selects it (tau_c, tau_d, both). Friction is
/// thus never a known term that a controller compensates: the paper's laws (9)/(37) treat
/// tau_c and tau_d as the bounded unknowns their fuzzy systems and robust terms absorb
/// (docs/simulation.md, "URDF arms").

#include <string>

#include "fzlmi/robot/chain_model.hpp"
#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

struct SerialArmOptions {
  ChainModel chain;
  UncertaintySelection uncertainty = UncertaintySelection::kNone;
  /// 0 (default): tau_d uses sign() with sign(0) = 0; s > 0 replaces sign(v) by tanh(v / s).
  double sign_smoothing = 0.0;

  /// False (with the reason) when the chain is not valid (ChainModel::IsValid) or the
  /// smoothing is negative or not finite.
  bool IsValid(std::string* why) const;
};

class SerialArm final : public Manipulator {
 public:
  /// Throws InputError when `options` is not valid.
  explicit SerialArm(SerialArmOptions options);

  int dof() const override { return options_.chain.dof(); }
  /// "urdf/NAME" (NAME: the URDF robot's name).
  std::string name() const override;
  void Inertia(const Vec& q, Mat* M) const override;
  void Coriolis(const Vec& q, const Vec& qd, Vec* c) const override;
  void Gravity(const Vec& q, Vec* g) const override;
  void ContinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_c) const override;
  void DiscontinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_d) const override;
  double PotentialEnergy(const Vec& q) const override;
  UncertaintySelection uncertainty() const override { return options_.uncertainty; }
  void set_uncertainty(UncertaintySelection s) override { options_.uncertainty = s; }
  /// Every term of (1) and (2); G = M^-1 by Cholesky (M is symmetric positive definite).
  void Evaluate(const Vec& q, const Vec& qd, ModelTerms<Eigen::Dynamic>* t) const override;

  /// C(q, qd) with C qd = c and Mdot - 2 C skew-symmetric (Christoffel symbols).
  Mat CoriolisMatrix(const Vec& q, const Vec& qd) const;
  const ChainModel& chain() const { return options_.chain; }
  const SerialArmOptions& options() const { return options_; }

 private:
  SerialArmOptions options_;
};

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
