#pragma once
/// @file
/// A serial kinematic chain of rigid bodies (what a URDF describes between two links): one
/// moving joint per body, revolute or prismatic, each with its fixed origin transform, axis,
/// viscous damping and Coulomb friction; each body with its mass, centre of mass and
/// rotational inertia. The dynamics over it are free functions (robot/chain_dynamics.hpp),
/// as in Pinocchio (a `Model` of constants, the algorithms apart).
///
/// Frames follow URDF (http://wiki.ros.org/urdf/XML/joint): body i's frame is the frame of
/// joint i, placed by `origin` in body i-1's frame (body 0 is the fixed base) and then
/// rotated about, or translated along, `axis` by q_i.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::robot {

enum class ChainJointType { kRevolute, kPrismatic };
const char* ToString(ChainJointType t);

/// One moving joint and the body it moves.
struct ChainJoint {
  std::string name;                 ///< the URDF joint's name
  std::string link;                 ///< the URDF link it moves (fixed children merged into it)
  ChainJointType type = ChainJointType::kRevolute;
  /// Pose of the joint frame at q = 0 in the parent body's frame (URDF <origin>, with any
  /// fixed joints between the two moving joints composed into it).
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit axis in the joint frame
  double damping = 0.0;   ///< viscous coefficient b (N m s/rad or N s/m), URDF <dynamics damping>
  double friction = 0.0;  ///< Coulomb coefficient f (N m or N), URDF <dynamics friction>
  double mass = 0.0;      ///< kg, of the body with its fixed children merged
  Eigen::Vector3d com = Eigen::Vector3d::Zero();        ///< centre of mass in the joint frame
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();    ///< about the centre of mass, joint-frame axes
};

/// The chain: joints from the base outwards, and gravity in the base frame.
struct ChainModel {
  std::string name;                 ///< the URDF robot's name
  std::string base_link, tip_link;
  std::vector<ChainJoint> joints;
  Eigen::Vector3d gravity{0.0, 0.0, -9.81};  ///< acceleration of gravity in the base frame, m/s^2

  int dof() const { return static_cast<int>(joints.size()); }

  /// False (with the reason) for an empty chain, a non-unit or non-finite axis, a
  /// non-orthonormal origin rotation, negative damping or friction, a negative mass, an
  /// inertia that is not symmetric positive semidefinite, a body with neither mass nor
  /// inertia, or non-finite gravity. The triangle inequality of the principal moments is not
  /// required: published identified sets violate it (the PUMA 560's link 3,
  /// data/robots/puma560.urdf), and it does not affect M's positive definiteness.
  bool IsValid(std::string* why) const;
};

}  // namespace fzlmi::robot

FZLMI_PUBLIC_END
