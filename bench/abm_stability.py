#!/usr/bin/env python3
"""Why the paper's integrator needs two kinematics passes per period: the Adams-Bashforth 5 /
Adams-Moulton 5 pair of solver.hpp on the test equation y' = lambda y, run for 3 s at h = 1 ms.
PECE (predict, evaluate, correct, evaluate: two evaluations per step) against PEC (one
evaluation per step, the history holding the predicted slopes). EAC-IK's closed loop is
V' = -k V, so h*lambda = -k*dt = -0.15 for the paper's k = 150 and dt = 1 ms.
Usage: abm_stability.py"""

AB = [[1], [3 / 2, -1 / 2], [23 / 12, -16 / 12, 5 / 12], [55 / 24, -59 / 24, 37 / 24, -9 / 24],
      [1901 / 720, -2774 / 720, 2616 / 720, -1274 / 720, 251 / 720]]
AM = [[1], [1 / 2, 1 / 2], [5 / 12, 8 / 12, -1 / 12], [9 / 24, 19 / 24, -5 / 24, 1 / 24],
      [251 / 720, 646 / 720, -264 / 720, 106 / 720, -19 / 720]]


def run(hl, pece, steps=3000):
    """|y| after `steps` steps from y = 1 (orders ramp up while the history fills)."""
    y, hist = 1.0, []
    for _ in range(steps):
        if pece or not hist:
            hist = ([hl * y] + hist)[:5]  # evaluation at the corrected point
        p = len(hist)
        y_star = y + sum(c * f for c, f in zip(AB[p - 1], hist))
        f_star = hl * y_star  # evaluation at the predicted point
        q = min(p + 1, 5)
        y = y + AM[q - 1][0] * f_star + sum(c * f for c, f in zip(AM[q - 1][1:], hist))
        if not pece:
            hist = ([f_star] + hist)[:5]
        if abs(y) > 1e100:
            return float("inf")
    return abs(y)


if __name__ == "__main__":
    print("h*lambda   |y| after 3000 steps: PECE (2 evaluations)   PEC (1 evaluation)")
    for hl in (-0.05, -0.10, -0.15, -0.30, -0.50, -1.00):
        print(f"{hl:8.2f}   {run(hl, True):12.3g}   {run(hl, False):12.3g}")
