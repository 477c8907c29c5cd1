#include "fzlmi/sim/reference.hpp"

#include "core/vector_math.hpp"

namespace fzlmi::sim {

const char* ToString(Reference::Kind k) { return k == Reference::Kind::kTracking ? "tracking" : "regulation"; }

Reference Reference::Paper(int n, Kind kind) {
  Reference r;
  r.kind = kind;
  r.set_point = Eigen::VectorXd::Zero(n);
  r.amplitude = Eigen::VectorXd::Constant(n, 2.0);
  r.frequency = Eigen::VectorXd::Constant(n, 3.0);
  r.offset = Eigen::VectorXd::Zero(n);
  return r;
}

void Reference::Evaluate(double t, double* q, double* qd, double* qdd) const {
  const int n = joints();
  if (kind == Kind::kRegulation) {
    for (int i = 0; i < n; ++i) {
      q[i] = set_point[i];
      qd[i] = 0.0;
      qdd[i] = 0.0;
    }
    return;
  }
  const bool has_phase = HasPhase();
  for (int i = 0; i < n; i += 2) {
    const int lanes = n - i >= 2 ? 2 : 1;
    double arg[2], sn[2], cs[2];
    for (int k = 0; k < 2; ++k) {
      const int j = i + (k < lanes ? k : 0);
      arg[k] = frequency[j] * t;
      if (has_phase) arg[k] += phase[j];
    }
    internal::SinCos2(arg, sn, cs);
    for (int k = 0; k < lanes; ++k) {
      const double w = frequency[i + k], a = amplitude[i + k];
      q[i + k] = offset[i + k] + a * sn[k];
      qd[i + k] = a * w * cs[k];
      qdd[i + k] = -a * w * w * sn[k];
    }
  }
}

bool Reference::IsValid(std::string* why) const {
  const Eigen::Index n = set_point.size();
  if (n == 0 || amplitude.size() != n || frequency.size() != n || offset.size() != n) {
    if (why) *why = "set_point, amplitude, frequency and offset need one entry per joint";
    return false;
  }
  if (phase.size() != 0 && phase.size() != n) {
    if (why) *why = "phase needs one entry per joint (or none)";
    return false;
  }
  if (!set_point.allFinite() || !amplitude.allFinite() || !frequency.allFinite() || !offset.allFinite() ||
      !phase.allFinite()) {
    if (why) *why = "reference values must be finite";
    return false;
  }
  return true;
}

}  // namespace fzlmi::sim
