#!/usr/bin/python3
"""Plots the closed-loop MuJoCo results (mujoco_closed_loop's CSV files) into docs/img/mujoco_*.png.

Usage: scripts/plot_mujoco.py [results/mujoco] [docs/img]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

METHODS = ["eac_paper", "eac_recommended", "znn", "dls"]
LABELS = {"eac_paper": "EAC-IK paper", "eac_recommended": "EAC-IK recommended",
          "znn": "ZNN", "dls": "DLS"}
COLORS = {"eac_paper": "C0", "eac_recommended": "C1", "znn": "C2", "dls": "C3"}
PATHS = ["section4", "circle", "transport"]


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def series(src, path, method, held, shaped, snr):
    name = "series_%s_%s_%s_%s_snr%s.csv" % (path, method, "held" if held else "free",
                                            "shaped" if shaped else "unshaped", snr)
    return read(os.path.join(src, name))


def hands_error(src, dst):
    fig, axes = plt.subplots(2, 3, figsize=(11, 5.5), sharex="col")
    for j, path in enumerate(PATHS):
        for m in METHODS:
            s = series(src, path, m, False, True, "55")
            axes[0, j].semilogy(s["t"], 0.5 * (s["e1p"] + s["e2p"]), color=COLORS[m],
                                lw=0.8, label=LABELS[m])
            axes[1, j].semilogy(s["t"], 0.5 * (s["e1a"] + s["e2a"]), color=COLORS[m], lw=0.8)
        axes[0, j].set_title(path)
        axes[1, j].set_xlabel("t [s]")
    axes[0, 0].set_ylabel("hand position error [m]")
    axes[1, 0].set_ylabel("hand orientation error [rad]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Simulated hands vs reference (mean of both hands; shaped commands, SNR 55 dB)",
                 fontsize=10)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, "mujoco_hands_error.png"), dpi=90)
    plt.close(fig)


def internal_force(src, dst):
    fig, axes = plt.subplots(2, 2, figsize=(10, 5.5), sharex=True)
    for j, snr in enumerate(["inf", "55"]):
        for m in METHODS:
            s = series(src, "transport", m, True, True, snr)
            axes[0, j].plot(s["t"], s["f_int"], color=COLORS[m], lw=0.8, label=LABELS[m])
            axes[1, j].plot(s["t"], s["t_int"], color=COLORS[m], lw=0.8)
        axes[0, j].set_title("held box, transport, %s" %
                             ("no noise" if snr == "inf" else "SNR %s dB" % snr))
        axes[1, j].set_xlabel("t [s]")
    axes[0, 0].set_ylabel("internal force [N]")
    axes[1, 0].set_ylabel("internal torque [N m]")
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, "mujoco_internal_force.png"), dpi=90)
    plt.close(fig)


def shaper_effort(src, dst):
    table = list(csv.DictReader(open(os.path.join(src, "table.csv"))))
    fig, axes = plt.subplots(1, 3, figsize=(12, 3.8))
    for shaped, style in ((False, ":"), (True, "-")):
        s = series(src, "section4", "eac_recommended", False, shaped, "55")
        axes[0].semilogy(s["t"], s["tau_rate_rms"], style, color="C1" if shaped else "0.4",
                         lw=0.8, label="shaped (theta_c)" if shaped else "unshaped (theta)")
    axes[0].set_title("EAC-IK recommended, Section 4, SNR 55 dB", fontsize=9)
    axes[0].set_xlabel("t [s]")
    axes[0].set_ylabel("RMS over joints of d(tau)/dt [N m/s]")
    axes[0].legend(fontsize=7)
    x = np.arange(len(METHODS))
    for k, (col, title) in enumerate((("tau_rate_rms", "torque rate RMS [N m/s]"),
                                      ("tau_rms", "torque RMS [N m]"))):
        ax = axes[k + 1]
        for shaped, off, hatch in (("1", -0.2, ""), ("0", 0.2, "//")):
            vals = [float(next(r[col] for r in table if r["path"] == "section4"
                               and r["method"] == m and r["held"] == "0" and r["shaper"] == shaped))
                    for m in METHODS]
            ax.bar(x + off, vals, 0.4, color=[COLORS[m] for m in METHODS], hatch=hatch,
                   edgecolor="k", lw=0.5, label="shaped" if shaped == "1" else "unshaped")
        ax.set_xticks(x)
        ax.set_xticklabels([LABELS[m] for m in METHODS], fontsize=7)
        ax.set_title(title + ", Section 4, SNR 55 dB", fontsize=9)
        if col == "tau_rate_rms":
            ax.set_yscale("log")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, "mujoco_shaper_effort.png"), dpi=90)
    plt.close(fig)


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "results/mujoco"
    dst = sys.argv[2] if len(sys.argv) > 2 else "docs/img"
    os.makedirs(dst, exist_ok=True)
    hands_error(src, dst)
    internal_force(src, dst)
    shaper_effort(src, dst)
    print("wrote %s/mujoco_hands_error.png, mujoco_internal_force.png, mujoco_shaper_effort.png"
          % dst)


if __name__ == "__main__":
    main()
