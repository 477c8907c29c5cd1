#pragma once
// A small state-feedback envelope that certifies in about a second (fits and margins off): the
// fixture of the envelope unit tests that need a real certificate but not the shipped one.
#include "fzlmi/design/envelope_setup.hpp"

namespace fzlmi::design::testing_support {

inline OperatingEnvelope SmallEnvelope() {
  OperatingEnvelope e;
  e.n = 2;
  e.q_min = Eigen::Vector2d(-0.5, -0.5);
  e.q_max = Eigen::Vector2d(0.5, 0.5);
  e.qd_max = Eigen::Vector2d(4, 4);
  e.reference = ReferenceClass::kSetPoint;
  e.r_min = Eigen::Vector2d(-0.3, -0.3);
  e.r_max = Eigen::Vector2d(0.3, 0.3);
  e.rd_max = e.rdd_max = Eigen::Vector2d::Zero();
  e.e0_min = Eigen::Vector4d(-0.02, 0, -0.02, 0);
  e.e0_max = Eigen::Vector4d(0.02, 0, 0.02, 0);
  e.xbar0_min = e.xbar0_max = Eigen::Vector4d::Zero();
  e.parameters = robot::TwoLinkParameterBox::Point(robot::TwoLinkArmOptions());
  e.parameters.uncertainty = robot::UncertaintySelection::kBoth;
  return e;
}

inline EnvelopeSetup SmallSetup() {
  EnvelopeSetup s;
  s.envelope = SmallEnvelope();
  s.controller.gains.pd = (Eigen::MatrixXd(2, 2) << 1e4, 400, 1e4, 400).finished();
  s.controller.gains.observer = (Eigen::MatrixXd(2, 2) << 2000, 1e6, 2000, 1e6).finished();
  s.controller.f_M = 2.0;
  s.controller.g_m = Eigen::Vector2d(0.855, 1.71);
  s.controller.g_M = Eigen::Vector2d(0.945, 1.89);
  s.options.loop = EnvelopeLoop::kStateFeedback;
  s.options.enclosure.cells_per_joint = 6;
  s.options.margin_quantities.clear();
  s.options.s_star_bisections = 0;
  s.fits = false;
  return s;
}

}  // namespace fzlmi::design::testing_support
