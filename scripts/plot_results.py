#!/usr/bin/python3
"""Figures of the reproduction (docs/results.md) from the CSV files the example programs write.

Usage: scripts/plot_results.py [RESULTS_DIR=results]  ->  RESULTS_DIR/figures/*.png
Needs matplotlib; without it, prints a message and exits 0.
"""
import csv
import os
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("plot_results.py: matplotlib is not installed; no figures made "
          "(apt-get install python3-matplotlib)")
    sys.exit(0)

METHODS = ["eac_paper", "eac_recommended", "znn", "dls", "znn_recommended"]
LABELS = {"eac_paper": "EAC-IK (paper: u = 0, ABM)", "eac_recommended": "EAC-IK (recommended)",
          "znn": "ZNN (paper: ABM, stacked, no posture)", "dls": "DLS (paper)",
          "znn_recommended": "ZNN (recommended: Euler, per-arm, same posture)"}
STYLE = {"eac_paper": "-", "eac_recommended": "-", "znn": "--", "dls": ":", "znn_recommended": "-."}


def read(path):
    """CSV as a dict of column -> list (floats where possible)."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    cols = {}
    for key in rows[0].keys() if rows else []:
        vals = [r[key] for r in rows]
        try:
            cols[key] = [float(v) for v in vals]
        except ValueError:
            cols[key] = vals
    return cols


def series(d):
    out = {}
    for m in METHODS:
        p = os.path.join(d, "series_%s.csv" % m)
        if os.path.exists(p):
            out[m] = read(p)
    return out


def save(fig, out, name):
    path = os.path.join(out, name)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print("wrote", path)


def paths_3d(s, hands, title, out, name, method="eac_recommended"):
    """End-effector paths vs references (Fig. 4a/b, 9a, 10a)."""
    fig = plt.figure(figsize=(5 * len(hands), 4.5))
    for i, h in enumerate(hands):
        ax = fig.add_subplot(1, len(hands), i + 1, projection="3d")
        d = s[method]
        ax.plot(d["p%sr_x" % h], d["p%sr_y" % h], d["p%sr_z" % h], "k-", lw=2.5, alpha=0.35,
                label="reference")
        for m, dm in s.items():
            ax.plot(dm["p%s_x" % h], dm["p%s_y" % h], dm["p%s_z" % h], STYLE[m], lw=0.8,
                    label=LABELS[m])
        ax.set_xlabel("x [m]")
        ax.set_ylabel("y [m]")
        ax.set_zlabel("z [m]")
        ax.set_title("%s hand" % ("left" if h == "1" else "right"))
        if i == 0:
            ax.legend(fontsize=7)
    fig.suptitle(title)
    save(fig, out, name)


def errors_time(s, title, out, name):
    """Pose errors over time per method (Fig. 4c/d) and eps3 (Fig. 4e)."""
    fig, axes = plt.subplots(2, 2, figsize=(11, 6.5), sharex=True)
    for ax, col, lab in zip(axes.flat, ["e1p", "e2p", "e1a", "e2a"],
                            ["|e1p| [m]", "|e2p| [m]", "|e1a| [rad]", "|e2a| [rad]"]):
        for m, d in s.items():
            ax.semilogy(d["t"], d[col], STYLE[m], lw=0.7, label=LABELS[m])
        ax.set_ylabel(lab)
        ax.grid(True, which="both", alpha=0.3)
    axes[1, 0].set_xlabel("t [s]")
    axes[1, 1].set_xlabel("t [s]")
    axes[0, 0].legend(fontsize=7)
    fig.suptitle(title)
    save(fig, out, name)


def eps3_time(s, title, out, name):
    fig, ax = plt.subplots(figsize=(8, 3.5))
    for m, d in s.items():
        ax.semilogy(d["t"], d["eps3"], STYLE[m], lw=0.7, label=LABELS[m])
    ax.set_xlabel("t [s]")
    ax.set_ylabel("eps3 = |E1 - E2|_M")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title(title)
    save(fig, out, name)


def joints(s, out, name, method="eac_recommended"):
    """Joint command trajectories (Fig. 5)."""
    d = s[method]
    fig, axes = plt.subplots(1, 2, figsize=(11, 4), sharey=True)
    for k, ax in enumerate(axes):
        for j in range(8):
            ax.plot(d["t"], d["q%d" % (8 * k + j + 1)], lw=0.8, label="joint %d" % (j + 1))
        ax.set_title("%s arm, %s, theta_c" % ("left" if k == 0 else "right", LABELS[method]))
        ax.set_xlabel("t [s]")
        ax.grid(True, alpha=0.3)
    axes[0].set_ylabel("joint command [rad]")
    axes[1].legend(fontsize=7, ncol=2)
    save(fig, out, name)


def sweep(path, param, out, name, xlog):
    """Fig. 6: mean errors vs SNR or gamma."""
    d = read(path)
    fig, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    methods = [m for m in METHODS if m in d["method"]]
    for ax, cols, lab in zip(axes, [("e1p", "e2p"), ("e1a", "e2a"), ("eps3",)],
                             ["position error [m]", "orientation error [rad]", "eps3"]):
        for m in methods:
            idx = [i for i, v in enumerate(d["method"]) if v == m]
            x = [d[param][i] for i in idx]
            for c, mk in zip(cols, ["o", "s"]):
                ax.plot(x, [d[c][i] for i in idx], STYLE[m] + mk, ms=4,
                        label="%s %s" % (LABELS[m], c))
        ax.set_yscale("log")
        if xlog:
            ax.set_xscale("log")
        ax.set_xlabel("SNR [dB]" if param == "snr" else "gamma")
        ax.set_ylabel(lab)
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=6)
    save(fig, out, name)


def drift(s, out, name):
    """Fig. 10: relative-pose drift of the hands during transport."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 3.8))
    for m, d in s.items():
        axes[0].semilogy(d["t"], d["rel_p"], STYLE[m], lw=0.7, label=LABELS[m])
        axes[1].semilogy(d["t"], d["rel_a"], STYLE[m], lw=0.7, label=LABELS[m])
    axes[0].set_ylabel("|p1 - p2 - (p1r - p2r)| [m]")
    axes[1].set_ylabel("relative orientation error [rad]")
    for ax in axes:
        ax.set_xlabel("t [s]")
        ax.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize=7)
    save(fig, out, name)


def main():
    res = sys.argv[1] if len(sys.argv) > 1 else "results"
    out = os.path.join(res, "figures")
    os.makedirs(out, exist_ok=True)
    made = 0
    s4 = series(os.path.join(res, "paper_simulation"))
    if s4:
        paths_3d(s4, ["1", "2"], "Section 4: hand paths vs references", out, "fig4ab_paths.png")
        errors_time(s4, "Section 4: pose errors at theta_c", out, "fig4cd_errors.png")
        eps3_time(s4, "Section 4: synchronization error at theta_c", out, "fig4e_eps3.png")
        joints(s4, out, "fig5_joints.png")
        made += 4
    for f, p, n, lg in [("noise_sweep.csv", "snr", "fig6a_noise_sweep.png", False),
                        ("gamma_sweep.csv", "gamma", "fig6b_gamma_sweep.png", True)]:
        if os.path.exists(os.path.join(res, f)):
            sweep(os.path.join(res, f), p, out, n, lg)
            made += 1
    c = series(os.path.join(res, "circle_tracking"))
    if c:
        paths_3d(c, ["1", "2"], "Section 5 circle: hand paths", out, "fig9a_circle_paths.png")
        errors_time(c, "Section 5 circle: pose errors at theta_c", out, "fig9b_circle_errors.png")
        made += 2
    q = series(os.path.join(res, "square_transport"))
    if q:
        paths_3d(q, ["1", "2"], "Section 5 transport: hand paths", out, "fig10a_square_paths.png")
        drift(q, out, "fig10b_square_drift.png")
        made += 2
    if not made:
        print("plot_results.py: no CSV files under %s (run the example programs first)" % res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
