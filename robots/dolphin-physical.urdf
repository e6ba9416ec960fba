<?xml version="1.0"?>
<!--
  The robotic dolphin of "Research on the Turning Maneuverability of a Bionic Robotic Dolphin"
  (shared/paper), Tables 1-2, in REP-103 axes: x forward, y left, z up, origin at the centre
  of mass of the whole robot in its rest pose.

  Paper frame -> this file: paper y (up) -> z, paper z (right) -> -y.
  Lengths (Table 2): L0 0.190, L1 0.080, L2 0.210, Cx 0.225, px 0.120, pz 0.140, qx 0.250,
  ry 0.100, rz 0.050 m.

  THE PHYSICAL VARIANT of robots/dolphin.urdf: the same links, joints and masses, with the
  inertia a solid ellipsoid of the robot's length, width and height has, a quarter of
  eq. 51's (eq. 51 takes the full dimensions as the semi-axes; docs/MODEL.md, "Robot
  description"): the composite Ixx 0.09075, Iyy 0.8095, Izz 0.8165 kg m^2. Only the body
  link's inertia differs from robots/dolphin.urdf (the appendages are as there, ASSUMED:
  head 0.60, each pectoral fin 0.12, caudal fluke 0.35, each intermediate joint link
  0.01 kg; tursiops robot prints the composite values).

  Collision geometry is a coarse primitive approximation used by parry3d for the displaced
  volume (about 0.0151 m^3, close to the neutral-buoyancy 0.01502 m^3) and the fin areas.
-->
<robot name="robotic_dolphin">
  <link name="body">
    <inertial>
      <origin xyz="-0.006235507246 0 0" rpy="0 0 0"/>
      <mass value="13.80"/>
      <inertia ixx="0.071529" ixy="0" ixz="0" iyy="0.647909684601" iyz="0" izz="0.636895684601"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.10" length="0.39"/></geometry>
    </collision>
  </link>

  <!-- Head: yaw joint L2 ahead of the centre of mass, pitch joint L1 further on,
       head centroid (L0 - L1)/2 beyond the pitch joint (paper eq. 30, see docs/MODEL.md). -->
  <link name="head_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <joint name="head_yaw" type="revolute">
    <parent link="body"/>
    <child link="head_yaw_link"/>
    <origin xyz="0.210 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6981317008" upper="0.6981317008" effort="10" velocity="3"/>
  </joint>
  <link name="head">
    <inertial>
      <origin xyz="0.055 0 0" rpy="0 0 0"/>
      <mass value="0.60"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0020" iyz="0" izz="0.0020"/>
    </inertial>
    <collision>
      <origin xyz="0.055 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.07"/></geometry>
    </collision>
  </link>
  <joint name="head_pitch" type="revolute">
    <parent link="head_yaw_link"/>
    <child link="head"/>
    <origin xyz="0.080 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.3490658504" upper="0.3490658504" effort="10" velocity="3"/>
  </joint>

  <!-- Pectoral fins, the paper's eqs. 3, 4 and 22. Swing joint about the spanwise axis (y)
       at (px, +-pz, 0): it feathers the fin, level at swing 0 and upright (normal forward,
       eq. 22 at theta_2 = 0) at swing 90 deg, so swing s is the paper's 90 deg - theta_2.
       Flap joint on the swing link about the fin's chordwise axis (-x on the left, +x on the
       right, so that equal joint angles are mirror images): an upright fin flaps front and
       back about the vertical and its normal turns with the flap angle (eq. 22, theta_3);
       a level fin flaps up and down. The fin centroid is ry outboard and rz along the chord
       from the joint axis, (rz, ry, 0) in the level fin's frame, which is eq. 3's C_2 at
       theta_2 = 90 deg. The swing range (+-150 deg, assumed: the paper gives none) reaches
       the upright posture with room to oscillate 60 deg about it. -->
  <link name="pectoral_left_swing_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <joint name="pectoral_left_swing" type="revolute">
    <parent link="body"/>
    <child link="pectoral_left_swing_link"/>
    <origin xyz="0.120 0.140 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6179938780" upper="2.6179938780" effort="5" velocity="15"/>
  </joint>
  <link name="pectoral_left_fin">
    <inertial>
      <origin xyz="0.050 0.100 0" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.000401" ixy="0" ixz="0" iyy="0.000101" iyz="0" izz="0.000500"/>
    </inertial>
    <collision>
      <origin xyz="0.050 0.100 0" rpy="0 0 0"/>
      <geometry><box size="0.100 0.200 0.010"/></geometry>
    </collision>
  </link>
  <joint name="pectoral_left_flap" type="revolute">
    <parent link="pectoral_left_swing_link"/>
    <child link="pectoral_left_fin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="-1 0 0"/>
    <limit lower="-1.0471975512" upper="1.0471975512" effort="5" velocity="15"/>
  </joint>

  <link name="pectoral_right_swing_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.01"/>
      <inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/>
    </inertial>
  </link>
  <joint name="pectoral_right_swing" type="revolute">
    <parent link="body"/>
    <child link="pectoral_right_swing_link"/>
    <origin xyz="0.120 -0.140 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6179938780" upper="2.6179938780" effort="5" velocity="15"/>
  </joint>
  <link name="pectoral_right_fin">
    <inertial>
      <origin xyz="0.050 -0.100 0" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.000401" ixy="0" ixz="0" iyy="0.000101" iyz="0" izz="0.000500"/>
    </inertial>
    <collision>
      <origin xyz="0.050 -0.100 0" rpy="0 0 0"/>
      <geometry><box size="0.100 0.200 0.010"/></geometry>
    </collision>
  </link>
  <joint name="pectoral_right_flap" type="revolute">
    <parent link="pectoral_right_swing_link"/>
    <child link="pectoral_right_fin"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.0471975512" upper="1.0471975512" effort="5" velocity="15"/>
  </joint>

  <!-- Caudal fin: pitch joint qx behind the centre of mass; the fluke (horizontal, normal z)
       has its centroid Cx behind the joint and beats up and down. -->
  <link name="caudal_fin">
    <inertial>
      <origin xyz="-0.225 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.0030" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0038"/>
    </inertial>
    <collision>
      <origin xyz="-0.225 0 0" rpy="0 0 0"/>
      <geometry><box size="0.296 0.280 0.012"/></geometry>
    </collision>
  </link>
  <joint name="caudal" type="revolute">
    <parent link="body"/>
    <child link="caudal_fin"/>
    <origin xyz="-0.250 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7853981634" upper="0.7853981634" effort="20" velocity="15"/>
  </joint>
</robot>
