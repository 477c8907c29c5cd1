#pragma once
/// @file
/// A complete simulation scenario: what the `robot`, `fuzzy`, `controller` and `simulation`
/// sections of one config file (docs/config.md) describe, and the closed loop built from it.
/// io::ReadScenario (fzlmi/io/scenario_config.hpp) reads it from a config.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "fzlmi/control/controller_config.hpp"
#include "fzlmi/fuzzy/fuzzy_basis.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/sim/closed_loop.hpp"
#include "fzlmi/sim/reference.hpp"
#include "fzlmi/sim/simulator.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::sim {

/// Initial conditions (section 5 defaults for the two-link arm).
struct InitialState {
  Eigen::VectorXd x;      ///< x(0) = [q_1 qd_1 ... ]: [0.5 2 -0.5 1]
  Eigen::VectorXd x_hat;  ///< x_hat(0): [0.5 0 -0.5 0]
  /// Every element of every theta_f,i at t = 0 (section 5: |theta_f(0)| = 0).
  double theta_f = 0.0;
  /// Every element of every theta_g,i at t = 0. Default 1: the paper's "|theta_g(0)| = 1"
  /// read as g-hat_ii(0) = theta_g,i^T psi_i = 1 with the normalised basis, i.e. every
  /// element 1 (a Euclidean norm of 1 would put every element at 1/3 < g_m = 0.5, outside
  /// the set the projection keeps; paper-notes 3b, docs/simulation.md).
  double theta_g = 1.0;
  /// Per joint (`simulation.initial.theta_g` given as a list of n numbers): every element of
  /// theta_g,i equals theta_g_joint(i). Empty (the config gave a number, or a scenario built
  /// by hand): every joint has theta_g. When filled, theta_g is not used.
  Eigen::VectorXd theta_g_joint;

  /// The value of joint i's elements (theta_g_joint(i), or theta_g when it is empty).
  double ThetaG(int i) const { return theta_g_joint.size() == 0 ? theta_g : theta_g_joint(i); }
  /// theta_g(0) stacked for the rule bases (joint i's g_rules(i) elements equal ThetaG(i)):
  /// what ClosedLoop::MakeState takes.
  Eigen::VectorXd StackedThetaG(const fuzzy::FuzzyRuleBases& bases) const;
};

/// The `simulation` section.
struct SimulationConfig {
  Reference reference;
  robot::UncertaintySelection uncertainty = robot::UncertaintySelection::kNone;
  ControlMode mode = ControlMode::kObserver;
  SimulationOptions options;
  InitialState initial;
};

struct Scenario {
  robot::TwoLinkArmOptions robot;
  fuzzy::FuzzyRuleBases::Options fuzzy;
  control::ControllerConfig controller;
  SimulationConfig simulation;
};

/// The closed loop of a scenario (the two-link arm, fixed-size types) and its initial state.
struct BuiltScenario {
  std::shared_ptr<robot::TwoLinkArm> arm;
  std::unique_ptr<ClosedLoop<2>> loop;
  Eigen::VectorXd y0;
};
/// Throws InputError when the pieces do not fit together (e.g. theta_g(0) outside its set).
BuiltScenario BuildScenario(const Scenario& scenario);

}  // namespace fzlmi::sim

FZLMI_PUBLIC_END
