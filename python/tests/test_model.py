"""Model, topology and their errors."""

import math

import numpy as np
import pytest

import eacik


def test_model_joints(model):
    assert model.num_joints == len(model.joints) == len(model.joint_names)
    j = model.joints[0]
    assert isinstance(j.type, eacik.JointType)
    assert j.lower <= j.upper and j.velocity_limit > 0
    assert j.axis.shape == (3,) and math.isclose(np.linalg.norm(j.axis), 1.0)
    assert model.joint(j.name).name == j.name
    assert model.find_joint("no such joint") == -1
    with pytest.raises(KeyError):
        model.joint("no such joint")


def test_load_from_string_and_path(urdf_path, model):
    m = eacik.load_urdf_string(urdf_path.read_text())
    assert m.joint_names == model.joint_names
    assert eacik.load_urdf(str(urdf_path)).num_joints == model.num_joints


def test_mimic_is_read():
    text = """<robot name="r"><link name="a"/><link name="b"/><link name="c"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="2" effort="1"/></joint>
    <joint name="j2" type="revolute"><parent link="b"/><child link="c"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="2" effort="1"/><mimic joint="j1" multiplier="0.5" offset="0.1"/></joint>
    </robot>"""
    m = eacik.load_urdf_string(text)
    assert m.joint("j1").mimic is None
    mimic = m.joint("j2").mimic
    assert (mimic.joint, mimic.multiplier, mimic.offset) == ("j1", 0.5, 0.1)


def test_bad_urdf_is_model_error_with_its_message():
    with pytest.raises(eacik.ModelError, match=r"line 1, column 1: text before the root element"):
        eacik.load_urdf_string("this is not xml")
    assert issubclass(eacik.ModelError, ValueError)
    with pytest.raises(eacik.ModelError, match="no_such_file.urdf"):
        eacik.load_urdf("/nonexistent/no_such_file.urdf")
    bad_limit = """<robot name="r"><link name="a"/><link name="b"/>
    <joint name="j1" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="1" upper="-1" velocity="2" effort="1"/></joint></robot>"""
    with pytest.raises(eacik.ModelError, match="j1"):
        eacik.load_urdf_string(bad_limit)


def test_topology(model, topo):
    assert topo.nb == 3 and topo.na(0) == 8 and topo.na(1) == 8
    assert topo.tip_links == ["left_tool", "right_tool"] or tuple(topo.tip_links) == ("left_tool", "right_tool")
    names = topo.torso_names(model)
    assert len(names) == 3
    last = model.joint(topo.arm_names(model, 0)[-1])
    locked = eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool",
                                          locked_joints={last.name: 0.5 * (last.lower + last.upper)})
    assert locked.na(0) == 7 and locked.na(1) == 8
    with pytest.raises(IndexError):
        topo.na(2)


def test_topology_errors(model):
    with pytest.raises(eacik.ModelError, match="no_such_link"):
        eacik.make_dual_arm_topology(model, "base_link", "no_such_link", "right_tool")
    with pytest.raises(eacik.ModelError, match="nope"):
        eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool", locked_joints={"nope": 0.0})
