<?xml version="1.0"?>
<!-- A fixed-base test arm for tests/urdf_loader.rs: revolute (shoulder_yaw, shoulder_pitch, wrist
     without <limit>), continuous (elbow, axis not normalised), prismatic (slide, oblique axis), a
     fixed tool with an inertia and a massless fixed tip. Inertial origins carry rpy rotations.
     Joints are listed out of tree order on purpose. -->
<robot name="test_arm">
  <link name="base">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="shoulder">
    <inertial>
      <origin xyz="0 0 0.15" rpy="0.3 0 0"/>
      <mass value="1.2"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.012"/>
    </inertial>
  </link>
  <link name="upper_arm">
    <inertial>
      <origin xyz="0.2 0 0" rpy="0 0.5 0.2"/>
      <mass value="0.8"/>
      <inertia ixx="0.004" ixy="0.0005" ixz="0.0002" iyy="0.03" iyz="-0.0001" izz="0.031"/>
    </inertial>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0.15 0.01 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="wrist_link">
    <inertial>
      <origin xyz="0.02 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.0004" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/>
    </inertial>
  </link>
  <link name="carriage">
    <inertial>
      <mass value="0.25"/>
      <inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0002"/>
    </inertial>
  </link>
  <link name="tool">
    <inertial>
      <origin xyz="0 0 0.03" rpy="0.2 0 0"/>
      <mass value="0.2"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0001"/>
    </inertial>
  </link>
  <link name="tip"/>

  <joint name="tool_mount" type="fixed">
    <parent link="carriage"/>
    <child link="tool"/>
    <origin xyz="0.05 0 0.02" rpy="0 1.5707963267948966 0"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <origin xyz="0.4 0 0" rpy="0.1 0.2 -0.3"/>
    <axis xyz="0 2 0"/>
    <limit effort="20" velocity="3"/>
  </joint>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="base"/>
    <child link="shoulder"/>
    <origin xyz="0 0 0.1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="2"/>
  </joint>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="shoulder"/>
    <child link="upper_arm"/>
    <origin xyz="0 0 0.3" rpy="0 0 1.5707963267948966"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2" upper="2" effort="40" velocity="2.5"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="tool"/>
    <child link="tip"/>
    <origin xyz="0 0 0.08"/>
  </joint>
  <joint name="wrist" type="revolute">
    <parent link="forearm"/>
    <child link="wrist_link"/>
    <origin xyz="0.3 0 0"/>
  </joint>
  <joint name="slide" type="prismatic">
    <parent link="wrist_link"/>
    <child link="carriage"/>
    <origin xyz="0.05 0 0"/>
    <axis xyz="1 1 0"/>
    <limit lower="0" upper="0.1" effort="100" velocity="0.5"/>
  </joint>
</robot>
