<robot name="r"><link name="r"/><link name="a"/><joint name="j" type="planar"><parent link="r"/><child link="a"/><limit effort="0" velocity="0"/></joint></robot>
