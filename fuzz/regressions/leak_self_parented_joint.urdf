<robot name="r"><link name="r"/><link name="a"/><joint name="j" type="fixed"><parent link="a"/><child link="a"/></joint></robot>
