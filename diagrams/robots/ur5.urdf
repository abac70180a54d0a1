<?xml version="1.0"?>
<!-- Universal Robots UR5, written from UR's published DH parameters (d1 = 0.089159, a2 = -0.425, a3 = -0.39225, d4 = 0.10915, d5 = 0.09465, d6 = 0.0823 m; alpha1 = alpha4 = pi/2, alpha5 = -pi/2), link masses (3.7, 8.393, 2.275, 1.219, 1.219, 0.1879 kg) and centres of mass in the DH frames ([0, -0.02561, 0.00193], [0.2125, 0, 0.11336], [0.15, 0, 0.0265], [0, -0.0018, 0.01634], [0, 0.0018, 0.01634], [0, 0, -0.001159] m), joint ranges +-2 pi. UR does not publish inertia tensors: each link's is a uniform solid cylinder about its centre of mass (radius 0.06 m, or 0.0375 m for the flange; length the link's), in the manner of the cylinder approximations of ROS's ur_description package (its numbers differ). Link i's frame is DH frame i-1 turned by theta_i: joint i's origin is Transz(d_{i-1}) Transx(a_{i-1}) Rotx(alpha_{i-1}); tool0 is DH frame 6. -->
<robot name="ur5">
  <link name="base_link"/>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.0019300000000000016 0.063549" rpy="1.5707963267948966 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.010267499999999999" ixy="0" ixz="0" iyy="0.00666" iyz="0" izz="0.010267499999999999"/>
    </inertial>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.0151074" ixy="0" ixz="0" iyy="0.13388583541666668" iyz="0" izz="0.13388583541666668"/>
    </inertial>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="150" velocity="3.15"/>
  </joint>
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/>
      <mass value="2.275"/>
      <inertia ixx="0.004095" ixy="0" ixz="0" iyy="0.031216803515624992" iyz="0" izz="0.031216803515624992"/>
    </inertial>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.10735" rpy="1.5707963267948966 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0025599" ixy="0" ixz="0" iyy="0.0021942" iyz="0" izz="0.0025599"/>
    </inertial>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.09285" rpy="-1.5707963267948966 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.0025599" ixy="0" ixz="0" iyy="0.0021942" iyz="0" izz="0.0025599"/>
    </inertial>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="28" velocity="3.2"/>
  </joint>
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.081141" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="8.4695925e-05" ixy="0" ixz="0" iyy="8.4695925e-05" iyz="0" izz="0.0001321171875"/>
    </inertial>
  </link>
  <joint name="tool0_fixed" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>
</robot>
