<?xml version="1.0"?>
<!-- The two-link arm of section 5 of the paper (Fig. 1): point masses m1 = m2 = 1 kg at the
     ends of links l1 = l2 = 1 m, moving in a vertical plane, joint angles measured from the
     upward vertical (q = 0 upright), as robot::TwoLinkArm (include/fzlmi/robot/two_link_arm.hpp)
     with its default options.
     Frames: z up (gravity -z), both joints about +y, so the link ends are at
     l1 (sin q1, 0, cos q1) and l1 (sin q1, 0, cos q1) + l2 (sin(q1 + q2), 0, cos(q1 + q2)).
     A URDF joint angle is relative to the parent link: theta1 = q1, theta2 = q2 - q1 for the
     absolute angles q of TwoLinkArm (docs/simulation.md, "URDF arms"). Point masses have a
     zero inertia tensor (a rigid body; robot/urdf_chain.hpp accepts it). No damping or
     friction: the section-5 uncertainty terms are TwoLinkArm's own. -->
<robot name="two_link_paper">
  <link name="base_link"/>
  <joint name="shoulder" type="continuous">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="link1">
    <!-- m1 = 1 kg at the end of l1 = 1 m -->
    <inertial>
      <origin xyz="0 0 1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 1" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="link2">
    <!-- m2 = 1 kg at the end of l2 = 1 m -->
    <inertial>
      <origin xyz="0 0 1" rpy="0 0 0"/>
      <mass value="1"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
</robot>
