<robot name="m"><link name="b"/><link name="l"/><link name="r"/>
<joint name="jl" type="continuous"><parent link="b"/><child link="l"/></joint>
<joint name="jr" type="prismatic"><parent link="b"/><child link="r"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
</robot>
