<?xml version="1.0"?>
<!-- Pioneer-3DX-class differential-drive robot, from published figures (see README.md).
     Base frame: origin at the axle midpoint, x forward, z up. The right wheel's axis is mirrored
     (0 -1 0), as many robot descriptions write it; the base's centre of mass sits behind and above
     the link frame (inertial origin away from the link frame). -->
<robot name="pioneer">
  <material name="red"><color rgba="0.78 0.10 0.10 1"/></material>
  <material name="tyre"><color rgba="0.10 0.10 0.10 1"/></material>
  <material name="grey"><color rgba="0.55 0.55 0.55 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="-0.040 0 0.070" rpy="0 0 0"/>
      <mass value="7.6"/>
      <inertia ixx="0.0633333" ixy="0" ixz="0" iyy="0.13224" iyz="0" izz="0.154533"/>
    </inertial>
    <visual>
      <origin xyz="-0.040 0 0.085" rpy="0 0 0"/>
      <geometry><box size="0.42 0.26 0.18"/></geometry>
      <material name="red"/>
    </visual>
    <collision>
      <origin xyz="-0.040 0 0.085" rpy="0 0 0"/>
      <geometry><box size="0.42 0.26 0.18"/></geometry>
    </collision>
  </link>

  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.165 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>
  <link name="left_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00128032" ixy="0" ixz="0" iyy="0.00128032" iyz="0" izz="0.00237656"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
      <material name="tyre"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </collision>
  </link>

  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.165 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
  </joint>
  <link name="right_wheel">
    <inertial>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00128032" ixy="0" ixz="0" iyy="0.00128032" iyz="0" izz="0.00237656"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
      <material name="tyre"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.047"/></geometry>
    </collision>
  </link>
  <joint name="caster_joint" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="-0.200 0 -0.0575" rpy="0 0 0"/>
  </joint>
  <link name="caster">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.000256" ixy="0" ixz="0" iyy="0.000256" iyz="0" izz="0.000256"/>
    </inertial>
    <visual><geometry><sphere radius="0.040"/></geometry><material name="grey"/></visual>
    <collision><geometry><sphere radius="0.040"/></geometry></collision>
    <contact><lateral_friction value="0.0"/><rolling_friction value="0.0"/><spinning_friction value="0.0"/></contact>
  </link>
</robot>
