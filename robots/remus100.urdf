<?xml version="1.0"?>
<!--
  The REMUS 100 AUV as Fossen models it (Handbook of Marine Craft Hydrodynamics and Motion
  Control, 2nd ed. 2021, sec. 8.4.2; Allen et al., "REMUS: a small, low cost AUV", 2000;
  his Python Vehicle Simulator, vehicles/remus100.py): a 1.6 m, 0.19 m hull taken as a
  prolate spheroid of semi-axes a = 0.8 m and b = 0.095 m, a tail rudder, stern planes and
  a propeller. REP-103 axes (x forward, y to port, z up), origin at the centre of mass,
  which sits 0.02 m below the hull's centre (the centre of buoyancy).

  Mass and inertia as Fossen computes them: the spheroid's displaced mass in sea water,
  m = 4/3 pi rho a b^2 = 31.0294 kg at rho = 1026 kg/m^3, with the inertia of a uniform
  spheroid about the centre of mass, Ix = 2/5 m b^2 = 0.112016 kg m^2 and
  Iy = Iz = 1/5 m (a^2 + b^2) = 4.027769 kg m^2. The fins and the propeller are
  massless: Fossen lumps them into the hull.

  The rudder and stern planes are all-moving surfaces at the tail, x = -a from the hull's
  centre, each a pair of fins on one joint (limits +-15 deg). A positive rudder angle
  turns the trailing edge to starboard (the vehicle turns to starboard, a negative yaw
  rate here, Fossen's positive one in NED); a positive stern-plane angle turns it down
  (the nose pitches down). The propeller is a continuous joint about +x.
-->
<robot name="remus100">
  <link name="hull">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="31.029384975800248"/>
      <inertia ixx="0.11201607976263891" ixy="0" ixz="0" iyy="4.027769316783752" iyz="0" izz="4.027769316783752"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.02" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.095" length="1.6"/></geometry>
    </collision>
  </link>
  <link name="rudder_fins"/>
  <link name="stern_plane_fins"/>
  <link name="propeller_blades"/>
  <joint name="rudder" type="revolute">
    <parent link="hull"/>
    <child link="rudder_fins"/>
    <origin xyz="-0.8 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="10" velocity="0"/>
  </joint>
  <joint name="stern_plane" type="revolute">
    <parent link="hull"/>
    <child link="stern_plane_fins"/>
    <origin xyz="-0.8 0 0.02" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-0.2617993877991494" upper="0.2617993877991494" effort="10" velocity="0"/>
  </joint>
  <joint name="propeller" type="continuous">
    <parent link="hull"/>
    <child link="propeller_blades"/>
    <origin xyz="-0.8 0 0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
</robot>
