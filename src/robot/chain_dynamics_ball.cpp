#include "robot/chain_dynamics_ball.hpp"

#include <sstream>

#include "fzlmi/core/error.hpp"

#include "robot/chain_dynamics.hxx"

namespace fzlmi::robot::internal {

using fzlmi::internal::Ball;

/// Arb's rigorous sine and cosine (declared before the template is instantiated below).
template <>
struct ChainScalar<Ball> {
  static void SinCos(const Ball& x, Ball* s, Ball* c) {
    *s = fzlmi::internal::Sin(x);
    *c = fzlmi::internal::Cos(x);
  }
};

namespace {

void CheckSize(const ChainModel& model, const std::vector<Ball>& x, const char* what) {
  if (static_cast<int>(x.size()) != model.dof()) {
    std::ostringstream s;
    s << "chain '" << model.name << "': " << what << " has " << x.size() << " entries, the chain has " << model.dof()
      << " joints";
    throw InputError(s.str());
  }
}

}  // namespace

std::vector<Ball> BallChainInertia(const ChainModel& model, const std::vector<Ball>& q) {
  CheckSize(model, q, "q");
  std::vector<Ball> M(model.dof() * model.dof());
  Crba<Ball>(model, q.data(), M.data());
  return M;
}

std::vector<Ball> BallChainGravity(const ChainModel& model, const std::vector<Ball>& q) {
  CheckSize(model, q, "q");
  std::vector<Ball> g(model.dof());
  Rnea<Ball>(model, q.data(), nullptr, nullptr, true, g.data());
  return g;
}

std::vector<Ball> BallChainInverseDynamics(const ChainModel& model, const std::vector<Ball>& q,
                                           const std::vector<Ball>& qd, const std::vector<Ball>& qdd) {
  CheckSize(model, q, "q");
  CheckSize(model, qd, "qd");
  CheckSize(model, qdd, "qdd");
  std::vector<Ball> tau(model.dof());
  Rnea<Ball>(model, q.data(), qd.data(), qdd.data(), true, tau.data());
  return tau;
}

}  // namespace fzlmi::robot::internal
