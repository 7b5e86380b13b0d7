<?xml version="1.0"?>
<!-- The 10-DoF biped of the symmetric DIRCON gait-planner paper, reconstructed from its
     Tables 1 and 2 and section 4; models/README.md lists every dimension and where it comes from. -->
<robot name="symmetric_biped">
  <material name="body"><color rgba="0.3 0.3 0.35 1"/></material>
  <material name="left"><color rgba="0.15 0.45 0.8 1"/></material>
  <material name="right"><color rgba="0.85 0.35 0.15 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.1455" rpy="0 0 0"/>
      <mass value="7.624"/>
      <inertia ixx="1.018477e-01" ixy="0" ixz="0" iyy="6.809566e-02" iyz="0" izz="6.234208e-02"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.1455" rpy="0 0 0"/>
      <geometry><box size="0.15 0.275 0.291"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.1455" rpy="0 0 0"/>
      <geometry><box size="0.15 0.275 0.291"/></geometry>
    </collision>
  </link>
  <link name="left_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.922"/>
      <inertia ixx="5.532000e-04" ixy="0" ixz="0" iyy="1.044933e-03" iyz="0" izz="1.044933e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.06"/></geometry>
      <material name="left"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.06"/></geometry>
    </collision>
  </link>
  <link name="left_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.776"/>
      <inertia ixx="3.944667e-04" ixy="0" ixz="0" iyy="3.944667e-04" iyz="0" izz="4.656000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
      <material name="left"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
    </collision>
  </link>
  <link name="left_hip_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.743"/>
      <inertia ixx="5.510583e-04" ixy="0" ixz="0" iyy="3.776917e-04" iyz="0" izz="6.191667e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.08 0.05"/></geometry>
      <material name="left"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.08 0.05"/></geometry>
    </collision>
  </link>
  <link name="left_thigh">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="1.116"/>
      <inertia ixx="1.376400e-02" ixy="0" ixz="0" iyy="1.376400e-02" iyz="0" izz="6.696000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
      <material name="left"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
    </collision>
  </link>
  <link name="left_shank">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="1.597"/>
      <inertia ixx="1.969633e-02" ixy="0" ixz="0" iyy="1.969633e-02" iyz="0" izz="9.582000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
      <material name="left"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
    </collision>
  </link>
  <link name="left_foot">
    <inertial>
      <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="1.631250e-04" ixy="0" ixz="0" iyy="9.250000e-04" iyz="0" izz="1.043125e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.19 0.075 0.03"/></geometry>
      <material name="left"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.19 0.075 0.03"/></geometry>
    </collision>
  </link>
  <link name="left_heel"/>
  <link name="left_toe"/>
  <joint name="left_hip_roll_fixed" type="fixed">
    <parent link="base_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0.1 0" rpy="0 0 0"/>
  </joint>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.261799" upper="1.658063" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_pitch_link"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_pitch_link"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.820305" upper="0.820305" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.099557" upper="1.099557" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="left_ankle" type="revolute">
    <parent link="left_shank"/>
    <child link="left_foot"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.483530" upper="1.483530" effort="38.7" velocity="6.28"/>
  </joint>
  <joint name="left_heel_fixed" type="fixed">
    <parent link="left_foot"/>
    <child link="left_heel"/>
    <origin xyz="-0.07 0 -0.06" rpy="0 0 0"/>
  </joint>
  <joint name="left_toe_fixed" type="fixed">
    <parent link="left_foot"/>
    <child link="left_toe"/>
    <origin xyz="0.12 0 -0.06" rpy="0 0 0"/>
  </joint>
  <link name="right_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.922"/>
      <inertia ixx="5.532000e-04" ixy="0" ixz="0" iyy="1.044933e-03" iyz="0" izz="1.044933e-03"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.06"/></geometry>
      <material name="right"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.1 0.06 0.06"/></geometry>
    </collision>
  </link>
  <link name="right_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.776"/>
      <inertia ixx="3.944667e-04" ixy="0" ixz="0" iyy="3.944667e-04" iyz="0" izz="4.656000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
      <material name="right"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.05"/></geometry>
    </collision>
  </link>
  <link name="right_hip_pitch_link">
    <inertial>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <mass value="0.743"/>
      <inertia ixx="5.510583e-04" ixy="0" ixz="0" iyy="3.776917e-04" iyz="0" izz="6.191667e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.08 0.05"/></geometry>
      <material name="right"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><box size="0.06 0.08 0.05"/></geometry>
    </collision>
  </link>
  <link name="right_thigh">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="1.116"/>
      <inertia ixx="1.376400e-02" ixy="0" ixz="0" iyy="1.376400e-02" iyz="0" izz="6.696000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
      <material name="right"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
    </collision>
  </link>
  <link name="right_shank">
    <inertial>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <mass value="1.597"/>
      <inertia ixx="1.969633e-02" ixy="0" ixz="0" iyy="1.969633e-02" iyz="0" izz="9.582000e-04"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
      <material name="right"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.19" rpy="0 0 0"/>
      <geometry><box size="0.06 0.06 0.38"/></geometry>
    </collision>
  </link>
  <link name="right_foot">
    <inertial>
      <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="1.631250e-04" ixy="0" ixz="0" iyy="9.250000e-04" iyz="0" izz="1.043125e-03"/>
    </inertial>
    <visual>
      <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.19 0.075 0.03"/></geometry>
      <material name="right"/>
    </visual>
    <collision>
      <origin xyz="0.025 0 -0.045" rpy="0 0 0"/>
      <geometry><box size="0.19 0.075 0.03"/></geometry>
    </collision>
  </link>
  <link name="right_heel"/>
  <link name="right_toe"/>
  <joint name="right_hip_roll_fixed" type="fixed">
    <parent link="base_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 -0.1 0" rpy="0 0 0"/>
  </joint>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.658063" upper="0.261799" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_pitch_link"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.785398" upper="0.785398" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_pitch_link"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.820305" upper="0.820305" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.099557" upper="1.099557" effort="13.0" velocity="6.28"/>
  </joint>
  <joint name="right_ankle" type="revolute">
    <parent link="right_shank"/>
    <child link="right_foot"/>
    <origin xyz="0 0 -0.38" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.483530" upper="1.483530" effort="38.7" velocity="6.28"/>
  </joint>
  <joint name="right_heel_fixed" type="fixed">
    <parent link="right_foot"/>
    <child link="right_heel"/>
    <origin xyz="-0.07 0 -0.06" rpy="0 0 0"/>
  </joint>
  <joint name="right_toe_fixed" type="fixed">
    <parent link="right_foot"/>
    <child link="right_toe"/>
    <origin xyz="0.12 0 -0.06" rpy="0 0 0"/>
  </joint>
</robot>
