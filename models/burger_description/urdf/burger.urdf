<?xml version="1.0"?>
<!-- models/burger/burger.urdf with visual meshes, laid out as a ROS description package
     (urdf/, meshes/): the body is an STL in millimetres named by package://, the tyres an OBJ
     named by a relative path. Collisions, masses and joints are burger.urdf's, so it drives the
     same. The meshes are our own shapes (scripts/make-burger-meshes.py), not ROBOTIS'. -->
<robot name="burger">
  <material name="body"><color rgba="0.20 0.45 0.85 1"/></material>
  <material name="dark"><color rgba="0.12 0.12 0.12 1"/></material>
  <material name="caster"><color rgba="0.6 0.6 0.6 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.032 0 0.062" rpy="0 0 0"/>
      <mass value="0.825"/>
      <inertia ixx="0.0031075" ixy="0" ixz="0" iyy="0.00306927" iyz="0" izz="0.00265678"/>
    </inertial>
    <visual>
      <origin xyz="-0.032 0 0.062" rpy="0 0 0"/>
      <geometry><mesh filename="package://burger_description/meshes/burger_base.stl" scale="0.001 0.001 0.001"/></geometry>
      <material name="body"/>
    </visual>
    <collision>
      <origin xyz="-0.032 0 0.062" rpy="0 0 0"/>
      <geometry><box size="0.138 0.14 0.16"/></geometry>
    </collision>
  </link>

  <joint name="wheel_left_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_left_link"/>
    <origin xyz="0 0.08 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_left_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0285"/>
      <inertia ixx="8.52863e-06" ixy="0" ixz="0" iyy="8.52863e-06" iyz="0" izz="1.55183e-05"/>
    </inertial>
    <visual>
      <geometry><mesh filename="../meshes/tire.obj" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/><spinning_friction value="0.0"/></contact>
  </link>

  <joint name="wheel_right_joint" type="continuous">
    <parent link="base_link"/>
    <child link="wheel_right_link"/>
    <origin xyz="0 -0.08 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
  </joint>
  <link name="wheel_right_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.0285"/>
      <inertia ixx="8.52863e-06" ixy="0" ixz="0" iyy="8.52863e-06" iyz="0" izz="1.55183e-05"/>
    </inertial>
    <visual>
      <geometry><mesh filename="../meshes/tire.obj" scale="0.001 0.001 0.001"/></geometry>
      <material name="dark"/>
    </visual>
    <collision>
      <geometry><cylinder radius="0.033" length="0.018"/></geometry>
    </collision>
    <contact><lateral_friction value="1.0"/><rolling_friction value="0.0"/><spinning_friction value="0.0"/></contact>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster_link"/>
    <origin xyz="-0.081 0 -0.024" rpy="0 0 0"/>
  </joint>
  <link name="caster_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.005"/>
      <inertia ixx="1.62e-07" ixy="0" ixz="0" iyy="1.62e-07" iyz="0" izz="1.62e-07"/>
    </inertial>
    <visual><geometry><sphere radius="0.009"/></geometry><material name="caster"/></visual>
    <collision><geometry><sphere radius="0.009"/></geometry></collision>
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/><spinning_friction value="0.0"/></contact>
  </link>
</robot>
