"""The solvers from Python: bit for bit with the C++ step, the forms of step(), run(), errors."""

import math
import re

import numpy as np
import pytest

import eacik
from conftest import STEPS, read_csv, start

CONFIGS = {"recommended": eacik.SolverParams.recommended, "paper": eacik.SolverParams.paper}
METHODS = {"eac": eacik.EacIk, "znn": eacik.ZnnIk, "dls": eacik.DlsIk}


def inputs(i, dt=1e-3):
    t = i * dt
    qb, qbd = eacik.paper.torso(t)
    return qb, qbd, eacik.paper.section4(0, t), eacik.paper.section4(1, t)


def check_row(row, out, status):
    assert int(row[0]) == int(status) == int(out.status)
    assert int(row[1]) == out.diagnostics.substeps
    got = np.concatenate([out.command_position, out.command_velocity, out.ik_position, out.diagnostics.eps])
    assert np.array_equal(got, row[2:]), np.max(np.abs(got - row[2:]))


@pytest.mark.parametrize("config", CONFIGS)
@pytest.mark.parametrize("method", METHODS)
def test_step_equals_cpp_bit_for_bit(model, topo, cpp_reference, config, method):
    rows = read_csv(cpp_reference / f"steps_{config}_{method}.csv")
    assert rows.shape == (STEPS, 2 + 3 * 16 + 3)
    ik = METHODS[method](model, topo, CONFIGS[config]())
    assert ik.method == method
    start(ik)
    out = ik.make_output()
    for i in range(STEPS):
        qb, qbd, left, right = inputs(i)
        if i % 2 == 0:  # the array forms: (position, rotation) pair with a (linear, angular) twist
            o = ik.step(qb, qbd, (left.position, left.rotation), (right.position, right.rotation),
                        (left.linear_velocity, left.angular_velocity),
                        np.concatenate([right.linear_velocity, right.angular_velocity]))
        else:  # PoseReference objects into a reused Output
            o = ik.step(qb, qbd, left, right, out=out)
            assert o is out
        check_row(rows[i], o, o.status)
    assert not np.array_equal(rows[0, 2:18], rows[-1, 2:18])  # the path moved the joints


@pytest.mark.parametrize("method", ["eac", "znn", "dls", "sync"])
@pytest.mark.parametrize("orientation", ["rotation_vector", "euler"])
def test_every_method_and_convention_equals_cpp(model, topo, cpp_reference, method, orientation):
    """Every law with either orientation convention (the precompiled instances), bit for bit."""
    euler = orientation == "euler"
    rows = read_csv(cpp_reference / f"steps_recommended_{method}{'_euler' if euler else ''}.csv")
    o = eacik.Orientation.EulerZYX if euler else eacik.Orientation.RotationVector
    ik = eacik.make_solver(method, model, topo, eacik.SolverParams.recommended(), orientation=o)
    assert ik.method == method
    start(ik)
    res = ik.run(**eacik.paper.section4_path(np.arange(STEPS) * 1e-3))
    got = np.hstack([res.command_position, res.command_velocity, res.ik_position, res.eps])
    assert np.array_equal(res.status, rows[:, 0].astype(np.uint8))
    assert np.array_equal(got, rows[:, 2:]), np.max(np.abs(got - rows[:, 2:]))


def test_the_conventions_differ(cpp_reference):
    """The Euler ZYX runs are not the rotation-vector ones (the orientation reaches the solver)."""
    for method in ["eac", "znn", "dls", "sync"]:
        rv = read_csv(cpp_reference / f"steps_recommended_{method}.csv")
        zyx = read_csv(cpp_reference / f"steps_recommended_{method}_euler.csv")
        assert not np.array_equal(rv[:, 2:], zyx[:, 2:]), method


@pytest.mark.parametrize("method", METHODS)
def test_input_output_objects_and_run_equal_cpp(model, topo, cpp_reference, method):
    rows = read_csv(cpp_reference / f"steps_recommended_{method}.csv")
    ik = eacik.make_solver(method, model, topo)
    start(ik)
    inp, out = ik.make_input(), ik.make_output()
    half = STEPS // 2
    for i in range(half):
        qb, qbd, left, right = inputs(i)
        inp.torso_position[:] = qb
        inp.torso_velocity = qbd
        inp.left = left
        inp.right.position[:] = right.position
        inp.right.rotation[:] = right.rotation
        inp.right.linear_velocity[:] = right.linear_velocity
        inp.right.angular_velocity[:] = right.angular_velocity
        check_row(rows[i], out, ik.step(inp, out))
    # The rest in one call, continuing from the solver's state.
    path = eacik.paper.section4_path(np.arange(half, STEPS) * 1e-3)
    res = ik.run(**path)
    got = np.hstack([res.command_position, res.command_velocity, res.ik_position, res.eps])
    assert np.array_equal(res.status, rows[half:, 0].astype(np.uint8))
    assert np.array_equal(res.substeps, rows[half:, 1].astype(np.int32))
    assert np.array_equal(got, rows[half:, 2:])


def test_run_equals_step_loop(model, topo):
    t = np.arange(300) * 1e-3
    path = eacik.paper.section4_path(t)
    a, b = eacik.EacIk(model, topo), eacik.EacIk(model, topo)
    start(a)
    start(b)
    res = a.run(**path)
    for i in range(len(t)):
        o = b.step(path["torso_position"][i], path["torso_velocity"][i],
                   (path["left_position"][i], path["left_rotation"][i]),
                   (path["right_position"][i], path["right_rotation"][i]),
                   (path["left_linear_velocity"][i], path["left_angular_velocity"][i]),
                   (path["right_linear_velocity"][i], path["right_angular_velocity"][i]))
        d = o.diagnostics
        assert np.array_equal(res.command_position[i], o.command_position)
        assert np.array_equal(res.ik_velocity[i], o.ik_velocity)
        assert np.array_equal(res.e1[i], d.e1) and np.array_equal(res.e12[i], d.e12)
        assert np.array_equal(res.lambda_[i], d.lambda_) and np.array_equal(res.cost[i], d.cost)
        assert res.min_eigenvalue[i] == d.min_eigenvalue and res.task_scale[i] == d.task_scale
        assert eacik.StepStatus(int(res.status[i])) == o.status
    assert res.command_position.shape == (300, 16) and res.eps.shape == (300, 3)


def test_run_into_an_earlier_result(model, topo):
    path = eacik.paper.section4_path(np.arange(200) * 1e-3)
    a, b = eacik.DlsIk(model, topo), eacik.DlsIk(model, topo)
    start(a)
    start(b)
    fresh = a.run(**path)
    reused = b.run(**path)
    keep = reused.command_position
    start(b)
    again = b.run(**path, out=reused)
    assert again is reused and again.command_position is keep  # written in place
    for name in ("command_position", "ik_velocity", "e12", "eps", "min_eigenvalue", "substeps",
                 "status", "input_fault"):
        assert np.array_equal(getattr(fresh, name), getattr(again, name)), name
    with pytest.raises(ValueError, match=r"out: a RunResult of shape \(100, 16\) expected, got \(200, 16\)"):
        b.run(**eacik.paper.section4_path(np.arange(100) * 1e-3), out=reused)
    with pytest.raises(TypeError, match="out: expected a RunResult"):
        b.run(**path, out=b.make_output())


def test_step_call_forms_and_argument_errors(model, topo):
    ik = eacik.EacIk(model, topo)
    start(ik)
    qb, qbd, left, right = inputs(0)
    state = ik.position
    ref = ik.step(qb, qbd, left, right)
    ik.reset(state[:8], state[8:])
    kw = ik.step(torso_velocity=qbd, right=right, left=left, torso_position=qb, out=ik.make_output())
    assert np.array_equal(ref.command_position, kw.command_position)
    inp, out = ik.make_input(), ik.make_output()
    inp.torso_position, inp.torso_velocity, inp.left, inp.right = qb, qbd, left, right
    ik.reset(state[:8], state[8:])
    assert ik.step(output=out, input=inp) == ref.status
    assert np.array_equal(out.command_position, ref.command_position)
    with pytest.raises(TypeError, match="missing argument 'right'"):
        ik.step(qb, qbd, left)
    with pytest.raises(TypeError, match="multiple values for argument 'left'"):
        ik.step(qb, qbd, left, right, left=left)
    with pytest.raises(TypeError, match="unexpected keyword"):
        ik.step(qb, qbd, left, right, outt=out)
    with pytest.raises(TypeError, match="at most 8 positional"):
        ik.step(qb, qbd, left, right, None, None, None, out, None)
    with pytest.raises(TypeError, match="out: expected an Output"):
        ik.step(qb, qbd, left, right, out=inp)
    with pytest.raises(TypeError, match="output: expected an Output"):
        ik.step(inp, inp)
    with pytest.raises(TypeError, match="'output' missing"):
        ik.step(inp)
    assert "step(self, input: Input, output: Output)" in eacik.Solver.step.__doc__
    # Input's fields: checked on assignment, views on reading.
    with pytest.raises(TypeError, match="left: expected a PoseReference, got int"):
        inp.left = 3
    with pytest.raises(ValueError, match=r"torso_velocity: expected shape \(3,\), got \(4,\)"):
        inp.torso_velocity = np.zeros(4)
    with pytest.raises(AttributeError, match="cannot be deleted"):
        del inp.right
    view = inp.torso_position
    inp.torso_position = qb[::-1].copy()
    assert np.array_equal(view, qb[::-1]) and "(nb,)" in type(inp).torso_position.__doc__
    inp.right.position[0] += 1.0  # a view into the Input
    assert inp.right.position[0] == right.position[0] + 1.0
    # Strided float64 views are read through their strides, not misread.
    wide = np.zeros((3, 2))
    wide[:, 0] = qb
    ik.reset(state[:8], state[8:])
    o = ik.step(wide[:, 0], qbd, (left.position, np.asfortranarray(left.rotation)), right,
                (left.linear_velocity, left.angular_velocity))
    assert np.array_equal(o.command_position, ref.command_position)
    big = np.asarray(qb, dtype=">f8")  # non-native byte order: converted
    ik.reset(state[:8], state[8:])
    assert np.array_equal(ik.step(big, qbd, left, right).command_position, ref.command_position)


def test_returned_outputs_are_never_shared_while_held(model, topo):
    ik = eacik.ZnnIk(model, topo)
    start(ik)
    kept, views, diags = [], [], []
    for i in range(6):
        o = ik.step(*inputs(i))
        if i % 2 == 0:
            kept.append((o, o.command_position.copy()))
        views.append((o.command_velocity, o.command_velocity.copy()))  # a view holds its Output
        diags.append((o.diagnostics, o.diagnostics.eps.copy()))
        ik.step(*inputs(i))  # its result dropped at once: free to be written again
    for o, value in kept:
        assert np.array_equal(o.command_position, value)
    for view, value in views:
        assert np.array_equal(view, value)
    for d, value in diags:
        assert np.array_equal(d.eps, value)
    assert len({id(o) for o, _ in kept}) == len(kept)


def test_four_by_four_pose_and_conversions(model, topo):
    ik = eacik.EacIk(model, topo)
    start(ik)
    qb, qbd, left, right = inputs(0)
    ref = ik.step(qb, qbd, left, right).command_position.copy()
    for convert in (lambda x: x.astype(np.float32).astype(np.float64), lambda x: x):
        start(ik)
        T_left, T_right = left.matrix(), right.matrix()
        twist_l = np.concatenate([left.linear_velocity, left.angular_velocity])
        twist_r = np.concatenate([right.linear_velocity, right.angular_velocity])
        # Fortran-ordered and strided arrays are read as the same values.
        o = ik.step(list(qb), np.asfortranarray(qbd), np.asfortranarray(convert(T_left)), convert(T_right),
                    np.repeat(twist_l, 2)[::2], twist_r)
        if convert(T_left) is T_left:
            assert np.array_equal(o.command_position, ref)
    start(ik)
    o32 = ik.step(qb.astype(np.float32), qbd.astype(np.float32), (left.position.astype(np.float32), left.rotation),
                  right)
    start(ik)
    o64 = ik.step(qb.astype(np.float32).astype(float), qbd.astype(np.float32).astype(float),
                  (left.position.astype(np.float32).astype(float), left.rotation), right)
    assert np.array_equal(o32.command_position, o64.command_position)


def test_nan_and_bad_rotation_are_rejected_input(model, topo):
    ik = eacik.EacIk(model, topo)
    start(ik)
    qb, qbd, left, right = inputs(0)
    held = ik.step(qb, qbd, left, right).command_position.copy()
    bad = eacik.PoseReference(left.position, left.rotation, left.linear_velocity, left.angular_velocity)
    bad.position[1] = math.nan
    o = ik.step(qb, qbd, bad, right)
    assert o.status == eacik.StepStatus.RejectedInput
    assert o.diagnostics.input_fault == eacik.InputFault.LeftPosition == o.input_fault
    assert eacik.to_string(o.input_fault) == "left reference position: non-finite or above input_limit"
    assert eacik.to_string(o.status) == "rejected_input"
    assert o.diagnostics.flags.bad_input
    assert np.array_equal(o.command_position, held) and np.all(o.command_velocity == 0)
    T = right.matrix()
    T[0, 1] = math.inf
    o = ik.step(qb, qbd, left, T)
    assert o.input_fault == eacik.InputFault.RightRotation
    o = ik.step(qb * math.nan, qbd, left, right)
    assert o.input_fault == eacik.InputFault.TorsoPosition
    o = ik.step(qb, qbd, left, right, secondary=np.full(16, math.nan))
    assert o.input_fault == eacik.InputFault.Secondary
    o = ik.step(qb, qbd, left, right.matrix(), right_twist=np.array([0, 0, 0, 0, math.nan, 0]))
    assert o.input_fault == eacik.InputFault.RightAngularVelocity
    assert np.all(np.isfinite(o.command_position))
    o = ik.step(qb, qbd, left, right)
    assert o.status != eacik.StepStatus.RejectedInput and o.input_fault == getattr(eacik.InputFault, "None")
    # In run(): one bad row is rejected, the others stepped.
    path = eacik.paper.section4_path(np.arange(1, 11) * 1e-3)
    path["left_rotation"][4, 2, 2] = math.nan
    res = ik.run(**path)
    assert res.status[4] == int(eacik.StepStatus.RejectedInput)
    assert res.input_fault[4] == int(eacik.InputFault.LeftRotation)
    assert np.all(res.status[[0, 1, 2, 3, 5, 6]] != int(eacik.StepStatus.RejectedInput))
    assert np.all(np.isfinite(res.command_position))


def test_wrong_shapes_and_dtypes_raise(model, topo):
    ik = eacik.ZnnIk(model, topo)
    start(ik)
    qb, qbd, left, right = inputs(0)
    with pytest.raises(ValueError, match=r"torso_position: expected shape \(3,\), got \(4,\)"):
        ik.step(np.zeros(4), qbd, left, right)
    with pytest.raises(ValueError, match=r"left position: expected shape \(3,\), got \(2,\)"):
        ik.step(qb, qbd, (left.position[:2], left.rotation), right)
    with pytest.raises(ValueError, match=r"right rotation: expected shape \(3, 3\), got \(9,\)"):
        ik.step(qb, qbd, left, (right.position, right.rotation.ravel()))
    with pytest.raises(ValueError, match=r"right: expected a 4x4 matrix .* got shape \(3, 4\)"):
        ik.step(qb, qbd, left, right.matrix()[:3])
    with pytest.raises(ValueError, match="bottom row"):
        T = left.matrix()
        T[3, 0] = 1
        ik.step(qb, qbd, T, right)
    with pytest.raises(ValueError, match=r"left twist: expected shape \(6,\), got \(3,\)"):
        ik.step(qb, qbd, left.matrix(), right, np.zeros(3))
    with pytest.raises(ValueError, match="own twist"):
        ik.step(qb, qbd, left, right, np.zeros(6))
    with pytest.raises(ValueError, match=r"secondary: expected shape \(16,\)"):
        ik.step(qb, qbd, left, right, secondary=np.zeros(15))
    with pytest.raises(TypeError, match="complex"):
        ik.step(qb.astype(np.complex128), qbd, left, right)
    with pytest.raises(TypeError, match="None"):
        ik.step(None, qbd, left, right)
    with pytest.raises(TypeError, match="object"):
        ik.step(np.array([1.0, None, 2.0], dtype=object), qbd, left, right)
    path = eacik.paper.section4_path(np.arange(5) * 1e-3)
    with pytest.raises(ValueError, match=r"left_rotation: expected shape \(5, 3, 3\), got \(4, 3, 3\)"):
        ik.run(**{**path, "left_rotation": path["left_rotation"][:4]})
    with pytest.raises(ValueError, match=r"torso_position: expected shape \(T, 3\)"):
        ik.run(**{**path, "torso_position": path["torso_position"][0]})
    with pytest.raises(ValueError, match=r"q_left: expected shape \(8,\)"):
        ik.reset(np.zeros(7), np.zeros(8))
    # An Input or Output of other sizes is refused by the step itself.
    last = model.joint(topo.arm_names(model, 0)[-1])
    locked = eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool",
                                          locked_joints={last.name: 0.5 * (last.lower + last.upper)})
    small = eacik.ZnnIk(model, locked)
    assert small.num_joints == 15
    assert ik.step(ik.make_input(), small.make_output()) == eacik.StepStatus.RejectedInput
    o = small.make_output()
    ik.step(ik.make_input(), o)
    assert o.input_fault == eacik.InputFault.OutputSize


def test_outputs_are_read_only_views(model, topo):
    ik = eacik.DlsIk(model, topo)
    start(ik)
    qb, qbd, left, right = inputs(0)
    o = ik.step(qb, qbd, left, right)
    with pytest.raises(ValueError):
        o.command_position[0] = 1.0
    keep = o.diagnostics.eps
    del o
    assert keep.shape == (3,) and np.all(np.isfinite(keep))  # the view keeps its Output alive


def test_parameters(model, topo):
    p = eacik.SolverParams()
    r = eacik.SolverParams.recommended()
    q = eacik.SolverParams.paper()
    assert p.task.gamma == r.task.gamma == 100.0
    assert p.integration.scheme == eacik.Integrator.Euler
    assert q.integration.scheme == eacik.Integrator.AdamsBashforthMoulton
    assert q.eac.inverse == eacik.ReducedInverse.MinimumNorm and p.eac.inverse == eacik.ReducedInverse.TaskWeighted
    assert p.limits.saturate_in_solve and q.limits.saturate_in_solve
    assert q.secondary.feedforward is False and q.znn.block_diagonal is False
    assert p.dls.mode == eacik.DampingMode.Adaptive and p.znn.activation == eacik.Activation.Linear
    assert p.recovery.keep_relative and "keep_relative=True" in repr(p.recovery)
    p.task.gamma = 20.0  # nested fields write through
    assert p.task.gamma == 20.0 and eacik.SolverParams().task.gamma == 100.0
    c = p.copy()
    c.task.gamma = 30.0
    assert p.task.gamma == 20.0
    assert "gamma=20.0" in repr(p)
    ik = eacik.EacIk(model, topo, p)
    assert ik.params.task.gamma == 20.0


@pytest.mark.parametrize("field, value, message", [
    ("task.gamma", -1.0, "SolverParams::task.gamma = -1: must be positive and finite"),
    ("dt", 2.0, "SolverParams::dt = 2: must be at most 1 s"),
    ("limits.max_joint_speed", 0.0, "SolverParams::limits.max_joint_speed = 0: must be positive"),
    ("eac.singular_threshold", math.nan, "SolverParams::eac.singular_threshold = nan: must be positive and finite"),
    ("dls.damping", -1.0, "SolverParams::dls.damping = -1"),
])
def test_bad_parameters_raise_parameter_error(model, topo, field, value, message):
    p = eacik.SolverParams()
    obj = p
    *path, last = field.split(".")
    for name in path:
        obj = getattr(obj, name)
    setattr(obj, last, value)
    cls = eacik.DlsIk if field.startswith("dls") else eacik.EacIk
    with pytest.raises(eacik.ParameterError) as e:
        cls(model, topo, p)
    assert str(e.value).startswith(message)
    assert isinstance(e.value, ValueError)
    if not field.startswith(("eac", "dls")):
        with pytest.raises(eacik.ParameterError, match=re.escape(message.split(": ")[0])):
            p.validate()


def test_reset_and_posture_errors(model, topo):
    ik = eacik.EacIk(model, topo)
    q = eacik.paper.comfort_posture()
    bad = q.copy()
    bad[0] = ik.upper_limit[0] + 1.0
    with pytest.raises(eacik.ParameterError):
        ik.reset(bad[:8], bad[8:])
    with pytest.raises(eacik.ParameterError):
        ik.set_posture(bad)
    ik.reset(q[:8], q[8:])
    assert np.array_equal(ik.position, q)


def test_solver_interface(model, topo):
    for name, cls in METHODS.items():
        s = eacik.make_solver(name, model, topo)
        assert type(s) is cls and isinstance(s, eacik.Solver) and s.method == name
    assert type(eacik.make_solver(eacik.Method.Dls, model, topo)) is eacik.DlsIk
    sync = eacik.make_solver("sync", model, topo)
    assert type(sync) is eacik.SyncIk and sync.method == "sync"
    assert type(eacik.make_solver(eacik.Method.Sync, model, topo)) is eacik.SyncIk
    with pytest.raises(ValueError, match="expected 'eac', 'znn', 'dls' or 'sync'"):
        eacik.make_solver("nope", model, topo)
    ik = eacik.EacIk(model, topo, orientation=eacik.Orientation.EulerZYX)
    assert ik.method == "eac" and ik.num_joints == 16 and ik.nb == 3
    assert len(ik.joint_names) == 16 and len(ik.torso_names) == 3
    assert np.all(ik.lower_limit < ik.upper_limit) and np.all(ik.speed_limit > 0)
    assert ik.kinematics.na(0) == 8


def test_sync_params_and_step(model, topo):
    p = eacik.SolverParams()
    assert p.sync.mode == eacik.SyncMode.Strict and p.sync.relative_weight == 10.0
    p.sync.mode = eacik.SyncMode.Weighted
    p.sync.relative_weight = 3.0
    ik = eacik.SyncIk(model, topo, p)
    assert ik.params.sync.mode == eacik.SyncMode.Weighted and ik.params.sync.relative_weight == 3.0
    bad = eacik.SolverParams()
    bad.sync.relative_weight = -1.0
    with pytest.raises(eacik.ParameterError, match="sync.relative_weight"):
        eacik.SyncIk(model, topo, bad)
    # At rest on its own poses, the priority holds them.
    q = eacik.paper.comfort_posture()
    ik.set_posture(q)
    ik.reset(q[:8], q[8:])
    left, right = ik.kinematics.forward(np.zeros(3), q[:8], q[8:])
    out = ik.step(np.zeros(3), np.zeros(3), (left.position, left.rotation),
                  (right.position, right.rotation))
    assert out.status == eacik.StepStatus.Ok
    assert np.max(np.abs(out.ik_position - q)) < 1e-9


def test_static_solve(model, topo):
    ik = eacik.EacIk(model, topo)
    res = start(ik)
    assert res.converged and res.message == "" and max(res.error) <= 1e-10 and res.iterations > 0
    kin = eacik.Kinematics(model, topo)
    qb, _ = eacik.paper.torso(0.0)
    left, _ = kin.forward(qb, res.q_left, res.q_right)
    np.testing.assert_allclose(left.position, eacik.paper.section4(0, 0.0).position, atol=1e-9)
    free = eacik.solve_static(kin, eacik.SolverParams(), qb, eacik.paper.section4(0, 0.0).matrix(),
                              eacik.paper.section4(1, 0.0), eacik.paper.comfort_posture()[:8],
                              eacik.paper.comfort_posture()[8:])
    assert np.array_equal(free.q_left, res.q_left)
    far = eacik.PoseReference(position=[5.0, 0.0, 0.0])
    miss = ik.solve_static(qb, far, far, res.q_left, res.q_right, eacik.StaticSolveOptions(max_iterations=20))
    assert not miss.converged and miss.message
