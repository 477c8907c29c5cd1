#pragma once
/// @file
/// Fuzzy basis functions of (4)-(5) for a rule base that is the full grid of the input sets
/// (the rule bases (58)-(61) of the paper: every combination of one set per input).
///
/// Normalised form (default, the weighted-centre defuzzifier of (4), paper-notes item 2):
///   phi_j(z) = prod_i mu_{i,j_i}(z_i) / sum_l prod_i mu_{i,l_i}(z_i)
///            = prod_i [ mu_{i,j_i}(z_i) / sum_k mu_{i,k}(z_i) ],
/// the second line because the denominator of a full grid factorises; so each input's
/// memberships are normalised once and the basis is their tensor product (it sums to one).
/// Printed form (`normalized = false`): phi_j = prod_i mu_{i,j_i}, as the text after (4) writes.
///
/// Rule order: the last input runs fastest (j = (k_1 m_2 + k_2) m_3 + k_3 for three inputs).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/fuzzy/gaussian_partition.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::fuzzy {

/// The fuzzy systems of a manipulator with n joints: one f_i and one g_ii per joint (7),
/// each over a chosen subset of the 2n variables z = (q_1..q_n, qd_1..qd_n) (variable
/// index v < n is q_{v+1}, v >= n is qd_{v-n+1}). Memberships of each variable are
/// evaluated once per call, whatever the number of rules that use them.
class FuzzyRuleBases {
 public:
  struct Options {
    /// One partition per variable (2n of them).
    std::vector<GaussianPartition> partitions;
    /// Variables of f_i, i = 0..n-1 (e.g. {{0,1,3},{0,1,2}} for (60)-(61)).
    std::vector<std::vector<int>> f_inputs;
    /// Variables of g_ii, positions only (e.g. {{0,1},{0,1}} for (58)-(59)).
    std::vector<std::vector<int>> g_inputs;
    bool normalized = true;
    bool IsValid(std::string* why) const;
  };

  /// Values of every basis at one point, preallocated by MakeValues() (no allocation later).
  struct Values {
    Eigen::VectorXd mu;   ///< memberships of every variable, concatenated
    Eigen::VectorXd phi;  ///< phi_1 .. phi_n of the f systems, concatenated (Phi of (8))
    Eigen::VectorXd psi;  ///< psi_1 .. psi_n of the g systems, concatenated (Psi of (8))
  };

  FuzzyRuleBases() = default;
  /// Throws InputError when `options` is not valid.
  explicit FuzzyRuleBases(Options options);

  int joints() const { return static_cast<int>(options_.f_inputs.size()); }
  /// Rules of f_i and of g_ii.
  int f_rules(int i) const { return f_offset_[i + 1] - f_offset_[i]; }
  int g_rules(int i) const { return g_offset_[i + 1] - g_offset_[i]; }
  /// Offsets of phi_i in Values::phi (size n + 1) and of psi_i in Values::psi.
  const std::vector<int>& f_offsets() const { return f_offset_; }
  const std::vector<int>& g_offsets() const { return g_offset_; }
  int total_f_rules() const { return f_offset_.back(); }
  int total_g_rules() const { return g_offset_.back(); }
  const Options& options() const { return options_; }

  Values MakeValues() const;
  /// Evaluates every basis at the variables z (size 2n: positions then velocities).
  /// Takes the two-joint path below when the rule bases have its layout, EvaluateGeneral
  /// otherwise; both give the same values, bit for bit.
  void Evaluate(const double* z, Values* values) const;
  /// The evaluation plans for any layout (what Evaluate does without the two-joint path).
  void EvaluateGeneral(const double* z, Values* values) const;

  /// True for the layout of section 5 with three sets per variable: n = 2, g_11 and g_22
  /// both on (q1, q2), f_i on (q1, q2, v_i) with v_i a velocity (9, 9, 27, 27 rules). Evaluate
  /// then runs a fixed-size path (memberships inlined, the tensor products unrolled).
  bool two_joint_layout() const { return two_joint_layout_; }
  /// For the two-joint layout: the variable index v_i of f_i's third input.
  int f_extra_input(int i) const { return f_extra_[i]; }

  /// The block-diagonal Phi = blkdiag(phi_1, ..., phi_n) of (8) (total_f_rules x n).
  Eigen::MatrixXd PhiMatrix(const Values& v) const;
  /// The block-diagonal Psi = blkdiag(psi_1, ..., psi_n) of (8) (total_g_rules x n).
  Eigen::MatrixXd PsiMatrix(const Values& v) const;

 private:
  /// How one system's basis is built: copy the basis of an earlier system whose inputs are a
  /// prefix of this one's (g_11 = g_22 on (q1, q2), f_1 = g_11 (x) qd2, ...), then expand
  /// with the remaining inputs.
  struct Plan {
    bool is_f;
    int index;                          // joint
    int source = -1;                    // earlier plan whose output is copied first (-1: start at 1)
    std::vector<std::pair<int, int>> expand;  // (mu offset, set count) of the remaining inputs
  };
  double* Output(const Plan& p, Values* v) const;
  void EvaluateTwoJoint(const double* z, Values* values) const;
  Options options_;
  bool two_joint_layout_ = false;
  int f_extra_[2] = {0, 0};
  std::vector<int> mu_offset_;  // per variable, into Values::mu
  std::vector<int> f_offset_, g_offset_;
  std::vector<Plan> plans_;     // g systems first, then f systems
};

/// The default rule bases of the section-5 arm (Fig. 2 is not printed; docs/config.md):
/// three sets per variable, positions centred at {-2, 0, 2} rad with width 1 rad,
/// velocities centred at {-6, 0, 6} rad/s with width 3 rad/s; f_1 on (q1, q2, qd2),
/// f_2 on (q1, q2, qd1), g_11 and g_22 on (q1, q2). For n != 2: f_i on (q_1..q_n, qd_i)
/// and g_ii on (q_1..q_n).
FuzzyRuleBases::Options DefaultRuleBases(int n);

}  // namespace fzlmi::fuzzy

FZLMI_PUBLIC_END
