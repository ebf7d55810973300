<?xml version="1.0"?>
<robot name="unknown_type">
  <link name="base_link"/>
  <link name="a"/>
  <joint name="j1" type="spherical">
    <parent link="base_link"/><child link="a"/><axis xyz="0 0 1"/>
  </joint>
</robot>
