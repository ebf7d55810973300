<?xml version="1.0"?>
<robot name="mimic_unknown">
  <link name="base_link"/>
  <link name="l"/>
  <link name="r"/>
  <joint name="jl" type="revolute">
    <parent link="base_link"/><child link="l"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <joint name="jr" type="revolute">
    <parent link="base_link"/><child link="r"/><axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
    <mimic joint="nowhere" multiplier="2" offset="0.1"/>
  </joint>
</robot>
