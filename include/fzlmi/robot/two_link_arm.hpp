#pragma once
/// @file
/// The two-link arm of section 5 of the paper (Fig. 1): point masses m1, m2 at the ends of
/// links l1, l2, absolute joint angles measured from the upward vertical (q = 0 is the
/// upright pose). Two variants:
///  - `paper`: M, c, g exactly as printed in section 5;
///  - `lagrangian` (default): the same M and g with the Coriolis vector the Lagrangian gives,
///    c2 = +m2 l1 l2 sin(q2 - q1) qd1^2 (the printed c2 has the opposite sign, so the
///    printed arm does not conserve energy: paper-notes item 1, docs/simulation.md).
/// Uncertainty terms of section 5, with configurable coefficients:
///   tau_c,i = b_i qd_i + a_i sin(w_i q_i)   (b = [1, 1.2], a = [10, 5], w = [3, 2])
///   tau_d,i = f_i sign(qd_i)                (f = [2, 1])

#include <Eigen/Core>
#include <string>

#include "fzlmi/robot/manipulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

enum class TwoLinkVariant { kLagrangian, kPaper };
const char* ToString(TwoLinkVariant v);

struct TwoLinkArmOptions {
  TwoLinkVariant variant = TwoLinkVariant::kLagrangian;
  double m1 = 1.0;        ///< kg (section 5)
  double m2 = 1.0;        ///< kg
  double l1 = 1.0;        ///< m
  double l2 = 1.0;        ///< m
  double gravity = 9.81;  ///< m/s^2
  UncertaintySelection uncertainty = UncertaintySelection::kNone;
  Eigen::Vector2d viscous{1.0, 1.2};      ///< b_i of tau_c, N m s/rad
  Eigen::Vector2d amplitude{10.0, 5.0};   ///< a_i of tau_c, N m
  Eigen::Vector2d frequency{3.0, 2.0};    ///< w_i of tau_c, 1/rad
  Eigen::Vector2d coulomb{2.0, 1.0};      ///< f_i of tau_d, N m
  /// 0 (default): tau_d uses the exact sign() with sign(0) = 0. A width s > 0 replaces
  /// sign(v) by tanh(v / s) (a smooth model of the same friction, for adaptive steps).
  double sign_smoothing = 0.0;

  /// False (with the reason) for non-positive masses or lengths, negative gravity,
  /// negative smoothing or any non-finite value.
  bool IsValid(std::string* why) const;
};

class TwoLinkArm final : public BasicManipulator<2> {
 public:
  /// Throws InputError when `options` is not valid.
  explicit TwoLinkArm(const TwoLinkArmOptions& options);

  int dof() const override { return 2; }
  std::string name() const override;
  void Inertia(const Vec& q, Mat* M) const override;
  void Coriolis(const Vec& q, const Vec& qd, Vec* c) const override;
  void Gravity(const Vec& q, Vec* g) const override;
  void ContinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_c) const override;
  void DiscontinuousUncertainty(const Vec& q, const Vec& qd, Vec* tau_d) const override;
  double PotentialEnergy(const Vec& q) const override;
  UncertaintySelection uncertainty() const override { return options_.uncertainty; }
  void set_uncertainty(UncertaintySelection s) override { options_.uncertainty = s; }
  /// Closed form: one sin/cos per angle, the 2x2 inverse by its adjugate.
  void Evaluate(const Vec& q, const Vec& qd, ModelTerms<2>* t) const override;
  /// F alone, by the same operations as Evaluate (so the same value).
  void Drift(const Vec& q, const Vec& qd, Vec* F) const override;
  /// Drift with the sin and cos of q taken from `at_q` (Evaluate at the same q): the same value.
  void DriftAtPose(const ModelTerms<2>& at_q, const Vec& q, const Vec& qd, Vec* F) const override;

  const TwoLinkArmOptions& options() const { return options_; }
  bool AsTwoLinkForm(TwoLinkForm* form) const override {
    *form = TwoLinkForm{this, 1.0, false};
    return true;
  }

  /// The constant factors Evaluate multiplies by, for an evaluator of several arms at once
  /// (src/robot/two_link_lanes.hpp) that must give Evaluate's values bit for bit.
  struct Factors {
    double m11, m12, neg_m12, m22, g1, g2;  ///< (m1 + m2) l1 l1, m2 l1 l2, -m2 l1 l2, m2 l2 l2, -g (m1 + m2) l1, -g m2 l2
    int tau_c_multiple[2];                  ///< k of sin(k q_i) by angle addition (0: the direct sine)
  };
  Factors factors() const { return {m11_, m12_, neg_m12_, m22_, g1_, g2_, {tau_c_multiple_[0], tau_c_multiple_[1]}}; }

 private:
  /// M, c, g, tau_c and G of Evaluate (what F needs).
  void InertialTerms(const Vec& q, const Vec& qd, Mat* M, Vec* c, Vec* g, Vec* tau_c, Mat* G) const;
  /// The same from sn = sin q, cs = cos q (as InertialTerms computes them).
  void InertialTermsAt(const double* sn, const double* cs, const Vec& q, const Vec& qd, Mat* M, Vec* c, Vec* g,
                       Vec* tau_c, Mat* G) const;
  TwoLinkArmOptions options_;
  // Constant factors of Evaluate, grouped as its expressions group them (left to right), so
  // that precomputing them changes no rounding: (m1 + m2) l1 l1, m2 l1 l2, -m2 l1 l2, m2 l2 l2,
  // -g (m1 + m2) l1, -g m2 l2; and k of tau_c's sin(k q) by angle addition (0: direct sine).
  double m11_ = 0, m12_ = 0, neg_m12_ = 0, m22_ = 0, g1_ = 0, g2_ = 0;
  int tau_c_multiple_[2] = {0, 0};
};

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
