#pragma once
/// @file
/// Reads the serial chain between two links of a URDF robot description
/// (http://wiki.ros.org/urdf/XML) into a ChainModel, with urdfdom (the standard parser).
///
/// - revolute and continuous joints become revolute joints, prismatic joints prismatic ones
///   (joint limits play no part in the dynamics and are not read);
/// - every link rigidly attached to a moving link (through fixed joints, on the path to
///   `tip_link` or off it) is merged into that link's body: masses add, the centre of mass
///   is the mass-weighted mean, the inertias are carried to it by the parallel-axis theorem
///   (Featherstone 2008, sec. 2.13); the fixed joints on the path compose into the next
///   moving joint's origin. Links before the first moving joint belong to the fixed base;
///   links behind moving joints off the path are not part of the chain;
/// - `<dynamics damping= friction=>` of each moving joint is read (0 when absent).
/// Gravity is not in a URDF: the chain gets -9.81 m/s^2 along the base link's z, which the
/// caller may change (the config's robot.gravity).
///
/// Bad input throws InputError with one line "FILE:LINE: <element name='...'>: what is wrong"
/// (line numbers by tinyxml2, as urdfdom reports none): XML that does not parse, a document
/// urdfdom rejects, an unknown joint type, a link with two parents or a closed kinematic
/// loop, an unknown base or tip link, no chain from base to tip, a floating or planar joint
/// in the chain, a zero joint axis, and a moving body whose merged inertia is not that of a
/// rigid body (negative mass, an inertia tensor not positive semidefinite, or neither mass
/// nor inertia: a link left without <inertial>, which would add a zero row and column to M
/// wherever nothing further out moves with its joint), a mimic joint in the chain. A point mass
/// (positive mass, zero inertia tensor) is a rigid body and is accepted: the paper's arm is
/// one.

#include <string>

#include "fzlmi/robot/chain_model.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

/// The chain from `base_link` to `tip_link` of the URDF file `path`.
ChainModel ReadUrdfChain(const std::string& path, const std::string& base_link, const std::string& tip_link);

/// The same from URDF text; `name` stands for the file in messages.
ChainModel ParseUrdfChain(const std::string& xml, const std::string& name, const std::string& base_link,
                          const std::string& tip_link);

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
