<?xml version="1.0"?>
<robot name="inverted_limits">
  <link name="base_link"/>
  <link name="a"/>
  <joint name="j1" type="prismatic">
    <parent link="base_link"/><child link="a"/><axis xyz="1 0 0"/>
    <limit lower="0.5" upper="-0.5" effort="1" velocity="1"/>
  </joint>
</robot>
