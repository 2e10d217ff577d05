#!/usr/bin/python3
"""results/REPORT.md from the results folder: assumptions, tables, figures and a reading.

Reads, under the results folder (default `results/`):
  manifest.json         the controllers (registry order, display names, level, rate) and the
                        paper's numbers (tables, sweeps, max_deviation) that y6sim writes beside
                        its outputs (scripts/manifest.py); the report names no controller and
                        holds no paper number of its own
  compare.csv           tidy metrics of `y6sim compare` (scenario,controller,seed,status,segment,
                        metric,value): the source of every number of the reading
  tables.md             Tables II and III with the paper's numbers beside ours (included as is)
  table1/*/sweep_*.md, .csv
                        the Table I sweeps of `y6sim sweep`, each in its own folder (also
                        sweep_*.md, .csv directly under the results folder); .md included, .csv
                        and _timing.csv read for the reading
  figures/*.png         the figures of scripts/plot.py (linked, relative to the report)
  series/<scenario>/    optional 50 Hz time series of the figures' flights (`--series`): checks
                        of the paper's statements about Figures 5-7
and the comment header of every scenario YAML under `scenarios/`.

Usage:
  /usr/bin/python3 scripts/report.py [--results results] [--scenarios scenarios]
      [--series results/series] [--out results/REPORT.md]

The reading is computed from the data: orderings of the controllers per table and metric, ours
against the paper's, with the numbers. Every controller of compare.csv is in every table of the
reading; where the paper has no value for one, its cell says "-". The report is written whole
or not at all (temporary file, then os.replace). Needs the standard library and numpy (and
scripts/plot.py for the sweep and series readers). Without results/manifest.json it stops with
a message.
"""

import argparse
import csv
import glob
import math
import os
import statistics
import sys
import tempfile
from collections import defaultdict

sys.dont_write_bytecode = True  # importing plot.py must not leave __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
# plot.py first: without numpy or matplotlib it prints one line naming the interpreter to use.
import plot  # noqa: E402  (the sweep and series readers live there)
import manifest as manifest_mod  # noqa: E402
import numpy as np  # noqa: E402

NOT_IN_PAPER = "-"

FIGURES = [
    ("fig5_trajectory_3d.png", "Fig. 5: 3D trajectory of each controller against the reference."),
    ("fig6_top_view.png", "Fig. 6 (left): top view (x-y)."),
    ("fig6_tracking_error.png", "Fig. 6 (right): tracking error p - p_ref(t) in x, y, z and its "
     "norm; vertical lines: segment boundaries; grey: before metrics start."),
    ("fig7_speed_accel.png", "Fig. 7: ground speed |v| and acceleration |dv/dt| (central "
     "difference of the 50 Hz truth velocity)."),
    ("table1_neurons.png", "Table I: tracking error and time per update against the number of "
     "hidden neurons, ours beside the paper's."),
    ("ann_internals.png", "ANN internals per axis, of the flight that logs them: u_PD, u_ANN, "
     "a_des = u_PD - u_ANN and the learning rate alpha."),
    ("environment.png", "What the controllers faced: wind velocity and the error of the last "
     "GPS fix."),
]

# ----------------------------------------------------------------------------- statistics

class Stat:
    """Mean, sample standard deviation and 95 % interval of per-seed values, as `y6sim compare`
    computed them (summary.csv: the C++ statistics module, exact Student t quantile); this script
    computes no interval of its own."""

    def __init__(self, n=0, mean=math.nan, std=math.nan, lo=math.nan, hi=math.nan):
        self.n, self.mean, self.std, self._lo, self._hi = n, mean, std, lo, hi

    @property
    def lo(self):
        return self._lo

    @property
    def hi(self):
        return self._hi

    def text(self):
        if self.n == 0:
            return "n/a"
        if self.n == 1:
            return f"{fmt(self.mean)} (1 run)"
        return f"{fmt(self.mean)} [{fmt(self.lo)}, {fmt(self.hi)}]"


class Values(defaultdict):
    """{(scenario, controller, segment, metric): [values of completed runs]} (from compare.csv),
    with `stat(key)`: the statistics of those values from summary.csv beside it."""

    def __init__(self):
        super().__init__(list)
        self.summary = {}
        self.pairs = {}

    def stat(self, key):
        return self.summary.get(key, Stat())

    def pair_p(self, scenario, a, b, metric):
        """The exact Wilcoxon p of the per-seed difference a - b (pairs.csv), or None."""
        return self.pairs.get((scenario, a, b, metric), self.pairs.get((scenario, b, a, metric)))


def read_pairs(path, into):
    """Adds pairs.csv's whole-flight Wilcoxon p-values to `into`: {(scenario, A, B, metric): p}."""
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["point"]:
                continue
            p = row["wilcoxon_p"]
            into[(row["scenario"], row["controller_a"], row["controller_b"], row["metric"])] = (
                float(p) if p not in ("", "nan") else math.nan)


def read_summary(path, into):
    """Adds summary.csv's rows (sweep points aside) to `into`: {(scenario, controller, segment,
    metric): Stat}. A missing file adds nothing."""
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            num = lambda k: float(row[k]) if row[k] not in ("", "nan") else math.nan
            into[(row["scenario"], row["controller"], row["segment"], row["metric"])] = Stat(
                int(row["n"]), num("mean"), num("std"), num("ci95_lo"), num("ci95_hi"))


def fmt(x):
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "n/a"
    return f"{x:.3g}" if abs(x) < 1000 else f"{x:.0f}"


def pct(x):
    return f"{100.0 * x:+.0f} %"


def read_compare(path):
    """{(scenario, controller, segment, metric): [values of completed runs]} and the run counts
    {(scenario, controller): (completed, total, {status: count})}. The authors' pipeline's
    compare.csv (`authors/compare.csv` beside `path`, written by the main job) is read with it."""
    values = Values()
    runs = defaultdict(dict)
    paths = [path]
    extra = os.path.join(os.path.dirname(path), "authors", "compare.csv")
    if os.path.exists(extra):
        paths.append(extra)
    for p in paths:
        read_summary(os.path.join(os.path.dirname(p), "summary.csv"), values.summary)
        read_pairs(os.path.join(os.path.dirname(p), "pairs.csv"), values.pairs)
        with open(p, newline="") as f:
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


# ----------------------------------------------------------------------------- reading

def ordering(values, higher_better):
    """Controllers sorted best first; values {controller: number}."""
    return sorted(values, key=lambda c: values[c], reverse=higher_better)


def order_text(mf, order, values=None):
    if values is None:
        return " < ".join(mf.display(c) for c in order)
    return ", ".join(f"{mf.display(c)} {fmt(values[c])}" for c in order)


def missing_text(mf, names):
    """", SE(3) -" for the controllers the paper has no value for (empty when none)."""
    return "".join(f", {mf.display(c)} {NOT_IN_PAPER}" for c in names)


def scenario_controllers(mf, counts, scen):
    """The controllers with runs of scen in compare.csv, in registry order."""
    return mf.ordered(c for s, c in counts if s == scen)


def paper_values(column):
    """{controller: the paper's value} of a column of the manifest's paper tables."""
    return {c: float(v) for c, v in (column.get("paper") or {}).items()}


ALPHA = 0.05  # the report's significance level, as `y6sim check`'s default (docs/metrics.md)


def holm(ps):
    """Holm's step-down adjustment of `ps` (None or NaN: 1), in the same order."""
    ps = [1.0 if p is None or math.isnan(p) else p for p in ps]
    order = sorted(range(len(ps)), key=lambda i: ps[i])
    out, running = [1.0] * len(ps), 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (len(ps) - rank) * ps[i]))
        out[i] = running
    return out


def tested_verdict(o_ours, o_paper, p_of):
    """The verdict of one paper column by rule 4 of the counts (docs/metrics.md, "Agreement
    counts"): 'agrees' when our order is the paper's and every neighbouring pair of it is
    separated by the paired test (Holm over those pairs, p < ALPHA); 'best agrees' when the best
    is the paper's and separated from the second; 'disagrees' when our best is another and is
    separated from the paper's best; else 'tie'. `p_of(a, b)` is the pair's Wilcoxon p. Returns
    (verdict, [(a, b, Holm p)] of the neighbouring pairs)."""
    pairs = list(zip(o_ours, o_ours[1:]))
    adjusted = holm([p_of(a, b) for a, b in pairs])
    tests = [(a, b, q) for (a, b), q in zip(pairs, adjusted)]
    separated = [q < ALPHA for _, _, q in tests]
    if o_ours == o_paper and all(separated):
        return "agrees", tests
    if o_ours[0] == o_paper[0] and separated[0]:
        return "best agrees", tests
    if o_ours[0] != o_paper[0]:
        p = p_of(o_ours[0], o_paper[0])
        if p is not None and not math.isnan(p) and p < ALPHA:
            return "disagrees", tests
    return "tie", tests


def compare_orders(ours, paper, higher):
    """Our ordering restricted to the controllers the paper flew, the paper's, and the verdict:
    'agrees', 'best agrees', 'disagrees', or None when fewer than two can be compared."""
    both = [c for c in ours if c in paper]
    if len(both) < 2:
        return None, None, None
    o_ours = ordering({c: ours[c] for c in both}, higher)
    o_paper = ordering({c: paper[c] for c in both}, higher)
    if o_ours == o_paper:
        return o_ours, o_paper, "agrees"
    return o_ours, o_paper, ("best agrees" if o_ours[0] == o_paper[0] else "disagrees")


def reading_tables(mf, values, counts, tables=None):
    """Markdown lines of the per-table, per-metric ordering comparison, the notes, the tallies
    and the relative differences of each pair of controllers the paper flew. `tables`: the
    manifest's paper tables (default), or the same with other scenarios (authors_tables)."""
    lines = []
    rows = []
    tally = {"full": 0, "best": 0, "total": 0}
    pairs = []
    for table in (mf.tables if tables is None else tables):
        scen, title = table["scenario"], table["title"]
        present = scenario_controllers(mf, counts, scen)
        if not present:
            lines.append(f"- {title}: scenario `{scen}` is not in compare.csv; not compared.")
            continue
        for col in table["columns"]:
            label, metric, higher = col["title"], col["metric"], bool(col["higher_is_better"])
            paper = paper_values(col)
            stats = {c: values.stat((scen, c, "whole", metric)) for c in present}
            have = [c for c in present if stats[c].n > 0]
            if not have:
                continue
            ours = {c: stats[c].mean for c in have}
            o_all = ordering(ours, higher)
            in_paper = [c for c in have if c in paper]
            paper_text = (order_text(mf, ordering({c: paper[c] for c in in_paper}, higher), paper)
                          + missing_text(mf, [c for c in have if c not in paper])
                          if in_paper else NOT_IN_PAPER)
            o_ours, o_paper, verdict = compare_orders(ours, paper, higher)
            tests = []
            if verdict:
                verdict, tests = tested_verdict(o_ours, o_paper,
                                                lambda a, b: values.pair_p(scen, a, b, metric))
                tally["total"] += 1
                tally["full"] += verdict == "agrees"
                tally["best"] += verdict in ("agrees", "best agrees")
                tally.setdefault(verdict, []).append(f"{title} {label}")
            else:
                verdict = "not in the paper" if not in_paper else "one controller in the paper"
            tie_text = "; ".join(f"{mf.display(a)} {'<' if q < ALPHA else '≈'} {mf.display(b)} (Holm p {fmt(q)})"
                                 for a, b, q in tests) or "-"
            rel = ", ".join(f"{mf.display(c)} "
                            f"{fmt(ours[c] / paper[c]) if c in paper else NOT_IN_PAPER}"
                            for c in have) if in_paper else NOT_IN_PAPER
            rows.append(f"| {title} | {label} | `{metric}` | "
                        f"{'higher' if higher else 'lower'} | {paper_text} | "
                        f"{order_text(mf, o_all, ours)} | {verdict} | {tie_text} | {rel} |")
            for i, a in enumerate(in_paper):
                for b in in_paper[:i]:
                    pairs.append((title, label, a, b, (paper[a] - paper[b]) / paper[b],
                                  (ours[a] - ours[b]) / ours[b]))
    header = ["| Table | Paper column | our metric | better | paper (best first) | "
              "ours, mean over seeds (best first) | ordering | neighbours, paired test | "
              "ours / paper |",
              "|---|---|---|---|---|---|---|---|---|"]
    return header + rows, lines, tally, pairs


def reading_pairs(mf, pairs):
    lines = ["| Table | column | A | B | paper (A - B) / B | ours | same sign |",
             "|---|---|---|---|---|---|---|"]
    agree = 0
    for title, label, a, b, p, o in pairs:
        same = (p > 0) == (o > 0)
        agree += same
        lines.append(f"| {title} | {label} | {mf.display(a)} | {mf.display(b)} | {pct(p)} | "
                     f"{pct(o)} | {'yes' if same else 'no'} |")
    return lines, agree


def not_in_paper(mf, counts):
    """Controllers of compare.csv that no paper table has a value for, in registry order."""
    flown = set()
    for table in mf.tables:
        for col in table["columns"]:
            flown |= set(paper_values(col))
    return [c for c in mf.ordered(c for _, c in counts) if c not in flown]


def reading_max_deviation(mf, values, counts):
    """Our max_deviation per segment beside the paper's text on Fig. 6 (manifest's
    paper.max_deviation: {scenario, segments: {segment: {controller: m}}})."""
    spec = mf.max_deviation
    scen, segments = spec.get("scenario"), spec.get("segments") or {}
    present = scenario_controllers(mf, counts, scen)
    if not present or not segments:
        return []
    lines = ["| Segment | Controller | paper (m) | ours `max_deviation` (m), mean [95 %] | "
             "ours `contour` (m) |", "|---|---|---|---|---|"]
    found = False
    for seg, paper in segments.items():
        for c in present:
            s = values.stat((scen, c, seg, "max_deviation"))
            m = values.stat((scen, c, seg, "contour"))
            if s.n == 0:
                continue
            found = True
            shown = fmt(float(paper[c])) if c in paper else NOT_IN_PAPER
            lines.append(f"| {seg} | {mf.display(c)} | {shown} | {s.text()} | {m.text()} |")
    if not found:
        return []
    out = lines + [""]
    for seg, paper in segments.items():
        paper = {c: float(v) for c, v in paper.items()}
        ours = {c: values.stat((scen, c, seg, "max_deviation")).mean for c in present
                if values.get((scen, c, seg, "max_deviation"))}
        if len(ours) < 2:
            continue
        o_both, o_paper, verdict = compare_orders(ours, paper, False)
        text = f"- {seg}: ours {order_text(mf, ordering(ours, False))}"
        if verdict:
            text += (f"; paper {order_text(mf, o_paper)} "
                     f"({'same order' if verdict == 'agrees' else 'different order'} among "
                     f"the controllers it flew); our largest maximum deviation among them is "
                     f"{fmt(max(ours[c] for c in o_both))} m against the paper's "
                     f"{fmt(max(paper[c] for c in o_both))} m")
        missing = [c for c in ours if c not in paper]
        if missing:
            text += (f"; {', '.join(mf.display(c) for c in missing)}: not in the paper "
                     f"({', '.join(fmt(ours[c]) + ' m' for c in missing)})")
        out.append(text + ".")
    return out


OTHER_DEFINITION = {"contour": "euclidean", "euclidean": "contour", "max_accel": "max_tangential_accel"}


def reading_other_definition(mf, values, counts, tables=None):
    """Each paper column read as `contour` or `euclidean`, read again as the other one, and the
    maximum acceleration |dv/dt| read again as the tangential d|v|/dt."""
    alt = []
    for table in (mf.tables if tables is None else tables):
        scen = table["scenario"]
        present = scenario_controllers(mf, counts, scen)
        for col in table["columns"]:
            metric, paper = col["metric"], paper_values(col)
            if metric not in OTHER_DEFINITION or not paper:
                continue
            other = OTHER_DEFINITION[metric]
            higher = bool(col.get("higher_is_better"))
            means = {c: values.stat((scen, c, "whole", other)).mean for c in present
                     if values.get((scen, c, "whole", other))}
            if len(means) < 2:
                continue
            _, o_p, verdict = compare_orders(means, paper, higher)
            unit = "m/s^2" if other == "max_tangential_accel" else "m"
            text = (f"- {table['title']} (`{scen}`), \"{col['title']}\" read as `{other}` instead of "
                    f"`{metric}`: {order_text(mf, ordering(means, higher), means)} {unit}")
            if verdict:
                same = "the paper's order" if verdict == "agrees" else "not the paper's order"
                text += f", {same} ({order_text(mf, o_p)})"
            alt.append(text + ".")
    return alt


def reading_sweep(mf, sweep_paths):
    out = []
    for path in sweep_paths:
        try:
            key, data = plot.read_sweep(path)
            paper, paper_title = plot.paper_sweep_columns(plot.sweep_manifest(path, mf), key)
        except (ValueError, OSError, manifest_mod.ManifestError) as e:
            out.append(f"- `{os.path.basename(path)}`: not read ({e}).")
            continue
        if not paper:
            out.append(f"- `{os.path.basename(path)}`: the paper has no sweep of `{key}`; ours "
                       "is in the tables above without a paper column.")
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
            paper_ms = dict(zip((int(v) for v in paper["value"]), paper["time_ms"]))
            growth = ms[n1] / ms[n0]
            text = (f"- Time per update (median over seeds) grows {fmt(growth)}-fold from N2 = "
                    f"{n0} to {n1} ({fmt(ms[n0])} to {fmt(ms[n1])} ms on this machine)")
            if n0 in paper_ms and n1 in paper_ms:
                p_growth = paper_ms[n1] / paper_ms[n0]
                text += (f"; the paper's {fmt(p_growth)}-fold ({fmt(paper_ms[n0])} to "
                         f"{fmt(paper_ms[n1])} ms, {paper_title}). Our absolute times are "
                         f"{fmt(paper_ms[n0] / ms[n0])} times shorter at N2 = {n0}")
            monotone = all(ms[a] <= ms[b] for a, b in zip(sorted(ms), sorted(ms)[1:]))
            text += (". Our time rises monotonically with N2." if monotone else
                     ". Our time is not monotone in N2 (timing noise on this machine).")
            out.append(text)
    return out


def reading_series(mf, series_dir):
    """Checks of the paper's statements on Figures 5-7 against the plotted zigzag_line flights
    (every controller with a run; the series' own manifest when it has one)."""
    scenario = "zigzag_line"
    if not series_dir or not os.path.isdir(series_dir):
        return []
    try:
        series_mf = plot.series_manifest(series_dir, scenario)
    except manifest_mod.ManifestError:
        series_mf = mf
    try:
        runs = plot.find_runs(series_dir, scenario, None, series_mf)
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
    names = series_mf
    if speeds:
        o = ordering(speeds, True)
        out.append(f"- Paper: \"highest average speeds are observed for the ANN during the zig-zag "
                   f"path\". Ours (seed {seed}, mean |v| over the zig-zag segment): "
                   f"{order_text(names, o, speeds)} m/s, so {names.display(o[0])} is fastest.")
    if arrival:
        o = ordering(arrival, False)
        line_end = fmt(seg["line"][1]) if "line" in seg else "n/a"
        out.append(f"- Paper: \"the ANN is the fastest to ... complete the trajectory\". Ours: "
                   f"first time within 1 m of the end point, {order_text(names, o, arrival)} s "
                   f"(the reference reaches it at t = {line_end} s).")
    if overshoot:
        o = ordering(overshoot, False)
        out.append(f"- Paper: an overshoot at the end of the 15 m/s line, then hover. Ours: "
                   f"overshoot past the end point along the line, "
                   f"{order_text(names, o, overshoot)} m.")
    if ez:
        o = ordering(ez, False)
        out.append(f"- Paper: \"slight deviation in z towards the end of the trajectory\". Ours: "
                   f"largest |e_z| from the start of the line on, {order_text(names, o, ez)} m.")
    return out


def controllers_text(mf, names):
    """One line per controller: display name, what it is, its output level and its rate."""
    rate = {"position": "the position rate (rates.position_hz)",
            "inner": "the inner-loop rate (rates.inner_hz)"}
    out = []
    for c in names:
        info = mf.info[c]
        out.append(f"{mf.display(c)} (`{c}`): {info.get('summary', '')}; output level "
                   f"`{info.get('level', '?')}`, run at "
                   f"{rate.get(info.get('rate'), repr(info.get('rate')))}")
    return "; ".join(out)


def assumptions_list(mf, names):
    return [
        "Error definitions: the paper does not define its columns. Our `mae` and `euclidean` are "
        "time-indexed (p(t) - p_ref(t)): a controller that lags behind the reference is charged "
        "for the lag even on the path. `contour` is a path error (distance to the nearest point "
        "of the path), which the tables use for the paper's \"Euc. error\" (docs/metrics.md, "
        "\"The paper's columns and ours\"). Orderings can flip between the two kinds, as the "
        "reading above shows where they do.",
        "Controllers compared: " + controllers_text(mf, names) + ". A controller run at the "
        "inner-loop rate updates more often on the same estimate than one at the position rate, "
        "which is part of the comparison (docs/controllers.md).",
        "Reference information: a controller fed position setpoints only (no velocity "
        "feed-forward) trails a moving reference by about v / k_p (its position gain) while it "
        "can stay close to the path, so the lag enters its time-indexed errors (`mae`, "
        "`euclidean`, `std`), not its `contour`; controllers that see the reference velocity "
        "do not lag this way (docs/controllers.md, \"The information difference\").",
        "Gains: the paper's gains and learning rates are not published; ours are tuned on a "
        "separate tuning set (scenarios/controllers/paper_gains.yaml; protocol in "
        "docs/controllers.md, \"Tuning protocol\"). There is no ground truth of the paper's "
        "tuning.",
        "Wind: a 5 m/s mean crosswind from +y with Dryden turbulence (W20 = 5 m/s) is our "
        "reading of \"average wind gusts of 5 m/s\"; the paper gives no direction, profile or "
        "gust shape (docs/environment.md, \"Wind\"). Every controller meets the same wind for a "
        "seed (common random numbers).",
        "Sensing: RTK GPS (10 Hz, 0.1 s latency, 2-4 cm noise, 5-10 cm bias) through a Kalman "
        "estimator read at each controller's rate; the paper's Pixhawk estimator is not "
        "modelled (docs/environment.md, \"GPS\" and \"Estimator\").",
        "Vehicle: drag and the lower-rotor efficiency are modelled choices (docs/models.md, "
        "\"Equations\"); the maximum speed and acceleration depend on them and on the tilt "
        "limits (50 deg).",
        "Trajectories: the zig-zag's number of legs and the speeds of Table II's trajectories are "
        "not given in the paper (assumed: 6 legs, 5 m/s zig-zag, 1 m/s circle); corners are "
        "flown without blending, so the velocity reference jumps there (docs/trajectories.md, "
        "\"Legs and the speed profile\" and \"The paper scenarios: path lengths and times\").",
        "Table I: our sweep flies the circle with no wind and ideal GPS, and times a whole "
        "position-controller update on this machine, not one ANN loop on an Odroid XU4; with the "
        "hidden weights fixed at v_i = (1, 1) the ANN output does not depend on N2 "
        "(docs/ann.md, \"N2-independence with the default hidden weights\"), so a flat error "
        "column is expected by construction.",
        "Seeds: the paper repeats each experiment twice (Table II); our means are over the seeds "
        "of compare.csv, and the 95 % intervals show which differences those seeds separate.",
    ]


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


def sweep_files(results, ext):
    """The sweep outputs (sweep_<scenario><ext>) under the results folder and its table1/*/
    folders (one per sweep, scripts/run_paper.sh), sorted by file name."""
    paths = (glob.glob(os.path.join(results, "sweep_*" + ext))
             + glob.glob(os.path.join(results, "table1", "*", "sweep_*" + ext)))
    return sorted(paths, key=lambda p: (os.path.basename(p), p))


def read_text(path):
    if os.path.exists(path):
        with open(path) as f:
            return f.read().strip()
    return None


AUTHORS_PREFIX = "authors_"
KI0_SUFFIX = "_pid_ki0"


def authors_tables(mf, counts):
    """The manifest's paper tables with each scenario replaced by its authors' variant
    (`authors_<scenario>`, scenarios/authors/), for the tables whose variant has runs."""
    flown = {s for s, _ in counts}
    out = []
    for table in mf.tables:
        scen = AUTHORS_PREFIX + table["scenario"]
        if scen in flown:
            out.append(dict(table, scenario=scen, title=table["title"] + ", authors' pipeline"))
    return out


def authors_table_md(mf, values, counts, table):
    """A table laid out as tables.md for an authors_ scenario, with the pid_pos k_i = 0
    sensitivity row (`authors_<scenario>_pid_ki0`) when it was flown."""
    scen = table["scenario"]
    rows = [(c, scen, mf.display(c)) for c in scenario_controllers(mf, counts, scen)]
    ki0 = scen + KI0_SUFFIX
    rows += [(c, ki0, f"{mf.display(c)} (k_i = 0)") for c in scenario_controllers(mf, counts, ki0)]
    head = "| Controller | runs | " + " | ".join(f"{c['title']} | paper" for c in table["columns"]) + " |"
    md = [f"### {table['title']} — scenario `{scen}`", "", head,
          "|---|---|" + "---|---|" * len(table["columns"])]
    for c, sc, name in rows:
        done, total, _ = counts[(sc, c)]
        cells = []
        for col in table["columns"]:
            paper = paper_values(col)
            cells += [values.stat((sc, c, "whole", col["metric"])).text(),
                      fmt(paper[c]) if c in paper else NOT_IN_PAPER]
        md.append(f"| {name} | {done}/{total} | " + " | ".join(cells) + " |")
    md += ["", "Columns:"]
    md += [f"- {c['title']} (`{c['metric']}`): {c['note']}" for c in table["columns"]]
    return md + [""]


def authors_why(mf, values, counts, tables):
    """Measured reasons for the authors' pipeline's disagreements: ANN-PD against PID_pos with
    and without its integral, per column (relative difference of the means)."""
    out = []
    for table in tables:
        scen, ki0 = table["scenario"], table["scenario"] + KI0_SUFFIX
        if (scen, "ann_pd") not in counts or (ki0, "pid_pos") not in counts or (scen, "pid_pos") not in counts:
            continue
        parts = []
        for col in table["columns"]:
            m = col["metric"]
            ann = values.stat((scen, "ann_pd", "whole", m)).mean
            pd0 = values.stat((ki0, "pid_pos", "whole", m)).mean
            pid = values.stat((scen, "pid_pos", "whole", m)).mean
            if any(math.isnan(x) for x in (ann, pd0, pid)) or not pd0 or not pid:
                continue
            parts.append(f"{col['title']}: ANN-PD vs PID_pos (k_i = 0) {pct((ann - pd0) / pd0)}, "
                         f"vs PID_pos {pct((ann - pid) / pid)}")
        if parts:
            out.append(f"- {table['title']} (`{scen}`): " + "; ".join(parts) + ".")
    if out:
        out = ["Under the authors' time base (1 ms per update at 30 updates per second) the "
               "effective learning rates are 0.03 times the nominal ones (docs/ann.md, \"Time "
               "base\"), so ANN-PD is measured here against the PD it assists, i.e. PID_pos "
               "without its integral (same k_p, k_d), and against PID_pos with it. Relative "
               "differences of the means (negative: ANN-PD lower):", ""] + out
    return out


def tally_md(tally, heading):
    """The count of paper columns whose ordering agrees, and the columns of each verdict."""
    if not tally["total"]:
        return []
    md = [f"{heading}: of {tally['total']} paper columns, our ordering of the controllers the "
          f"paper flew matches the paper's in {tally['full']} and names the same best "
          f"controller in {tally['best']}, counting only what the paired tests separate "
          f"(Holm-corrected p < {ALPHA} over each column's neighbouring pairs; a tie is not a "
          f"match).", ""]
    for verdict, text in (("agrees", "Same order as the paper, every step separated"),
                          ("best agrees", "Same best controller, separated from the second"),
                          ("disagrees", "Different best controller, separated from the paper's best"),
                          ("tie", "Not separated by our seeds where the order matters")):
        items = tally.get(verdict, [])
        md += [f"- {text} ({len(items)}): {'; '.join(items) if items else 'none'}."]
    return md + [""]


def agreement_md(mf, values, counts, tables, out_dir, compare_csv, heading):
    """The ordering table, its tally and the pair comparison for `tables` (section 4)."""
    md = []
    table_lines, notes, tally, pairs = reading_tables(mf, values, counts, tables)
    md += table_lines + [""] + (notes + [""] if notes else [])
    md += tally_md(tally, heading)
    if pairs:
        lines, agree = reading_pairs(mf, pairs)
        md += lines + ["", f"The sign of the difference agrees in {agree} of {len(pairs)} "
                       "comparisons.", ""]
    return md


# --- issue 23: the scenarios of scenarios/trajectories/ (results/trajectories/compare.csv) ------
TRAJECTORY_METRICS = [("contour", "contour (m)"), ("euclidean", "time-based Euc. (m)"), ("rmse", "RMSE (m)"),
                      ("max_deviation", "max dev. (m)"), ("max_speed", "max speed (m/s)"),
                      ("max_tilt_deg", "max tilt (deg)")]


def trajectories_md(results, mf):
    """Per scenario of results/trajectories/, one row per controller: completed runs and mean ±
    standard deviation over the completed seeds of the whole flight's metrics."""
    path = os.path.join(results, "trajectories", "compare.csv")
    if not os.path.exists(path):
        return []
    runs, values = {}, {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            key = (row["scenario"], row["controller"])
            runs.setdefault(key, {})[row["seed"]] = row["status"]
            if row["status"] == "completed" and row["segment"] == "whole":
                try:
                    values.setdefault(key + (row["metric"],), []).append(float(row["value"]))
                except ValueError:
                    pass
    out = ["## 3. Trajectories from data (scenarios/trajectories/)", "",
           "Controller-study references, not the paper's (docs/trajectories.md, \"The scenarios of "
           "scenarios/trajectories/\"): every registered controller, the same wind and noise per seed. "
           "Cells: mean ± standard deviation over the completed seeds, whole flight after the start "
           f"hover; from `{os.path.relpath(path, results)}`. A controller that did not complete a run "
           "is a result: its runs column says so.", ""]
    scenarios = []
    for s, _ in runs:
        if s not in scenarios:
            scenarios.append(s)
    for s in scenarios:
        ctrls = mf.ordered(c for sc, c in runs if sc == s)
        out += [f"### `{s}`", "", "| Controller | runs | " + " | ".join(h for _, h in TRAJECTORY_METRICS) + " |",
                "|---|---|" + "---|" * len(TRAJECTORY_METRICS)]
        for c in ctrls:
            st = runs[(s, c)]
            done = sum(1 for v in st.values() if v == "completed")
            others = sorted({v for v in st.values() if v != "completed"})
            cells = []
            for m, _ in TRAJECTORY_METRICS:
                xs = values.get((s, c, m), [])
                if not xs:
                    cells.append("-")
                    continue
                mean = sum(xs) / len(xs)
                sd = (sum((x - mean) ** 2 for x in xs) / (len(xs) - 1)) ** 0.5 if len(xs) > 1 else 0.0
                cells.append(f"{fmt(mean)} ± {fmt(sd)}")
            status = f"{done}/{len(st)}" + (f" ({', '.join(others)})" if others else "")
            out += [f"| {c} | {status} | " + " | ".join(cells) + " |"]
        out += [""]
    return out
# --- end issue 23


# --- issue 21: the paper's scenarios on other airframes (results/airframes/) --------------------
AIRFRAME_METRICS = ["euclidean", "rmse", "contour", "max_deviation"]
AIRFRAME_ORDER = ["quad_x", "hex_x", "x8"]  # by rotor count; others after, by name


def summary_tables(path):
    """{scenario: (columns, {controller: {column: cell}})} from the whole-flight "Summary" tables
    that `y6sim compare` writes into tables.md (statistics as the C++ computed them)."""
    out = {}
    text = read_text(path)
    if not text:
        return out
    scen, columns = None, None
    for line in text.splitlines():
        if line.startswith("### "):
            scen, columns = None, None
            if line.startswith("### Summary — scenario `") and line.endswith("`, whole flight"):
                scen = line[len("### Summary — scenario `"):-len("`, whole flight")]
            continue
        if scen is None or not line.startswith("|") or line.startswith("|---"):
            continue
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if columns is None:
            columns = [c.split(" (")[0] for c in cells]
            continue
        out.setdefault(scen, (columns, {}))[1][cells[0]] = dict(zip(columns, cells))
    return out


def mean_ci(cell):
    """'2.881 ± 0.018 [2.859, 2.904]' -> '2.881 [2.859, 2.904]' (mean and 95 % interval)."""
    if "±" not in cell:
        return cell
    mean, rest = cell.split("±", 1)
    ci = rest[rest.find("["):] if "[" in rest else ""
    return f"{mean.strip()} {ci}".strip()


def airframes_md(results, mf):
    """Per paper scenario, one row per controller and airframe: the Y6 from the main comparison's
    tables.md, the other airframes from results/airframes/tables.md (C++ statistics)."""
    path = os.path.join(results, "airframes", "tables.md")
    other = summary_tables(path)
    if not other:
        return []
    main = summary_tables(os.path.join(results, "tables.md"))
    bases = sorted(main, key=len, reverse=True)
    groups = {}  # base scenario -> [(airframe, controller rows)]
    for scen, (_, rows) in other.items():
        base = next((b for b in bases if scen.endswith("_" + b)), None)
        if base is None:
            continue
        groups.setdefault(base, []).append((scen[:-len(base) - 1], rows))
    out = ["## 5. The paper's scenarios on other airframes (scenarios/airframes/)", "",
           "The paper's circle and zig-zag + line flown by a quad X, a hex X and a coaxial X8 of the "
           "Y6's mass class (scenarios/vehicles/, sources and conversions in each file and in "
           "docs/models.md, \"Airframe vehicles of scenarios/airframes/\"), every registered "
           "controller with the paper gains (no tuning to an airframe), the same wind and noise per "
           "seed. Cells: mean [95 % t-interval of the mean] over the completed runs, whole flight "
           "after the start hover, as `y6sim compare` computed them: the y6 rows from "
           f"`tables.md` (the main comparison, its seeds), the others from `{os.path.relpath(path, results)}`. "
           "A run that crashed or diverged is a result: the statuses column counts them and the "
           "means leave them out.", ""]
    for base in [b for b in main if b in groups]:
        order = lambda item: (AIRFRAME_ORDER.index(item[0]) if item[0] in AIRFRAME_ORDER else len(AIRFRAME_ORDER), item[0])
        airframes = [("y6", main[base][1])] + sorted(groups[base], key=order)
        ctrls = mf.ordered({c for _, rows in airframes for c in rows})
        cols = AIRFRAME_METRICS
        out += [f"### `{base}` by airframe", "",
                "| Controller | airframe | runs | statuses | " + " | ".join(f"{m} (m)" for m in cols) + " |",
                "|---|---|---|---|" + "---|" * len(cols)]
        for c in ctrls:
            for a, rows in airframes:
                row = rows.get(c)
                if row is None:
                    continue
                out += [f"| {c} | {a} | {row.get('runs', '-')} | {row.get('statuses', '-')} | "
                        + " | ".join(mean_ci(row.get(m, "-")) for m in cols) + " |"]
        out += [""]
    return out
# --- end issue 21


# --- issue 22: faults on a schedule (results/faults/, results/faults_mc/) -------------------------
def fault_sections(path):
    """The "### Fault" tables of a tables.md as `y6sim compare` wrote them (C++ statistics)."""
    text = read_text(path)
    out, keep = [], False
    for line in (text or "").splitlines():
        if line.startswith("### "):
            keep = line.startswith("### Fault `")
        if keep:
            out.append(line)
    return out


def faults_md(results):
    folders = [f for f in ("faults", "faults_mc") if os.path.isfile(os.path.join(results, f, "tables.md"))]
    if not folders:
        return []
    out = ["## 6. Faults on a schedule (scenarios/faults/)", "",
           "Rotor losses (detected after 0.1 s, and undetected), a GPS outage and a Monte Carlo over the "
           "lost rotor and the onset (docs/faults.md), every registered controller with the paper gains "
           "(nothing tuned to survive). The tables are copied from each folder's `tables.md`, as "
           "`y6sim compare` computed them: survival with its exact 95 % interval, recovery time over "
           "the runs that recovered, and the errors from the onset to the end.", ""]
    for f in folders:
        out += [f"Source: `{f}/tables.md`.", ""] + fault_sections(os.path.join(results, f, "tables.md")) + [""]
    return out
# --- end issue 22


def build_report(mf, results, scen_dir, series_dir, out_path):
    out_dir = os.path.dirname(os.path.abspath(out_path))
    md = ["# y6sim: reproduction of Patel et al., *An ANN-Assisted Controller for Fast and "
          "Agile UAV Flight*", "",
          "Generated by `scripts/report.py` from the results folder; every number below is read "
          "from the files named in each section. Regenerate it rather than editing it.", ""]

    md += ["## 1. Scenarios and their assumptions", ""]
    headers = scenario_headers(scen_dir) if os.path.isdir(scen_dir) else []
    # scenarios/authors/ holds scenarios too (the authors' pipeline), not include fragments.
    is_top = lambda p: os.sep not in p or p.startswith("authors" + os.sep) or p.startswith("trajectories" + os.sep) or p.startswith("airframes" + os.sep) or p.startswith("faults" + os.sep)  # issues 23, 21, 22
    top = [(p, h) for p, h in headers if is_top(p)]
    shared = [(p, h) for p, h in headers if not is_top(p)]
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
    sweep_mds = sweep_files(results, ".md")
    for path in sweep_mds:
        md += [read_text(path), ""]
    if not sweep_mds:
        md += ["(no sweep_*.md found: run `y6sim sweep` for Table I)", ""]
    compare_csv = os.path.join(results, "compare.csv")
    if os.path.exists(compare_csv):
        a_values, a_counts = read_compare(compare_csv)
        a_tables = authors_tables(mf, a_counts)
        if a_tables:
            md += ["### The same tables through the authors' pipeline (scenarios/authors/)", "",
                   "Each `authors_<scenario>` flies its paper scenario with what the authors' "
                   "public code shows (docs/controllers.md, \"The authors' pipeline\"): step speed "
                   "changes, no reference velocity on the zig-zags, their Y6 attitude and throttle "
                   "mapping for PID_pos and ANN-PD, their ANN time base, rate factor and "
                   "learning rates. Gains are ours. The k_i = 0 rows are PID_pos at the authors' "
                   "GUI default (`authors_<scenario>_pid_ki0`). Cells as above: mean ± standard "
                   "deviation [95 % interval of the mean] over seeds, whole flight, completed runs. "
                   "Table I through the authors' pipeline is the `sweep_authors_circle_5m` table "
                   "above.", ""]
            for t in a_tables:
                md += authors_table_md(mf, a_values, a_counts, t)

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
        unknown = mf.unknown(c for _, c in counts)
        if unknown:
            print(f"warning: compare.csv has runs of {', '.join(unknown)}, not a controller of "
                  f"{mf.path}: left out of the reading", file=sys.stderr)
            counts = {k: v for k, v in counts.items() if k[1] not in unknown}
        table_lines, notes, tally, pairs = reading_tables(mf, values, counts)
        bad = {k: v for k, v in counts.items() if v[0] < v[1]}
        md += [f"From `{os.path.relpath(compare_csv, out_dir)}`: whole-flight metrics, means over "
               "the completed seeds of each controller; the paper's numbers and the controllers' "
               f"names from `{os.path.relpath(mf.path, out_dir)}`. \"ordering\" compares the "
               "order (best first) of our means with the paper's, among the controllers the "
               f"paper flew; a controller it did not fly is ranked in ours and shown as "
               f"\"{NOT_IN_PAPER}\" in the paper's column. \"neighbours, paired test\" gives "
               "each adjacent pair in our order with the Holm-corrected exact Wilcoxon p of its "
               "per-seed differences (pairs.csv): `<` separated, `≈` a tie our seeds do not "
               "separate; the ordering verdict counts only separated steps.", ""]
        if unknown:
            md += [f"compare.csv also has runs of {', '.join(f'`{c}`' for c in unknown)}, which "
                   f"the manifest does not list: left out.", ""]
        md += table_lines + [""] + (notes + [""] if notes else [])
        md += tally_md(tally, "Our pipeline")
        if bad:
            parts = []
            for (scen, ctrl), (done, total, statuses) in sorted(bad.items()):
                why = ", ".join(f"{k} {n}" for k, n in statuses.items() if k != "completed")
                parts.append(f"{scen}/{ctrl}: {total - done} of {total} ({why})")
            md += ["Runs that did not complete (excluded from the means): " + "; ".join(parts)
                   + ".", ""]
        else:
            md += ["Every run in compare.csv completed.", ""]
        if pairs:
            lines, agree = reading_pairs(mf, pairs)
            md += ["### Each pair of controllers the paper flew, relative difference", "",
                   "(A - B) / B per paper column, in the paper and in our means; negative: A "
                   "lower. The paper's headline improvements of its ANN-assisted controller over "
                   "the two PIDs are rows of this kind (Table III, MAE).", ""] + lines + [
                       "", f"The sign of the difference agrees in {agree} of {len(pairs)} "
                       "comparisons."]
            missing = not_in_paper(mf, counts)
            if missing:
                md += ["", "Not in the paper (no pair to compare): "
                       + ", ".join(mf.display(c) for c in missing)
                       + "; its values are in the table above."]
            md += [""]
        a_tables = authors_tables(mf, counts)
        if a_tables:
            md += ["### The authors' pipeline: agreement", "",
                   "The same reading for the `authors_` scenarios (the k_i = 0 rows are not part "
                   "of it: they are a sensitivity row of one controller).", ""]
            md += agreement_md(mf, values, counts, a_tables, out_dir, compare_csv, "Authors' pipeline")
            why = authors_why(mf, values, counts, a_tables)
            if why:
                md += ["#### Why columns disagree there, as measured", ""] + why + [""]
        alt = reading_other_definition(mf, values, counts) + reading_other_definition(mf, values, counts, a_tables)
        if alt:
            md += ["### The other definition of a column", ""] + alt + [""]
        maxdev = reading_max_deviation(mf, values, counts)
        if maxdev:
            md += ["### Maximum deviation from the path (the paper's text on Fig. 6)", "",
                   "Paper: the maximum deviation from the trajectory per controller and segment, "
                   "as its text on Fig. 6 gives it. Ours: `max_deviation` (largest distance to "
                   f"the path) per segment of `{mf.max_deviation.get('scenario')}`.", ""]
            md += maxdev + [""]
    else:
        md += [f"(compare.csv not found under {results}: no reading of Tables II and III)", ""]

    sweep_csvs = [p for p in sweep_files(results, ".csv") if not p.endswith("_timing.csv")]
    sweep_lines = reading_sweep(mf, sweep_csvs or sweep_mds)
    if sweep_lines:
        md += ["### Table I (hidden neurons)", ""] + sweep_lines + [""]
    series_lines = reading_series(mf, series_dir)
    if series_lines:
        md += ["### The paper's statements on Figures 5-7, checked on the plotted flights", "",
               f"From the time series under `{os.path.relpath(series_dir, out_dir)}`; one seed, "
               "so these are illustrations, not statistics.", ""] + series_lines + [""]

    md += ["### Modelling assumptions that plausibly explain differences", ""]
    compared = (mf.ordered(c for _, c in read_compare(compare_csv)[1])
                if os.path.exists(compare_csv) else [])
    md += [f"- {a}" for a in assumptions_list(mf, compared or mf.controllers)] + [""]
    md += trajectories_md(results, mf)  # issue 23
    md += airframes_md(results, mf)  # issue 21
    md += faults_md(results)  # issue 22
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
    try:
        mf = manifest_mod.load(os.path.join(args.results, manifest_mod.FILENAME))
    except manifest_mod.ManifestError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    write_atomic(out, build_report(mf, args.results, args.scenarios, series, out))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
