#!/usr/bin/python3
"""results/REPORT.md from the results folder: assumptions, tables, figures and a reading.

Reads, under the results folder (default `results/`):
  compare.csv           tidy metrics of `y6sim compare` (scenario,controller,seed,status,segment,
                        metric,value): the source of every number of the reading
  tables.md             Tables II and III with the paper's numbers beside ours (included as is)
  sweep_*.md, .csv      the Table I sweep of `y6sim sweep` (.md included; .csv and _timing.csv
                        read for the reading)
  figures/*.png         the figures of scripts/plot.py (linked, relative to the report)
  series/<scenario>/    optional 50 Hz time series of the figures' flights (`--series`): checks
                        of the paper's statements about Figures 5-7
and the comment header of every scenario YAML under `scenarios/`.

Usage:
  /usr/bin/python3 scripts/report.py [--results results] [--scenarios scenarios]
      [--series results/series] [--out results/REPORT.md]

The reading is computed from the data: orderings of the controllers per table and metric, ours
against the paper's, with the numbers. The report is written whole or not at all (temporary
file, then os.replace). Needs the standard library (and scripts/plot.py for the sweep reader).
"""

import argparse
import csv
import glob
import math
import os
import re
import statistics
import sys
import tempfile
from collections import defaultdict

sys.dont_write_bytecode = True  # importing plot.py must not leave __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import plot  # noqa: E402  (the sweep reader and the paper's Table I live there)

CONTROLLERS = ("pid_fcu", "pid_pos", "ann_pd")
NAMES = {"pid_fcu": "PID_FCU", "pid_pos": "PID_pos", "ann_pd": "ANN-PD"}

# The paper's Tables II and III. Each column: (label as in tables.md, our default metric, higher
# is "better"?, {controller: value}). The mapping of a paper column to our metric is read from
# the column legend of tables.md when present (the C++ side owns it); these are the fallbacks.
PAPER_TABLES = [
    {"title": "Table II (zig-zag)", "scenario": "zigzag", "columns": [
        ("Euc. error (m)", "contour", False, {"pid_fcu": 1.331, "pid_pos": 1.022, "ann_pd": 0.861}),
        ("MAE (m)", "mae", False, {"pid_fcu": 5.378, "pid_pos": 4.942, "ann_pd": 4.550}),
        ("sigma (m)", "std", False, {"pid_fcu": 2.178, "pid_pos": 1.834, "ann_pd": 1.721}),
    ]},
    {"title": "Table II (circle)", "scenario": "circle", "columns": [
        ("Euc. error (m)", "contour", False, {"pid_fcu": 1.147, "pid_pos": 1.042, "ann_pd": 0.511}),
        ("MAE (m)", "mae", False, {"pid_fcu": 1.776, "pid_pos": 1.617, "ann_pd": 0.757}),
        ("sigma (m)", "std", False, {"pid_fcu": 0.396, "pid_pos": 0.542, "ann_pd": 0.299}),
    ]},
    {"title": "Table III (zig-zag + straight line)", "scenario": "zigzag_line", "columns": [
        ("MAE (m)", "mae", False, {"pid_fcu": 3.749, "pid_pos": 3.429, "ann_pd": 1.356}),
        ("Max. speed (m/s)", "max_speed", True, {"pid_fcu": 17.8, "pid_pos": 20.0, "ann_pd": 18.3}),
        ("Max. acceleration (m/s^2)", "max_accel", True,
         {"pid_fcu": 5.222, "pid_pos": 5.373, "ann_pd": 8.065}),
    ]},
]

# The paper's text on Fig. 6: maximum deviation from the trajectory, zig-zag and straight line.
PAPER_MAX_DEVIATION = {"zigzag": {"pid_fcu": 2.5, "pid_pos": 2.0, "ann_pd": 1.0},
                       "line": {"pid_fcu": 13.0, "pid_pos": 9.0, "ann_pd": 5.0}}

FIGURES = [
    ("fig5_trajectory_3d.png", "Fig. 5: 3D trajectory of each controller against the reference."),
    ("fig6_top_view.png", "Fig. 6 (left): top view (x-y)."),
    ("fig6_tracking_error.png", "Fig. 6 (right): tracking error p - p_ref(t) in x, y, z and its "
     "norm; vertical lines: segment boundaries; grey: before metrics start."),
    ("fig7_speed_accel.png", "Fig. 7: ground speed |v| and acceleration |dv/dt| (central "
     "difference of the 50 Hz truth velocity)."),
    ("table1_neurons.png", "Table I: tracking error and time per update against the number of "
     "hidden neurons, ours beside the paper's."),
    ("ann_internals.png", "ANN-PD internals per axis: u_PD, u_ANN, a_des = u_PD - u_ANN and the "
     "learning rate alpha."),
    ("environment.png", "What the controllers faced: wind velocity and the error of the last "
     "GPS fix."),
]

T95 = {1: 12.706, 2: 4.303, 3: 3.182, 4: 2.776, 5: 2.571, 6: 2.447, 7: 2.365, 8: 2.306,
       9: 2.262, 10: 2.228, 15: 2.131, 20: 2.086, 30: 2.042, 60: 2.000}


# ----------------------------------------------------------------------------- statistics

class Stat:
    """Mean, sample standard deviation and 95 % interval (Student t) of per-seed values."""

    def __init__(self, values):
        self.values = list(values)
        self.n = len(self.values)
        self.mean = sum(self.values) / self.n if self.n else math.nan
        if self.n > 1:
            var = sum((v - self.mean) ** 2 for v in self.values) / (self.n - 1)
            self.std = math.sqrt(var)
            df = self.n - 1
            t = T95[max(k for k in T95 if k <= df)] if df < 120 else 1.96
            self.half = t * self.std / math.sqrt(self.n)
        else:
            self.std, self.half = 0.0, 0.0

    @property
    def lo(self):
        return self.mean - self.half

    @property
    def hi(self):
        return self.mean + self.half

    def text(self):
        if self.n == 0:
            return "n/a"
        if self.n == 1:
            return f"{fmt(self.mean)} (1 run)"
        return f"{fmt(self.mean)} [{fmt(self.lo)}, {fmt(self.hi)}]"


def fmt(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


def pct(x):
    return f"{100.0 * x:+.0f} %"


def read_compare(path):
    """{(scenario, controller, segment, metric): [values of completed runs]} and the run counts
    {(scenario, controller): (completed, total, {status: count})}."""
    values = defaultdict(list)
    runs = defaultdict(dict)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            runs[(row["scenario"], row["controller"])][row["seed"]] = row["status"]
            if row["status"] != "completed" or row["value"] in ("", "nan", "null"):
                continue
            v = float(row["value"])
            if math.isfinite(v):
                key = (row["scenario"], row["controller"], row["segment"], row["metric"])
                values[key].append(v)
    counts = {}
    for key, seeds in runs.items():
        statuses = defaultdict(int)
        for s in seeds.values():
            statuses[s] += 1
        counts[key] = (statuses.get("completed", 0), len(seeds), dict(statuses))
    return values, counts


def column_metrics(tables_md):
    """{(table title, column label): metric} from the '- label (`metric`): ...' legend lines
    of tables.md, per '### Table ...' section."""
    out = {}
    if not tables_md:
        return out
    title = None
    for line in tables_md.splitlines():
        m = re.match(r"^#+\s*(Table .+?)\s+(?:—|--|-)\s+scenario", line)
        if m:
            title = m.group(1).strip()
            continue
        m = re.match(r"^- (.+?) \(`(\w+)`\):", line)
        if m and title:
            out[(title, m.group(1).strip())] = m.group(2)
    return out


# ----------------------------------------------------------------------------- reading

def ordering(values, higher_better):
    """Controllers sorted best first; values {controller: number}."""
    return sorted(values, key=lambda c: values[c], reverse=higher_better)


def order_text(order, values=None):
    if values is None:
        return " < ".join(NAMES[c] for c in order)
    return ", ".join(f"{NAMES[c]} {fmt(values[c])}" for c in order)


def separated(order, stats):
    """Pairs of neighbours in `order` whose 95 % intervals overlap (not separated by the seeds)."""
    ties = []
    for a, b in zip(order, order[1:]):
        sa, sb = stats[a], stats[b]
        if sa.n > 1 and sb.n > 1 and not (sa.hi < sb.lo or sb.hi < sa.lo):
            ties.append((a, b))
    return ties


def reading_tables(values, counts, mapping):
    """Markdown lines of the per-table, per-metric ordering comparison, and the tallies."""
    lines = []
    rows = []
    tally = {"full": 0, "best": 0, "total": 0}
    improvements = []
    for table in PAPER_TABLES:
        scen = table["scenario"]
        present = [c for c in CONTROLLERS if (scen, c) in counts]
        if not present:
            lines.append(f"- {table['title']}: scenario `{scen}` is not in compare.csv; "
                         "not compared.")
            continue
        for label, default_metric, higher, paper in table["columns"]:
            metric = mapping.get((table["title"], label), default_metric)
            stats = {c: Stat(values.get((scen, c, "whole", metric), [])) for c in present}
            have = [c for c in present if stats[c].n > 0]
            if len(have) < 2:
                continue
            ours = {c: stats[c].mean for c in have}
            paper_sub = {c: paper[c] for c in have}
            o_ours, o_paper = ordering(ours, higher), ordering(paper_sub, higher)
            full = o_ours == o_paper
            best = o_ours[0] == o_paper[0]
            tally["total"] += 1
            tally["full"] += full
            tally["best"] += best
            ties = separated(o_ours, stats)
            verdict = "agrees" if full else ("best agrees" if best else "disagrees")
            tie_text = "; ".join(f"{NAMES[a]}/{NAMES[b]} overlap" for a, b in ties) or "-"
            rel = ", ".join(f"{fmt(ours[c] / paper_sub[c])}" for c in have)
            tally.setdefault(verdict, []).append(f"{table['title']} {label}")
            rows.append(f"| {table['title']} | {label} | `{metric}` | "
                        f"{'higher' if higher else 'lower'} | {order_text(o_paper, paper_sub)} | "
                        f"{order_text(o_ours, ours)} | {verdict} | {tie_text} | {rel} |")
            if "ann_pd" in have:
                for other in ("pid_fcu", "pid_pos"):
                    if other in have:
                        improvements.append((table["title"], label, metric, other,
                                             (paper["ann_pd"] - paper[other]) / paper[other],
                                             (ours["ann_pd"] - ours[other]) / ours[other]))
    header = ["| Table | Paper column | our metric | better | paper (best first) | "
              "ours, mean over seeds (best first) | ordering | 95 % intervals of neighbours | "
              "ours / paper (" + ", ".join(NAMES[c] for c in CONTROLLERS) + ") |",
              "|---|---|---|---|---|---|---|---|---|"]
    return header + rows, lines, tally, improvements


def reading_improvements(improvements):
    lines = ["| Table | column | ANN-PD vs | paper (ANN-PD - X) / X | ours | same sign |",
             "|---|---|---|---|---|---|"]
    agree = 0
    for title, label, _, other, p, o in improvements:
        same = (p > 0) == (o > 0)
        agree += same
        lines.append(f"| {title} | {label} | {NAMES[other]} | {pct(p)} | {pct(o)} | "
                     f"{'yes' if same else 'no'} |")
    return lines, agree


def reading_max_deviation(values, counts):
    scen = "zigzag_line"
    if not any((scen, c) in counts for c in CONTROLLERS):
        return []
    lines = ["| Segment | Controller | paper (m) | ours `max_deviation` (m), mean [95 %] | "
             "ours `contour` (m) |", "|---|---|---|---|---|"]
    found = False
    for seg, paper in PAPER_MAX_DEVIATION.items():
        for c in CONTROLLERS:
            s = Stat(values.get((scen, c, seg, "max_deviation"), []))
            m = Stat(values.get((scen, c, seg, "contour"), []))
            if s.n == 0:
                continue
            found = True
            lines.append(f"| {seg} | {NAMES[c]} | {fmt(paper[c])} | {s.text()} | {m.text()} |")
    if not found:
        return []
    out = lines + [""]
    for seg, paper in PAPER_MAX_DEVIATION.items():
        ours = {c: Stat(values.get((scen, c, seg, "max_deviation"), [])).mean for c in CONTROLLERS
                if values.get((scen, c, seg, "max_deviation"))}
        if len(ours) < 2:
            continue
        o_ours = ordering(ours, False)
        o_paper = ordering({c: paper[c] for c in ours}, False)
        out.append(f"- {seg}: paper {order_text(o_paper)}; ours {order_text(o_ours)} "
                   f"({'same order' if o_ours == o_paper else 'different order'}); our largest "
                   f"maximum deviation is {fmt(max(ours.values()))} m against the paper's "
                   f"{fmt(max(paper[c] for c in ours))} m.")
    return out


def reading_sweep(sweep_paths):
    out = []
    paper = plot.PAPER_TABLE1
    for path in sweep_paths:
        try:
            data = plot.read_sweep(path)
        except (ValueError, OSError) as e:
            out.append(f"- `{os.path.basename(path)}`: not read ({e}).")
            continue
        ns = list(data)
        for metric in ("contour", "euclidean"):
            means = {n: sum(d[metric]) / len(d[metric]) for n, d in data.items() if d[metric]}
            if len(means) < 2:
                continue
            lo, hi = min(means.values()), max(means.values())
            mid = sum(means.values()) / len(means)
            p_lo, p_hi = min(paper["error_m"]), max(paper["error_m"])
            p_mid = sum(paper["error_m"]) / len(paper["error_m"])
            spread, p_spread = (hi - lo) / mid, (p_hi - p_lo) / p_mid
            out.append(f"- Error (`{metric}`) over N2 = {', '.join(map(str, ns))}: ours "
                       f"{fmt(lo)}-{fmt(hi)} m (max - min = {fmt(100 * spread)} % of the "
                       f"mean), paper {fmt(p_lo)}-{fmt(p_hi)} m ({fmt(100 * p_spread)} %): ours "
                       f"varies {'less' if spread < p_spread else 'more'} with N2 than the "
                       f"paper's; our level is {fmt(mid / p_mid)} times the paper's.")
        # Median over seeds: wall-clock timing has outliers.
        ms = {n: statistics.median(d["ms"]) for n, d in data.items() if d["ms"]}
        if len(ms) >= 2:
            n0, n1 = min(ms), max(ms)
            paper_ms = dict(zip(paper["neurons"], paper["time_ms"]))
            growth = ms[n1] / ms[n0]
            text = (f"- Time per update (median over seeds) grows {fmt(growth)}-fold from N2 = "
                    f"{n0} to {n1} ({fmt(ms[n0])} to {fmt(ms[n1])} ms on this machine)")
            if n0 in paper_ms and n1 in paper_ms:
                p_growth = paper_ms[n1] / paper_ms[n0]
                text += (f"; the paper's {fmt(p_growth)}-fold ({fmt(paper_ms[n0])} to "
                         f"{fmt(paper_ms[n1])} ms, one ANN loop on an Odroid XU4). Our absolute "
                         f"times are {fmt(paper_ms[n0] / ms[n0])} times shorter at N2 = {n0}")
            monotone = all(ms[a] <= ms[b] for a, b in zip(sorted(ms), sorted(ms)[1:]))
            text += (". Our time rises monotonically with N2." if monotone else
                     ". Our time is not monotone in N2 (timing noise on this machine).")
            out.append(text)
    return out


def reading_series(series_dir):
    """Checks of the paper's statements on Figures 5-7 against the plotted zigzag_line flights."""
    if not series_dir or not os.path.isdir(series_dir):
        return []
    try:
        runs = plot.find_runs(series_dir, "zigzag_line", None)
    except (ValueError, OSError) as e:
        return [f"- Time series not read: {e}."]
    if not runs:
        return []
    out = []
    segs = plot.segments_of(runs)
    seg = {name: (t0, t1) for name, t0, t1 in segs}
    speeds, overshoot, arrival, ez = {}, {}, {}, {}
    for r in runs:
        v = np.linalg.norm(r.vec("v"), axis=1)
        p, ref = r.vec("p"), r.vec("p_ref")
        if "zigzag" in seg:
            t0, t1 = seg["zigzag"]
            mask = (r.t >= t0) & (r.t <= t1)
            if mask.any():
                speeds[r.controller] = float(v[mask].mean())
        end = ref[-1]
        direction = ref[-1] - ref[int(np.searchsorted(r.t, seg["line"][0]))] if "line" in seg \
            else None
        if direction is not None and np.linalg.norm(direction) > 0:
            u = direction / np.linalg.norm(direction)
            overshoot[r.controller] = float(np.max((p - end) @ u))
        near = np.nonzero(np.linalg.norm(p - end, axis=1) < 1.0)[0]
        if "line" in seg:
            near = near[r.t[near] >= seg["line"][0]]
        if len(near):
            arrival[r.controller] = float(r.t[near[0]])
        if "line" in seg:
            t0 = seg["line"][0]
            mask = r.t >= t0
            ez[r.controller] = float(np.max(np.abs(p[mask, 2] - ref[mask, 2])))
    seed = runs[0].seed
    if speeds:
        o = ordering(speeds, True)
        out.append(f"- Paper: \"highest average speeds are observed for the ANN during the zig-zag "
                   f"path\". Ours (seed {seed}, mean |v| over the zig-zag segment): "
                   f"{order_text(o, speeds)} m/s, so "
                   f"{'ANN-PD is fastest' if o[0] == 'ann_pd' else NAMES[o[0]] + ' is fastest'}.")
    if arrival:
        o = ordering(arrival, False)
        line_end = fmt(seg["line"][1]) if "line" in seg else "n/a"
        out.append(f"- Paper: \"the ANN is the fastest to ... complete the trajectory\". Ours: "
                   f"first time within 1 m of the end point, {order_text(o, arrival)} s "
                   f"(the reference reaches it at t = {line_end} s).")
    if overshoot:
        o = ordering(overshoot, False)
        out.append(f"- Paper: an overshoot at the end of the 15 m/s line, then hover. Ours: "
                   f"overshoot past the end point along the line, {order_text(o, overshoot)} m.")
    if ez:
        o = ordering(ez, False)
        out.append(f"- Paper: \"slight deviation in z towards the end of the trajectory\". Ours: "
                   f"largest |e_z| from the start of the line on, {order_text(o, ez)} m.")
    return out


def assumptions_list():
    return [
        "Error definitions: the paper does not define its columns. Our `mae` and `euclidean` are "
        "time-indexed (p(t) - p_ref(t)): a controller that lags behind the reference is charged "
        "for the lag even on the path. `contour` is a path error (distance to the nearest point "
        "of the path), which the tables use for the paper's \"Euc. error\" (design.md section 8). "
        "Orderings can flip between the two kinds, as the reading above shows where they do.",
        "Reference information: `pid_fcu` gets position setpoints only (PX4 offboard position "
        "mode, no velocity feed-forward), so in steady flight it trails the reference by "
        "v / MPC_XY_P (5.3 m at 5 m/s with MPC_XY_P = 0.95 1/s) while it can stay close to the "
        "path; `pid_pos` and `ann_pd` see the reference velocity through de/dt = v_ref - v. "
        "This lag enters the time-indexed errors (`mae`, `euclidean`, `std`) of `pid_fcu`, "
        "not its `contour`.",
        "Shared gains: `ann_pd` uses `pid_pos`'s k_p and k_d without its integral; the paper's "
        "gains and learning rates are not published, ours are tuned on a separate tuning set "
        "(scenarios/controllers/paper_gains.yaml). There is no ground truth of the paper's "
        "tuning.",
        "Wind: a 5 m/s mean crosswind from +y with Dryden turbulence (W20 = 5 m/s) is our "
        "reading of \"average wind gusts of 5 m/s\"; the paper gives no direction, profile or "
        "gust shape. Every controller meets the same wind for a seed (common random numbers).",
        "Sensing: RTK GPS (10 Hz, 0.1 s latency, 2-4 cm noise, 5-10 cm bias) through a Kalman "
        "estimator read at 30 Hz; the paper's Pixhawk estimator is not modelled.",
        "Vehicle: drag and the lower-rotor efficiency are modelled choices (design.md section 3); "
        "the maximum speed and acceleration depend on them and on the tilt limits (50 deg).",
        "Trajectories: the zig-zag's number of legs and the speeds of Table II's trajectories are "
        "not given in the paper (assumed: 6 legs, 5 m/s zig-zag, 1 m/s circle); corners are "
        "flown without blending, so the velocity reference jumps there.",
        "Table I: our sweep flies the circle with no wind and ideal GPS, and times a whole "
        "position-controller update on this machine, not one ANN loop on an Odroid XU4; with the "
        "hidden weights fixed at v_i = (1, 1) the ANN output does not depend on N2 "
        "(design.md section 6), so a flat error column is expected by construction.",
        "Seeds: the paper repeats each experiment twice (Table II); our means are over the seeds "
        "of compare.csv, and the 95 % intervals show which differences those seeds separate.",
    ]


# ----------------------------------------------------------------------------- sections

def scenario_headers(scen_dir):
    """[(relative path, header text)] of scenario YAML files: top level first, then shared."""
    files = sorted(glob.glob(os.path.join(scen_dir, "*.yaml")))
    files += sorted(glob.glob(os.path.join(scen_dir, "*", "*.yaml")))
    out = []
    for path in files:
        lines = []
        with open(path) as f:
            for line in f:
                if not line.startswith("#"):
                    break
                lines.append(line[1:].strip())
        out.append((os.path.relpath(path, scen_dir), " ".join(l for l in lines if l)))
    return out


def read_text(path):
    if os.path.exists(path):
        with open(path) as f:
            return f.read().strip()
    return None


def build_report(results, scen_dir, series_dir, out_path):
    out_dir = os.path.dirname(os.path.abspath(out_path))
    md = ["# y6sim: reproduction of Patel et al., *An ANN-Assisted Controller for Fast and "
          "Agile UAV Flight*", "",
          "Generated by `scripts/report.py` from the results folder; every number below is read "
          "from the files named in each section. Regenerate it rather than editing it.", ""]

    md += ["## 1. Scenarios and their assumptions", ""]
    headers = scenario_headers(scen_dir) if os.path.isdir(scen_dir) else []
    top = [(p, h) for p, h in headers if os.sep not in p]
    shared = [(p, h) for p, h in headers if os.sep in p]
    for p, h in top:
        md += [f"### `{os.path.splitext(os.path.basename(p))[0]}` (scenarios/{p})", "",
               h or "(no comment header)", ""]
    if shared:
        md += ["### Files included by the scenarios", ""]
        for p, h in shared:
            md += [f"- `scenarios/{p}`: {h or '(no comment header)'}"]
        md += [""]
    if not headers:
        md += [f"(no scenario files found under {scen_dir})", ""]

    md += ["## 2. Tables: the paper's numbers beside ours", ""]
    tables_md = read_text(os.path.join(results, "tables.md"))
    md += [tables_md if tables_md else "(tables.md not found: run `y6sim compare`)", ""]
    sweep_mds = sorted(glob.glob(os.path.join(results, "sweep_*.md")))
    for path in sweep_mds:
        md += [read_text(path), ""]
    if not sweep_mds:
        md += ["(no sweep_*.md found: run `y6sim sweep` for Table I)", ""]

    md += ["## 3. Figures", ""]
    fig_dir = os.path.join(results, "figures")
    for name, caption in FIGURES:
        path = os.path.join(fig_dir, name)
        if os.path.exists(path):
            rel = os.path.relpath(path, out_dir).replace(os.sep, "/")
            md += [f"![{name}]({rel})", "", f"*{caption}*", ""]
        else:
            md += [f"- `{name}` not found ({caption})", ""]

    md += ["## 4. Reading: agreement and disagreement", ""]
    compare_csv = os.path.join(results, "compare.csv")
    if os.path.exists(compare_csv):
        values, counts = read_compare(compare_csv)
        mapping = column_metrics(tables_md)
        table_lines, notes, tally, improvements = reading_tables(values, counts, mapping)
        bad = {k: v for k, v in counts.items() if v[0] < v[1]}
        md += [f"From `{os.path.relpath(compare_csv, out_dir)}`: whole-flight metrics, means over "
               "the completed seeds of each controller. \"ordering\" compares the order of the "
               "controllers (best first) in our means with the paper's; \"95 % intervals of "
               "neighbours\" names adjacent pairs in our order whose intervals overlap, i.e. "
               "that our seeds do not separate.", ""]
        md += table_lines + [""] + notes
        if tally["total"]:
            md += [f"Of {tally['total']} paper columns, our ordering of the three controllers "
                   f"matches the paper's in {tally['full']} and names the same best controller "
                   f"in {tally['best']}.", ""]
            for verdict, text in (("agrees", "Same order as the paper"),
                                  ("best agrees", "Same best controller, different order"),
                                  ("disagrees", "Different best controller")):
                items = tally.get(verdict, [])
                md += [f"- {text} ({len(items)}): {'; '.join(items) if items else 'none'}."]
            md += [""]
        if bad:
            parts = []
            for (scen, ctrl), (done, total, statuses) in sorted(bad.items()):
                why = ", ".join(f"{k} {n}" for k, n in statuses.items() if k != "completed")
                parts.append(f"{scen}/{ctrl}: {total - done} of {total} ({why})")
            md += ["Runs that did not complete (excluded from the means): " + "; ".join(parts)
                   + ".", ""]
        else:
            md += ["Every run in compare.csv completed.", ""]
        if improvements:
            lines, agree = reading_improvements(improvements)
            md += ["### ANN-PD against each PID, relative difference", "",
                   "The paper's \"63 % and 60 %\" improvements are Table III's MAE: "
                   "(1.356 - 3.749) / 3.749 and (1.356 - 3.429) / 3.429. Negative: ANN-PD lower.",
                   ""] + lines + ["", f"The sign of the difference agrees in {agree} of "
                                      f"{len(improvements)} comparisons.", ""]
        # Alternative definition for the paper's "Euc. error" column of Table II.
        alt = []
        for table in PAPER_TABLES[:2]:
            scen = table["scenario"]
            label, default_metric, _, paper = table["columns"][0]
            metric = mapping.get((table["title"], label), default_metric)
            other = "euclidean" if metric != "euclidean" else "contour"
            means = {c: Stat(values.get((scen, c, "whole", other), [])).mean for c in CONTROLLERS
                     if values.get((scen, c, "whole", other))}
            if len(means) >= 2:
                o = ordering(means, False)
                o_p = ordering({c: paper[c] for c in means}, False)
                same = "the paper's order" if o == o_p else "not the paper's order"
                alt.append(f"- {table['title']}, \"Euc. error\" read as `{other}` instead of "
                           f"`{metric}`: {order_text(o, means)} m, {same} ({order_text(o_p)}).")
        if alt:
            md += ["### The other error definition", ""] + alt + [""]
        maxdev = reading_max_deviation(values, counts)
        if maxdev:
            md += ["### Maximum deviation from the path (the paper's text on Fig. 6)", "",
                   "Paper: \"the maximum deviation from the trajectory in case of ANN is about 1 m "
                   "and 5 m ... for the zig-zag and straight-line parts ... for PID_FCU and "
                   "PID_pos it is about 2.5 m and 2 m for zig-zag and 13 m and 9 m for "
                   "straight-line parts\". Ours: `max_deviation` (largest distance to the path) "
                   "per segment of `zigzag_line`.", ""] + maxdev + [""]
    else:
        md += [f"(compare.csv not found under {results}: no reading of Tables II and III)", ""]

    sweep_csvs = sorted(p for p in glob.glob(os.path.join(results, "sweep_*.csv"))
                        if not p.endswith("_timing.csv"))
    sweep_lines = reading_sweep(sweep_csvs or sweep_mds)
    if sweep_lines:
        md += ["### Table I (hidden neurons)", ""] + sweep_lines + [""]
    series_lines = reading_series(series_dir)
    if series_lines:
        md += ["### The paper's statements on Figures 5-7, checked on the plotted flights", "",
               f"From the time series under `{os.path.relpath(series_dir, out_dir)}`; one seed, "
               "so these are illustrations, not statistics.", ""] + series_lines + [""]

    md += ["### Modelling assumptions that plausibly explain differences", ""]
    md += [f"- {a}" for a in assumptions_list()] + [""]
    return "\n".join(md)


def write_atomic(path, text):
    folder = os.path.dirname(os.path.abspath(path))
    os.makedirs(folder, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=".report.", suffix=".md.tmp", dir=folder)
    try:
        with os.fdopen(fd, "w") as f:
            f.write(text)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--results", default="results", help="results folder (default: results)")
    ap.add_argument("--scenarios", default="scenarios", help="scenario folder (default: scenarios)")
    ap.add_argument("--series", default=None,
                    help="time series of the figures' flights (default: RESULTS/series)")
    ap.add_argument("--out", default=None, help="report path (default: RESULTS/REPORT.md)")
    args = ap.parse_args(argv)
    if not os.path.isdir(args.results):
        print(f"error: results folder {args.results} not found", file=sys.stderr)
        return 1
    out = args.out or os.path.join(args.results, "REPORT.md")
    series = args.series or os.path.join(args.results, "series")
    write_atomic(out, build_report(args.results, args.scenarios, series, out))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
