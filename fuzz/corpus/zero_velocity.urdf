<?xml version="1.0"?>
<robot name="zero_velocity">
  <link name="base_link"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="a"/><axis xyz="0 1 0"/>
    <limit lower="-1" upper="1" effort="1" velocity="0"/>
  </joint>
  <joint name="j2" type="continuous">
    <parent link="base_link"/><child link="b"/><axis xyz="0 1 0"/>
    <limit effort="1" velocity="-2"/>
  </joint>
</robot>
