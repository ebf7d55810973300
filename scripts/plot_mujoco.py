#!/usr/bin/python3
"""Plots the closed-loop MuJoCo results (mujoco_closed_loop's CSV files) into docs/img/mujoco_*.png
and writes their tables (Markdown, as in docs/results.md) to <results>/tables.md.

Usage: scripts/plot_mujoco.py [results/mujoco] [docs/img]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

METHODS = ["eac_paper", "eac_recommended", "znn", "dls", "znn_recommended"]
HELD_METHODS = METHODS + ["sync_strict"]  # the relative pose first: the held box only
LABELS = {"eac_paper": "EAC-IK paper", "eac_recommended": "EAC-IK recommended",
          "znn": "ZNN paper", "dls": "DLS paper", "znn_recommended": "ZNN recommended",
          "sync_strict": "relative first, strict"}
COLORS = {"eac_paper": "C0", "eac_recommended": "C1", "znn": "C2", "dls": "C3",
          "znn_recommended": "C4", "sync_strict": "C5"}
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
    fig, axes = plt.subplots(3, 3, figsize=(11, 7.5), sharex="col")
    for j, path in enumerate(PATHS):
        for m in METHODS:
            s = series(src, path, m, False, True, "55")
            axes[0, j].semilogy(s["t"], 0.5 * (s["e1p"] + s["e2p"]), color=COLORS[m],
                                lw=0.8, label=LABELS[m])
            axes[1, j].semilogy(s["t"], s["dev"], color=COLORS[m], lw=0.8)
            axes[2, j].semilogy(s["t"], s["q_err"], color=COLORS[m], lw=0.8)
        axes[0, j].set_title(path)
        axes[2, j].set_xlabel("t [s]")
    axes[0, 0].set_ylabel("hand vs reference [m]")
    axes[1, 0].set_ylabel("hand vs kinematic\nprediction [m]")
    axes[2, 0].set_ylabel("max |q - q_c| [rad]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle("Simulated hands (position error, mean of both hands; deviation from the forward "
                 "kinematics at the command, worse hand) and joints; shaped commands, SNR 55 dB",
                 fontsize=9)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, "mujoco_hands_error.png"), dpi=90)
    plt.close(fig)


def internal_force(src, dst):
    fig, axes = plt.subplots(2, 2, figsize=(10, 5.5), sharex=True)
    for j, snr in enumerate(["inf", "55"]):
        for m in HELD_METHODS:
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
    axes[0].set_ylabel("RMS over arm joints of d(tau)/dt [N m/s]")
    axes[0].legend(fontsize=7)
    x = np.arange(len(METHODS))
    for k, (col, title) in enumerate((("tau_rate_rms", "arm torque rate RMS [N m/s]"),
                                      ("tau_rms", "arm torque RMS [N m]"))):
        ax = axes[k + 1]
        for shaped, off, hatch in (("1", -0.2, ""), ("0", 0.2, "//")):
            vals = [float(next(r[col] for r in table if r["path"] == "section4"
                               and r["method"] == m and r["held"] == "0" and r["shaper"] == shaped))
                    for m in METHODS]
            ax.bar(x + off, vals, 0.4, color=[COLORS[m] for m in METHODS], hatch=hatch,
                   edgecolor="k", lw=0.5, label="shaped" if shaped == "1" else "unshaped")
        ax.set_xticks(x)
        ax.set_xticklabels([LABELS[m].replace(" recommended", "\nrecommended")
                            .replace(" paper", "\npaper") for m in METHODS], fontsize=7)
        ax.set_title(title + ", Section 4, SNR 55 dB", fontsize=9)
        if col == "tau_rate_rms":
            ax.set_yscale("log")
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(dst, "mujoco_shaper_effort.png"), dpi=90)
    plt.close(fig)


def tables(src):
    rows = list(csv.DictReader(open(os.path.join(src, "table.csv"))))

    def get(path, m, held, snr, shaped):
        return next(r for r in rows if r["path"] == path and r["method"] == m
                    and r["held"] == held and r["snr"] == snr and r["shaper"] == shaped)

    def f(x, scale=1.0, digits=2):
        return "%.*f" % (digits, float(x) * scale)

    out = ["Free hands, shaped commands, SNR 55 dB (errors in mm and mrad):", "",
           "| path | method | hand pos. mean / max | hand ori. mean / max | vs prediction mean / "
           "max (bound) | joint mean / max [mrad] | arm τ RMS [N m] | τ max [N m] (joint) | "
           "arm τ̇ RMS [N m/s] | saturated periods |",
           "|---|---|---|---|---|---|---|---|---|---|"]
    for path in PATHS:
        for m in METHODS:
            r = get(path, m, "0", "55", "1")
            row = ("| %s | %s | %s / %s | %s / %s | %s / %s (%s) | %s / %s | %s | %s (%s) | %.0f "
                   "| %s |")
            out.append(row % (
                path, m, f(r["e_pos_mean"], 1e3), f(r["e_pos_max"], 1e3),
                f(r["e_ang_mean"], 1e3), f(r["e_ang_max"], 1e3), f(r["dev_mean"], 1e3),
                f(r["dev_max"], 1e3), f(r["dev_bound"], 1e3), f(r["q_err_mean"], 1e3),
                f(r["q_err_max"], 1e3, 1), f(r["tau_rms"]),
                f(r["tau_max"], 1, 1), r["tau_max_joint"], float(r["tau_rate_rms"]),
                r["sat_periods"]))
    out += ["", "Shaper off (the IK state θ, θ̇ sent to the servos) against on, SNR 55 dB:",
            "",
            "| path | method | arm τ̇ RMS [N m/s] on / off | arm τ RMS [N m] on / off | τ max [N m] "
            "on / off | saturated periods on / off (joint, off) | vs prediction max [mm] on / off "
            "(bound) | hand pos. mean [mm] on / off |",
            "|---|---|---|---|---|---|---|---|"]
    for path in PATHS:
        for m in METHODS:
            a, b = get(path, m, "0", "55", "1"), get(path, m, "0", "55", "0")
            out.append("| %s | %s | %.0f / %.0f | %s / %s | %s / %s | %s / %s (%s) | %s / %s (%s) "
                       "| %s / %s |" % (
                           path, m, float(a["tau_rate_rms"]), float(b["tau_rate_rms"]),
                           f(a["tau_rms"]), f(b["tau_rms"]), f(a["tau_max"], 1, 1),
                           f(b["tau_max"], 1, 1), a["sat_periods"], b["sat_periods"],
                           b["sat_joint"] or "-", f(a["dev_max"], 1e3), f(b["dev_max"], 1e3),
                           f(a["dev_bound"], 1e3), f(a["e_pos_mean"], 1e3),
                           f(b["e_pos_mean"], 1e3)))
    out += ["", "Held box, transport:", "",
            "| run | method | internal force mean / max [N] | internal torque mean / max [N m] | "
            "hand pos. mean / max [mm] | vs prediction mean / max [mm] | arm τ̇ RMS [N m/s] | "
            "saturated periods |",
            "|---|---|---|---|---|---|---|---|"]
    for label, snr, shaped in (("shaped, no noise", "inf", "1"), ("shaped, SNR 55 dB", "55", "1"),
                               ("unshaped, SNR 55 dB", "55", "0")):
        for m in HELD_METHODS:
            r = get("transport", m, "1", snr, shaped)
            out.append("| %s | %s | %s / %s | %s / %s | %s / %s | %s / %s | %.0f | %s |" % (
                label, m, f(r["f_int_mean"]), f(r["f_int_max"], 1, 1), f(r["t_int_mean"], 1, 3),
                f(r["t_int_max"], 1, 2), f(r["e_pos_mean"], 1e3), f(r["e_pos_max"], 1e3),
                f(r["dev_mean"], 1e3), f(r["dev_max"], 1e3), float(r["tau_rate_rms"]),
                r["sat_periods"]))
    with open(os.path.join(src, "tables.md"), "w") as fh:
        fh.write("\n".join(out) + "\n")


def main():
    src = sys.argv[1] if len(sys.argv) > 1 else "results/mujoco"
    dst = sys.argv[2] if len(sys.argv) > 2 else "docs/img"
    os.makedirs(dst, exist_ok=True)
    hands_error(src, dst)
    internal_force(src, dst)
    shaper_effort(src, dst)
    tables(src)
    print("wrote %s/mujoco_hands_error.png, mujoco_internal_force.png, mujoco_shaper_effort.png, "
          "%s/tables.md" % (dst, src))


if __name__ == "__main__":
    main()
