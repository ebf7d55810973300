<?xml version="1.0"?>
<robot name="floating_in_chain">
  <link name="base_link"/>
  <link name="torso"/>
  <link name="left_tool"/>
  <link name="right_tool"/>
  <link name="head"/>
  <joint name="float" type="floating">
    <parent link="base_link"/><child link="torso"/><origin xyz="0 0 1"/>
  </joint>
  <joint name="left" type="revolute">
    <parent link="torso"/><child link="left_tool"/><axis xyz="0 0 1"/>
    <origin xyz="0 0.2 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="right" type="revolute">
    <parent link="torso"/><child link="right_tool"/><axis xyz="0 0 1"/>
    <origin xyz="0 -0.2 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="neck" type="planar">
    <parent link="torso"/><child link="head"/><axis xyz="0 0 1"/>
    <limit effort="1" velocity="1"/>
  </joint>
</robot>
