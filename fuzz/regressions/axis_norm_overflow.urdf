<robot name="r"><link name="r"/><link name="a"/><joint name="j" type="continuous"><parent link="r"/><child link="a"/><axis xyz="1e155 0 0"/></joint></robot>
