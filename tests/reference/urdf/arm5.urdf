<?xml version="1.0"?>
<!-- A five-joint arm written for rudy's tests (no outside source): revolute
     joints about z, y and a skew axis, a prismatic joint, a continuous one and
     a fixed tool, with joint origins turned by roll-pitch-yaw and inertials
     off their links' origins in turned frames with products of inertia.
     tests/reference/make_pinocchio.py gives Pinocchio's dynamics of it. -->
<robot name="arm5">
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.05"/>
      <mass value="4.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/>
    </inertial>
  </link>
  <joint name="shoulder_pan" type="revolute">
    <parent link="base_link"/>
    <child link="upper"/>
    <origin xyz="0 0 0.12" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <link name="upper">
    <inertial>
      <origin xyz="0.02 -0.01 0.1" rpy="0.1 -0.2 0.3"/>
      <mass value="2.5"/>
      <inertia ixx="0.031" ixy="0.002" ixz="-0.001" iyy="0.027" iyz="0.0015" izz="0.012"/>
    </inertial>
  </link>
  <joint name="shoulder_lift" type="revolute">
    <parent link="upper"/>
    <child link="forearm"/>
    <origin xyz="0.03 0.0 0.25" rpy="0.3 0.1 -0.2"/>
    <axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="3"/>
  </joint>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0.01 0.0" rpy="0 0.4 0"/>
      <mass value="1.7"/>
      <inertia ixx="0.004" ixy="-0.0003" ixz="0.0002" iyy="0.019" iyz="0.0001" izz="0.018"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="forearm"/>
    <child link="wrist"/>
    <origin xyz="0.3 0.0 0.0" rpy="-0.25 0 0.15"/>
    <axis xyz="0 0.6 0.8"/>
    <limit lower="-3" upper="3" effort="30" velocity="3"/>
  </joint>
  <link name="wrist">
    <inertial>
      <origin xyz="0.05 0.0 0.02"/>
      <mass value="0.9"/>
      <inertia ixx="0.0011" ixy="0" ixz="0.0001" iyy="0.0014" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="slide" type="prismatic">
    <parent link="wrist"/>
    <child link="carriage"/>
    <origin xyz="0.08 0.01 0.0" rpy="0 0 0.5"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.1" upper="0.1" effort="100" velocity="1"/>
  </joint>
  <link name="carriage">
    <inertial>
      <origin xyz="0.02 0.0 -0.01" rpy="0.2 0.0 0.1"/>
      <mass value="0.6"/>
      <inertia ixx="0.0005" ixy="0.00002" ixz="0" iyy="0.0007" iyz="-0.00003" izz="0.0006"/>
    </inertial>
  </link>
  <joint name="spin" type="continuous">
    <parent link="carriage"/>
    <child link="rotor"/>
    <origin xyz="0.04 0.0 0.0" rpy="0 1.2 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="rotor">
    <inertial>
      <origin xyz="0.0 0.005 0.01"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="tool_mount" type="fixed">
    <parent link="rotor"/>
    <child link="tool"/>
    <origin xyz="0.0 0.0 0.06" rpy="0.3 0 0"/>
  </joint>
  <link name="tool">
    <inertial>
      <origin xyz="0.0 0.01 0.03" rpy="0 0 0.7"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" ixy="0.00001" ixz="0" iyy="0.0003" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
</robot>
