#include "fzlmi/design/envelope.hpp"

#include <cmath>
#include <sstream>

#include "fzlmi/core/error.hpp"

namespace fzlmi::design {

const char* ToString(ReferenceClass c) { return c == ReferenceClass::kSetPoint ? "set_point" : "bounded"; }

ReferenceClass ParseReferenceClass(const std::string& text) {
  if (text == "set_point") return ReferenceClass::kSetPoint;
  if (text == "bounded") return ReferenceClass::kBounded;
  throw InputError("reference class '" + text + "': expected set_point or bounded");
}

double OperatingEnvelope::AccelerationBound() const { return rdd_max.size() ? rdd_max.norm() : 0.0; }

namespace {

bool Finite(const Eigen::VectorXd& v) { return v.allFinite(); }

bool Box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, int size, const std::string& key, std::string* why) {
  std::ostringstream os;
  if (lo.size() != size || hi.size() != size) {
    os << "envelope." << key << ": expected " << size << " values in lower and upper, got " << lo.size() << " and "
       << hi.size();
  } else if (!Finite(lo) || !Finite(hi)) {
    os << "envelope." << key << ": values must be finite";
  } else {
    for (int i = 0; i < size; ++i)
      if (!(lo(i) <= hi(i))) {
        os << "envelope." << key << ": lower[" << i << "] = " << lo(i) << " > upper[" << i << "] = " << hi(i)
           << " (an inverted box)";
        break;
      }
  }
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

bool NonNegative(const Eigen::VectorXd& v, int size, const std::string& key, bool strict, std::string* why) {
  std::ostringstream os;
  if (v.size() != size) {
    os << "envelope." << key << ": expected " << size << " values, got " << v.size();
  } else {
    for (int i = 0; i < size; ++i)
      if (!std::isfinite(v(i)) || (strict ? !(v(i) > 0) : !(v(i) >= 0))) {
        os << "envelope." << key << "[" << i << "] = " << v(i) << ": must be finite and " << (strict ? "> 0" : ">= 0");
        break;
      }
  }
  if (os.str().empty()) return true;
  if (why) *why = os.str();
  return false;
}

}  // namespace

bool OperatingEnvelope::IsValid(std::string* why) const {
  if (n != 2) {
    if (why) *why = "envelope: only the two-link arm (n = 2) is supported so far, got n = " + std::to_string(n);
    return false;
  }
  if (!Box(q_min, q_max, n, "position", why)) return false;
  if (!NonNegative(qd_max, n, "velocity", true, why)) return false;
  if (!Box(r_min, r_max, n, reference == ReferenceClass::kSetPoint ? "reference.set_point" : "reference.position", why))
    return false;
  if (!NonNegative(rd_max, n, "reference.velocity", false, why)) return false;
  if (!NonNegative(rdd_max, n, "reference.acceleration", false, why)) return false;
  if (reference == ReferenceClass::kSetPoint && (rd_max.cwiseAbs().maxCoeff() > 0 || rdd_max.cwiseAbs().maxCoeff() > 0)) {
    if (why) *why = "envelope.reference: a set point has zero velocity and acceleration";
    return false;
  }
  for (int i = 0; i < n; ++i) {
    if (r_min(i) < q_min(i) || r_max(i) > q_max(i)) {
      std::ostringstream os;
      os << "envelope.reference: the reference box of joint " << i + 1 << " [" << r_min(i) << ", " << r_max(i)
         << "] is not inside envelope.position [" << q_min(i) << ", " << q_max(i) << "]";
      if (why) *why = os.str();
      return false;
    }
    if (rd_max(i) >= qd_max(i)) {
      std::ostringstream os;
      os << "envelope.reference.velocity[" << i << "] = " << rd_max(i) << " is not below envelope.velocity[" << i
         << "] = " << qd_max(i);
      if (why) *why = os.str();
      return false;
    }
  }
  if (!Box(e0_min, e0_max, 2 * n, "initial.tracking_error", why)) return false;
  if (!Box(xbar0_min, xbar0_max, 2 * n, "initial.estimation_error", why)) return false;
  std::string pw;
  if (!parameters.IsValid(&pw)) {
    if (why) *why = "envelope.parameters: " + pw;
    return false;
  }
  return true;
}

OperatingEnvelope OperatingEnvelope::Scaled(const std::string& which, double factor) const {
  if (!(factor >= 0) || !std::isfinite(factor)) throw InputError("envelope scaling: factor must be finite and >= 0");
  OperatingEnvelope e = *this;
  auto scale_box = [factor](Eigen::VectorXd* lo, Eigen::VectorXd* hi) {
    const Eigen::VectorXd c = 0.5 * (*lo + *hi), r = 0.5 * (*hi - *lo);
    *lo = c - factor * r;
    *hi = c + factor * r;
  };
  if (which == "reference") {
    scale_box(&e.r_min, &e.r_max);
    e.rd_max *= factor;
    e.rdd_max *= factor;
  } else if (which == "initial_error") {
    // About zero (the errors' natural centre), not the box centre.
    e.e0_min *= factor;
    e.e0_max *= factor;
    e.xbar0_min *= factor;
    e.xbar0_max *= factor;
  } else if (which == "payload") {
    e.parameters.payload.lo *= factor;
    e.parameters.payload.hi *= factor;
  } else if (which == "velocity") {
    e.qd_max *= factor;
  } else {
    throw InputError("envelope scaling: unknown quantity '" + which +
                     "' (expected reference, initial_error, payload, velocity)");
  }
  return e;
}

}  // namespace fzlmi::design
