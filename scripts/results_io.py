#!/usr/bin/python3
"""Readers of y6sim's outputs for the scripts, without matplotlib: the time series of `y6sim run`
(Run, find_runs, find_batch, segments_of, metrics_start) and the sweeps of `y6sim sweep`
(read_sweep, paper_sweep_columns, sweep_manifest). scripts/plot.py draws from them;
scripts/report.py reads with them, so that the report's text needs numpy but not matplotlib.

Every name, label and paper number comes from the manifest (scripts/manifest.py); the swept key
of a sweep from its manifest's `sweep.key` (or, without one, the one column of the tidy CSV that
is not a fixed column). Only the CSVs are read, never the Markdown the C++ writes for people.
"""

import csv
import glob
import json
import os
import re
import sys

sys.dont_write_bytecode = True  # importing manifest.py must not leave __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import numpy as np  # noqa: E402
import manifest as manifest_mod  # noqa: E402

AXES = ("x", "y", "z")
COMPARE_FIXED = ("scenario", "controller", "seed", "status", "segment", "metric", "value")
TIMING_FIXED = ("scenario", "controller", "seed", "controller_ms_per_update")


class Run:
    """One flight: its time series (column name -> numpy array) and its run JSON (or {}); its
    name, label and colour from the manifest."""

    def __init__(self, controller, seed, csv_path, manifest):
        self.controller = controller
        self.manifest = manifest
        self.seed = seed
        self.csv_path = csv_path
        with open(csv_path, newline="") as f:
            header = next(csv.reader(f))
        data = np.loadtxt(csv_path, delimiter=",", skiprows=1, ndmin=2)
        if data.shape[0] < 3:
            raise ValueError(f"{csv_path}: needs at least 3 rows, got {data.shape[0]}")
        self.col = {name: data[:, i] for i, name in enumerate(header)}
        json_path = os.path.splitext(csv_path)[0] + ".json"
        self.meta = {}
        if os.path.exists(json_path):
            with open(json_path) as f:
                self.meta = json.load(f)

    def has(self, *names):
        return all(n in self.col for n in names)

    def vec(self, prefix):
        """The (n, 3) array of columns prefix_x, prefix_y, prefix_z."""
        return np.column_stack([self.col[f"{prefix}_{a}"] for a in AXES])

    @property
    def t(self):
        return self.col["t"]

    @property
    def label(self):
        status = self.meta.get("status", "completed")
        text = self.manifest.label(self.controller)
        if status != "completed":
            text += f" [{status} at t = {self.meta.get('end_time_s', self.t[-1]):.1f} s]"
        return text

    @property
    def display(self):
        return self.manifest.display(self.controller)

    @property
    def colour(self):
        return self.manifest.colour(self.controller)

    @property
    def linestyle(self):
        return self.manifest.linestyle(self.controller)

    def style(self, **kw):
        """Line keywords of this run: its colour, line style and legend label."""
        return dict(color=self.colour, linestyle=self.linestyle, label=self.label, **kw)


CSV_NAME = re.compile(r"^(?P<ctrl>.+)_seed(?P<seed>\d+)\.csv$")


def run_folders(series_dir, scenario):
    """Where the runs of scenario are: <series>/<scenario>/ (y6sim run's layout), else <series>."""
    return [os.path.join(series_dir, scenario), series_dir]


def series_manifest(series_dir, scenario):
    """The manifest of a series folder: in <series>/<scenario>/ or <series>/."""
    return manifest_mod.find(run_folders(series_dir, scenario))


def find_csvs(series_dir, scenario):
    """{controller: {seed: CSV path}} of the run CSVs of scenario, whatever the controller."""
    found = {}
    for folder in run_folders(series_dir, scenario):
        for path in sorted(glob.glob(os.path.join(folder, "*_seed*.csv"))):
            m = CSV_NAME.match(os.path.basename(path))
            if m:
                found.setdefault(m.group("ctrl"), {})[int(m.group("seed"))] = path
        if found:
            break
    return found


def find_runs(series_dir, scenario, seed, manifest, found=None):
    """The run of each controller of the manifest's registry for scenario (and seed; default:
    the lowest seed present), in registry order. A CSV of a controller the manifest does not
    list is reported on stderr, not drawn."""
    return find_batch(series_dir, scenario, seed, manifest, found)[0]


def find_batch(series_dir, scenario, seed, manifest, found=None):
    """(runs, spread): the run of each controller at seed (default: its lowest seed), in registry
    order, and {controller: [its runs at the other seeds, in seed order]}."""
    if found is None:
        found = find_csvs(series_dir, scenario)
    for ctrl in manifest.unknown(found):
        print(f"warning: {ctrl}: not a controller of {manifest.path}; its runs "
              f"({', '.join(os.path.basename(p) for p in found[ctrl].values())}) are not drawn",
              file=sys.stderr)
    runs, spread = [], {}
    for ctrl in manifest.ordered(found):
        seeds = found[ctrl]
        s = seed if seed is not None else min(seeds)
        if s in seeds:
            runs.append(Run(ctrl, s, seeds[s], manifest))
            spread[ctrl] = [Run(ctrl, k, seeds[k], manifest) for k in sorted(seeds) if k != s]
    return runs, spread


def segments_of(runs):
    """Trajectory segments [(name, t_start, t_end)] from the first run JSON that has them."""
    for r in runs:
        segs = r.meta.get("trajectory_segments")
        if segs:
            return [(s["name"], float(s["t_start_s"]), float(s["t_end_s"])) for s in segs]
    return []


def metrics_start(runs):
    for r in runs:
        if "metrics_start_s" in r.meta:
            return float(r.meta["metrics_start_s"])
    return 0.0


def sweep_key(path):
    """The swept key of a sweep's files: the manifest beside them (`sweep.key`), or None."""
    mpath = os.path.join(os.path.dirname(os.path.abspath(path)), manifest_mod.FILENAME)
    try:
        with open(mpath) as f:
            sweep = json.load(f).get("sweep")
    except (OSError, ValueError):
        return None
    return sweep.get("key") if isinstance(sweep, dict) else None


def read_sweep(path):
    """The sweep as (swept key, {value: {"contour": [..], "euclidean": [..], "ms": [..]}}),
    per-seed lists of completed runs, whole flight. The key is the manifest's (`sweep.key`,
    beside the files); without a manifest, the one column of the tidy CSV that is not a fixed
    column (a sweep with drawn columns needs its manifest). Errors from the tidy CSV
    (`<base>.csv`); the time per update from the timing CSV beside it (`<base>_timing.csv`,
    column controller_ms_per_update), else from a metric of that name in the tidy CSV."""
    base, _ = os.path.splitext(path)
    if base.endswith("_timing"):
        base = base[: -len("_timing")]
    csv_path, timing_path = base + ".csv", base + "_timing.csv"
    if not os.path.exists(csv_path):
        raise ValueError(f"{path}: the sweep's tidy CSV {csv_path} is not there (the Markdown "
                         "tables are for people; the scripts read the CSVs)")
    known = sweep_key(csv_path)
    rows = {}

    def row_of(n):
        return rows.setdefault(n, {"contour": [], "euclidean": [], "ms": []})

    def swept_column(fieldnames, fixed, where):
        if known is not None:
            if known not in fieldnames:
                raise ValueError(f"{where}: no column {known!r}, the swept key of its manifest")
            return known
        key = [c for c in fieldnames if c not in fixed]
        if len(key) != 1:
            raise ValueError(f"{where}: expected one swept column without a manifest beside it, "
                             f"got {key}")
        return key[0]

    with open(csv_path, newline="") as f:
        reader = csv.DictReader(f)
        key = swept_column(reader.fieldnames or [], COMPARE_FIXED, csv_path)
        for row in reader:
            if row["segment"] != "whole" or row["status"] != "completed":
                continue
            d = row_of(swept_value(row[key]))
            if row["metric"] in ("contour", "euclidean"):
                d[row["metric"]].append(float(row["value"]))
            elif row["metric"] == "controller_ms_per_update":
                d["ms"].append(float(row["value"]))
    if os.path.exists(timing_path):
        with open(timing_path, newline="") as f:
            reader = csv.DictReader(f)
            tkey = swept_column(reader.fieldnames or [], TIMING_FIXED, timing_path)
            if tkey != key:
                raise ValueError(f"{timing_path}: swept column {tkey!r}, the tidy CSV's is {key!r}")
            timed = {}
            for row in reader:
                timed.setdefault(swept_value(row[key]), []).append(float(row["controller_ms_per_update"]))
            for n, ms in timed.items():
                row_of(n)["ms"] = ms
    if not rows:
        raise ValueError(f"{path}: no completed run in {csv_path}")
    return key, dict(sorted(rows.items(), key=lambda kv: sort_key(kv[0])))


def swept_value(text):
    """A swept value: a number when it reads as one (an int when whole), else its text."""
    try:
        v = float(text)
    except (TypeError, ValueError):
        return str(text)
    return int(v) if v.is_integer() else v


def sort_key(v):
    """Numbers in order, then texts in order."""
    return (0, v, "") if isinstance(v, (int, float)) else (1, 0, v)


def paper_sweep_columns(manifest, key):
    """The paper's rows for the swept key, as {"value": [..], "time_ms": [..], "error_m": [..]}
    and its title, from the manifest's paper.sweeps; (None, None) when the paper has none."""
    sweep = manifest.paper_sweep(key)
    if not sweep or not sweep.get("rows"):
        return None, None
    rows = sweep["rows"]
    return ({k: [float(r[k]) for r in rows] for k in ("value", "time_ms", "error_m")},
            sweep.get("title", key))


def sweep_manifest(sweep_path, fallback):
    """The manifest beside the sweep's files, else fallback (the series' manifest)."""
    path = os.path.join(os.path.dirname(os.path.abspath(sweep_path)), manifest_mod.FILENAME)
    return manifest_mod.load(path) if os.path.isfile(path) else fallback
