<?xml version="1.0"?>
<robot name="valid_dual_arm">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="world"/>
  <link name="base_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
    <visual><geometry><box size="0.3 0.3 0.1"/></geometry><material name="grey"/></visual>
    <collision><geometry><cylinder radius="0.1" length="0.5"/></geometry></collision>
  </link>
  <link name="torso_lift"/>
  <link name="torso_yaw"/>
  <link name="chest"/>
  <link name="head"/>
  <link name="l1"/><link name="l2"/><link name="l3"/><link name="left_tool"/>
  <link name="r1"/><link name="r2"/><link name="r3"/><link name="right_tool"/>
  <link name="finger_a"/><link name="finger_b"/>
  <joint name="world_fix" type="fixed"><parent link="world"/><child link="base_link"/></joint>
  <joint name="torso_lift_joint" type="prismatic">
    <parent link="base_link"/><child link="torso_lift"/><origin xyz="0 0 0.4"/>
    <axis xyz="0 0 1"/><limit lower="0" upper="0.3" effort="100" velocity="0.2"/>
  </joint>
  <joint name="torso_yaw_joint" type="revolute">
    <parent link="torso_lift"/><child link="torso_yaw"/><origin xyz="0 0 0.1" rpy="0 0 0.3"/>
    <axis xyz="0 0 1"/><limit lower="-2.6" upper="2.6" effort="50" velocity="1.5"/>
  </joint>
  <joint name="chest_fix" type="fixed">
    <parent link="torso_yaw"/><child link="chest"/><origin xyz="0.02 0 0.3" rpy="0.1 0 0"/>
  </joint>
  <joint name="neck" type="continuous">
    <parent link="chest"/><child link="head"/><origin xyz="0 0 0.2"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="l_j1" type="revolute">
    <parent link="chest"/><child link="l1"/><origin xyz="0 0.2 0" rpy="-1.5707963 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="1" effort="20" velocity="2"/>
  </joint>
  <joint name="l_j2" type="revolute">
    <parent link="l1"/><child link="l2"/><origin xyz="0 0 0.25"/>
    <axis xyz="0.6 0.8 0"/><limit lower="-1.5" upper="1.5" effort="20" velocity="2"/>
  </joint>
  <joint name="l_j3" type="continuous">
    <parent link="l2"/><child link="l3"/><origin xyz="0 0 0.25"/><axis xyz="0 0 -1"/>
    <limit effort="10" velocity="3"/>
  </joint>
  <joint name="l_tool_fix" type="fixed">
    <parent link="l3"/><child link="left_tool"/><origin xyz="0 0 0.1" rpy="0 1.5707963 0"/>
  </joint>
  <joint name="r_j1" type="revolute">
    <parent link="chest"/><child link="r1"/><origin xyz="0 -0.2 0" rpy="1.5707963 0 0"/>
    <axis xyz="0 1 0"/><limit lower="-3" upper="1" effort="20" velocity="2"/>
  </joint>
  <joint name="r_j2" type="revolute">
    <parent link="r1"/><child link="r2"/><origin xyz="0 0 0.25"/>
    <axis xyz="1 0 0"/><limit lower="-1.5" upper="1.5" effort="20" velocity="2"/>
  </joint>
  <joint name="r_j3" type="prismatic">
    <parent link="r2"/><child link="r3"/><origin xyz="0 0 0.25"/><axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="0.1" effort="10" velocity="0.5"/>
  </joint>
  <joint name="r_tool_fix" type="fixed">
    <parent link="r3"/><child link="right_tool"/><origin xyz="0 0 0.1"/>
  </joint>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="right_tool"/><child link="finger_a"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="5" velocity="0.1"/>
  </joint>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="right_tool"/><child link="finger_b"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="5" velocity="0.1"/>
    <mimic joint="finger_a_joint" multiplier="1" offset="0"/>
  </joint>
</robot>
