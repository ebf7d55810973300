"""Loads the shipped URDF, brings both hands onto poses with the static solve, prints the joints.

Usage: PYTHONPATH=build/python /usr/bin/python3 examples/python/static_pose.py
"""

import pathlib

import numpy as np

import eacik


def rpy(roll, pitch, yaw):
    """R = Rz(yaw) Ry(pitch) Rx(roll)."""
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


root = pathlib.Path(__file__).resolve().parents[2]
model = eacik.load_urdf(root / "models" / "humanoid_upper_body_22dof.urdf")
topo = eacik.make_dual_arm_topology(model, "base_link", "left_tool", "right_tool")
ik = eacik.EacIk(model, topo)

torso = np.zeros(ik.nb)
# The Section 4 start poses: in front of the shoulders, palms turned by roll pi/6.
left = (np.array([0.55, 0.57, 0.45]), rpy(np.pi / 6, 0.0, 0.0))  # (position [m], rotation)
right = np.eye(4)                                                # or a 4x4 pose
right[:3, :3] = rpy(np.pi / 6, 0.0, 0.0)
right[:3, 3] = [0.55, -0.57, 0.45]
start = eacik.paper.comfort_posture()

res = ik.solve_static(torso, left, right, start[:8], start[8:])
print(f"converged: {res.converged} in {res.iterations} iterations, errors {res.error[0]:.1e}, {res.error[1]:.1e}"
      + (f" ({res.message})" if res.message else ""))
for name, q in zip(ik.joint_names, np.concatenate([res.q_left, res.q_right])):
    print(f"  {name:24s} {q:+.6f} rad")
tips = ik.kinematics.forward(torso, res.q_left, res.q_right)
print("left hand at", np.round(tips[0].position, 6), " right hand at", np.round(tips[1].position, 6))
