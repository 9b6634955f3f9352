<?xml version="1.0"?>
<!-- A 12-DoF test biped for gaitlab: hand-written numbers, SI units. -->
<robot name="biped12_mimic">
  <link name="world"/>
  <joint name="floating_base" type="floating">
    <parent link="world"/>
    <child link="pelvis"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="pelvis">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.03" iyy="0.02" izz="0.025" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/pelvis.stl"/></geometry></visual>
  </link>
  <link name="imu">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/imu.stl"/></geometry></visual>
  </link>
  <joint name="imu_mount" type="fixed">
    <parent link="pelvis"/>
    <child link="imu"/>
    <origin xyz="0.05 0 0.1" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="l_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/l_hip_yaw_link.stl"/></geometry></visual>
  </link>
  <link name="l_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/l_hip_roll_link.stl"/></geometry></visual>
  </link>
  <link name="l_thigh">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 1.5707963267948966 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.002" iyy="0.016" izz="0.016" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/l_thigh.stl"/></geometry></visual>
  </link>
  <link name="l_shank">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.012" iyy="0.012" izz="0.0015" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/l_shank.stl"/></geometry></visual>
  </link>
  <link name="l_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/l_ankle_link.stl"/></geometry></visual>
  </link>
  <link name="l_foot">
    <inertial>
      <origin xyz="0.02 0 -0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" iyy="0.0015" izz="0.0018" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/l_foot.stl"/></geometry></visual>
  </link>
  <link name="l_sole">
    <collision>
      <origin xyz="0.03 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.22 0.1 0.01"/></geometry>
    </collision>
  </link>
  <joint name="l_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="l_hip_yaw_link"/>
    <origin xyz="0 0.09 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="40" velocity="6"/>
  </joint>
  <joint name="l_hip_roll" type="revolute">
    <parent link="l_hip_yaw_link"/>
    <child link="l_hip_roll_link"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="60" velocity="6"/>
  </joint>
  <joint name="l_hip_pitch" type="revolute">
    <parent link="l_hip_roll_link"/>
    <child link="l_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.6" effort="80" velocity="6"/>
  </joint>
  <joint name="l_knee" type="revolute">
    <parent link="l_thigh"/>
    <child link="l_shank"/>
    <origin xyz="0 0 -0.32" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.2" effort="80" velocity="6"/>
  </joint>
  <joint name="l_ankle_pitch" type="revolute">
    <parent link="l_shank"/>
    <child link="l_ankle_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="0.7" effort="50" velocity="6"/>
  </joint>
  <joint name="l_ankle_roll" type="revolute">
    <parent link="l_ankle_link"/>
    <child link="l_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="30" velocity="6"/>
  </joint>
  <joint name="l_sole_mount" type="fixed">
    <parent link="l_foot"/>
    <child link="l_sole"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="r_hip_yaw_link">
    <inertial>
      <origin xyz="0 0 -0.02" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0004" iyy="0.0004" izz="0.0003" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/r_hip_yaw_link.stl"/></geometry></visual>
  </link>
  <link name="r_hip_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" iyy="0.0005" izz="0.0005" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/r_hip_roll_link.stl"/></geometry></visual>
  </link>
  <link name="r_thigh">
    <inertial>
      <origin xyz="0 0 -0.15" rpy="0 1.5707963267948966 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.002" iyy="0.016" izz="0.016" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/r_thigh.stl"/></geometry></visual>
  </link>
  <link name="r_shank">
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.012" iyy="0.012" izz="0.0015" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/r_shank.stl"/></geometry></visual>
  </link>
  <link name="r_ankle_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0001" iyy="0.0001" izz="0.0001" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/r_ankle_link.stl"/></geometry></visual>
  </link>
  <link name="r_foot">
    <inertial>
      <origin xyz="0.02 0 -0.03" rpy="0 0 0"/>
      <mass value="0.6"/>
      <inertia ixx="0.0006" iyy="0.0015" izz="0.0018" ixy="0" ixz="0" iyz="0"/>
    </inertial>
    <visual><geometry><mesh filename="package://biped12/meshes/r_foot.stl"/></geometry></visual>
  </link>
  <link name="r_sole">
    <collision>
      <origin xyz="0.03 0 0.005" rpy="0 0 0"/>
      <geometry><box size="0.22 0.1 0.01"/></geometry>
    </collision>
  </link>
  <joint name="r_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="r_hip_yaw_link"/>
    <origin xyz="0 -0.09 -0.05" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="40" velocity="6"/>
  </joint>
  <joint name="r_hip_roll" type="revolute">
    <parent link="r_hip_yaw_link"/>
    <child link="r_hip_roll_link"/>
    <origin xyz="0 0 -0.04" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="60" velocity="6"/>
  </joint>
  <joint name="r_hip_pitch" type="revolute">
    <parent link="r_hip_roll_link"/>
    <child link="r_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.6" upper="0.6" effort="80" velocity="6"/>
  </joint>
  <joint name="r_knee" type="revolute">
    <parent link="r_thigh"/>
    <child link="r_shank"/>
    <origin xyz="0 0 -0.32" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="2.2" effort="80" velocity="6"/>
  </joint>
  <joint name="r_ankle_pitch" type="revolute">
    <parent link="r_shank"/>
    <child link="r_ankle_link"/>
    <origin xyz="0 0 -0.3" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.7" upper="0.7" effort="50" velocity="6"/>
  </joint>
  <joint name="r_ankle_roll" type="revolute">
    <parent link="r_ankle_link"/>
    <child link="r_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="30" velocity="6"/>
  </joint>
  <joint name="r_sole_mount" type="fixed">
    <parent link="r_foot"/>
    <child link="r_sole"/>
    <origin xyz="0 0 -0.06" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
  </joint>
  <!-- Arms with mimic joints (tests only): r_arm follows l_arm, r_hand follows l_arm (the chain r_hand = 2 · r_arm − 0.1 resolved; Pinocchio 4.1.0 reads no chains), r_slider follows l_slider. -->
  <link name="l_arm">
    <inertial>
      <origin xyz="0 0.02 -0.12" rpy="0.1 -0.2 0.3"/>
      <mass value="1.2"/>
      <inertia ixx="0.004" iyy="0.0045" izz="0.001" ixy="0.0001" ixz="0" iyz="-0.0002"/>
    </inertial>
  </link>
  <link name="r_arm">
    <inertial>
      <origin xyz="0 -0.02 -0.12" rpy="0.1 -0.2 0.3"/>
      <mass value="1.1"/>
      <inertia ixx="0.0038" iyy="0.004" izz="0.0012" ixy="0.0001" ixz="0" iyz="-0.0002"/>
    </inertial>
  </link>
  <link name="r_hand">
    <inertial>
      <origin xyz="0.03 0 -0.05" rpy="0.1 -0.2 0.3"/>
      <mass value="0.4"/>
      <inertia ixx="0.0005" iyy="0.0006" izz="0.0004" ixy="0.0001" ixz="0" iyz="-0.0002"/>
    </inertial>
  </link>
  <link name="l_slider">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0.1 -0.2 0.3"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" iyy="0.0002" izz="0.0001" ixy="0.0001" ixz="0" iyz="-0.0002"/>
    </inertial>
  </link>
  <link name="r_slider">
    <inertial>
      <origin xyz="0 0 0.02" rpy="0.1 -0.2 0.3"/>
      <mass value="0.3"/>
      <inertia ixx="0.0002" iyy="0.0002" izz="0.0001" ixy="0.0001" ixz="0" iyz="-0.0002"/>
    </inertial>
  </link>
  <joint name="l_arm_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="l_arm"/>
    <origin xyz="0 0.15 0.3" rpy="0.1 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="5"/>
  </joint>
  <joint name="r_arm_pitch" type="revolute">
    <parent link="pelvis"/>
    <child link="r_arm"/>
    <origin xyz="0 -0.15 0.3" rpy="-0.1 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="20" velocity="5"/>
    <mimic joint="l_arm_pitch" multiplier="-0.7" offset="0.2"/>
  </joint>
  <joint name="r_wrist" type="revolute">
    <parent link="r_arm"/>
    <child link="r_hand"/>
    <origin xyz="0 0 -0.25" rpy="0 0.3 0"/>
    <axis xyz="1 0 1"/>
    <limit lower="-2" upper="2" effort="20" velocity="5"/>
    <mimic joint="l_arm_pitch" multiplier="-1.4" offset="0.3"/>
  </joint>
  <joint name="l_slide" type="prismatic">
    <parent link="pelvis"/>
    <child link="l_slider"/>
    <origin xyz="0.1 0.05 0.2" rpy="0 0 0.5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="20" velocity="5"/>
  </joint>
  <joint name="r_slide" type="prismatic">
    <parent link="pelvis"/>
    <child link="r_slider"/>
    <origin xyz="0.1 -0.05 0.2" rpy="0 0 -0.5"/>
    <axis xyz="0.3 0 1"/>
    <limit lower="-2" upper="2" effort="20" velocity="5"/>
    <mimic joint="l_slide" multiplier="0.5" offset="0.01"/>
  </joint>
  <link name="r_fingertip"/>
  <joint name="r_fingertip_mount" type="fixed">
    <parent link="r_hand"/>
    <child link="r_fingertip"/>
    <origin xyz="0.02 0.01 -0.08" rpy="0.2 0.1 0"/>
  </joint>
</robot>
