<?xml version="1.0"?>
<robot name="zero_axis">
  <link name="base_link"/>
  <link name="a"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="a"/><axis xyz="0 0 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
