"""Fixtures of the eacik Python tests: the shipped model and the C++ reference run."""

import os
import pathlib
import subprocess

import numpy as np
import pytest

import eacik

ROOT = pathlib.Path(__file__).resolve().parents[2]
MODEL_DIR = pathlib.Path(os.environ.get("EACIK_MODEL_DIR", ROOT / "models"))
URDF = MODEL_DIR / "humanoid_upper_body_22dof.urdf"
STEPS = 2000  # the Section 4 path's first 2 s, compared bit for bit


def reference_program():
    """The C++ program the comparison runs (built by CMake with the tests)."""
    exe = os.environ.get("EACIK_PYTHON_REFERENCE")
    if exe:
        return pathlib.Path(exe)
    # From the build tree: <build>/python/eacik/_eacik*.so -> <build>/python/eacik_python_reference.
    return pathlib.Path(eacik.__file__).resolve().parents[1] / "eacik_python_reference"


@pytest.fixture(scope="session")
def urdf_path():
    return URDF


@pytest.fixture(scope="session")
def model():
    return eacik.load_urdf(URDF)


@pytest.fixture(scope="session")
def topo(model):
    return eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool")


@pytest.fixture(scope="session")
def cpp_reference(tmp_path_factory):
    """Directory of the C++ program's CSV files (17 significant digits: exact as read back)."""
    exe = reference_program()
    if not exe.exists():
        pytest.fail(f"{exe} not found: build the target eacik_python_reference (EACIK_BUILD_TESTS=ON)")
    out = tmp_path_factory.mktemp("cpp")
    subprocess.run([str(exe), str(URDF), str(out), str(STEPS)], check=True)
    return out


def read_csv(path):
    return np.array([[float(x) for x in line.split(",")] for line in path.read_text().splitlines()])


def start(solver):
    """Static solve onto the Section 4 path at t = 0 from the comfort posture, then reset (as the C++)."""
    posture = eacik.paper.comfort_posture()
    solver.set_posture(posture)
    qb, _ = eacik.paper.torso(0.0)
    res = solver.solve_static(qb, eacik.paper.section4(0, 0.0), eacik.paper.section4(1, 0.0), posture[:8], posture[8:])
    assert res.converged, res.message
    solver.reset(res.q_left, res.q_right)
    return res
