"""The cost of stepping from Python against the C++ loop, side by side (medians).

  PYTHONPATH=build/python /usr/bin/python3 -P python/bench_step.py [--steps 2000] [--repeats 15]

EAC-IK (recommended parameters, run-time sizes) along the first --steps periods of the Section 4
path, references precomputed, from the static solve at t = 0. The C++ loop is
eacik_python_reference --bench (built with EACIK_BUILD_TESTS), the loop that Solver.run() wraps.
Per step: run() (new result arrays, or out= an earlier result), and the Python loop of step() in
its three forms; the overhead of a form is its time per step less that of the C++ run made just
before it (pairs of runs milliseconds apart). run() is paired with the C++ loop that keeps every
period's outputs in the layout of run()'s arrays (allocated once), and also shown against the bare
loop, which keeps nothing.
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


reused = ik.run(**path)


def run_into():
    ik.run(**path, out=reused)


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


class CppLoop:
    """The C++ loop in a process of its own, one run per request, each printed at once."""

    def __init__(self):
        self.proc = subprocess.Popen([str(args.reference), "--bench", str(urdf), str(T), "0"],
                                     stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)

    def per_step(self, keep=False):
        self.proc.stdin.write("keep\n" if keep else "\n")
        self.proc.stdin.flush()
        return float(self.proc.stdout.readline())

    def close(self):
        self.proc.stdin.close()
        self.proc.wait()


if not args.reference.exists():
    sys.exit(f"{args.reference} not found: build the target eacik_python_reference")
forms = (("run() (C++ loop inside), new arrays", run_form), ("run(out=) into an earlier result", run_into),
         ("step(arrays) -> new Output", step_new),
         ("step(PoseReference, out=Output)", step_out), ("step(Input, Output), fields set", step_io))
# Paired: every Python run is preceded by a C++ run of the same path, milliseconds before it, so
# that a drift of the machine's speed (up to 2x within seconds on this VM) hits both alike. Medians
# of the Python times, of the C++ times, and of the pairs' differences and ratios.
cpp_loop = CppLoop()
cpp, cpp_keep, pairs, bare = [], [], {name: [] for name, _ in forms}, {name: [] for name, _ in forms}
for _ in range(args.repeats):
    for name, fn in forms:
        keeps = name.startswith("run")
        c = cpp_loop.per_step(keep=keeps)
        (cpp_keep if keeps else cpp).append(c)
        t = per_step(fn)
        pairs[name].append((t, c))
        if keeps:  # run() against the bare loop too, for the cost of keeping the outputs
            bare[name].append((t, cpp_loop.per_step()))
cpp_loop.close()
print(f"EAC-IK, Section 4 path, {T} steps, {args.repeats} rounds of paired runs, medians per step:")
print(f"  C++ loop                                   {np.median(cpp) * 1e6:8.2f} us")
print(f"  C++ loop keeping the outputs as run() does {np.median(cpp_keep) * 1e6:8.2f} us")


def show(name, p, against):
    t, c = np.array(p).T
    print(f"  {name:42s} {np.median(t) * 1e6:8.2f} us   overhead {np.median(t - c) * 1e6:+6.2f} us "
          f"({np.median(t / c - 1) * 100:+5.1f} %) over the {against}")


for name, _ in forms:
    show(name, pairs[name], "loop keeping the outputs" if name.startswith("run") else "C++ loop")
for name, _ in forms:
    if bare[name]:
        show(name, bare[name], "bare C++ loop")
