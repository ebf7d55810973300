#!/usr/bin/python3
"""Plots the held-object runs (held_object's series.csv) into docs/img/held_object_strain.png: the
object's strain (the hands' relative position error) per method over each case, and
docs/img/held_object_gamma.png from gamma.csv when it is there.

Usage: scripts/plot_held_object.py [results/held_object] [docs/img]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

CASES = ["transport", "joint_limit", "out_of_reach", "speed", "torso"]
METHODS = ["eac_paper", "eac_recommended", "sync_strict", "sync_strict_retreat", "znn",
           "znn_relative_weighted"]
LABELS = {"eac_paper": "EAC-IK, paper settings", "eac_recommended": "EAC-IK, recommended",
          "sync_strict": "relative first (strict, no retreat)",
          "sync_strict_retreat": "relative first (strict, with the retreat)",
          "znn": "ZNN, recommended settings",
          "znn_relative_weighted": "ZNN + weighted relative task (w = 10)"}


def main():
    results = sys.argv[1] if len(sys.argv) > 1 else "results/held_object"
    img = sys.argv[2] if len(sys.argv) > 2 else "docs/img"
    rows = list(csv.DictReader(open(os.path.join(results, "series.csv"))))
    fig, axes = plt.subplots(len(CASES), 1, figsize=(9, 2.3 * len(CASES)), sharex=True)
    for ax, case in zip(axes, CASES):
        for m in METHODS:
            sel = [r for r in rows if r["case"] == case and r["method"] == m]
            t = np.array([float(r["t"]) for r in sel])
            e = np.array([float(r["strain_p"]) for r in sel])
            ax.semilogy(t, np.maximum(e, 1e-9), label=LABELS[m], lw=1)
        ax.axhline(1e-3, color="k", ls=":", lw=0.8)
        ax.axvspan(0.2, 3.2, color="0.92", zorder=0)
        ax.set_ylabel(case + "\nstrain [m]")
        ax.set_ylim(1e-9, 1)
    axes[0].legend(fontsize=7, ncol=2, loc="upper right")
    axes[-1].set_xlabel("t [s] (grey: the excursion; dotted: 1 mm)")
    fig.suptitle("Held object: the hands' relative position error at the IK state")
    fig.tight_layout()
    fig.savefig(os.path.join(img, "held_object_strain.png"), dpi=110)
    gpath = os.path.join(results, "gamma.csv")
    if os.path.exists(gpath):
        g = [r for r in csv.DictReader(open(gpath)) if r["phase"] == "away"]
        fig, ax = plt.subplots(1, 2, figsize=(10, 3.5))
        for i, base in enumerate(["eac_paper", "eac_recommended"]):
            for case in CASES:
                sel = [r for r in g if r["method"] == base and r["case"] == case]
                x = [float(r["gamma"]) for r in sel]
                y = [float(r["strain_p_max"]) for r in sel]
                ax[i].loglog(x, y, "o-", label=case)
            ax[i].set_title(LABELS[base])
            ax[i].set_xlabel("gamma [1/w]")
            ax[i].set_ylabel("max strain in the excursion [m]")
        ax[0].legend(fontsize=7)
        fig.tight_layout()
        fig.savefig(os.path.join(img, "held_object_gamma.png"), dpi=110)


if __name__ == "__main__":
    main()
