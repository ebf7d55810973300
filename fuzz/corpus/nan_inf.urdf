<?xml version="1.0"?>
<robot name="nan_inf">
  <link name="base_link"/>
  <link name="left_tool"/>
  <link name="right_tool"/>
  <joint name="left" type="revolute">
    <parent link="base_link"/><child link="left_tool"/><axis xyz="nan 0 1"/>
    <origin xyz="inf 0 -inf" rpy="nan 0 0"/>
    <limit lower="-inf" upper="inf" effort="1" velocity="nan"/>
  </joint>
  <joint name="right" type="revolute">
    <parent link="base_link"/><child link="right_tool"/><axis xyz="0 0 1"/>
    <origin xyz="1e999 0 0"/>
    <limit lower="NaN" upper="1" effort="1" velocity="Infinity"/>
  </joint>
</robot>
