#!/usr/bin/env python3
"""Plot a `zeta study` CSV: RMSE against median render time, log-log (--mode=study), or
the error achieved against the error requested of renderToTolerance (--mode=tolerance).

One colour per rule and one line per rule and opacity mode (solid: table, dashed: exact
exp), through its steps from coarse to fine; runs alone in their group (other table sizes
at the finest step, the step-free exact rule) are single markers. The Pareto front (the
CSV's pareto column) is a black staircase through ringed points.

    python3 tools/plot_study.py study.csv study.png [--title=TEXT]
    python3 tools/plot_study.py tolerance.csv tolerance.png --mode=tolerance [--title=TEXT]

    python3 tools/plot_study.py path_study.csv path_study.png --mode=path [--title=TEXT]

In path mode (`zeta study --integrator path`): the path integrator's RMSE against its time
through its paths a pixel, with its own noise estimate dashed and the 1/sqrt(time) slope,
and the march's single-scattering image as one marker.

In tolerance mode: the true and the estimated max error against the requested tolerance,
log-log, with the line y = x (below it: the tolerance is met).

Exit status: 0 written, 2 bad arguments or CSV, 3 matplotlib is not installed
(Debian: apt-get install python3-matplotlib). Without matplotlib it retries under Debian's
/usr/bin/python3, where that package installs it.
"""

import argparse
import csv
import os
import sys

EXIT_BAD_INPUT = 2
EXIT_NO_MATPLOTLIB = 3

# Debian's python3-matplotlib is installed for this interpreter; a python3 found first on
# PATH (pyenv, a virtual environment) may lack it.
SYSTEM_PYTHON = "/usr/bin/python3"

# An RMSE of exactly 0 cannot sit on a log axis: it is drawn this factor below the
# smallest positive one, with a downward triangle.
ZERO_ERROR_FACTOR = 0.1
# Used when no run has a positive RMSE at all.
FALLBACK_ERROR_FLOOR = 1e-12

FIGURE_INCHES = (11.0, 6.0)
DPI = 120
REQUIRED_COLUMNS = ("rule", "zeta", "table_size", "step_voxels", "median_seconds", "rmse", "pareto")
TOLERANCE_COLUMNS = ("tolerance", "step_voxels", "estimated_max_error", "max_error")
MODE_STUDY = "study"
MODE_TOLERANCE = "tolerance"
MODE_PATH = "path"
TOLERANCE_FIGURE_INCHES = (7.0, 6.0)

RULE_COLOURS = {"riemann": "tab:blue", "max": "tab:orange", "linear": "tab:green", "exact": "tab:red"}
OTHER_COLOUR = "tab:gray"
# Lit scenes: one colour per shadow mode (all their runs are riemann).
SHADOW_COLOURS = {"exact": "tab:blue", "cache": "tab:purple", "map": "tab:green"}
ZETA_LINE_STYLES = {"table": "-", "exact": "--"}
# Markers of the runs that are alone in their group, cycled by table size.
SINGLE_MARKERS = ("^", "D", "P", "X", "*")


def step_label(text):
    """'0.125' -> '1/8', '2' -> '2'."""
    step = float(text)
    inverse = 1.0 / step
    if step < 1.0 and inverse == round(inverse):
        return "1/%d" % round(inverse)
    return "%g" % step


def group_key(row):
    return (row["rule"], row["zeta"], row["table_size"], row.get("shadows", ""))


def group_name(rule, zeta, table_size, shadows):
    if rule == "exact":
        return "exact (cell by cell)"
    name = "%s, table %s" % (rule, table_size) if zeta == "table" else "%s, exact exp" % rule
    return name + (", %s shadows" % shadows if shadows else "")


def read_rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in REQUIRED_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError("%s: missing columns %s" % (path, ", ".join(missing)))
        rows = []
        for row in reader:
            row["seconds"] = float(row["median_seconds"])
            row["error"] = float(row["rmse"])
            row["step"] = float(row["step_voxels"]) if row["step_voxels"] else 0.0
            row["on_front"] = row["pareto"] == "1"
            rows.append(row)
    if not rows:
        raise ValueError("%s: no runs" % path)
    return rows


def read_tolerance_rows(path):
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        missing = [c for c in TOLERANCE_COLUMNS if c not in (reader.fieldnames or [])]
        if missing:
            raise ValueError("%s: missing columns %s" % (path, ", ".join(missing)))
        rows = []
        for row in reader:
            rows.append({"requested": float(row["tolerance"]), "step_voxels": row["step_voxels"],
                         "estimated": float(row["estimated_max_error"]), "true": float(row["max_error"])})
    if not rows:
        raise ValueError("%s: no tolerances" % path)
    return sorted(rows, key=lambda r: r["requested"])


def plot_tolerance(plt, rows, title, path):
    """True and estimated max error against the requested tolerance, log-log, with y = x."""
    errors = [r[k] for r in rows for k in ("estimated", "true")]
    positive = [e for e in errors if e > 0.0]
    floor = min(positive) * ZERO_ERROR_FACTOR if positive else FALLBACK_ERROR_FLOOR

    def shown(e):
        return e if e > 0.0 else floor

    fig, ax = plt.subplots(figsize=TOLERANCE_FIGURE_INCHES)
    xs = [r["requested"] for r in rows]
    ax.plot(xs, [shown(r["true"]) for r in rows], "-o", color="tab:blue", label="true max error (vs reference)")
    ax.plot(xs, [shown(r["estimated"]) for r in rows], "--s", color="tab:orange", label="estimated max error")
    for r in rows:  # to read the chosen steps off the plot
        ax.annotate("step " + step_label(r["step_voxels"]), (r["requested"], shown(r["true"])),
                    textcoords="offset points", xytext=(4, -10), fontsize=7, color="tab:blue")
    lo = min(xs + positive)
    hi = max(xs + positive)
    ax.plot([lo, hi], [lo, hi], "k:", linewidth=0.8, label="y = x (requested)")
    for r in rows:
        for key, colour in (("true", "tab:blue"), ("estimated", "tab:orange")):
            if r[key] <= 0.0:
                ax.plot(r["requested"], floor, "v", color=colour, markersize=9)
    if len(positive) < len(errors):
        ax.plot([], [], "kv", label="error 0 (drawn at %.0e)" % floor)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("requested tolerance (max per-channel error)")
    ax.set_ylabel("achieved max per-channel error")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=DPI, bbox_inches="tight")


def read_path_rows(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        raise ValueError("%s: no runs" % path)
    for r in rows:
        for key in ("median_seconds", "rmse", "estimated_rmse"):
            r[key] = float(r[key])
        r["spp"] = int(r["spp"])
    return rows


def plot_path(plt, rows, title, path):
    fig, ax = plt.subplots(figsize=FIGURE_INCHES)
    paths = [r for r in rows if r["integrator"] == "path"]
    t = [r["median_seconds"] for r in paths]
    ax.plot(t, [r["rmse"] for r in paths], "o-", color="tab:blue",
            label="path tracing, %s bounces: RMSE against the reference" % paths[0]["max_bounces"])
    # One path a pixel has no sample variance: its estimate is 0 and left out.
    estimated = [r for r in paths if r["estimated_rmse"] > 0.0]
    ax.plot([r["median_seconds"] for r in estimated], [r["estimated_rmse"] for r in estimated], "x--",
            color="tab:blue", alpha=0.6, label="path tracing: its own estimate (variance layer)")
    for r in paths:
        ax.annotate("%d spp" % r["spp"], (r["median_seconds"], r["rmse"]), textcoords="offset points",
                    xytext=(4, 4), fontsize=7)
    first = paths[0]
    slope = [first["rmse"] * (first["median_seconds"] / x) ** 0.5 for x in t]
    ax.plot(t, slope, ":", color="grey", label="1 / sqrt(time)")
    for r in rows:
        if r["integrator"] == "march":
            ax.plot([r["median_seconds"]], [r["rmse"]], "s", color="tab:red", markersize=9,
                    label="march: single scattering, exact shadows")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("median wall time of one render (s)")
    ax.set_ylabel("RMSE against the converged path-traced image (R, G, B)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=DPI, bbox_inches="tight")


def rerun_with_system_python():
    """Re-execute this script under SYSTEM_PYTHON if that is another interpreter (no return)."""
    if not os.path.exists(SYSTEM_PYTHON):
        return
    if os.path.realpath(sys.executable) == os.path.realpath(SYSTEM_PYTHON):
        return
    os.execv(SYSTEM_PYTHON, [SYSTEM_PYTHON, os.path.abspath(__file__)] + sys.argv[1:])


def plot(plt, rows, title, path):
    positive = [r["error"] for r in rows if r["error"] > 0.0]
    floor = min(positive) * ZERO_ERROR_FACTOR if positive else FALLBACK_ERROR_FLOOR
    for r in rows:
        r["plotted"] = r["error"] if r["error"] > 0.0 else floor

    groups = {}
    for r in rows:
        groups.setdefault(group_key(r), []).append(r)

    fig, ax = plt.subplots(figsize=FIGURE_INCHES)
    single_sizes = sorted({key[2] for key, members in groups.items() if len(members) == 1 and key[2]}, key=int)
    for (rule, zeta, table_size, shadows), members in groups.items():
        colour = SHADOW_COLOURS.get(shadows) or RULE_COLOURS.get(rule, OTHER_COLOUR)
        label = group_name(rule, zeta, table_size, shadows)
        members.sort(key=lambda r: -r["step"])  # coarse to fine
        xs = [r["seconds"] for r in members]
        ys = [r["plotted"] for r in members]
        if len(members) > 1:
            ax.plot(xs, ys, ZETA_LINE_STYLES.get(zeta, ":"), marker="o", markersize=4, color=colour, label=label)
            for r in (members[0], members[-1]):  # to read the steps off the plot
                ax.annotate(step_label(r["step_voxels"]), (r["seconds"], r["plotted"]), textcoords="offset points",
                            xytext=(4, 4), fontsize=7, color=colour)
        else:
            marker = "s" if not table_size else SINGLE_MARKERS[single_sizes.index(table_size) % len(SINGLE_MARKERS)]
            step = " at step %s" % step_label(members[0]["step_voxels"]) if members[0]["step_voxels"] else ""
            ax.plot(xs, ys, marker, markersize=6, color=colour, label=label + step)
        for r in members:
            if r["error"] <= 0.0:
                ax.plot(r["seconds"], r["plotted"], "v", color=colour, markersize=9)

    front = sorted((r for r in rows if r["on_front"]), key=lambda r: r["seconds"])
    if front:
        fx = [r["seconds"] for r in front]
        fy = [r["plotted"] for r in front]
        ax.plot(fx, fy, "k-", drawstyle="steps-post", linewidth=0.8, label="Pareto front")
        ax.plot(fx, fy, "o", markersize=11, markerfacecolor="none", markeredgecolor="k")
    if len(positive) < len(rows):
        ax.plot([], [], "kv", label="RMSE 0 (drawn at %.0e)" % floor)

    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("median wall time of one render (s)")
    ax.set_ylabel("RMSE against the reference (all channels)")
    ax.set_title(title)
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=7, loc="center left", bbox_to_anchor=(1.01, 0.5))  # beside the plot, hiding no point
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=DPI, bbox_inches="tight")


def main():
    parser = argparse.ArgumentParser(description="Plot a zeta study CSV (log-log).")
    parser.add_argument("csv")
    parser.add_argument("png", help="output image (always PNG, whatever its name)")
    parser.add_argument("--title", default="zeta study")
    parser.add_argument("--mode", choices=(MODE_STUDY, MODE_TOLERANCE, MODE_PATH), default=MODE_STUDY,
                        help="study: RMSE against time; tolerance: achieved against requested error; "
                             "path: the path integrator's RMSE against time")
    args = parser.parse_args()
    read, draw = {MODE_STUDY: (read_rows, plot), MODE_TOLERANCE: (read_tolerance_rows, plot_tolerance),
                  MODE_PATH: (read_path_rows, plot_path)}[args.mode]

    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        rerun_with_system_python()
        print("plot_study.py: matplotlib is not installed (Debian: apt-get install python3-matplotlib)",
              file=sys.stderr)
        return EXIT_NO_MATPLOTLIB

    try:
        rows = read(args.csv)
    except (OSError, ValueError, KeyError) as e:
        print("plot_study.py: %s" % e, file=sys.stderr)
        return EXIT_BAD_INPUT
    try:
        draw(plt, rows, args.title, args.png)
    except OSError as e:
        print("plot_study.py: %s: %s" % (args.png, e), file=sys.stderr)
        return EXIT_BAD_INPUT
    return 0


if __name__ == "__main__":
    sys.exit(main())
