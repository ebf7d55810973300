<?xml version="1.0"?>
<robot name="loop_detached">
  <link name="base_link"/>
  <link name="left_tool"/>
  <link name="right_tool"/>
  <link name="c"/>
  <link name="d"/>
  <joint name="jl" type="continuous"><parent link="base_link"/><child link="left_tool"/></joint>
  <joint name="jr" type="continuous"><parent link="base_link"/><child link="right_tool"/></joint>
  <joint name="cd" type="fixed"><parent link="c"/><child link="d"/></joint>
  <joint name="dc" type="fixed"><parent link="d"/><child link="c"/></joint>
</robot>
