<?xml version="1.0"?>
<!--
  A single-joint carangiform robotic fish, to show that tursiops runs any robot described by
  files alone: a rigid 0.40 m body and a caudal fin that yaws left and right about a
  vertical joint. It turns by offsetting the tail (caudal bias), like Tan et al.'s
  single-joint fish (the paper's Ref. [21]). All numbers are ASSUMED, sized like a small
  laboratory fish: 0.80 kg, neutrally buoyant; the fin inertia is lumped for the native
  integrators. REP-103 axes, origin at the centre of mass.
-->
<robot name="robotic_fish">
  <link name="body">
    <inertial>
      <origin xyz="0.010 0 0" rpy="0 0 0"/>
      <mass value="0.75"/>
      <inertia ixx="0.00055" ixy="0" ixz="0" iyy="0.0088" iyz="0" izz="0.0090"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.240 0.050 0.070"/></geometry>
    </collision>
  </link>
  <link name="caudal_fin">
    <inertial>
      <origin xyz="-0.03 0 0" rpy="0 0 0"/>
      <mass value="0.05"/>
      <inertia ixx="0.00002" ixy="0" ixz="0" iyy="0.00002" iyz="0" izz="0.00001"/>
    </inertial>
    <collision>
      <origin xyz="-0.03 0 0" rpy="0 0 0"/>
      <geometry><box size="0.060 0.004 0.070"/></geometry>
    </collision>
  </link>
  <joint name="caudal" type="revolute">
    <parent link="body"/>
    <child link="caudal_fin"/>
    <origin xyz="-0.120 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981634" upper="0.7853981634" effort="1" velocity="20"/>
  </joint>
</robot>
