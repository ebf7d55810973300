<?xml version="1.0"?>
<robot name="self_parented">
  <link name="base_link"/>
  <link name="a"/>
  <joint name="j_ok" type="revolute">
    <parent link="base_link"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="j_self" type="revolute">
    <parent link="a"/><child link="a"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>
