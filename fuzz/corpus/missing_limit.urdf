<?xml version="1.0"?>
<robot name="missing_limit">
  <link name="base_link"/>
  <link name="a"/>
  <joint name="j1" type="revolute">
    <parent link="base_link"/><child link="a"/><axis xyz="0 0 1"/>
  </joint>
</robot>
