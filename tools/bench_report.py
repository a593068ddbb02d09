#!/usr/bin/env python3
"""Turns the raw runs of tools/bench.sh into bench/results.md (see tools/bench.sh).

    tools/bench_report.py WORK OUT.md

WORK is the bench's scratch folder. What it holds (all written by tools/bench.sh):

    meta.tsv        key, value: runs, cores, cpu, date, commit, ..., total_s
    cases.tsv       case, renderer (zeta | vdb_render), command (scratch folder shown as $TMP)
    unavailable.tsv case, why (a feature zeta does not have yet: the case was not run)
    runs/CASE.R.*   run R of a case: out, err (its output), time (GNU time -v), wall (s), rc
    checks.tsv      check, kind (agree | identical | error), image A case, image B case, tolerance
    checks/NAME.*   txt (what `zeta diff` printed), rc (its exit code)
    sections.tsv    section, paragraph under its heading
    rows.tsv        section, scene, model, renderer, case, reference case, check
    effects.tsv     label, case (the effects table)
    scenes.tsv      scene, file, `zeta info` output file (the scenes table)
    targets.tsv     target, metric, case, reference case, op, threshold, unit, checks

The render phase of a run is vdb_render's `ray-tracing ... completed in X sec` (-v) or zeta's
`setup + integrate` (--stats); the whole command is its wall time. A ratio is the median over
runs of reference / case, runs paired by index (the bench alternates them A B A B).

Prints the report and exits 1 if any image check or command failed, else 0 (a missed target
is reported as MISS, not as a failure).
"""

import csv
import os
import re
import statistics
import sys


def read_tsv(path):
    if not os.path.exists(path):
        return []
    with open(path, newline="") as f:
        return [row for row in csv.reader(f, delimiter="\t", quoting=csv.QUOTE_NONE) if row]


def read_text(path):
    try:
        with open(path, errors="replace") as f:
            return f.read()
    except FileNotFoundError:
        return ""


def median(values):
    values = [v for v in values if v is not None]
    return statistics.median(values) if values else None


def number(pattern, text, group=1, kind=float):
    m = re.search(pattern, text, re.MULTILINE)
    return kind(m.group(group)) if m else None


class Run:
    """One run of one case: what it printed, how long it took, how much memory it used."""

    def __init__(self, base, renderer):
        self.rc = number(r"^(-?\d+)", read_text(base + ".rc"), kind=int)
        self.wall = number(r"^([\d.]+)", read_text(base + ".wall"))
        self.err_text = read_text(base + ".err")
        text = read_text(base + ".out") + "\n" + self.err_text
        rss_kb = number(r"Maximum resident set size \(kbytes\): (\d+)", read_text(base + ".time"), kind=int)
        self.rss_mib = rss_kb / 1024.0 if rss_kb is not None else None
        self.setup = self.integrate = self.render = None
        self.threads = self.samples = self.shadow_samples = None
        self.effects = None
        if renderer == "tool":
            # A command that renders nothing (zeta info, vdb_print): its phase is the whole run.
            self.render = self.wall
        elif renderer == "vdb_render":
            # The line after "ray-tracing <grid>..." is the render phase's timer.
            m = re.search(r"ray-tracing[^\n]*\n[^\n]*completed in ([\d.eE+-]+) sec", text)
            self.render = float(m.group(1)) if m else None
        else:
            self.setup = number(r"^setup\s+([\d.]+) s", text)
            self.integrate = number(r"^integrate\s+([\d.]+) s", text)
            self.threads = number(r"^integrate\s+[\d.]+ s on (\d+) threads", text, kind=int)
            self.samples = number(r"^samples\s+(\d+) primary", text, kind=int)
            self.shadow_samples = number(r"^samples\s+\d+ primary, (\d+) shadow", text, kind=int)
            self.effects = number(r"^effects\s+(.*)$", text, kind=str)
            if self.setup is not None and self.integrate is not None:
                self.render = self.setup + self.integrate

    @property
    def ok(self):
        return self.rc == 0 and self.render is not None

    @property
    def rate_per_core(self):
        """Primary samples per second per thread of the integration (zeta only)."""
        if not (self.samples and self.integrate and self.threads):
            return None
        return self.samples / (self.integrate * self.threads)


class Case:
    def __init__(self, work, name, renderer, command, why_unavailable):
        self.name, self.renderer, self.command = name, renderer, command
        self.unavailable = why_unavailable
        self.runs = []
        r = 0
        while not why_unavailable and os.path.exists(os.path.join(work, "runs", f"{name}.{r}.rc")):
            self.runs.append(Run(os.path.join(work, "runs", f"{name}.{r}"), renderer))
            r += 1

    @property
    def failed(self):
        return not self.unavailable and (not self.runs or not all(r.ok for r in self.runs))

    def failure(self):
        for r in self.runs:
            if not r.ok and r.rc == 124:
                return "timed out (killed after BENCH_TIMEOUT seconds)"
            if not r.ok:
                last = [l for l in r.err_text.splitlines() if l.strip()]
                why = last[-1] if last else "no timing in its output"
                return f"exit {r.rc}: {why}" if r.rc else why
        return "not run"

    def med(self, attr):
        return median([getattr(r, attr) for r in self.runs if r.ok])

    def first(self, attr):
        for r in self.runs:
            if r.ok and getattr(r, attr) is not None:
                return getattr(r, attr)
        return None

    def peak_rss(self):
        values = [r.rss_mib for r in self.runs if r.rss_mib is not None]
        return max(values) if values else None


def ratio(ref, case, attr="render"):
    """Median over paired runs of ref / case."""
    pairs = []
    for a, b in zip(ref.runs, case.runs):
        x, y = getattr(a, attr), getattr(b, attr)
        if a.ok and b.ok and x is not None and y:
            pairs.append(x / y)
    return median(pairs)


class Check:
    def __init__(self, work, name, kind, a, b, tolerance):
        self.name, self.kind, self.a, self.b, self.tolerance = name, kind, a, b, tolerance
        self.text = read_text(os.path.join(work, "checks", name + ".txt"))
        self.rc = number(r"^(-?\d+)", read_text(os.path.join(work, "checks", name + ".rc")), kind=int)
        m = re.search(r"^max \|diff\|\s+R (\S+)\s+G (\S+)\s+B (\S+)\s+A (\S+)", self.text, re.MULTILINE)
        self.max = max(float(v) for v in m.groups()) if m else None
        self.rms = number(r"^rms\s+(\S+)", self.text)
        self.b_label = b

    @property
    def ran(self):
        return self.rc is not None

    @property
    def failed(self):
        if not self.ran:
            return False  # not run: a case it needs was unavailable or failed (reported there)
        if self.kind == "error":
            return self.rc != 0 or self.max is None
        return self.rc != 0

    def describe(self):
        if not self.ran:
            return "not checked"
        if self.max is None:
            last = [l for l in self.text.splitlines() if l.strip()]
            return "**FAILED**: " + (last[-1] if last else f"zeta diff exit {self.rc}")
        if self.kind == "error":
            return f"error vs {self.b_label}: max {self.max:.3g}, rms {self.rms:.3g}"
        what = "identical" if self.kind == "identical" else f"agree with {self.b_label}"
        if self.rc == 0:
            return f"{what} (max {self.max:.2g} <= {self.tolerance})"
        return f"**FAILED**: differs from {self.b_label} by max {self.max:.3g} > {self.tolerance} (rms {self.rms:.3g})"


def fmt(value, digits=3, suffix=""):
    if value is None:
        return "—"
    if value == 0:
        return "0" + suffix
    if abs(value) >= 100:
        return f"{value:.0f}{suffix}"
    return f"{value:.{digits}g}{suffix}"


def fmt_seconds(value):
    if value is None:
        return "—"
    return f"{value:.3f}" if value < 10 else f"{value:.1f}"


def fmt_mib(value):
    if value is None:
        return "—"
    return f"{value / 1024:.2f} GiB" if value >= 1024 else f"{value:.0f} MiB"


def info_value(text, label):
    m = re.search(r"^\s+" + re.escape(label) + r"\s+(.*)$", text, re.MULTILINE)
    return m.group(1).strip() if m else None


def scene_facts(text):
    """Active voxels, active index box, fraction of it that is empty, grid memory (zeta info)."""
    active = info_value(text, "active voxels")
    box = info_value(text, "index bbox")
    memory = info_value(text, "memory")
    tiles = info_value(text, "active tiles")
    empty = None
    dims = re.search(r"\((\d+)x(\d+)x(\d+)\)", box or "")
    if active and dims:
        volume = int(dims.group(1)) * int(dims.group(2)) * int(dims.group(3))
        empty = 1.0 - int(active) / volume
    return {"active": int(active) if active else None, "box": dims.group(0).strip("()") if dims else box,
            "empty": empty, "memory": memory.replace(" in memory", "") if memory else None, "tiles": tiles}


def main(work, out_path):
    meta = dict((row[0], row[1] if len(row) > 1 else "") for row in read_tsv(os.path.join(work, "meta.tsv")))
    runs = int(meta.get("runs", "1"))
    unavailable = dict((row[0], row[1]) for row in read_tsv(os.path.join(work, "unavailable.tsv")))
    cases = {}
    for name, renderer, command in read_tsv(os.path.join(work, "cases.tsv")):
        cases[name] = Case(work, name, renderer, command, unavailable.get(name))
    checks = {}
    for name, kind, a, b, tolerance in read_tsv(os.path.join(work, "checks.tsv")):
        checks[name] = Check(work, name, kind, a, b, tolerance)
    check_of_case = {}
    for c in checks.values():
        check_of_case.setdefault(c.a, []).append(c)

    def case_state(name):
        """'' when usable, else why not (unavailable, failed, images disagree)."""
        c = cases.get(name)
        if c is None:
            return "not run"
        if c.unavailable:
            return "n/a: " + c.unavailable
        if c.failed:
            return "FAILED: " + c.failure()
        return ""

    rows = read_tsv(os.path.join(work, "rows.tsv"))
    # A case by its renderer column ("zeta --dense"), for the ratio and check columns.
    row_label = dict((r[4], r[3]) for r in rows)
    for c in checks.values():
        c.b_label = row_label.get(c.b, c.b)

    failures = []
    for c in cases.values():
        if c.failed:
            failures.append(f"{c.name}: {c.failure()}")
    for c in checks.values():
        if c.failed:
            failures.append(f"image check {c.name}: {c.describe()}")

    lines = []
    emit = lines.append
    quick = meta.get("quick") == "1"
    emit("# zeta benchmarks")
    emit("")
    emit(f"`{meta.get('command', 'tools/bench.sh')}` on {meta.get('cores', '?')} cores ({meta.get('cpu', '?')}), "
         f"{meta.get('date', '?')}, zeta {meta.get('commit', '?')}, {meta.get('vdb_render', 'vdb_render')}; "
         f"the whole bench took {fmt_seconds(float(meta['total_s'])) if 'total_s' in meta else '?'} s.")
    generated = [f"`{k[10:]}.vdb` in {v}" for k, v in meta.items() if k.startswith("generated_")]
    if generated:
        emit("")
        emit("Generated for this run (then cached in `build/bench-cache/`): " + "; ".join(generated) + ".")
    if quick:
        emit("")
        emit("**Quick run** (`BENCH_QUICK=1`): images 4x smaller on each side; the targets are set for the full "
             "sizes and are indicative only.")
    emit("")
    emit(f"Times are medians of {runs} run{'s' if runs != 1 else ''} in seconds; within each group the cases "
         "alternate A B A B ... **render** is the render phase, on which the targets are judged: vdb_render's "
         "`ray-tracing ... completed in X sec` (`-v`), zeta's `setup + integrate` (`--stats`). **whole** is the "
         "wall time of the whole command (load, render, write the EXR). **×** is the median over runs of the "
         "per-pair ratio (reference time / this row's time, render phase; whole command in parentheses). "
         "**samples/s/core** = primary samples / (integrate seconds × threads). **peak RSS** is GNU time's "
         "maximum resident set size (largest of the runs). Every image is checked (`zeta diff`) before its "
         "time counts: a row whose image disagrees is **FAILED**.")
    emit("")

    # Targets
    emit("## Targets")
    emit("")
    emit("| target | measured | required | verdict |")
    emit("|---|---:|---:|---|")
    for row in read_tsv(os.path.join(work, "targets.tsv")):
        label, metric, case, ref, op, threshold, unit = row[:7]
        need = [n for n in (row[7].split(",") if len(row) > 7 and row[7] else [])]
        threshold = float(threshold)
        states = [s for s in (case_state(case), case_state(ref) if ref else "") if s]
        bad_checks = [checks[n] for n in need if n in checks and checks[n].failed]
        value, extra = None, ""
        if metric == "ratio":
            value = ratio(cases[ref], cases[case]) if not states else None
            if value is not None:
                whole = ratio(cases[ref], cases[case], "wall")
                integ = ratio(cases[ref], cases[case], "integrate") if cases[case].renderer == "zeta" and \
                    cases[ref].renderer == "zeta" else None
                extra = f" (whole {fmt(whole)}×" + (f", integrate {fmt(integ)}×" if integ else "") + ")"
        elif metric == "whole":
            value = ratio(cases[ref], cases[case], "wall") if not states else None
        elif metric == "per_frame":
            # REFERENCE's whole time over CASE's whole time per frame (CHECKS frames:N).
            frames = [int(n[7:]) for n in need if n.startswith("frames:")]
            need = [n for n in need if not n.startswith("frames:")]
            ref_wall, case_wall = cases[ref].med("wall"), cases[case].med("wall")
            if not states and frames and ref_wall and case_wall:
                value = ref_wall / (case_wall / frames[0])
                extra = f" ({fmt(case_wall / frames[0])} s a frame against {fmt(ref_wall)} s for one frame alone)"
        elif metric == "rss_grid":
            rss = cases[case].peak_rss() if not states else None
            grid = [n[5:] for n in need if n.startswith("info:")]
            image = [float(n[6:]) for n in need if n.startswith("image:")]
            need = [n for n in need if not n.startswith(("info:", "image:"))]
            memory = scene_facts(read_text(grid[0]))["memory"] if grid else None
            mib = number(r"^([\d.]+) MiB", memory or "")
            if rss is not None and mib and image:
                value = (rss - image[0]) / mib
                extra = f" (peak {fmt_mib(rss)} less {fmt(image[0])} MiB of image buffers, over the grid's {memory})"
        elif metric == "rate":
            value = cases[case].med("rate_per_core") / 1e6 if not states and cases[case].med("rate_per_core") else None
        elif metric == "rss":
            value = cases[case].peak_rss() / 1024 if not states and cases[case].peak_rss() else None
            grid = [n[5:] for n in need if n.startswith("info:")]
            need = [n for n in need if not n.startswith("info:")]
            if value is not None and grid:
                memory = scene_facts(read_text(grid[0]))["memory"]
                extra = f" (the grid: {memory} in memory)" if memory else ""
        elif metric == "total":
            value = float(meta["total_s"]) / 60 if "total_s" in meta else None
            states = []
        elif metric == "rms":
            # CASE names an error check here: the RMS of its images' difference.
            check = checks.get(case)
            value = check.rms if check is not None and check.ran else None
            states = [s for s in (case_state(check.a), case_state(check.b)) if s] if check is not None else []
        if states:
            failed = [s for s in states if s.startswith("FAILED")]
            verdict = "; ".join(failed or states)
        elif bad_checks:
            verdict = "FAILED: images disagree (" + ", ".join(c.name for c in bad_checks) + ")"
        elif value is None:
            verdict = "FAILED: not measured"
        else:
            met = value >= threshold if op == ">=" else value < threshold
            verdict = "PASS" if met else "MISS"
        for n in need:
            if n in checks and checks[n].kind == "error" and checks[n].ran and not checks[n].failed:
                extra += "; " + checks[n].describe()
        suffix = "×" if unit == "x" else " " + unit
        emit(f"| {label} | {fmt(value) + suffix if value is not None else '—'}{extra} | {op} {fmt(threshold)}{suffix} "
             f"| {verdict} |")
    emit("")

    # Scenes
    scenes = read_tsv(os.path.join(work, "scenes.tsv"))
    if scenes:
        emit("## Scenes")
        emit("")
        emit("| scene | file | active voxels | active tiles | active index box | empty part of the box | grid memory |")
        emit("|---|---|---:|---:|---|---:|---:|")
        for scene, path, info in scenes:
            path = path.replace(work, "$TMP")
            facts = scene_facts(read_text(info))
            emit(f"| {scene} | `{path}` | {facts['active']:,} | {facts['tiles'] or '—'} | {facts['box'] or '—'} | "
                 f"{fmt(100 * facts['empty'], 3, ' %') if facts['empty'] is not None else '—'} | "
                 f"{facts['memory'] or '—'} |" if facts["active"] is not None else
                 f"| {scene} | `{path}` | — | — | — | — | — |")
        emit("")

    # The side-by-side tables, one per section.
    paragraphs = dict((row[0], row[1]) for row in read_tsv(os.path.join(work, "sections.tsv")))
    order = []
    for row in rows:
        if row[0] not in order:
            order.append(row[0])
    for section in order:
        emit(f"## {section}")
        emit("")
        if paragraphs.get(section):
            emit(paragraphs[section])
            emit("")
        emit("| scene | model | renderer | render (s) | whole (s) | × vs reference | samples/s/core | peak RSS | "
             "image check |")
        emit("|---|---|---|---:|---:|---|---:|---:|---|")
        for _, scene, model, renderer, name, ref, check in (r for r in rows if r[0] == section):
            c = cases[name]
            state = case_state(name)
            if state:
                emit(f"| {scene} | {model} | {renderer} | {state} | | | | | |")
                continue
            rel = "—"
            if ref and not case_state(ref):
                rel = f"{fmt(ratio(cases[ref], c))}× ({fmt(ratio(cases[ref], c, 'wall'))}×) vs {row_label.get(ref, ref)}"
            rate = c.med("rate_per_core")
            check_text = checks[check].describe() if check in checks else "—"
            # A time whose image disagrees does not count: struck through.
            bad = check in checks and checks[check].failed
            t = (lambda v: f"~~{v}~~") if bad else (lambda v: v)
            emit(f"| {scene} | {model} | {renderer} | {t(fmt_seconds(c.med('render')))} | "
                 f"{t(fmt_seconds(c.med('wall')))} | {t(rel)} | {t(fmt(rate / 1e6, 3, ' M')) if rate else '—'} | "
                 f"{fmt_mib(c.peak_rss())} | {check_text} |")
        emit("")

    # Effects
    effects = read_tsv(os.path.join(work, "effects.tsv"))
    if effects:
        emit("## What each effect costs")
        emit("")
        emit(paragraphs.get("effects", ""))
        emit("")
        emit("| scene | effects (`--stats`) | integrate (s) | setup (s) | primary samples | shadow samples |")
        emit("|---|---|---:|---:|---:|---:|")
        for label, name in effects:
            c = cases[name]
            state = case_state(name)
            if state:
                emit(f"| {label} | {state} | | | | |")
                continue
            emit(f"| {label} | {c.first('effects') or '—'} | {fmt_seconds(c.med('integrate'))} | "
                 f"{fmt_seconds(c.med('setup'))} | {c.first('samples') or 0:,} | {c.first('shadow_samples') or 0:,} |")
        emit("")

    # The micro-benchmarks, as Google Benchmark printed them.
    micro = read_text(os.path.join(work, "micro.txt"))
    if micro:
        emit("## Micro-benchmarks")
        emit("")
        emit("`build/bench/micro/zeta_micro_bench` (Google Benchmark; `cmake --build build --target zeta_micro_bench`): "
             "the span walk, the trilinear samplers (OpenVDB's `BoxSampler` through an accessor, zeta's eight "
             "accessor lookups, the leaf bricks, the dense array), the telescoped march's density sums over the spans' samples (scalar stencils and each SIMD form), an emitting medium's product/sum over the same samples (scalar and each SIMD form), vdb_render's primary samples and shadow rays in SIMD lanes, and the opacity table against `expm1`, on "
             "`assets/smoke1.vdb` along 4096 fixed rays, one thread; cycles are the time-stamp counter's (nominal rate).")
        emit("")
        emit("```")
        emit(micro.rstrip())
        emit("```")
        emit("")

    # Commands, so that any row can be rerun by hand.
    emit("## Commands")
    emit("")
    emit("Each case as run (`$TMP` is the bench's scratch folder; zeta's `--stats` and vdb_render's `-v` give the "
         "render phase; every command ran under `/usr/bin/time -v`).")
    emit("")
    for c in cases.values():
        emit(f"- `{c.name}`: `{c.command}`" + (f" (not run: {c.unavailable})" if c.unavailable else ""))
    emit("")

    if failures:
        emit("## FAILURES")
        emit("")
        for f in failures:
            emit(f"- {f}")
        emit("")

    text = "\n".join(lines)
    with open(out_path + ".tmp", "w") as f:
        f.write(text)
    os.replace(out_path + ".tmp", out_path)
    print(text)
    if failures:
        print("\nbench: FAILED: " + "; ".join(failures), file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 3:
        print(__doc__, file=sys.stderr)
        sys.exit(2)
    sys.exit(main(sys.argv[1], sys.argv[2]))
