#include "fzlmi/sim/scenario.hpp"

#include <string>

#include "fzlmi/core/error.hpp"

namespace fzlmi::sim {

Eigen::VectorXd InitialState::StackedThetaG(const fuzzy::FuzzyRuleBases& bases) const {
  if (theta_g_joint.size() != 0 && theta_g_joint.size() != bases.joints())
    throw InputError("initial state: theta_g(0) has " + std::to_string(theta_g_joint.size()) +
                     " per-joint values for " + std::to_string(bases.joints()) + " joints");
  Eigen::VectorXd v(bases.total_g_rules());
  const auto& go = bases.g_offsets();
  for (int i = 0; i < bases.joints(); ++i) v.segment(go[i], go[i + 1] - go[i]).setConstant(ThetaG(i));
  return v;
}

BuiltScenario BuildScenario(const Scenario& sc) {
  BuiltScenario b;
  robot::TwoLinkArmOptions ro = sc.robot;
  ro.uncertainty = sc.simulation.uncertainty;
  b.arm = std::make_shared<robot::TwoLinkArm>(ro);
  b.loop = std::make_unique<ClosedLoop<2>>(b.arm, fuzzy::FuzzyRuleBases(sc.fuzzy), sc.controller,
                                           sc.simulation.reference, sc.simulation.mode);
  const auto& fz = b.loop->fuzzy();
  try {
    b.y0 = b.loop->MakeState(sc.simulation.initial.x, sc.simulation.initial.x_hat,
                           Eigen::VectorXd::Constant(fz.total_f_rules(), sc.simulation.initial.theta_f),
                           sc.simulation.initial.StackedThetaG(fz));
  } catch (const InputError& e) {
    throw InputError(std::string("key 'simulation.initial': ") + e.what());
  }
  return b;
}

}  // namespace fzlmi::sim
