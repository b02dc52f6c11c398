<?xml version="1.0"?>
<!-- impedance project: the 3-DOF RRR arm of paper S2 (Beyhan & Adar 2024), written from its
     modified-DH table (Table 1). The paper gives no lengths or masses: l1 = 0.20 m, l2 = l3 = 0.30 m
     and the masses below are our plausible choices. See urdf/README.md. -->
<robot name="beyhan_3dof">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.002" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.002"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.2"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="8e-05" ixy="0" ixz="0" iyy="0.00304" iyz="0" izz="0.00304"/>
    </inertial>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.3"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="0.17 0 0" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="7e-05" ixy="0" ixz="0" iyy="0.0027" iyz="0" izz="0.0027"/>
    </inertial>
    <collision>
      <origin xyz="0.135 0 0" rpy="0 1.5708 0"/>
      <geometry><cylinder radius="0.02" length="0.27"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="revolute">
    <parent link="base"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159265358979" upper="3.14159265358979" effort="5" velocity="3"/>
    <dynamics damping="0" friction="0" armature="0.005"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.5" upper="3.14159265358979" effort="5" velocity="3"/>
    <dynamics damping="0" friction="0" armature="0.005"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8" upper="2.8" effort="5" velocity="3"/>
    <dynamics damping="0" friction="0" armature="0.005"/>
  </joint>
  <link name="ee">
    <collision>
      <origin xyz="-0.015 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.015"/></geometry>
    </collision>
  </link>
  <joint name="ee_fixed" type="fixed">
    <parent link="link_3"/>
    <child link="ee"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
</robot>
