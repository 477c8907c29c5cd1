#pragma once
/// @file
/// The chain dynamics of robot/chain_dynamics.hpp in Arb balls (core/ball.hpp): given a ball
/// per joint coordinate (a box of poses and velocities), each result is a ball containing the
/// exact value at every point of the box. The same template as the double functions
/// (chain_dynamics.hxx), instantiated on Ball: what is enclosed is what the arm computes.
/// Internal: Arb stays a private dependency.

#include <vector>

#include "core/ball.hpp"
#include "fzlmi/robot/chain_model.hpp"

namespace fzlmi::robot::internal {

/// M over the box q (n x n, row-major).
std::vector<fzlmi::internal::Ball> BallChainInertia(const ChainModel& model, const std::vector<fzlmi::internal::Ball>& q);
/// g over the box q.
std::vector<fzlmi::internal::Ball> BallChainGravity(const ChainModel& model, const std::vector<fzlmi::internal::Ball>& q);
/// M qdd + C qd + g over the boxes q, qd, qdd.
std::vector<fzlmi::internal::Ball> BallChainInverseDynamics(const ChainModel& model,
                                                            const std::vector<fzlmi::internal::Ball>& q,
                                                            const std::vector<fzlmi::internal::Ball>& qd,
                                                            const std::vector<fzlmi::internal::Ball>& qdd);

}  // namespace fzlmi::robot::internal
