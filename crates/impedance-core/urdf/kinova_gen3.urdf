<?xml version="1.0"?>
<!-- impedance project: Kinova Gen3 7-DOF (no vision module).
     Kinematic and inertial numbers from Kinova's published Gen3 URDF (ros_kortex, BSD-3-Clause);
     names, collision primitives and layout are ours. See urdf/README.md. -->
<robot name="kinova_gen3">
  <link name="base">
    <inertial>
      <origin xyz="-0.000648 -0.000166 0.084487" rpy="0 0 0"/>
      <mass value="1.697"/>
      <inertia ixx="0.004622" ixy="9E-06" ixz="6E-05" iyy="0.004495" iyz="9E-06" izz="0.002079"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.078215" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.15643"/></geometry>
    </collision>
  </link>
  <link name="link_1">
    <inertial>
      <origin xyz="-2.3E-05 -0.010364 -0.07336" rpy="0 0 0"/>
      <mass value="1.377"/>
      <inertia ixx="0.00457" ixy="1E-06" ixz="2E-06" iyy="0.004831" iyz="0.000448" izz="0.001409"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0026875 -0.06419" rpy="0 3.09975 1.5708"/>
      <geometry><cylinder radius="0.045" length="0.128492"/></geometry>
    </collision>
  </link>
  <link name="link_2">
    <inertial>
      <origin xyz="-4.4E-05 -0.09958 -0.013278" rpy="0 0 0"/>
      <mass value="1.163"/>
      <inertia ixx="0.011088" ixy="5E-06" ixz="0" iyy="0.001072" iyz="-0.000691" izz="0.011255"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.10519 -0.0031875" rpy="0 1.60109 -1.5708"/>
      <geometry><cylinder radius="0.045" length="0.210477"/></geometry>
    </collision>
  </link>
  <link name="link_3">
    <inertial>
      <origin xyz="-4.4E-05 -0.006641 -0.117892" rpy="0 0 0"/>
      <mass value="1.163"/>
      <inertia ixx="0.010932" ixy="0" ixz="-7E-06" iyy="0.011127" iyz="0.000606" izz="0.001043"/>
    </inertial>
    <collision>
      <origin xyz="0 0.0031875 -0.10519" rpy="0 3.1113 1.5708"/>
      <geometry><cylinder radius="0.045" length="0.210477"/></geometry>
    </collision>
  </link>
  <link name="link_4">
    <inertial>
      <origin xyz="-1.8E-05 -0.075478 -0.015006" rpy="0 0 0"/>
      <mass value="0.93"/>
      <inertia ixx="0.008147" ixy="-1E-06" ixz="0" iyy="0.000631" iyz="-0.0005" izz="0.008316"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.104215 -0.0031875" rpy="0 1.60137 -1.5708"/>
      <geometry><cylinder radius="0.04" length="0.208527"/></geometry>
    </collision>
  </link>
  <link name="link_5">
    <inertial>
      <origin xyz="1E-06 -0.009432 -0.063883" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.001596" ixy="0" ixz="0" iyy="0.001607" iyz="0.000256" izz="0.000399"/>
    </inertial>
    <collision>
      <origin xyz="0 8.7525e-05 -0.052965" rpy="0 3.13994 1.5708"/>
      <geometry><cylinder radius="0.035" length="0.10593"/></geometry>
    </collision>
  </link>
  <link name="link_6">
    <inertial>
      <origin xyz="1E-06 -0.045483 -0.00965" rpy="0 0 0"/>
      <mass value="0.678"/>
      <inertia ixx="0.001641" ixy="0" ixz="0" iyy="0.00041" iyz="-0.000278" izz="0.001641"/>
    </inertial>
    <collision>
      <origin xyz="0 -0.052965 -8.7525e-05" rpy="0 1.57245 -1.5708"/>
      <geometry><cylinder radius="0.035" length="0.10593"/></geometry>
    </collision>
  </link>
  <link name="link_7">
    <inertial>
      <origin xyz="-9.3E-05 0.000132 -0.022905" rpy="0 0 0"/>
      <mass value="0.364"/>
      <inertia ixx="0.000214" ixy="0" ixz="1E-06" iyy="0.000223" iyz="-2E-06" izz="0.00024"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 3.14159 0"/>
      <geometry><cylinder radius="0.035" length="0.05"/></geometry>
    </collision>
  </link>
  <joint name="joint_1" type="continuous">
    <parent link="base"/>
    <child link="link_1"/>
    <origin xyz="0 0 0.15643" rpy="3.1416 2.7629E-18 -4.9305E-36"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
    <dynamics damping="0" friction="0" armature="0.05"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0.005375 -0.12838" rpy="1.5708 2.1343E-17 -1.1102E-16"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.24" upper="2.24" effort="39" velocity="1.3963"/>
    <dynamics damping="0" friction="0" armature="0.05"/>
  </joint>
  <joint name="joint_3" type="continuous">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0 -0.21038 -0.006375" rpy="-1.5708 1.2326E-32 -2.9122E-16"/>
    <axis xyz="0 0 1"/>
    <limit effort="39" velocity="1.3963"/>
    <dynamics damping="0" friction="0" armature="0.05"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0 0.006375 -0.21038" rpy="1.5708 -6.6954E-17 -1.6653E-16"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.57" upper="2.57" effort="39" velocity="1.3963"/>
    <dynamics damping="0" friction="0" armature="0.05"/>
  </joint>
  <joint name="joint_5" type="continuous">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 -0.20843 -0.006375" rpy="-1.5708 2.2204E-16 -6.373E-17"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
    <dynamics damping="0" friction="0" armature="0.02"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0.00017505 -0.10593" rpy="1.5708 9.2076E-28 -8.2157E-15"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.09" upper="2.09" effort="9" velocity="1.2218"/>
    <dynamics damping="0" friction="0" armature="0.02"/>
  </joint>
  <joint name="joint_7" type="continuous">
    <parent link="link_6"/>
    <child link="link_7"/>
    <origin xyz="0 -0.10593 -0.00017505" rpy="-1.5708 -5.5511E-17 9.6396E-17"/>
    <axis xyz="0 0 1"/>
    <limit effort="9" velocity="1.2218"/>
    <dynamics damping="0" friction="0" armature="0.02"/>
  </joint>
  <link name="ee">
    <collision>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <joint name="ee_fixed" type="fixed">
    <parent link="link_7"/>
    <child link="ee"/>
    <origin xyz="0 0 -0.0615250000000001" rpy="3.14159265358979 1.09937075168372E-32 0"/>
  </joint>
</robot>
