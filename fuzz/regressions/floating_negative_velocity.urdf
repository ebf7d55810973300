<robot name="r"><link name="r"/><link name="a"/><joint name="j" type="floating"><parent link="r"/><child link="a"/><limit effort="0" velocity="-1"/></joint></robot>
