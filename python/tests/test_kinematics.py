"""Kinematics: equal to the C++ kinematics bit for bit, Jacobians against finite differences."""

import numpy as np
import pytest

import eacik
from conftest import read_csv


def configuration(s):
    q = eacik.paper.comfort_posture() + 0.1 * s * np.array([1.0 if j % 2 == 0 else -1.0 for j in range(16)])
    return np.array([0.05 * s, -0.03 * s, 0.02 * s]), q


def test_equal_to_cpp(model, topo, cpp_reference):
    kin = eacik.Kinematics(model, topo)
    rows = read_csv(cpp_reference / "kinematics.csv")
    assert len(rows) == 5
    for row in rows:
        qb, q = configuration(int(row[0]))
        tips = kin.compute(qb, q[:8], q[8:])
        at = 1
        for tip in tips:
            # C++ writes column-major: Fortran order here.
            for value, size in ((tip.position, 3), (tip.rotation, 9), (tip.jacobian, 6 * 11)):
                expected = row[at:at + size]
                at += size
                assert np.array_equal(value.flatten(order="F"), expected)
        assert at == len(row)


def rotation_log(R):
    angle = np.arccos(np.clip((np.trace(R) - 1) / 2, -1, 1))
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    return w * (0.5 if angle < 1e-12 else angle / (2 * np.sin(angle)))


@pytest.mark.parametrize("s", [0, 2, 4])
def test_jacobian_matches_finite_differences(model, topo, s):
    kin = eacik.Kinematics(model, topo)
    qb, q = configuration(s)
    left, right = kin.compute(qb, q[:8], q[8:])
    assert left.jacobian.shape == (6, 11) and left.position.shape == (3,) and left.rotation.shape == (3, 3)
    h = 1e-6
    for arm, tip in ((0, left), (1, right)):
        x = np.concatenate([qb, q[8 * arm:8 * arm + 8]])
        numeric = np.zeros((6, 11))
        for c in range(11):
            poses = []
            for sign in (1, -1):
                y = x.copy()
                y[c] += sign * h
                ql, qr = (y[3:], q[8:]) if arm == 0 else (q[:8], y[3:])
                poses.append(kin.forward(y[:3], ql, qr)[arm])
            numeric[:3, c] = (poses[0].position - poses[1].position) / (2 * h)
            numeric[3:, c] = rotation_log(poses[0].rotation @ poses[1].rotation.T) / (2 * h)
        # Central differences: error O(h^2) plus rounding ~1e-16 / h.
        np.testing.assert_allclose(tip.jacobian, numeric, atol=1e-8, rtol=0)


def test_forward_and_limits(model, topo):
    kin = eacik.Kinematics(model, topo)
    qb, q = configuration(1)
    a = kin.forward(qb, q[:8], q[8:])
    b = kin.compute(qb, q[:8], q[8:])
    for x, y in zip(a, b):
        assert np.array_equal(x.position, y.position) and np.array_equal(x.rotation, y.rotation)
        assert np.array_equal(x.matrix()[:3, 3], y.position)
    assert kin.nb == 3 and kin.na(0) == kin.na(1) == 8
    assert len(kin.torso_names) == 3 and len(kin.arm_names(1)) == 8
    assert np.all(kin.arm_lower(0) < kin.arm_upper(0))
    assert kin.torso_velocity_limit.shape == (3,)


def test_shapes_and_dtypes(model, topo):
    kin = eacik.Kinematics(model, topo)
    qb, q = configuration(1)
    with pytest.raises(ValueError, match=r"q_left: expected shape \(8,\), got \(7,\)"):
        kin.compute(qb, q[:7], q[8:])
    with pytest.raises(ValueError, match=r"torso_position: expected shape \(3,\), got \(3, 1\)"):
        kin.compute(qb.reshape(3, 1), q[:8], q[8:])
    with pytest.raises(TypeError, match="complex"):
        kin.compute(qb.astype(complex), q[:8], q[8:])
    with pytest.raises(TypeError, match="real numbers"):
        kin.compute(qb > 0, q[:8], q[8:])
    with pytest.raises(TypeError):
        kin.compute(["a", "b", "c"], q[:8], q[8:])
    # Converted to float64: float32, integers, strided views, lists.
    ref = kin.forward(qb, q[:8], q[8:])[0].position
    strided = np.zeros(16)
    strided[::2] = q[:8]
    assert np.array_equal(kin.forward(list(qb), strided[::2], q[8:])[0].position, ref)
    q32 = q.astype(np.float32)
    assert np.array_equal(kin.forward(qb, q32[:8], q32[8:])[0].position,
                          kin.forward(qb, q32[:8].astype(float), q32[8:].astype(float))[0].position)
    assert np.array_equal(kin.forward(np.zeros(3, dtype=int), q[:8], q[8:])[0].position,
                          kin.forward(np.zeros(3), q[:8], q[8:])[0].position)
