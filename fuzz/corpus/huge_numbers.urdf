<?xml version="1.0"?>
<robot name="huge_numbers">
  <link name="base_link"/>
  <link name="s"/>
  <link name="left_tool"/>
  <link name="right_tool"/>
  <joint name="torso" type="revolute">
    <parent link="base_link"/><child link="s"/><axis xyz="3e100 -1e100 1e-300"/>
    <origin xyz="1e300 -1e300 1e-300" rpy="1e300 -1e300 3e200"/>
    <limit lower="-1.7976931348623157e308" upper="1.7976931348623157e308" effort="1e308" velocity="1e308"/>
  </joint>
  <joint name="left" type="prismatic">
    <parent link="s"/><child link="left_tool"/><axis xyz="0 1e-5 0"/>
    <limit lower="-1e300" upper="1e300" effort="1" velocity="4.9e-324"/>
  </joint>
  <joint name="right" type="continuous">
    <parent link="s"/><child link="right_tool"/><axis xyz="0 0 -1e10"/>
    <origin xyz="-1e300 0 0" rpy="0 1.5707963267948966 0"/>
    <limit effort="1e308" velocity="1.7976931348623157e308"/>
  </joint>
</robot>
