"""The paper's Section 4 simulation from Python: every method along the dual-arm path, plotted.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/section4.py [--duration 40] [--out DIR]
"""

import argparse
import pathlib

import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np

import eacik

ROOT = pathlib.Path(__file__).resolve().parents[2]
parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--duration", type=float, default=40.0, help="path length [s]")
parser.add_argument("--out", type=pathlib.Path, default=pathlib.Path("."), help="where section4.png goes")
args = parser.parse_args()

model = eacik.load_urdf(ROOT / "models" / "humanoid_upper_body_22dof.urdf")
topo = eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool")
kin, dt = eacik.Kinematics(model, topo), 1e-3
t = np.arange(int(round(args.duration / dt))) * dt
path = eacik.paper.section4_path(t)
after = eacik.paper.section4_path(t + dt)  # step() at t commands t + dt: measure there
posture = eacik.paper.comfort_posture()
methods = {"EAC-IK (paper)": ("eac", eacik.SolverParams.paper()), "EAC-IK": ("eac", eacik.SolverParams()),
           "ZNN": ("znn", eacik.SolverParams.paper()), "DLS": ("dls", eacik.SolverParams.paper())}

fig, axes = plt.subplots(3, 1, sharex=True, figsize=(8, 8))
for label, (method, params) in methods.items():
    ik = eacik.make_solver(method, model, topo, params)
    ik.set_posture(posture)
    start = ik.solve_static(path["torso_position"][0], eacik.paper.section4(0, 0.0), eacik.paper.section4(1, 0.0),
                            posture[:8], posture[8:])
    ik.reset(start.q_left, start.q_right)
    res = ik.run(**path)  # the whole path in C++
    err = np.zeros((len(t), 2))  # position error of each hand at the command [m]
    for i in range(0, len(t), 10):
        q = res.command_position[i]
        tips = kin.forward(after["torso_position"][i], q[:8], q[8:])
        err[i] = [np.linalg.norm(tips[k].position - after[f"{s}_position"][i]) for k, s in enumerate(("left", "right"))]
    n = np.bincount(res.status, minlength=4)
    print(f"{label:15s} mean |e1| {err[::10, 0].mean():.3e} m, |e2| {err[::10, 1].mean():.3e} m, "
          f"ok/limited/degraded/rejected {n[0]}/{n[1]}/{n[2]}/{n[3]}")
    axes[0].semilogy(t[::10], err[::10, 0], label=label)
    axes[1].semilogy(t[::10], err[::10, 1], label=label)
    axes[2].semilogy(t[::10], np.maximum(res.eps[::10, 2], 1e-16), label=label)
for ax, name in zip(axes, ("left hand |p error| [m]", "right hand |p error| [m]", "eps3 (at the IK state) [w]")):
    ax.set(ylabel=name)
    ax.grid(True, which="both", alpha=0.3)
axes[0].legend()
axes[2].set(xlabel="t [s]")
fig.tight_layout()
fig.savefig(args.out / "section4.png", dpi=120)
print(f"wrote {args.out / 'section4.png'}")
