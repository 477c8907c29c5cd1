<?xml version="1.0"?>
<!-- The PUMA 560 (Unimation), dynamics of links 1-6 as in P. I. Corke's Robotics Toolbox
     (puma560.m, standard Denavit-Hartenberg model), whose parameters are those measured by
     B. Armstrong, O. Khatib and J. Burdick, "The explicit dynamic model and inertial parameters
     of the PUMA 560 arm", Proc. IEEE ICRA 1986, pp. 510-518.
     Conversion: URDF link i is the frame that turns with joint i about z_(i-1) of the DH model;
     the DH frame i is Tz(d_i) Tx(a_i) Rx(alpha_i) in it, so joint i+1's origin is
     xyz = (a_i, 0, d_i), rpy = (alpha_i, 0, 0), and link i's centre of mass is
     (a_i, 0, d_i) + Rx(alpha_i) r_i with the inertia axes of DH frame i (rpy = (alpha_i, 0, 0)),
     r_i and I_i being the toolbox's (given in DH frame i). q here is the toolbox's q.
     Link 1's mass is 0 in the source (only its moment about the joint-1 axis, Iyy = 0.35
     kg m^2 in DH frame 1, was identified); link 3's principal moments (0.066, 0.086, 0.0125)
     violate the triangle inequality of a rigid body by 0.0075 kg m^2, as published.
     Not modelled (URDF has no rotor inertia): the motor inertias Jm G^2 the toolbox adds.
     Joint damping = B G^2 and friction = (Tc+ - Tc-) / 2 |G| (the toolbox's motor viscous and
     mean Coulomb friction referred to the link side through the gear ratio G). -->
<robot name="puma560">
  <link name="base_link"/>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7" upper="4.7" effort="100" velocity="3"/>
    <dynamics damping="5.80182" friction="25.9836"/>
  </joint>
  <link name="link1">
    <!-- m = 0 kg, r = (0, 0, 0) m and I = diag(0, 0.35, 0) kg m^2 in DH frame 1 -->
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0.35" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7" upper="4.7" effort="100" velocity="3"/>
    <dynamics damping="9.49687" friction="10.6198"/>
  </joint>
  <link name="link2">
    <!-- m = 17.4 kg, r = (-0.3638, 0.006, 0.2275) m and I = diag(0.13, 0.524, 0.539) kg m^2 in DH frame 2 -->
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7" upper="4.7" effort="100" velocity="3"/>
    <dynamics damping="3.98043" friction="6.3642"/>
  </joint>
  <link name="link3">
    <!-- m = 4.8 kg, r = (-0.0203, -0.0141, 0.07) m and I = diag(0.066, 0.086, 0.0125) kg m^2 in DH frame 3 -->
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="-1.5707963267948966 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.086" iyz="0" izz="0.0125"/>
    </inertial>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7" upper="4.7" effort="100" velocity="3"/>
    <dynamics damping="0.411645" friction="1.06831"/>
  </joint>
  <link name="link4">
    <!-- m = 0.82 kg, r = (0, 0.019, 0) m and I = diag(0.0018, 0.0013, 0.0018) kg m^2 in DH frame 4 -->
    <inertial>
      <origin xyz="0 0 0.4508" rpy="1.5707963267948966 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0013" iyz="0" izz="0.0018"/>
    </inertial>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7" upper="4.7" effort="100" velocity="3"/>
    <dynamics damping="0.427283" friction="0.854445"/>
  </joint>
  <link name="link5">
    <!-- m = 0.34 kg, r = (0, 0, 0) m and I = diag(0.0003, 0.0004, 0.0003) kg m^2 in DH frame 5 -->
    <inertial>
      <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.7" upper="4.7" effort="100" velocity="3"/>
    <dynamics damping="0.215823" friction="0.55444"/>
  </joint>
  <link name="link6">
    <!-- m = 0.09 kg, r = (0, 0, 0.032) m and I = diag(0.00015, 0.00015, 4e-05) kg m^2 in DH frame 6 -->
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
  </link>
</robot>
