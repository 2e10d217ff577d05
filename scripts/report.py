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
or not at all (temporary file, then os.replace). Needs the standard library and numpy, not
matplotlib (scripts/results_io.py reads the sweeps and series). Without results/manifest.json it stops with
a message.
"""

import argparse
import csv
import glob
import json
import math
import os
import statistics
import sys
import tempfile
from collections import defaultdict

sys.dont_write_bytecode = True  # importing the readers must not leave __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import manifest as manifest_mod  # noqa: E402
try:
    import numpy as np  # noqa: E402  (the time series; the text needs no matplotlib)
except ImportError:
    print(f"error: report.py needs numpy; {sys.executable} cannot import it: run it with "
          "/usr/bin/python3 (Debian: apt-get install python3-numpy)", file=sys.stderr)
    sys.exit(1)
import results_io  # noqa: E402  (the sweep and series readers)
import report_hover  # noqa: E402  (the final-hover section, issue 26)

NOT_IN_PAPER = "-"

FIGURES = [
    ("fig5_trajectory_3d.png", "Fig. 5: 3D trajectory of each controller against the reference."),
    ("fig6_top_view.png", "Fig. 6 (left): top view (x-y)."),
    ("fig6_tracking_error.png", "Fig. 6 (right): tracking error p - p_ref(t) in x, y, z and its "
     "norm; vertical lines: segment boundaries; grey: before metrics start."),
    ("fig7_speed_accel.png", "Fig. 7: ground speed |v| and acceleration |dv/dt| (central "
     "difference of the logged truth velocity)."),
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
        self.diffs = {}

    def pair_diff(self, scenario, a, b, metric):
        """(n, mean, lo, hi) of the per-seed difference a - b (pairs.csv, either order), or None."""
        d = self.diffs.get((scenario, a, b, metric))
        if d is not None:
            return d
        d = self.diffs.get((scenario, b, a, metric))
        return None if d is None else (d[0], -d[1], -d[3], -d[2])

    def stat(self, key):
        return self.summary.get(key, Stat())

    def pair_p(self, scenario, a, b, metric):
        """The exact Wilcoxon p of the per-seed difference a - b (pairs.csv), or None."""
        return self.pairs.get((scenario, a, b, metric), self.pairs.get((scenario, b, a, metric)))


def read_pairs(path, into, diffs=None):
    """Adds pairs.csv's whole-flight Wilcoxon p-values to `into`: {(scenario, A, B, metric): p},
    and to `diffs` the paired difference A - B: {(scenario, A, B, metric): (n, mean, lo, hi)} (the
    C++ statistics module's mean and 95 % t-interval of the per-seed differences)."""
    if not os.path.exists(path):
        return
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            if row["point"]:
                continue
            num = lambda k: float(row[k]) if row[k] not in ("", "nan") else math.nan
            key = (row["scenario"], row["controller_a"], row["controller_b"], row["metric"])
            into[key] = num("wilcoxon_p")
            if diffs is not None:
                diffs[key] = (int(row["n"]), num("mean_diff"), num("ci95_lo"), num("ci95_hi"))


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


def pct1(x):
    """A percentage with one decimal below 10 % (the claims' intervals), whole above."""
    return f"{100.0 * x:+.1f} %" if abs(x) < 0.1 else pct(x)


def read_compare(path):
    """{(scenario, controller, segment, metric): [values of completed runs]} and the run counts
    {(scenario, controller): (completed, total, {status: count})}. The authors' pipeline's
    compare.csv and the final hover's (`authors/compare.csv`, `hover/compare.csv` beside `path`,
    written by the main job) are read with it."""
    values = Values()
    runs = defaultdict(dict)
    paths = [path]
    for folder in ("authors", "hover"):  # the authors' pipeline; the final hover (issue 26)
        extra = os.path.join(os.path.dirname(path), folder, "compare.csv")
        if os.path.exists(extra):
            paths.append(extra)
    for p in paths:
        read_summary(os.path.join(os.path.dirname(p), "summary.csv"), values.summary)
        read_pairs(os.path.join(os.path.dirname(p), "pairs.csv"), values.pairs, values.diffs)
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


def order_text(mf, order, values=None, higher=False):
    """`order` (best first) as "A < B < C" (lower is better) or "A > B > C" (higher is better),
    or with values "A 1.2, B 3.4"."""
    if values is None:
        return (" > " if higher else " < ").join(mf.display(c) for c in order)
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
            sep = ">" if higher else "<"  # best first: the sign the numbers have
            tie_text = "; ".join(f"{mf.display(a)} {sep if q < ALPHA else '≈'} {mf.display(b)} (Holm p {fmt(q)})"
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
                text += f", {same} ({order_text(mf, o_p, higher=higher)})"
            alt.append(text + ".")
    return alt


def reading_sweep(mf, sweep_paths):
    out = []
    for path in sweep_paths:
        try:
            key, data = results_io.read_sweep(path)
            paper, paper_title = results_io.paper_sweep_columns(results_io.sweep_manifest(path, mf), key)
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
            out.append(f"- `{os.path.basename(path)}`, error (`{metric}`) over N2 = {', '.join(map(str, ns))}: ours "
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
            text = (f"- `{os.path.basename(path)}`, time per update (median over seeds) grows {fmt(growth)}-fold from N2 = "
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
    """Checks of the paper's statements on its figures (the manifest's
    paper.figure_statements: scenario, and per statement the check, segment and text) against
    the plotted flights of that scenario (every controller with a run; the series' own manifest
    when it has one)."""
    spec = mf.paper.get("figure_statements") or {}
    scenario, statements = spec.get("scenario"), spec.get("statements") or []
    if not scenario or not statements or not series_dir or not os.path.isdir(series_dir):
        return []
    try:
        series_mf = results_io.series_manifest(series_dir, scenario)
    except manifest_mod.ManifestError:
        series_mf = mf
    try:
        runs = results_io.find_runs(series_dir, scenario, None, series_mf)
    except (ValueError, OSError) as e:
        return [f"- Time series not read: {e}."]
    if not runs:
        return []
    seg = {name: (t0, t1) for name, t0, t1 in results_io.segments_of(runs)}
    seed, names = runs[0].seed, series_mf
    out = []
    for st in statements:
        check, sname = st.get("check"), st.get("segment")
        if sname not in seg:
            out.append(f"- Paper: \"{st.get('text')}\". Not checked: the flights have no segment `{sname}`.")
            continue
        t0, t1 = seg[sname]
        got = {}
        for r in runs:
            p, ref = r.vec("p"), r.vec("p_ref")
            end = ref[-1]
            after = r.t >= t0
            if check == "fastest_on_segment":
                mask = after & (r.t <= t1)
                if mask.any():
                    got[r.controller] = float(np.linalg.norm(r.vec("v"), axis=1)[mask].mean())
            elif check == "first_near_end":
                near = np.nonzero((np.linalg.norm(p - end, axis=1) < float(st["radius_m"])) & after)[0]
                if len(near):
                    got[r.controller] = float(r.t[near[0]])
            elif check == "overshoot_past_end":
                direction = end - ref[int(np.searchsorted(r.t, t0))]
                if np.linalg.norm(direction) > 0:
                    got[r.controller] = float(np.max((p - end) @ (direction / np.linalg.norm(direction))))
            elif check == "max_abs_e_z_from":
                if after.any():
                    got[r.controller] = float(np.max(np.abs(p[after, 2] - ref[after, 2])))
        if not got:
            continue
        higher = check == "fastest_on_segment"
        o = ordering(got, higher)
        text = f"- Paper: \"{st.get('text')}\". Ours (seed {seed}, "
        if check == "fastest_on_segment":
            text += (f"mean |v| over segment `{sname}`): {order_text(names, o, got)} m/s, so "
                     f"{names.display(o[0])} is fastest.")
        elif check == "first_near_end":
            text += (f"first time within {fmt(float(st['radius_m']))} m of the end point from the start of "
                     f"`{sname}` on): {order_text(names, o, got)} s (the reference reaches it at "
                     f"t = {fmt(t1)} s).")
        elif check == "overshoot_past_end":
            text += f"overshoot past the end point along segment `{sname}`): {order_text(names, o, got)} m."
        else:
            text += f"largest |e_z| from the start of segment `{sname}` on): {order_text(names, o, got)} m."
        out.append(text)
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


def assumptions_list(mf, names, docs_dir):
    """The controllers compared (from the manifest), then the bullets of the "Modelling
    assumptions" section of docs/reproduction.md (where the scenario facts are written)."""
    out = ["Controllers compared: " + controllers_text(mf, names) + ". A controller run at the "
           "inner-loop rate updates more often on the same estimate than one at the position rate, "
           "which is part of the comparison (docs/controllers.md)."]
    path = os.path.join(docs_dir, "reproduction.md")
    if not os.path.exists(path):
        return out + [f"(the other assumptions are in docs/reproduction.md, not found under {docs_dir})"]
    section, bullets = False, []
    with open(path) as f:
        for line in f:
            if line.startswith("## "):
                section = line.strip() == "## Modelling assumptions"
            elif section and line.startswith("- "):
                bullets.append(line[2:].strip())
            elif section and line.startswith("  ") and bullets:
                bullets[-1] += " " + line.strip()
    return out + bullets


def scenario_headers(scen_dir):
    """[(relative path, header as Markdown)] of scenario YAML files: top level first, then
    shared. The header is the file's leading comment: its prose lines joined into paragraphs (a
    bare `#` ends one), its indented lines (a table of overrides and their sources, say) kept as
    they are laid out, in a text block."""
    files = sorted(glob.glob(os.path.join(scen_dir, "*.yaml")))
    files += sorted(glob.glob(os.path.join(scen_dir, "*", "*.yaml")))
    out = []
    for path in files:
        lines = []
        with open(path) as f:
            for line in f:
                if not line.startswith("#"):
                    break
                text = line[1:].rstrip("\n").rstrip()
                lines.append(text[1:] if text.startswith(" ") else text)
        out.append((os.path.relpath(path, scen_dir), header_markdown(lines)))
    return out


def header_markdown(lines):
    """Comment lines (without their `#`) as Markdown: paragraphs of the prose lines (a blank
    line or a change of indentation ends one); a run of lines indented by two spaces or more
    that is laid out in columns (a gap of three spaces inside a line, or lines indented deeper
    than the run's first: a table of overrides and their sources) as a fenced text block."""
    runs = []  # [(indented, [line])]: consecutive lines of one kind; a blank line ends a run
    for line in lines:
        if not line.strip():
            runs.append((False, []))
            continue
        indented = line.startswith("  ")
        if not runs or runs[-1][0] != indented or not runs[-1][1]:
            runs.append((indented, []))
        runs[-1][1].append(line)
    blocks = []
    for indented, run in runs:
        if not run:
            continue
        first = len(run[0]) - len(run[0].lstrip())
        columns = any("   " in l.strip() or len(l) - len(l.lstrip()) > first for l in run)
        if indented and columns:
            blocks.append("\n".join(["```text"] + run + ["```"]))
        else:
            blocks.append(" ".join(l.strip() for l in run))
    return "\n\n".join(blocks)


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


def variants_of(counts, scen):
    """The sensitivity variants of a scenario flown beside it: [(variant scenario, label)] for
    every `<scen>_<suffix>` with runs, label the suffix in words, sorted by name. A scenario
    whose name extends another flown scenario's that itself extends scen (authors_zigzag_line
    for authors_zigzag) belongs to that longer one."""
    flown = {s for s, _ in counts}
    longer = [b for b in flown if b.startswith(scen + "_") and b in BASE_NAMES]
    names = sorted(v for v in flown if v.startswith(scen + "_") and v not in longer
                   and not any(v == b or v.startswith(b + "_") for b in longer))
    return [(v, v[len(scen) + 1:].replace("_", " ")) for v in names]


BASE_NAMES = set()  # the scenarios of the paper tables, with and without AUTHORS_PREFIX (build_report)


def authors_table_md(mf, values, counts, table):
    """A table laid out as tables.md for an authors_ scenario, with the rows of its sensitivity
    variants (`authors_<scenario>_<suffix>`, e.g. the velocity as measured) when they were flown."""
    scen = table["scenario"]
    rows = [(c, scen, mf.display(c)) for c in scenario_controllers(mf, counts, scen)]
    for v, label in variants_of(counts, scen):
        rows += [(c, v, f"{mf.display(c)} ({label})") for c in scenario_controllers(mf, counts, v)]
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


def headline_pairs(mf):
    """The (a, b) controller pairs of the paper's relative_difference claims, in claim order."""
    out = []
    for c in mf.claims:
        if c.get("kind") == "relative_difference" and (c["a"], c["b"]) not in out:
            out.append((c["a"], c["b"]))
    return out


def authors_why(mf, values, counts, tables):
    """Measured reasons for the authors' pipeline's disagreements: for each pair of the paper's
    headline claims (a against b), the relative difference of the means per column in the
    authors' pipeline, in each of its sensitivity variants, and in y6sim's pipeline."""
    out = []
    for a, b in headline_pairs(mf):
        for table in tables:
            scen = table["scenario"]
            base = scen[len(AUTHORS_PREFIX):]
            flights = [(scen, "authors' pipeline")] + [(v, label) for v, label in variants_of(counts, scen)]
            flights.append((base, "y6sim's pipeline"))
            parts = []
            for col in table["columns"]:
                m = col["metric"]
                cells = []
                for sc, label in flights:
                    va = values.stat((sc, a, "whole", m)).mean
                    vb = values.stat((sc, b, "whole", m)).mean
                    if (sc, a) in counts and (sc, b) in counts and not math.isnan(va) and vb and not math.isnan(vb):
                        cells.append(f"{label} {pct((va - vb) / vb)}")
                if cells:
                    parts.append(f"{col['title']}: " + ", ".join(cells))
            if parts:
                out.append(f"- {table['title']} (`{scen}`), {mf.display(a)} against {mf.display(b)}: "
                           + "; ".join(parts) + ".")
    if out:
        out = ["Relative differences of the means (a - b) / b, negative: the first controller lower, "
               "in the authors' pipeline, in each of its sensitivity variants (docs/controllers.md, "
               "section 8: `as_measured` keeps the authors' gains with the velocity not doubled; "
               "`y6sim_gains` flies y6sim's gains file over the pipeline, velocity as measured) and "
               "in y6sim's pipeline. The step from one to the next is what that change does; the "
               "ANN's time base is the same in all but the last (docs/ann.md, \"Time base\").", ""] + out
    return out


# --- issue 26: the paper's central claims (manifest paper.claims), each judged from the data ---

def pipelines_of(counts, scen):
    """[(scenario, pipeline label)] of a paper scenario flown in y6sim's pipeline and the
    authors' (`authors_<scenario>`), those with runs."""
    flown = {s for s, _ in counts}
    return [(sc, label) for sc, label in ((scen, "y6sim's pipeline"),
                                          (AUTHORS_PREFIX + scen, "authors' pipeline")) if sc in flown]


def claim_relative(mf, values, counts, claim):
    """A relative_difference claim: the paper's (a - b) / b from its table, ours from the paired
    per-seed difference a - b (pairs.csv: mean and 95 % t-interval, divided by b's mean) in each
    pipeline. Verdict: reproduced when the paired test separates a from b in the paper's
    direction and the paper's value lies in our interval; direction only when it is separated
    in the paper's direction but the paper's value is outside the interval; else not."""
    table = mf.table(claim["table"])
    col = next((c for c in table["columns"] if c["metric"] == claim["metric"]), None) if table else None
    if col is None:
        return [f"- {claim['text']}: table {claim.get('table')} or its column is not in the manifest."]
    a, b, m = claim["a"], claim["b"], claim["metric"]
    paper = paper_values(col)
    p_rel = (paper[a] - paper[b]) / paper[b]
    out = [f"- **{claim['text']}.** Paper: {mf.display(a)} {fmt(paper[a])} against {mf.display(b)} "
           f"{fmt(paper[b])} ({col['title']}, {table['title']}), (a - b) / b = {pct(p_rel)}."]
    for scen, label in pipelines_of(counts, table["scenario"]):
        mean_b = values.stat((scen, b, "whole", m)).mean
        d = values.pair_diff(scen, a, b, m)
        p = values.pair_p(scen, a, b, m)
        if d is None or not mean_b or math.isnan(mean_b):
            out.append(f"  - {label} (`{scen}`): no paired comparison of {m}.")
            continue
        n, diff, lo, hi = d
        rel, rlo, rhi = diff / mean_b, lo / mean_b, hi / mean_b
        separated = p is not None and not math.isnan(p) and p < ALPHA
        same_dir = (rel < 0) == (p_rel < 0)
        inside = rlo <= p_rel <= rhi
        if separated and same_dir and inside:
            verdict = "**reproduced** (direction and size)"
        elif separated and same_dir:
            verdict = (f"**direction reproduced, size not** (the paper's {pct(p_rel)} is outside "
                       "our interval)")
        elif separated:
            verdict = "**not reproduced**: separated in the opposite direction"
        else:
            verdict = "**not reproduced**: our seeds do not separate the two"
        out.append(f"  - {label} (`{scen}`, {n} paired seeds): (a - b) / b = {pct1(rel)} "
                   f"[{pct1(rlo)}, {pct1(rhi)}] (paired difference {fmt(diff)} [{fmt(lo)}, {fmt(hi)}] "
                   f"over {mf.display(b)}'s mean {fmt(mean_b)}; Wilcoxon p {fmt(p)}): {verdict}.")
        variants = variants_of(counts, scen)
        cells = []
        for v, vlabel in variants:
            va, vb = values.stat((v, a, "whole", m)).mean, values.stat((v, b, "whole", m)).mean
            if vb and not math.isnan(va) and not math.isnan(vb):
                cells.append(f"{vlabel} {pct((va - vb) / vb)}")
        if cells:
            out.append(f"    Measured reasons (the same difference of the means in the sensitivity "
                       f"variants, one change each): {'; '.join(cells)}.")
    return out


def claim_final_hover(mf, values, counts, claim):
    """A final_hover claim: the controller's mean speed (`mean_speed`) in the segment after the
    reference stops (its peak-to-peak motion is in report_hover's section), against the other
    controllers the paper flew, with
    the 95 % intervals of summary.csv. Verdict: reproduced when its interval reaches down to the
    others' (it is not above every one of them)."""
    scen, seg, c = claim["scenario"], claim["segment"], claim["controller"]
    paper_flew = set()
    for t in mf.tables:
        for col in t["columns"]:
            paper_flew |= set(paper_values(col))
    out = [f"- **{claim['text']}.** Measured: mean |v| (`mean_speed`) in segment `{seg}` of "
           f"`{scen}`, mean [95 % interval] over seeds."]
    for sc, label in pipelines_of(counts, scen):
        stats = {k: values.stat((sc, k, seg, "mean_speed")) for k in scenario_controllers(mf, counts, sc)}
        stats = {k: st for k, st in stats.items() if st.n > 0}
        if c not in stats:
            out.append(f"  - {label} (`{sc}`): no `mean_speed` of {mf.display(c)} in `{seg}` "
                       "(compare.csv has no such metric or segment).")
            continue
        others = {k: st for k, st in stats.items() if k != c and k in paper_flew}
        cells = ", ".join(f"{mf.display(k)} {st.text()}" for k, st in stats.items())
        if not others:
            out.append(f"  - {label} (`{sc}`): {cells} m/s; no other controller the paper flew to "
                       "compare with.")
            continue
        top = max(st.hi for st in others.values())
        slowest = min(st.mean for st in others.values())
        if stats[c].lo <= top:
            verdict = "**reproduced**: it settles as the others do"
        else:
            verdict = (f"**not reproduced**: it keeps moving, {fmt(stats[c].mean / slowest)} times "
                       "the mean speed of the stillest other controller the paper flew")
        out.append(f"  - {label} (`{sc}`): {cells} m/s: {verdict}.")
    return out


def claim_flat_sweep(mf, results, claim):
    """A flat_sweep claim: the spread (max - min over the swept values, of the means over seeds)
    of our error against the paper's, and the growth of the time per update, per sweep folder of
    the claim's sweep (y6sim's and the authors' pipeline)."""
    sweep = next((w for w in mf.sweeps if w.get("id") == claim["sweep"]), None)
    if sweep is None:
        return [f"- {claim['text']}: sweep {claim['sweep']} is not in the manifest."]
    p_err = [float(r["error_m"]) for r in sweep["rows"]]
    p_spread = (max(p_err) - min(p_err)) / (sum(p_err) / len(p_err))
    p_ms = [float(r["time_ms"]) for r in sweep["rows"]]
    out = [f"- **{claim['text']}.** Paper ({sweep['title']}): error {fmt(min(p_err))}-{fmt(max(p_err))} m "
           f"(max - min = {fmt(100 * p_spread)} % of the mean), time per loop {fmt(p_ms[-1] / p_ms[0])}-fold "
           f"from the first to the last value."]
    names = {"sweep_" + sc + ".csv": label for sc, label in ((sweep["scenario"], "y6sim's pipeline"),
                                                             (AUTHORS_PREFIX + sweep["scenario"], "authors' pipeline"))}
    for path in sweep_files(results, ".csv"):
        label = names.get(os.path.basename(path))
        if not label:
            continue
        try:
            key, data = results_io.read_sweep(path)
        except (ValueError, OSError) as e:
            out.append(f"  - {label}: `{os.path.basename(path)}` not read ({e}).")
            continue
        metric = next((c["metric"] for t in mf.tables for c in t["columns"]
                       if t["scenario"] == sweep["scenario"]), "contour")
        means = {n: sum(d[metric]) / len(d[metric]) for n, d in data.items() if d.get(metric)}
        if len(means) < 2:
            continue
        spread = (max(means.values()) - min(means.values())) / (sum(means.values()) / len(means))
        ms = {n: statistics.median(d["ms"]) for n, d in data.items() if d["ms"]}
        growth = ms[max(ms)] / ms[min(ms)] if len(ms) >= 2 else math.nan
        flat = spread <= p_spread
        out.append(f"  - {label} (`{os.path.basename(path)}`): `{metric}` max - min = "
                   f"{fmt(100 * spread)} % of the mean, time per update {fmt(growth)}-fold: "
                   + ("**reproduced** (flat, within the paper's own variation)" if flat else
                      "**not reproduced** (our error varies more than the paper's)")
                   + "; with the hidden weights fixed the ANN's output does not depend on N2 "
                   "(docs/ann.md), so flatness is expected by construction.")
    return out


def claims_md(mf, values, counts, results):
    """The paper's central claims, each stated as reproduced or not in each pipeline."""
    out = []
    for claim in mf.claims:
        kind = claim.get("kind")
        if kind == "relative_difference":
            out += claim_relative(mf, values, counts, claim)
        elif kind == "final_hover":
            out += claim_final_hover(mf, values, counts, claim)
        elif kind == "flat_sweep":
            out += claim_flat_sweep(mf, results, claim)
    if not out:
        return []
    return (["### The paper's central claims", "",
             "Each claim as `scenarios/paper/paper_tables.yaml` states it (through the manifest), "
             f"judged in both pipelines from compare.csv, pairs.csv and summary.csv (α = {ALPHA}). "
             "Reasons not measured here: the paper's real flights met disturbances (gusts, "
             "ground effect, battery sag, the real estimator) that the simulation does not have "
             "(\"Modelling assumptions\" below).", ""] + out + [""])
# --- end issue 26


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
    stats = Values()
    read_summary(os.path.join(os.path.dirname(path), "summary.csv"), stats.summary)
    out = ["## 5. Trajectories from data (scenarios/trajectories/)", "",
           "Controller-study references, not the paper's (docs/trajectories.md, \"The scenarios of "
           "scenarios/trajectories/\"): every registered controller, the same wind and noise per seed. "
           "Cells: mean [95 % t-interval of the mean] over the completed seeds (`summary.csv`, the "
           "C++ statistics), whole flight after the start "
           f"hover; runs from `{os.path.relpath(path, results)}`. A controller that did not complete a run "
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
            cells = [stats.stat((s, c, "whole", m)).text() if values.get((s, c, m)) else "-"
                     for m, _ in TRAJECTORY_METRICS]
            status = f"{done}/{len(st)}" + (f" ({', '.join(others)})" if others else "")
            out += [f"| {c} | {status} | " + " | ".join(cells) + " |"]
        out += [""]
    return out
# --- end issue 23


# --- issue 21: the paper's scenarios on other airframes (results/airframes/) --------------------
AIRFRAME_METRICS = ["euclidean", "rmse", "contour", "max_deviation"]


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
    # The airframes in the order the batch flew them (its manifest's scenarios), others after.
    try:
        with open(os.path.join(results, "airframes", manifest_mod.FILENAME)) as f:
            flown = json.load(f).get("batch", {}).get("scenarios", [])
    except (OSError, ValueError):
        flown = []
    batch_order = []
    for scen in flown:
        base = next((b for b in bases if scen.endswith("_" + b)), None)
        if base is not None and scen[:-len(base) - 1] not in batch_order:
            batch_order.append(scen[:-len(base) - 1])
    groups = {}  # base scenario -> [(airframe, controller rows)]
    for scen, (_, rows) in other.items():
        base = next((b for b in bases if scen.endswith("_" + b)), None)
        if base is None:
            continue
        groups.setdefault(base, []).append((scen[:-len(base) - 1], rows))
    out = ["## 6. The paper's scenarios on other airframes (scenarios/airframes/)", "",
           "The paper's scenarios flown by the airframes of scenarios/airframes/ (each file's header "
           "in section 1 names its vehicle; sources and conversions in scenarios/vehicles/ and "
           "docs/models.md, \"Airframe vehicles of scenarios/airframes/\"), every registered "
           "controller with the paper gains (no tuning to an airframe), the same wind and noise per "
           "seed. Cells: mean [95 % t-interval of the mean] over the completed runs, whole flight "
           "after the start hover, as `y6sim compare` computed them: the paper vehicle's rows from "
           f"`tables.md` (the main comparison, its seeds), the others from `{os.path.relpath(path, results)}`. "
           "A run that crashed or diverged is a result: the statuses column counts them and the "
           "means leave them out.", ""]
    for base in [b for b in main if b in groups]:
        order = lambda item: (batch_order.index(item[0]) if item[0] in batch_order else len(batch_order), item[0])
        airframes = [("paper vehicle", main[base][1])] + sorted(groups[base], key=order)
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
    out = ["## 7. Faults on a schedule (scenarios/faults/)", "",
           "The fault scenarios of scenarios/faults/ (each file's header in section 1 says what fails, "
           "when, and whether it is detected) and their Monte Carlo (docs/faults.md), every registered "
           "controller with the paper gains "
           "(nothing tuned to survive). The tables are copied from each folder's `tables.md`, as "
           "`y6sim compare` computed them: survival with its exact 95 % interval, recovery time over "
           "the runs that recovered, and the errors from the onset to the end.", ""]
    for f in folders:
        out += [f"Source: `{f}/tables.md`.", ""] + fault_sections(os.path.join(results, f, "tables.md")) + [""]
    return out
# --- end issue 22


# --- issue 26: variants of the paper scenarios (results/variants/: one model change each) ------

def variants_md(results, mf):
    """Each scenario of results/variants/ beside the paper scenario it varies (the longest paper
    scenario name it extends), on that scenario's paper columns: mean [95 % interval] over the
    completed seeds, whole flight, from the two folders' summary.csv (C++ statistics)."""
    folder = os.path.join(results, "variants")
    path = os.path.join(folder, "compare.csv")
    if not os.path.exists(path):
        return []
    v_values = Values()
    read_summary(os.path.join(folder, "summary.csv"), v_values.summary)
    # compare.csv has one row per metric and segment of a run: count runs by seed, not rows.
    seeds = defaultdict(dict)
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            seeds[(row["scenario"], row["controller"])][row["seed"]] = row["status"]
    v_counts = {k: (sum(st == "completed" for st in v.values()), len(v)) for k, v in seeds.items()}
    base_values, base_counts = read_compare(os.path.join(results, "compare.csv"))

    def speed_cap(path, scenario_file=None):
        """The speed-cap line of `y6sim vehicle-info` (vehicles.txt: one block per file, each
        starting with "<file>: valid vehicle"), of the block of scenario_file (any when None)."""
        if not os.path.exists(path):
            return None
        block = scenario_file is None
        with open(path) as f:
            for line in f:
                if line.endswith(": valid vehicle\n"):
                    block = scenario_file is None or line.startswith(scenario_file + ":")
                elif block and "level-flight speed" in line:
                    return line.strip()
        return None
    tables = {t["scenario"]: t for t in mf.tables}
    out = []
    for scen in sorted({s for s, _ in v_counts}):
        base = max((b for b in tables if scen.startswith(b + "_")), key=len, default=None)
        if base is None:
            continue
        cols = tables[base]["columns"]
        head = "| Controller | scenario | runs | " + " | ".join(c["title"] for c in cols) + " |"
        out += [f"### `{scen}` beside `{base}`", ""]
        caps = [(base, speed_cap(os.path.join(results, "vehicle.txt"))),
                (scen, speed_cap(os.path.join(folder, "vehicles.txt"), f"scenarios/variants/{scen}.yaml"))]
        out += [f"- `{s_}` (`y6sim vehicle-info`): {cap}." for s_, cap in caps if cap]
        out += ["", head, "|---|---|---|" + "---|" * len(cols)]
        for c in mf.ordered({k for s, k in v_counts if s == scen}):
            for sc, vals, counts in ((base, base_values, base_counts), (scen, v_values, v_counts)):
                if (sc, c) not in counts:
                    continue
                done, total = counts[(sc, c)][:2]
                out.append(f"| {mf.display(c)} | `{sc}` | {done}/{total} | "
                           + " | ".join(vals.stat((sc, c, "whole", col["metric"])).text() for col in cols) + " |")
        out += [""]
    if not out:
        return []
    return (["## 8. Variants of the paper scenarios (scenarios/variants/)", "",
             "One model change each, commented in its file (e.g. the authors' rotor drag: "
             "docs/controllers.md, section 8, \"Settings that are inferred\"), every registered "
             "controller, the same wind and noise per seed as the scenario it varies. Cells: mean "
             "[95 % interval] over the completed runs, whole flight, from `variants/summary.csv` and "
             "the main `summary.csv`; the variant's seeds are its own folder's.", ""] + out)
# --- end issue 26


def build_report(mf, results, scen_dir, series_dir, out_path, docs_dir="docs"):
    out_dir = os.path.dirname(os.path.abspath(out_path))
    BASE_NAMES.clear()
    for t in list(mf.tables) + list(mf.sweeps):
        BASE_NAMES.update({t["scenario"], AUTHORS_PREFIX + t["scenario"]})
    md = ["# y6sim: reproduction of Patel et al., *An ANN-Assisted Controller for Fast and "
          "Agile UAV Flight*", "",
          "Generated by `scripts/report.py` from the results folder; every number below is read "
          "from the files named in each section. Regenerate it rather than editing it.", ""]

    md += ["## 1. Scenarios and their assumptions", ""]
    headers = scenario_headers(scen_dir) if os.path.isdir(scen_dir) else []
    # A scenario names itself (a top-level `name:` key); an include fragment does not.
    def is_top(rel):
        with open(os.path.join(scen_dir, rel)) as f:
            return any(line.startswith("name:") for line in f)
    top = [(p, h) for p, h in headers if is_top(p)]
    shared = [(p, h) for p, h in headers if not is_top(p)]
    for p, h in top:
        md += [f"### `{os.path.splitext(os.path.basename(p))[0]}` (scenarios/{p})", "",
               h or "(no comment header)", ""]
    if shared:
        md += ["### Files included by the scenarios", ""]
        for p, h in shared:
            item = f"- `scenarios/{p}`: {h or '(no comment header)'}"
            md += [item.replace("\n", "\n  ")]  # a block of the header stays in the item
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
                   "mapping, their ANN time base and rate factor, their GUI gains and their "
                   "doubled-velocity odometry (scenarios/controllers/authors_gains.yaml). Rows marked "
                   "in brackets are the sensitivity variants `authors_<scenario>_<suffix>` (e.g. "
                   "the velocity as measured, or y6sim's gains). Cells as above: mean ± standard "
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
        md += claims_md(mf, values, counts, results)  # issue 26: the reading opens with them
        hover_claim = next((c["text"] for c in mf.claims if c.get("kind") == "final_hover"), None)
        md += report_hover.hover_section(results, claim=hover_claim,
                                         heading="### The final hover: the ANN's limit cycle")
        md += ["### Every paper column", ""]
        md += [f"From `{os.path.relpath(compare_csv, out_dir)}`: whole-flight metrics, means over "
               "the completed seeds of each controller; the paper's numbers and the controllers' "
               f"names from `{os.path.relpath(mf.path, out_dir)}`. \"ordering\" compares the "
               "order (best first) of our means with the paper's, among the controllers the "
               f"paper flew; a controller it did not fly is ranked in ours and shown as "
               f"\"{NOT_IN_PAPER}\" in the paper's column. \"neighbours, paired test\" gives "
               "each adjacent pair in our order with the Holm-corrected exact Wilcoxon p of its "
               "per-seed differences (pairs.csv): `<` (lower is better) or `>` (higher is better) "
               "separated, `≈` a tie our seeds do not separate; the ordering verdict counts only "
               "separated steps.", ""]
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
                   "The same reading for the `authors_` scenarios (their sensitivity variants are "
                   "not part of it: they fly two controllers each).", ""]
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
    sweep_lines = reading_sweep(mf, sweep_csvs)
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
    md += [f"- {a}" for a in assumptions_list(mf, compared or mf.controllers, docs_dir)] + [""]
    md += trajectories_md(results, mf)  # issue 23
    md += airframes_md(results, mf)  # issue 21
    md += faults_md(results)  # issue 22
    md += variants_md(results, mf)  # issue 26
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
    ap.add_argument("--docs", default=None,
                    help="docs folder, for docs/reproduction.md (default: beside the scenario folder)")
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
    docs = args.docs or os.path.join(os.path.dirname(os.path.abspath(args.scenarios)), "docs")
    write_atomic(out, build_report(mf, args.results, args.scenarios, series, out, docs))
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
