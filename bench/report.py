#!/usr/bin/python3
"""Turns a Google Benchmark JSON (aggregates) into results/bench/latest.md, and optionally the
scaling plot: report.py JSON MD [--callgrind CG.json] [--plot PNG]."""
import argparse
import json
import re
import sys

TO_NS = {"ns": 1.0, "us": 1e3, "ms": 1e6, "s": 1e9}


def load(path):
    with open(path) as f:
        data = json.load(f)
    med, ctx = {}, data.get("context", {})
    for b in data["benchmarks"]:
        agg = b.get("aggregate_name")
        if agg not in (None, "median"):
            continue
        # A fixed iteration count adds "/iterations:N" to the name.
        name = re.sub(r"/iterations:\d+$", "", b.get("run_name", b["name"]))
        if agg is None and name in med:
            continue  # prefer the median when both are present
        scale = TO_NS[b.get("time_unit", "ns")]
        entry = {"real": b["real_time"] * scale, "cpu": b["cpu_time"] * scale}
        for k in ("p50_ns", "p99_ns", "p999_ns", "max_ns", "substeps", "substepped",
                  "rank_trigger", "error_trigger", "den_ns", "num_ns", "ratio", "p99_over_p50",
                  "limited", "limited_p50_ns", "free_p50_ns"):
            if k in b:
                entry[k] = b[k]
        med[name] = entry
    return med, ctx


def fmt(ns):
    return f"{ns / 1e3:.3f} us" if ns >= 1e3 else f"{ns:.1f} ns"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json")
    ap.add_argument("md")
    ap.add_argument("--callgrind")
    ap.add_argument("--plot")
    a = ap.parse_args()
    med, ctx = load(a.json)
    t = lambda n: med[n]["real"] if n in med else float("nan")
    out = ["# eacik benchmarks (medians)", ""]
    out.append(f"Host: {ctx.get('host_name', '?')}, {ctx.get('num_cpus', '?')} CPUs at "
               f"{ctx.get('mhz_per_cpu', '?')} MHz, load average {ctx.get('load_avg', '?')}, "
               f"date {ctx.get('date', '?')} (Google Benchmark's own library build: "
               f"{ctx.get('library_build_type', '?')}; eacik is Release).")
    out += ["", "| benchmark | median real time | median CPU time |", "|---|---:|---:|"]
    for name, e in med.items():
        if name.startswith(("BM_Scaling", "BM_EacIkWorstCase", "BM_PeriodLatency",
                            "BM_TimingReference", "BM_Paired")):
            continue
        out.append(f"| `{name}` | {fmt(e['real'])} | {fmt(e['cpu'])} |")
    c = lambda n: med[n]["cpu"] if n in med else float("nan")
    cg = {}
    if a.callgrind:
        with open(a.callgrind) as f:
            cg = json.load(f)
    ir = lambda m: cg.get(m, float("nan"))
    E, R, K = "BM_EacIkStep/paper22", "BM_EacIkStep/recommended", "BM_Kinematics/paper22"
    Z, D = "BM_ZnnStep/paper22", "BM_KdlTreeIkVelWdls/paper22"
    nan = float("nan")
    p = lambda n: med.get("BM_Paired/" + n, {}).get("ratio", nan)
    # (quantity, real-time value, CPU-time value, paired ratio, callgrind value, target, test):
    # the targets of docs/performance.md, each judged on its paired ratio.
    U = "BM_EacIkStep/paper22_euler"
    rows = [
        ("paper's law on Euler / kinematics", t(U) / t(K), c(U) / c(K),
         p("eac_paper_euler_over_kinematics"), ir("eac_paper_euler") / ir("kinematics"), "<= 2.0",
         lambda v: v <= 2.0),
        ("paper's PECE step / kinematics", t(E) / t(K), c(E) / c(K),
         p("eac_paper_over_kinematics"), ir("eac_paper") / ir("kinematics"), "<= 4.0",
         lambda v: v <= 4.0),
        ("KDL wdls step / paper's law on Euler", t(D) / t(U), c(D) / c(U),
         p("kdl_over_eac_paper_euler"), nan, ">= 40", lambda v: v >= 40),
        ("KDL wdls step / paper's PECE step", t(D) / t(E), c(D) / c(E), p("kdl_over_eac_paper"),
         nan, ">= 20", lambda v: v >= 20),
        ("KDL FK + both Jacobians / kinematics", nan, nan, p("kdl_kinematics_over_kinematics"),
         nan, ">= 25", lambda v: v >= 25),
        ("fair ZNN / paper's law on Euler", nan, nan, p("znn_fair_over_eac_paper_euler"),
         ir("znn_fair") / ir("eac_paper_euler"), ">= 2.0", lambda v: v >= 2.0),
        ("recommended / fair ZNN with the same posture", nan, nan,
         p("eac_recommended_over_znn_fair"), ir("eac_recommended") / ir("znn_fair_posture"),
         "<= 1.15", lambda v: v <= 1.15),
    ]
    # Other paired ratios, not targets.
    euler_rows = [
        ("ZNN stacked / EAC paper", t(Z) / t(E), c(Z) / c(E), p("znn_over_eac_paper"),
         ir("znn") / ir("eac_paper"), "-", None),
        ("ZNN Euler (stacked) / EAC paper Euler", nan, nan, p("znn_euler_over_eac_paper_euler"),
         nan, "-", None),
        ("recommended / ZNN recommended", nan, nan, p("eac_recommended_over_znn_recommended"),
         ir("eac_recommended") / ir("znn_recommended"), "-", None),
        ("recommended / fair ZNN without posture", nan, nan,
         p("eac_recommended_over_znn_fair_no_posture"), nan, "-", None),
        ("EAC paper (PECE) / EAC paper Euler", t(E) / t(U), c(E) / c(U),
         p("eac_paper_over_eac_paper_euler"), ir("eac_paper") / ir("eac_paper_euler"), "-", None),
        ("exact eigenvalue / certificate (Euler)", nan, nan,
         p("eac_paper_euler_exact_over_certified"),
         ir("eac_paper_euler_exact") / ir("eac_paper_euler"), "-", None),
    ]
    show = lambda v: "-" if v != v else f"{v:.2f}"

    def target_table(title, table_rows):
        nonlocal out
        out += ["", title, "", "| quantity | real time | CPU time | paired | callgrind Ir | target "
                "| holds |", "|---|---:|---:|---:|---:|---:|---|"]
        for q, vr, vc, vp, vi, tgt, ok in table_rows:
            judged = vp if vp == vp else vc
            # A run filtered to other benchmarks has no figure to judge: say so, not "no".
            if ok is None:
                verdict = "-"
            elif judged != judged:
                verdict = "not measured"
            else:
                verdict = "yes" if ok(judged) else "**no**"
            out.append(f"| {q} | {show(vr)} | {show(vc)} | {show(vp)} | {show(vi)} | {tgt} | "
                       f"{verdict} |")

    target_table("## Targets (ratios judged on the paired run where there is one, else on CPU time)",
                 rows)
    target_table("## Other paired ratios", euler_rows)
    paired = [(n, e) for n, e in med.items() if n.startswith("BM_Paired/")]
    if paired:
        out += ["", "## Paired runs (the two workloads timed in alternation, blocks of 100 calls; "
                "1000 of eacik's against 100 of KDL's)",
                "", "| benchmark | denominator per call | numerator per call | median ratio |",
                "|---|---:|---:|---:|"]
        for n, e in paired:
            out.append(f"| `{n}` | {fmt(e['den_ns'])} | {fmt(e['num_ns'])} | {e['ratio']:.2f} |")
    out += ["", "## Per-period times along the whole 40 s path (steady_clock per step)", "",
            "| benchmark | p50 | p99 | p99.9 | max | sub-steps / period | periods sub-stepped "
            "| sigma_min(N) < 0.15 | max eps > 1e-2 |",
            "|---|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for name, e in med.items():
        if "p99_ns" not in e:
            continue
        # BM_TimingReference/spin times a fixed arithmetic chain, not a solver: no sub-steps.
        solver = (f"{e['substeps']:.2f} | {100 * e.get('substepped', 0):.1f} % | "
                  f"{100 * e.get('rank_trigger', 0):.1f} % | "
                  f"{100 * e.get('error_trigger', 0):.1f} %" if "substeps" in e
                  else "- | - | - | -")
        out.append(f"| `{name}` | {fmt(e['p50_ns'])} | {fmt(e['p99_ns'])} | "
                   f"{fmt(e['p999_ns'])} | {fmt(e['max_ns'])} | {solver} |")
    scaling = {}
    for name, e in med.items():
        m = re.match(r"BM_Scaling(\w+)/(fixed|dynamic)/(\d+)$", name)
        if m:
            scaling.setdefault((m.group(1), m.group(2)), {})[int(m.group(3))] = e["real"]
    if scaling:
        sizes = sorted({n for v in scaling.values() for n in v})
        out += ["", "## Scaling (one step; arms of na joints, 3-joint torso; a series named"
                " ...Recommended has the recommended parameters, the others the paper's)", "",
                "| series | " + " | ".join(f"na={n}" for n in sizes) + " |",
                "|---|" + "---:|" * len(sizes)]
        for (method, kind), v in sorted(scaling.items()):
            cells = [fmt(v[n]) if n in v else "-" for n in sizes]
            out.append(f"| {method} {kind} | " + " | ".join(cells) + " |")
    if cg:
        out += ["", "## Callgrind (instructions per period, collection only around the loop)", "",
                "| driver mode | instructions / period |", "|---|---:|"]
        for mode, ir in cg.items():
            out.append(f"| {mode} | {ir:,.0f} |")
    with open(a.md, "w") as f:
        f.write("\n".join(out) + "\n")
    if a.plot and scaling:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        # Left the paper's parameters (ABM PECE, stacked baselines), right the recommended ones
        # (Euler, per-arm baselines, the same secondary objectives for every method).
        fig, axes = plt.subplots(1, 2, figsize=(11.0, 4.2), sharey=True)
        styles = {"dynamic": "-o", "fixed": "--s"}
        panels = [("", "paper parameters (ABM PECE, stacked 12-row ZNN and DLS)",
                   {"EacIk": "EAC-IK", "Znn": "ZNN stacked", "Dls": "DLS stacked"}),
                  ("Recommended", "recommended parameters (Euler, per-arm ZNN and DLS)",
                   {"EacIk": "EAC-IK", "Znn": "ZNN per arm", "Dls": "DLS per arm"})]
        colors = {"EacIk": "C0", "Znn": "C1", "Dls": "C2"}
        for ax, (suffix, title, labels) in zip(axes, panels):
            for (series, kind), v in sorted(scaling.items()):
                method = series[:-len(suffix)] if suffix else series
                if (suffix and not series.endswith(suffix)) or method not in labels:
                    continue
                n = sorted(v)
                ax.plot(n, [v[k] / 1e3 for k in n], styles[kind], color=colors[method],
                        label=f"{labels[method]}, {kind} size")
            ax.set_xlabel("joints per arm (na), 3-joint torso")
            ax.set_xticks(sizes)
            ax.set_ylim(bottom=0)
            ax.grid(True, which="both", alpha=0.3)
            ax.legend(fontsize="small")
            ax.set_title(title, fontsize="medium")
        axes[0].set_ylabel("median time per step [us]")
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)
    return 0


if __name__ == "__main__":
    sys.exit(main())
