<?xml version="1.0"?>
<robot name="tiny_numbers">
  <link name="base_link"/>
  <link name="left_tool"/>
  <link name="right_tool"/>
  <joint name="left" type="revolute">
    <parent link="base_link"/><child link="left_tool"/><axis xyz="1e-200 1e-200 1e-200"/>
    <origin xyz="4.9e-324 -4.9e-324 0" rpy="1e-310 0 0"/>
    <limit lower="-1e-300" upper="1e-300" effort="1" velocity="1e-300"/>
  </joint>
  <joint name="right" type="prismatic">
    <parent link="base_link"/><child link="right_tool"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0" effort="0" velocity="-0"/>
  </joint>
</robot>
