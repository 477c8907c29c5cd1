<?xml version="1.0"?>
<!-- A three-joint arm (waist yaw, shoulder pitch, prismatic forearm) with a tool bolted to the
     forearm by a fixed joint: exercises revolute and prismatic joints, off-axis centres of mass,
     full inertia tensors, rotated inertial frames, a fixed link merged into its parent and
     <dynamics> damping and friction.
     Parameters are not of a commercial arm: they are computed for aluminium (2700 kg/m^3)
     bodies from the textbook solid-body formulas (solid cylinder of radius r and length L:
     I_axis = m r^2 / 2, I_transverse = m (3 r^2 + L^2) / 12; solid box a x b x c:
     I_x = m (b^2 + c^2) / 12, ...), then given small products of inertia (a realistic asymmetry,
     kept positive definite):
       column:  cylinder r = 0.08 m, L = 0.30 m  -> m = 16.29 kg (rounded to 16.3)
       upper arm: box 0.50 x 0.08 x 0.08 m      -> m = 8.64 kg
       forearm (sliding): cylinder r = 0.03 m, L = 0.40 m -> m = 3.05 kg
       tool: box 0.06 x 0.06 x 0.10 m            -> m = 0.97 kg
     Damping and friction are of the order of small geared joints. -->
<robot name="three_joint_arm">
  <link name="base_link"/>
  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="column"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.1" upper="3.1" effort="200" velocity="2"/>
    <dynamics damping="0.8" friction="1.5"/>
  </joint>
  <link name="column">
    <inertial>
      <origin xyz="0.005 -0.003 0.15" rpy="0 0 0"/>
      <mass value="16.3"/>
      <inertia ixx="0.1483" ixy="0.002" ixz="-0.001" iyy="0.1480" iyz="0.0015" izz="0.0522"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="column"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="150" velocity="2"/>
    <dynamics damping="0.5" friction="1.0"/>
  </joint>
  <link name="upper_arm">
    <!-- box along x; its inertial frame turned about z by 0.1 rad -->
    <inertial>
      <origin xyz="0.25 0.01 0.0" rpy="0 0 0.1"/>
      <mass value="8.64"/>
      <inertia ixx="0.00922" ixy="0.0005" ixz="0.0002" iyy="0.1846" iyz="0.0001" izz="0.1846"/>
    </inertial>
  </link>
  <joint name="forearm_slide" type="prismatic">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.5 0 0" rpy="0 0.2 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="100" velocity="0.5"/>
    <dynamics damping="2.0" friction="3.0"/>
  </joint>
  <link name="forearm">
    <!-- cylinder along x -->
    <inertial>
      <origin xyz="0.2 0 0.005" rpy="0 0 0"/>
      <mass value="3.05"/>
      <inertia ixx="0.00137" ixy="0" ixz="0.0001" iyy="0.0413" iyz="0" izz="0.0413"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="forearm"/>
    <child link="tool"/>
    <origin xyz="0.4 0 0" rpy="0.3 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.03 0.0 0.02" rpy="0 0 0"/>
      <mass value="0.97"/>
      <inertia ixx="0.00110" ixy="0" ixz="0" iyy="0.00110" iyz="0" izz="0.000582"/>
    </inertial>
  </link>
</robot>
