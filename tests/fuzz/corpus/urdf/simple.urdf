<?xml version="1.0"?>
<robot name="simple">
  <link name="base_link">
    <inertial><origin xyz="0 0 0.03"/><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.0104"/></inertial>
    <collision><origin xyz="0 0 0.03"/><geometry><box size="0.2 0.15 0.05"/></geometry></collision>
    <contact><lateral_friction value="0.7"/><rolling_friction value="0.01"/></contact>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="left_wheel"/>
    <origin xyz="0 0.1 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="left_wheel">
    <inertial><mass value="0.1"/><inertia ixx="6.6e-05" ixy="0" ixz="0" iyy="6.6e-05" iyz="0" izz="0.000125"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="red"><color rgba="1 0 0 1"/></material></visual>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/><child link="right_wheel"/>
    <origin xyz="0 -0.1 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <link name="right_wheel">
    <inertial><mass value="0.1"/><inertia ixx="6.6e-05" ixy="0" ixz="0" iyy="6.6e-05" iyz="0" izz="0.000125"/></inertial>
    <collision><geometry><cylinder radius="0.05" length="0.02"/></geometry></collision>
  </link>
</robot>
