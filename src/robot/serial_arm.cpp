#include "fzlmi/robot/serial_arm.hpp"

#include <Eigen/Cholesky>
#include <cmath>

#include "fzlmi/core/error.hpp"
#include "fzlmi/robot/chain_dynamics.hpp"

namespace fzlmi::robot {
namespace {

double Sign(double v, double smoothing) {
  if (smoothing > 0.0) return std::tanh(v / smoothing);
  return v > 0.0 ? 1.0 : (v < 0.0 ? -1.0 : 0.0);
}

}  // namespace

bool SerialArmOptions::IsValid(std::string* why) const {
  if (!std::isfinite(sign_smoothing) || sign_smoothing < 0.0) {
    if (why) *why = "sign_smoothing must be >= 0";
    return false;
  }
  return chain.IsValid(why);
}

SerialArm::SerialArm(SerialArmOptions options) : options_(std::move(options)) {
  std::string why;
  if (!options_.IsValid(&why)) throw InputError("serial arm '" + options_.chain.name + "': " + why);
}

std::string SerialArm::name() const { return "urdf/" + options_.chain.name; }

void SerialArm::Inertia(const Vec& q, Mat* M) const { *M = ChainInertia(options_.chain, q); }

void SerialArm::Coriolis(const Vec& q, const Vec& qd, Vec* c) const { *c = ChainCoriolis(options_.chain, q, qd); }

void SerialArm::Gravity(const Vec& q, Vec* g) const { *g = ChainGravity(options_.chain, q); }

void SerialArm::ContinuousUncertainty(const Vec& /*q*/, const Vec& qd, Vec* tau_c) const {
  tau_c->resize(dof());
  for (int i = 0; i < dof(); ++i) (*tau_c)(i) = HasTauC(options_.uncertainty) ? options_.chain.joints[i].damping * qd(i) : 0.0;
}

void SerialArm::DiscontinuousUncertainty(const Vec& /*q*/, const Vec& qd, Vec* tau_d) const {
  tau_d->resize(dof());
  for (int i = 0; i < dof(); ++i)
    (*tau_d)(i) =
        HasTauD(options_.uncertainty) ? options_.chain.joints[i].friction * Sign(qd(i), options_.sign_smoothing) : 0.0;
}

double SerialArm::PotentialEnergy(const Vec& q) const { return ChainPotentialEnergy(options_.chain, q); }

void SerialArm::Evaluate(const Vec& q, const Vec& qd, ModelTerms<Eigen::Dynamic>* t) const {
  Inertia(q, &t->M);
  Coriolis(q, qd, &t->c);
  Gravity(q, &t->g);
  ContinuousUncertainty(q, qd, &t->tau_c);
  DiscontinuousUncertainty(q, qd, &t->tau_d);
  const Eigen::LLT<Eigen::MatrixXd> llt(t->M);
  if (llt.info() != Eigen::Success)
    throw NumericalError("serial arm '" + options_.chain.name + "': M(q) is not positive definite at this q");
  t->G = llt.solve(Eigen::MatrixXd::Identity(dof(), dof()));
  t->F.noalias() = -t->G * (t->c + t->g + t->tau_c);
  t->d.noalias() = -t->G * t->tau_d;
}

SerialArm::Mat SerialArm::CoriolisMatrix(const Vec& q, const Vec& qd) const { return ChainCoriolisMatrix(options_.chain, q, qd); }

}  // namespace fzlmi::robot
