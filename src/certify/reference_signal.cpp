#include "fzlmi/certify/reference_signal.hpp"

#include <cmath>

#include "fzlmi/core/error.hpp"

namespace fzlmi::certify {

void ReferenceSignal::Evaluate(double t, Eigen::VectorXd* q, Eigen::VectorXd* qd, Eigen::VectorXd* qdd) const {
  const int n = joints();
  q->resize(n);
  qd->resize(n);
  qdd->resize(n);
  for (int i = 0; i < n; ++i) {
    double p = offset(i), v = 0.0, a = 0.0;
    for (int k = 0; k < terms(); ++k) {
      const double w = frequency(i, k), arg = w * t + phase(i, k);
      const double s = std::sin(arg), c = std::cos(arg);
      p += amplitude(i, k) * s;
      v += amplitude(i, k) * w * c;
      a -= amplitude(i, k) * w * w * s;
    }
    (*q)(i) = p;
    (*qd)(i) = v;
    (*qdd)(i) = a;
  }
}

double ReferenceSignal::AccelerationBound() const {
  double sum = 0.0;
  for (int i = 0; i < joints(); ++i) {
    double b = 0.0;
    for (int k = 0; k < terms(); ++k) b += std::abs(amplitude(i, k)) * frequency(i, k) * frequency(i, k);
    sum += b * b;
  }
  return std::sqrt(sum);
}

bool ReferenceSignal::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  const int n = joints();
  if (n < 1) return fail("reference: no joint");
  if (amplitude.rows() != n || frequency.rows() != n || phase.rows() != n || frequency.cols() != amplitude.cols() ||
      phase.cols() != amplitude.cols())
    return fail("reference: amplitude, frequency and phase must all be n x K");
  if (!offset.allFinite() || !amplitude.allFinite() || !frequency.allFinite() || !phase.allFinite())
    return fail("reference: a value is not finite");
  if (terms() > 0 && frequency.minCoeff() < 0.0) return fail("reference: a frequency is negative");
  return true;
}

ReferenceSignal ReferenceSignal::SetPoint(const Eigen::VectorXd& q) {
  ReferenceSignal r;
  r.offset = q;
  r.amplitude.resize(q.size(), 0);
  r.frequency.resize(q.size(), 0);
  r.phase.resize(q.size(), 0);
  return r;
}

sim::Reference ReferenceSignal::ToSimulatorReference() const {
  sim::Reference ref = sim::Reference::Paper(joints(), sim::Reference::Kind::kRegulation);
  if (IsSetPoint()) {
    ref.set_point = offset;
    return ref;
  }
  if (terms() != 1)
    throw InputError("verify: a reference with more than one sinusoid per joint cannot be simulated (sampling.sinusoids must be 1)");
  ref.kind = sim::Reference::Kind::kTracking;
  ref.amplitude = amplitude.col(0);
  ref.frequency = frequency.col(0);
  ref.offset = offset;
  ref.set_point = offset;
  if (phase.cwiseAbs().maxCoeff() != 0.0) ref.phase = phase.col(0);
  return ref;
}

}  // namespace fzlmi::certify
