#include "robot/two_link_terms.hpp"

#include "fzlmi/robot/two_link_enclosure.hpp"

namespace fzlmi::robot::internal {

using fzlmi::internal::Ball;

TwoLinkParams<double> PointParams(const TwoLinkArmOptions& o) {
  TwoLinkParams<double> p;
  p.variant = o.variant;
  p.uncertainty = o.uncertainty;
  p.gravity = o.gravity;
  p.sign_smoothing = o.sign_smoothing;
  p.m1 = o.m1;
  p.m2 = o.m2;
  p.l1 = o.l1;
  p.l2 = o.l2;
  p.payload = 0.0;
  for (int i = 0; i < 2; ++i) {
    p.viscous[i] = o.viscous(i);
    p.amplitude[i] = o.amplitude(i);
    p.frequency[i] = o.frequency(i);
    p.coulomb[i] = o.coulomb(i);
  }
  return p;
}

TwoLinkParams<Ball> BallParams(const TwoLinkParameterBox& box) {
  auto ball = [](const Interval& v) { return Ball::FromInterval(v.lo, v.hi); };
  TwoLinkParams<Ball> p;
  p.variant = box.variant;
  p.uncertainty = box.uncertainty;
  p.gravity = box.gravity;
  p.sign_smoothing = box.sign_smoothing;
  p.m1 = ball(box.m1);
  p.m2 = ball(box.m2);
  p.l1 = ball(box.l1);
  p.l2 = ball(box.l2);
  p.payload = ball(box.payload);
  for (int i = 0; i < 2; ++i) {
    p.viscous[i] = ball(box.viscous[i]);
    p.amplitude[i] = ball(box.amplitude[i]);
    p.frequency[i] = ball(box.frequency[i]);
    p.coulomb[i] = ball(box.coulomb[i]);
  }
  return p;
}

template void EvaluateInertia<double>(const TwoLinkParams<double>&, const double[2], TwoLinkTerms<double>*);
template void EvaluateTerms<double>(const TwoLinkParams<double>&, const double[2], const double[2],
                                    TwoLinkTerms<double>*, const double*);
template void EvaluateInertia<Ball>(const TwoLinkParams<Ball>&, const Ball[2], TwoLinkTerms<Ball>*);
template void EvaluateTerms<Ball>(const TwoLinkParams<Ball>&, const Ball[2], const Ball[2], TwoLinkTerms<Ball>*,
                                  const Ball*);

}  // namespace fzlmi::robot::internal
