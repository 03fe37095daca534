"""Report of the accuracy-cost study: reads OUT/runs.csv (cases.py) and writes OUT/report.md
(one Markdown table per case and error measure, Pareto-optimal runs marked) and one PNG per
case and error measure (error against wall time, log-log, Pareto front drawn), matplotlib.

usage: report.py OUT [--mode quick|full] [--seconds S]
A run is Pareto-optimal when no other run of the same case and measure is both faster and
more accurate (lower wall time and lower error).
"""
import argparse
import csv
import datetime
import os
import platform
import re
from collections import OrderedDict

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt


def pareto(rows):
    """Indices (into rows) of the Pareto front in (wall_s, error), both minimised."""
    order = sorted(range(len(rows)), key=lambda i: (rows[i]["wall"], rows[i]["err"]))
    front, best = [], float("inf")
    for i in order:
        if rows[i]["err"] < best:
            front.append(i)
            best = rows[i]["err"]
    return front


def setting(r):
    """The label of a run's settings other than resolution (one marker series per label)."""
    parts = [r["kernel"]]
    if r["n_ngb"]:
        parts.append(f"ngb {float(r['n_ngb']):.3g}")
    if r["cfl"]:
        parts.append(f"cfl {r['cfl']}")
    if r.get("time_bins") == "on":
        parts.append("time bins")
    return ", ".join(parts)


def fmt(v, digits=3):
    try:
        x = float(v)
    except (TypeError, ValueError):
        return v or ""
    if x == 0:
        return "0"
    if abs(x) >= 1e4 or abs(x) < 1e-2:
        return f"{x:.{digits - 1}e}"
    return f"{x:.{digits}g}"


def slug(s):
    return re.sub(r"[^A-Za-z0-9]+", "-", s).strip("-").lower()


def main():
    p = argparse.ArgumentParser()
    p.add_argument("out")
    p.add_argument("--mode", default="full")
    p.add_argument("--seconds", type=float, default=None)
    p.add_argument("--load", default="")
    a = p.parse_args()
    with open(os.path.join(a.out, "runs.csv")) as f:
        rows = list(csv.DictReader(f))
    groups = OrderedDict()
    failed = []
    for r in rows:
        if r["status"] != "ok" or r["error_value"] == "":
            failed.append(r)
            continue
        r["wall"], r["err"] = float(r["wall_s"]), float(r["error_value"])
        groups.setdefault((r["case"], r["error_name"]), []).append(r)

    md = ["# Accuracy against cost", ""]
    stamp = datetime.datetime.now().strftime("%Y-%m-%d %H:%M")
    md.append(f"Mode: **{a.mode}** (`bench/accuracy-cost/run{' --quick' if a.mode == 'quick' else ''}`), "
              f"{stamp}, {platform.node()}, {os.cpu_count()} cores"
              + (f", load average at start {a.load}" if a.load else "")
              + (f"; the study took {a.seconds:.0f} s." if a.seconds is not None else "."))
    md.append("")
    md.append("Wall time is the run program's (sphrun; `icgen body --relax` for the planet; "
              "bench_gravity's tree solve for gravity), so it carries the machine's load; cpu_s in "
              "runs.csv is the same run's CPU time. Pareto-optimal runs (no other run of the case is "
              "both faster and more accurate) are marked **P**. Every run is in `runs.csv`.")
    md.append("")
    if a.mode == "quick":
        md.append("This is the **quick** mode: a few small runs per case, to show the shape of each "
                  "trade-off and that every case runs; the full ladder is `bench/accuracy-cost/run` "
                  "without `--quick`. On a loaded machine compare cpu_s rather than wall s.")
        md.append("")
    for (case, measure), rs in groups.items():
        front = set(pareto(rs))
        md.append(f"## {case}: {measure}")
        md.append("")
        md.append(f"![{case} {measure}]({slug(case + '-' + measure)}.png)")
        md.append("")
        md.append("| N | kernel | N_ngb | CFL | theta | steps | error | wall s | cpu s | particle-updates | updates/s | P |")
        md.append("|---:|---|---:|---:|---:|---|---:|---:|---:|---:|---:|:-:|")
        for i, r in sorted(enumerate(rs), key=lambda t: (t[1]["kernel"], float(t[1]["particles"]), t[1]["wall"])):
            steps = "bins" if r.get("time_bins") == "on" else ("global" if r["cfl"] else "")
            md.append(f"| {r['particles']} | {r['kernel']} | {fmt(r['n_ngb'])} | {r['cfl']} | "
                      f"{r['opening_angle']} | {steps} | {fmt(r['error_value'])} | {fmt(r['wall_s'])} | "
                      f"{fmt(r['cpu_s'])} | {fmt(r['particle_steps'])} | {fmt(r['updates_per_s'])} | "
                      f"{'**P**' if i in front else ''} |")
        md.append("")
        plot(a.out, case, measure, rs, front)
    notes_path = os.path.join(a.out, "notes.txt")
    notes = open(notes_path).read().splitlines() if os.path.exists(notes_path) else []
    if failed or notes:
        md.append("## Failed or skipped")
        md.append("")
        for n in notes:
            md.append(f"- {n}")
        for r in failed:
            md.append(f"- {r['case']} N={r['particles']} {r['kernel']}: {r['status']}: {r['note']}")
        md.append("")
    times = os.path.join(a.out, "case_times.txt")
    if os.path.exists(times):
        md.append("## Time per case")
        md.append("")
        md.append("| case | s |")
        md.append("|---|---:|")
        for l in open(times).read().splitlines():
            c, s = l.split("\t")
            md.append(f"| {c} | {s} |")
        md.append("")
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(md))
    print(f"report: {os.path.join(a.out, 'report.md')}, {len(groups)} plots")


def plot(out, case, measure, rs, front):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    series = OrderedDict()
    for i, r in enumerate(rs):
        # gravity: one series per solver and N ("wendland_c2 softening, fmm4/64" -> "fmm4/64").
        label = (setting(r) if not case.startswith("gravity") else
                 f"{r['kernel'].split(', ')[-1].split('/a')[0]} N={r['particles']}")
        series.setdefault(label, []).append(i)
    # Gravity: a colour per solver, a marker per N; otherwise a colour per series.
    solvers = list(OrderedDict.fromkeys(l.split(" N=")[0] for l in series))
    sizes = list(OrderedDict.fromkeys(l.split(" N=")[-1] for l in series))
    for k, (label, idx) in enumerate(series.items()):
        gravity = case.startswith("gravity")
        colour = f"C{solvers.index(label.split(' N=')[0]) % 10}" if gravity else f"C{k % 10}"
        marker = "osD^v"[sizes.index(label.split(" N=")[-1]) % 5] if gravity else "o"
        ax.plot([rs[i]["wall"] for i in idx], [rs[i]["err"] for i in idx], marker,
                color=colour, ms=6, label=label)
    for r in rs:
        tag = (f"theta {r['opening_angle']}" + (f" a{r['kernel'].split('/a')[1]}" if "/a" in r["kernel"] else "")
               if case.startswith("gravity") else f"{r['particles']}")
        ax.annotate(tag, (r["wall"], r["err"]), textcoords="offset points", xytext=(4, 3), fontsize=7)
    f = sorted(front, key=lambda i: rs[i]["wall"])
    ax.step([rs[i]["wall"] for i in f], [rs[i]["err"] for i in f], "k--", where="post", lw=1,
            label="Pareto front")
    ax.plot([rs[i]["wall"] for i in f], [rs[i]["err"] for i in f], "o", ms=11, mfc="none",
            mec="k", mew=1.2)
    positive = all(r["err"] > 0 for r in rs)
    ax.set_xscale("log")
    if positive:
        ax.set_yscale("log")
    ax.set_xlabel("wall time [s]")
    ax.set_ylabel(measure)
    ax.set_title(f"{case}: {measure} against wall time")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(out, slug(case + "-" + measure) + ".png"), dpi=110)
    plt.close(fig)


if __name__ == "__main__":
    main()
