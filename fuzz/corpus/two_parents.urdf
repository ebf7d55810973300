<?xml version="1.0"?>
<robot name="two_parents">
  <link name="base_link"/>
  <link name="a"/>
  <link name="b"/>
  <joint name="j1" type="continuous"><parent link="base_link"/><child link="a"/></joint>
  <joint name="j2" type="continuous"><parent link="base_link"/><child link="b"/></joint>
  <joint name="j3" type="continuous"><parent link="a"/><child link="b"/></joint>
</robot>
