<?xml version="1.0"?>
<!-- The lecture's 4-DOF arm of arm4.json (standard DH) written as URDF: link i's frame is DH frame i-1 turned by theta_i, so joint i's origin is Transz(d_{i-1}) Transx(a_{i-1}) Rotx(alpha_{i-1}) (xyz = a 0 d, rpy = alpha 0 0), every axis is z, and the fixed joint to 'hand' is the last DH transform (DH frame 4). Each inertial origin is DH frame i seen from the link frame (xyz = [a_i 0 d_i] + Rotx(alpha_i) com_i, rpy = alpha_i 0 0) and the inertia is the DH file's, in that frame. tests/robotics/model/urdf_test.cpp checks that both files give the same pose, Jacobian, B(q) and h. -->
<robot name="arm4">
  <link name="base_link"/>
  <joint name="waist" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" effort="100" velocity="2"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 -1.2246467991473533e-17 0.2" rpy="1.5707963267948966 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.114" ixy="0" ixz="0.001" iyy="0.0144" iyz="0" izz="0.114"/>
    </inertial>
  </link>
  <joint name="shoulder" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.4" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="100" velocity="2"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.25 0 0.01" rpy="0 0 0"/>
      <mass value="5.0"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="0" iyy="0.106" iyz="0" izz="0.106"/>
    </inertial>
  </link>
  <joint name="elbow" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.356194490192345" upper="2.356194490192345" effort="100" velocity="2"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0409" iyz="0.0002" izz="0.0409"/>
    </inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5707963267948966" upper="1.5707963267948966" effort="100" velocity="2"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0.075 -0.02 1.2246467991473532e-18" rpy="1.5707963267948966 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0025" iyz="0.0001" izz="0.0025"/>
    </inertial>
  </link>
  <joint name="hand_fixed" type="fixed">
    <parent link="link4"/>
    <child link="hand"/>
    <origin xyz="0.15 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="hand"/>
</robot>
