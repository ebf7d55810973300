"""The cost of stepping from Python against the C++ loop, side by side (medians).

  PYTHONPATH=build/python /usr/bin/python3 -P python/bench_step.py [--steps 2000] [--repeats 15]

EAC-IK (recommended parameters, run-time sizes) along the first --steps periods of the Section 4
path, references precomputed, from the static solve at t = 0. The C++ loop is
eacik_python_reference --bench (built with EACIK_BUILD_TESTS), the loop that Solver.run() wraps.
Per step: run(), and the Python loop of step() in its three forms; the overhead of a form is its
time per step less the C++ loop's, both taken in the same round (rounds interleave all of them).
"""

import argparse
import os
import pathlib
import subprocess
import sys
import time

import numpy as np

import eacik

parser = argparse.ArgumentParser(description="step() from Python against the C++ loop")
parser.add_argument("--steps", type=int, default=2000)
parser.add_argument("--repeats", type=int, default=15)
parser.add_argument("--reference", type=pathlib.Path,
                    default=pathlib.Path(eacik.__file__).resolve().parents[1] / "eacik_python_reference",
                    help="the C++ timing program")
args = parser.parse_args()

root = pathlib.Path(__file__).resolve().parents[1]
urdf = pathlib.Path(os.environ.get("EACIK_MODEL_DIR", root / "models")) / "humanoid_upper_body_22dof.urdf"
model = eacik.load_urdf(urdf)
topo = eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool")
ik = eacik.EacIk(model, topo)
posture = eacik.paper.comfort_posture()
ik.set_posture(posture)
path = eacik.paper.section4_path(np.arange(args.steps) * 1e-3)
first = ik.solve_static(path["torso_position"][0], eacik.paper.section4(0, 0.0), eacik.paper.section4(1, 0.0),
                        posture[:8], posture[8:])
T = args.steps
tp, tv = path["torso_position"], path["torso_velocity"]
poses = [[(path[f"{s}_position"][i], path[f"{s}_rotation"][i]) for i in range(T)] for s in ("left", "right")]
twists = [[(path[f"{s}_linear_velocity"][i], path[f"{s}_angular_velocity"][i]) for i in range(T)]
          for s in ("left", "right")]
refs = [[eacik.PoseReference(*poses[k][i], *twists[k][i]) for i in range(T)] for k in range(2)]
inp, out = ik.make_input(), ik.make_output()


def run_form():
    ik.run(**path)


def step_new():
    for i in range(T):
        ik.step(tp[i], tv[i], poses[0][i], poses[1][i], twists[0][i], twists[1][i])


def step_out():
    for i in range(T):
        ik.step(tp[i], tv[i], refs[0][i], refs[1][i], out=out)


def step_io():
    for i in range(T):
        inp.torso_position = tp[i]
        inp.torso_velocity = tv[i]
        inp.left = refs[0][i]
        inp.right = refs[1][i]
        ik.step(inp, out)


def per_step(fn):
    ik.reset(first.q_left, first.q_right)
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) / T


def cpp_per_step():
    out = subprocess.run([str(args.reference), "--bench", str(urdf), str(T), "3"], check=True,
                         capture_output=True, text=True).stdout
    return float(out)


if not args.reference.exists():
    sys.exit(f"{args.reference} not found: build the target eacik_python_reference")
forms = (("run() (C++ loop inside)", run_form), ("step(arrays) -> new Output", step_new),
         ("step(PoseReference, out=Output)", step_out), ("step(Input, Output), fields set", step_io))
# Interleaved: each round times the C++ loop (a median of 3 in its own process) and every Python
# form once, so that a drift of the machine's speed hits all of them alike; medians over rounds,
# and the median of the per-round differences for the overheads.
cpp, times = [], {name: [] for name, _ in forms}
for _ in range(args.repeats):
    cpp.append(cpp_per_step())
    for name, fn in forms:
        times[name].append(per_step(fn))
cpp = np.array(cpp)
print(f"EAC-IK, Section 4 path, {T} steps, {args.repeats} interleaved rounds, medians per step:")
print(f"  C++ loop                                   {np.median(cpp) * 1e6:8.2f} us")
for name, _ in forms:
    t = np.array(times[name])
    d = np.median(t - cpp)
    r = np.median(t / cpp - 1)
    print(f"  {name:42s} {np.median(t) * 1e6:8.2f} us   overhead {d * 1e6:+6.2f} us ({r * 100:+5.1f} %)")
