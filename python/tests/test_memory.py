"""No memory growth over 1e5 steps from Python."""

import os

import numpy as np

import eacik
from conftest import start


def resident_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")


def test_no_growth_over_1e5_steps(model, topo):
    ik = eacik.EacIk(model, topo)
    start(ik)
    qb, qbd = eacik.paper.torso(0.0)
    left, right = eacik.paper.section4(0, 0.0), eacik.paper.section4(1, 0.0)
    pl, Rl, pr, Rr = left.position.copy(), left.rotation.copy(), right.position.copy(), right.rotation.copy()
    nan_pose = (np.array([np.nan, 0.0, 0.0]), Rl)
    out = ik.make_output()

    def steps(n):
        for i in range(n):
            # Each form: new Outputs, a reused Output, rejected inputs, views taken and dropped.
            if i % 4 == 0:
                o = ik.step(qb, qbd, (pl, Rl), (pr, Rr))
            elif i % 4 == 1:
                o = ik.step(qb, qbd, left, right, out=out)
            elif i % 4 == 2:
                o = ik.step(qb, qbd, nan_pose, (pr, Rr))
            else:
                o = ik.step(qb, qbd, left.matrix(), right.matrix(), np.zeros(6), np.zeros(6))
            _ = o.diagnostics.eps[0] + o.command_position[0]

    steps(10_000)  # warm-up: allocator pools and caches settle
    before = resident_bytes()
    steps(100_000)
    growth = resident_bytes() - before
    # A leak of one Output per step (4 vectors of 16 doubles, ~600 B) would be ~60 MB here.
    assert growth < 1 << 20, f"resident memory grew by {growth} bytes over 1e5 steps"
