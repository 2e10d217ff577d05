#!/usr/bin/python3
"""Figures of the paper's experiments (Figures 5-7, Table I) from y6sim's outputs.

Reads the 50 Hz time-series CSVs and run JSONs that `y6sim run` (or `y6sim compare`) writes for
one scenario, one file per controller, and optionally the Table I sweep (`y6sim sweep`, its .csv
or .md). The controllers, their order, display names and colours come from the manifest.json
that y6sim writes beside its outputs (scripts/manifest.py): every controller of the registry
that has a run is drawn, in registry order. Writes PNGs at print resolution:

  fig5_trajectory_3d.png   3D trajectory of each controller against the reference
  fig6_top_view.png        top view (x-y)
  fig6_tracking_error.png  tracking error p - p_ref(t) in x, y, z and its norm over time
  fig7_speed_accel.png     ground speed |v| and acceleration |dv/dt| (central difference)
  table1_neurons.png       error and time per update against hidden neurons, ours vs the paper
  ann_internals.png        u_PD, u_ANN and alpha per axis, of the first run that logs them
  environment.png          wind and GPS error over time: what the controllers faced

Usage:
  /usr/bin/python3 scripts/plot.py --series DIR --scenario zigzag_line --out results/figures \
      [--seed N] [--sweep results/table1/circle_5m/sweep_circle_5m.csv|.md]

DIR holds `<scenario>/<controller>_seed<N>.csv` (the layout of `y6sim run --out DIR`) or the
CSVs directly, and manifest.json (in DIR or beside the CSVs); the sweep's manifest.json is beside
its CSV (else DIR's is used). Without a manifest plot.py stops with a message. Units: SI (m,
m/s, m/s^2), angles in degrees. Every PNG is written whole or not at all (temporary file, then
os.replace). Needs only the standard library, numpy and matplotlib.
"""

import argparse
import csv
import glob
import json
import math
import os
import re
import sys
import tempfile

sys.dont_write_bytecode = True  # importing manifest.py must not leave __pycache__ in scripts/
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402  (the backend must be chosen first)
import numpy as np  # noqa: E402

import manifest as manifest_mod  # noqa: E402

DPI = 200  # print resolution; every figure has a fixed size in inches, so a fixed pixel size

REF_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.2, "label": "reference"}
AXES = ("x", "y", "z")

# Pixel sizes follow from these (inches * DPI); tests/test_plots.py checks them.
FIGSIZE = {
    "fig5_trajectory_3d": (10.0, 7.0),
    "fig6_top_view": (12.0, 5.0),
    "fig6_tracking_error": (12.0, 9.0),
    "fig7_speed_accel": (12.0, 7.0),
    "table1_neurons": (8.0, 10.0),
    "ann_internals": (12.0, 9.0),
    "environment": (12.0, 7.0),
}

plt.rcParams.update({
    "font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11, "legend.fontsize": 9,
    "figure.titlesize": 13, "axes.grid": True, "grid.alpha": 0.3, "lines.linewidth": 1.3,
})


# ----------------------------------------------------------------------------- loading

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
    if found is None:
        found = find_csvs(series_dir, scenario)
    for ctrl in manifest.unknown(found):
        print(f"warning: {ctrl}: not a controller of {manifest.path}; its runs "
              f"({', '.join(os.path.basename(p) for p in found[ctrl].values())}) are not drawn",
              file=sys.stderr)
    runs = []
    for ctrl in manifest.ordered(found):
        seeds = found[ctrl]
        s = seed if seed is not None else min(seeds)
        if s in seeds:
            runs.append(Run(ctrl, s, seeds[s], manifest))
    return runs


def tracking_error(run):
    return run.vec("p") - run.vec("p_ref")


def acceleration(run):
    """|dv/dt| by central differences of the truth velocity (one-sided at the two ends)."""
    v = run.vec("v")
    return np.linalg.norm(np.gradient(v, run.t, axis=0), axis=1)


# ----------------------------------------------------------------------------- decoration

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


def mark_segments(ax, segments, t_metrics=0.0, names=True):
    """Vertical lines at segment boundaries, segment names on top, unmeasured time shaded."""
    if t_metrics > 0.0:
        ax.axvspan(ax.get_xlim()[0], t_metrics, color="0.85", alpha=0.5, zorder=0, lw=0)
    for i, (name, t0, t1) in enumerate(segments):
        if i > 0:
            ax.axvline(t0, color="0.35", linestyle=":", linewidth=1.0, zorder=1)
        if names:
            ax.text(0.5 * (t0 + t1), 1.01, name, transform=ax.get_xaxis_transform(),
                    ha="center", va="bottom", fontsize=8, color="0.3", clip_on=False)


def segment_points(run, segments):
    """Reference positions at the segment boundaries (for marking them in space)."""
    pts = []
    for name, t0, _ in segments[1:]:
        i = int(np.searchsorted(run.t, t0))
        if i < len(run.t):
            pts.append((name, run.vec("p_ref")[i]))
    return pts


def save(fig, out_dir, name):
    """Write fig to out_dir/name.png atomically (temporary file in the same folder)."""
    path = os.path.join(out_dir, name + ".png")
    fd, tmp = tempfile.mkstemp(prefix="." + name + ".", suffix=".png.tmp", dir=out_dir)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=DPI, format="png")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    finally:
        plt.close(fig)
    print(f"wrote {path}")
    return path


def new_figure(name, **kw):
    return plt.figure(figsize=FIGSIZE[name], dpi=DPI, **kw)


def run_title(scenario, runs):
    seeds = sorted({r.seed for r in runs})
    return f"scenario {scenario}, seed {', '.join(map(str, seeds))}"


# ----------------------------------------------------------------------------- figures

def fig5_trajectory_3d(runs, scenario, out_dir):
    name = "fig5_trajectory_3d"
    fig = new_figure(name)
    ax = fig.add_axes((0.02, 0.05, 0.93, 0.85), projection="3d")
    ref = runs[0].vec("p_ref")
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], **REF_STYLE)
    for r in runs:
        p = r.vec("p")
        ax.plot(p[:, 0], p[:, 1], p[:, 2], **r.style(linewidth=1.2))
    allp = np.vstack([ref] + [r.vec("p") for r in runs])
    lo, hi = np.nanmin(allp, axis=0), np.nanmax(allp, axis=0)
    # z is drawn over at least 2 m, so decimetre wiggles are not blown up to the height of the
    # zig-zag; the box is not to scale (a 125 m x 10 m flight drawn to scale is a line).
    z_mid, z_half = 0.5 * (lo[2] + hi[2]), max(0.5 * (hi[2] - lo[2]), 1.0)
    ax.set_zlim(z_mid - z_half, z_mid + z_half)
    ax.set_box_aspect((3.0, 1.3, 0.7), zoom=1.2)
    for seg_name, pt in segment_points(runs[0], segments_of(runs)):
        ax.scatter(*pt, color="black", s=18, depthshade=False)
        ax.text(pt[0], pt[1], pt[2] + 0.25 * z_half, seg_name, fontsize=8, color="0.25")
    ax.set_xlabel("x (m)", labelpad=10)
    ax.set_ylabel("y (m)", labelpad=8)
    ax.set_zlabel("z (m)", labelpad=6)
    ax.view_init(elev=28, azim=-62)
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=min(len(runs) + 1, 6),
               frameon=False)
    fig.suptitle(f"Fig. 5: trajectory tracking in 3D, {run_title(scenario, runs)}\n"
                 "(axes not to scale; dots: segment starts)")
    return save(fig, out_dir, name)


def fig6_top_view(runs, scenario, out_dir):
    name = "fig6_top_view"
    fig = new_figure(name)
    ax = fig.add_subplot()
    ref = runs[0].vec("p_ref")
    ax.plot(ref[:, 0], ref[:, 1], **REF_STYLE)
    for r in runs:
        p = r.vec("p")
        ax.plot(p[:, 0], p[:, 1], **r.style())
    points = segment_points(runs[0], segments_of(runs))
    for i, (seg_name, pt) in enumerate(points):
        last = i == len(points) - 1
        ax.plot(pt[0], pt[1], "ko", markersize=4)
        ax.annotate(seg_name, (pt[0], pt[1]), textcoords="offset points",
                    xytext=(-4 if last else 4, 6), ha="right" if last else "left",
                    fontsize=8, color="0.25")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(f"Fig. 6 (top view): {run_title(scenario, runs)}; axes not to scale; "
                 "dots: segment starts")
    ax.legend(loc="best")
    fig.tight_layout()
    return save(fig, out_dir, name)


def fig6_tracking_error(runs, scenario, out_dir):
    name = "fig6_tracking_error"
    fig = new_figure(name)
    axs = fig.subplots(4, 1, sharex=True)
    segs, t_m = segments_of(runs), metrics_start(runs)
    for r in runs:
        e = tracking_error(r)
        for k in range(3):
            axs[k].plot(r.t, e[:, k], **r.style())
        axs[3].plot(r.t, np.linalg.norm(e, axis=1), **r.style())
    for k, a in enumerate(AXES):
        axs[k].set_ylabel(f"$e_{a}$ (m)")
        axs[k].axhline(0.0, color="0.5", linewidth=0.8)
    axs[3].set_ylabel("|e| (m)")
    axs[3].set_xlabel("time t (s)")
    axs[0].set_xlim(runs[0].t[0], max(r.t[-1] for r in runs))
    for i, ax in enumerate(axs):
        mark_segments(ax, segs, t_m, names=(i == 0))
    axs[3].legend(loc="upper left", ncol=3)
    fig.suptitle(f"Fig. 6 (tracking error): e = p - p_ref(t), {run_title(scenario, runs)}; "
                 "grey: not measured")
    fig.tight_layout()
    return save(fig, out_dir, name)


def fig7_speed_accel(runs, scenario, out_dir):
    name = "fig7_speed_accel"
    fig = new_figure(name)
    axs = fig.subplots(2, 1, sharex=True)
    segs, t_m = segments_of(runs), metrics_start(runs)
    ref = runs[0]
    axs[0].plot(ref.t, np.linalg.norm(ref.vec("v_ref"), axis=1), **REF_STYLE)
    for r in runs:
        axs[0].plot(r.t, np.linalg.norm(r.vec("v"), axis=1), **r.style())
        axs[1].plot(r.t, acceleration(r), **r.style())
    axs[0].set_ylabel("ground speed |v| (m/s)")
    axs[1].set_ylabel("acceleration |dv/dt| (m/s$^2$)")
    axs[1].set_xlabel("time t (s)")
    axs[0].set_xlim(runs[0].t[0], max(r.t[-1] for r in runs))
    for i, ax in enumerate(axs):
        ax.set_ylim(bottom=0.0)
        mark_segments(ax, segs, t_m, names=(i == 0))
    axs[0].legend(loc="upper left")
    fig.suptitle(f"Fig. 7: ground speed and acceleration, {run_title(scenario, runs)} "
                 "(|dv/dt|: central difference at the log rate)")
    fig.tight_layout()
    return save(fig, out_dir, name)


def ann_internals(runs, scenario, out_dir):
    name = "ann_internals"
    # Keyed on the columns, not on a controller's name: any controller that logs them is drawn.
    ann = [r for r in runs if r.has("u_pd_x", "u_ann_x", "alpha_x")]
    if not ann:
        print("skipped ann_internals.png: no run with u_pd/u_ann/alpha columns")
        return None
    r = ann[0]
    fig = new_figure(name)
    axs = fig.subplots(3, 2, sharex=True, gridspec_kw={"width_ratios": [2.2, 1.0]})
    segs, t_m = segments_of([r]), metrics_start([r])
    u_pd, u_ann, alpha = r.vec("u_pd"), r.vec("u_ann"), r.vec("alpha")
    for k, a in enumerate(AXES):
        ax = axs[k, 0]
        ax.plot(r.t, u_pd[:, k], color="#1f77b4", label="$u_{PD}$", linewidth=1.0)
        ax.plot(r.t, u_ann[:, k], color="#ff7f0e", label="$u_{ANN}$", linewidth=1.4)
        ax.plot(r.t, u_pd[:, k] - u_ann[:, k], color="0.3", linewidth=0.7, alpha=0.6,
                label="$a_{des} = u_{PD} - u_{ANN}$")
        ax.set_ylabel(f"{a} axis (m/s$^2$)")
        axs[k, 1].plot(r.t, alpha[:, k], color="#9467bd")
        axs[k, 1].set_ylabel(f"{a} axis: $\\alpha$ (m/s$^3$)")
        for c in (0, 1):
            mark_segments(axs[k, c], segs, t_m, names=(k == 0 and c == 0))
    axs[0, 0].legend(loc="upper left", ncol=3)
    axs[0, 1].set_title("learning rate $\\alpha$")
    axs[2, 0].set_xlabel("time t (s)")
    axs[2, 1].set_xlabel("time t (s)")
    axs[0, 0].set_xlim(r.t[0], r.t[-1])
    fig.suptitle(f"{r.label}: ANN internals per axis, {run_title(scenario, [r])}")
    fig.tight_layout()
    return save(fig, out_dir, name)


def environment(runs, scenario, out_dir):
    """Wind and GPS error; drawn once when identical for every controller (common random
    numbers for one seed), else once per controller."""
    name = "environment"
    have = [r for r in runs if r.has("wind_x", "gps_err_x")]
    if not have:
        print("skipped environment.png: no wind/gps_err columns")
        return None

    def same(key):
        a = have[0].vec(key)
        for r in have[1:]:
            b = r.vec(key)
            n = min(len(a), len(b))
            if not np.allclose(a[:n], b[:n], equal_nan=True, atol=1e-9):
                return False
        return True

    shared = same("wind") and same("gps_err")
    drawn = have[:1] if shared else have
    fig = new_figure(name)
    axs = fig.subplots(2, 1, sharex=True)
    segs, t_m = segments_of(runs), metrics_start(runs)
    axis_colours = {"x": "#1f77b4", "y": "#ff7f0e", "z": "#2ca02c"}
    styles = ["-", "--", ":"]
    for j, r in enumerate(drawn):
        suffix = "" if shared else f", {r.display}"
        w, g = r.vec("wind"), r.vec("gps_err")
        for k, a in enumerate(AXES):
            axs[0].plot(r.t, w[:, k], color=axis_colours[a], linestyle=styles[j % 3],
                        linewidth=1.0, label=f"wind$_{a}${suffix}")
            axs[1].plot(r.t, 100.0 * g[:, k], color=axis_colours[a], linestyle=styles[j % 3],
                        linewidth=1.0, drawstyle="steps-post", label=f"GPS error$_{a}${suffix}")
    axs[0].set_ylabel("wind velocity (m/s)")
    axs[1].set_ylabel("GPS fix error (cm)")
    axs[1].set_xlabel("time t (s)")
    axs[0].set_xlim(runs[0].t[0], max(r.t[-1] for r in runs))
    for i, ax in enumerate(axs):
        ax.axhline(0.0, color="0.5", linewidth=0.8)
        mark_segments(ax, segs, t_m, names=(i == 0))
        ax.legend(loc="upper right", ncol=3)
    which = ("identical for every controller (same seed)" if shared
             else "per controller")
    fig.suptitle(f"Environment: wind (air velocity, world frame) and error of the last GPS fix\n"
                 f"{run_title(scenario, runs)}, {which}")
    fig.tight_layout()
    return save(fig, out_dir, name)


# ----------------------------------------------------------------------------- Table I

def read_sweep(path):
    """The sweep as (swept key, {N2: {"contour": [..], "euclidean": [..], "ms": [..]}}), per-seed
    lists; the key is the swept column's name (e.g. ann_pd.ann.hidden_neurons). Errors from the
    tidy CSV; the time per update from the timing CSV beside it
    (`<base>_timing.csv`, column controller_ms_per_update), else from a metric of that name in
    the tidy CSV, else from the .md table (one mean per N2)."""
    base, ext = os.path.splitext(path)
    if base.endswith("_timing"):
        base = base[: -len("_timing")]
    csv_path, md_path, timing_path = base + ".csv", base + ".md", base + "_timing.csv"
    rows = {}
    keys = set()

    def row_of(n):
        return rows.setdefault(n, {"contour": [], "euclidean": [], "ms": []})

    def swept_column(fieldnames, known):
        key = [c for c in fieldnames if c not in known]
        if len(key) != 1:
            raise ValueError(f"expected one swept column, got {key}")
        keys.add(key[0])
        return key[0]

    if os.path.exists(csv_path):
        with open(csv_path, newline="") as f:
            reader = csv.DictReader(f)
            key = swept_column(reader.fieldnames, ("scenario", "controller", "seed", "status",
                                                   "segment", "metric", "value"))
            for row in reader:
                if row["segment"] != "whole" or row["status"] != "completed":
                    continue
                d = row_of(int(float(row[key])))
                if row["metric"] in ("contour", "euclidean"):
                    d[row["metric"]].append(float(row["value"]))
                elif row["metric"] == "controller_ms_per_update":
                    d["ms"].append(float(row["value"]))
    if os.path.exists(timing_path):
        with open(timing_path, newline="") as f:
            reader = csv.DictReader(f)
            key = swept_column(reader.fieldnames, ("scenario", "controller", "seed",
                                                   "controller_ms_per_update"))
            timed = {}
            for row in reader:
                timed.setdefault(int(float(row[key])), []).append(
                    float(row["controller_ms_per_update"]))
            for n, ms in timed.items():
                row_of(n)["ms"] = ms
    if os.path.exists(md_path):
        md_key, md_rows = parse_sweep_md(md_path)
        if md_key:
            keys.add(md_key)
        for n, cells in md_rows.items():
            d = row_of(n)
            if not d["ms"] and cells.get("ms") is not None:
                d["ms"] = [cells["ms"]]
            for m in ("contour", "euclidean"):
                if not d[m] and cells.get(m) is not None:
                    d[m] = [cells[m]]
    if not rows:
        raise ValueError(f"{path}: no sweep data (looked for {csv_path}, {timing_path} and "
                         f"{md_path})")
    if len(keys) != 1:
        raise ValueError(f"{path}: expected one swept key in {csv_path}, {timing_path} and "
                         f"{md_path}, got {sorted(keys)}")
    return keys.pop(), dict(sorted(rows.items()))


def leading_number(cell):
    m = re.match(r"\s*([-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?)", cell)
    return float(m.group(1)) if m else None


def parse_sweep_md(md_path):
    """The swept key (the first column's title) and the rows of the sweep's Markdown table:
    {neurons: {"contour", "euclidean", "ms"}} (means)."""
    out = {}
    header = None
    key = None
    with open(md_path) as f:
        for line in f:
            if not line.startswith("|"):
                continue
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            if header is None:
                header = [c.lower() for c in cells]
                key = cells[0]
                continue
            if set("".join(cells)) <= set("-: "):
                continue
            n = leading_number(cells[0])
            if n is None:
                continue
            row = {}
            for c, h in zip(cells, header):
                if h.startswith("contour"):
                    row["contour"] = leading_number(c)
                elif h.startswith("euclidean"):
                    row["euclidean"] = leading_number(c)
                elif h.startswith("time per update"):
                    row["ms"] = leading_number(c)
            out[int(n)] = row
    return key, out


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


def table1_neurons(sweep_path, out_dir, manifest):
    name = "table1_neurons"
    key, data = read_sweep(sweep_path)
    paper, paper_title = paper_sweep_columns(manifest, key)
    n = np.array(list(data.keys()), dtype=float)
    fig = new_figure(name)
    ax_e, ax_t, ax_r = fig.subplots(3, 1, sharex=True)
    if paper:
        ax_e.plot(paper["value"], paper["error_m"], "ks--", label="paper: Euc. error")
    for metric, colour, marker, text in (("contour", "#2ca02c", "o", "ours: contour"),
                                         ("euclidean", "#1f77b4", "^", "ours: euclidean")):
        vals = [data[k][metric] for k in data]
        if not all(vals):
            continue
        mean = np.array([np.mean(v) for v in vals])
        std = np.array([np.std(v, ddof=1) if len(v) > 1 else 0.0 for v in vals])
        seeds = min(len(v) for v in vals)
        spread = f"mean ± std over {seeds} seeds" if seeds > 1 else "one value per N$_2$"
        ax_e.errorbar(n, mean, yerr=std, color=colour, marker=marker, capsize=3,
                      label=f"{text} ({spread})")
    ax_e.set_yscale("log")
    ax_e.set_ylabel("tracking error (m, log)")
    ax_e.set_title("error against hidden neurons N$_2$")
    ax_e.legend(loc="best")

    if paper:
        paper_ms = np.array(paper["time_ms"])
        ax_t.plot(paper["value"], paper_ms, "ks--", label="paper: one ANN loop, Odroid XU4")
        ax_r.plot(paper["value"], paper_ms / paper_ms[0], "ks--", label="paper")
    # Wall-clock timing has outliers (other processes, parallel sweep jobs): the median over
    # seeds, with bars from the smallest to the largest.
    ms = np.array([np.median(data[k]["ms"]) if data[k]["ms"] else math.nan for k in data])
    if np.isfinite(ms).any():
        lo = np.array([min(data[k]["ms"]) if data[k]["ms"] else math.nan for k in data])
        hi = np.array([max(data[k]["ms"]) if data[k]["ms"] else math.nan for k in data])
        seeds = min(len(data[k]["ms"]) for k in data if data[k]["ms"])
        spread = f"median, min-max over {seeds} seeds" if seeds > 1 else "one value per N$_2$"
        ax_t.errorbar(n, ms, yerr=[ms - lo, hi - ms], fmt="o-", color="#d62728", capsize=3,
                      label=f"ours: one position-controller update,\nthis machine ({spread})")
        first = ms[np.isfinite(ms)][0]
        ax_r.plot(n, ms / first, "o-", color="#d62728",
                  label=f"ours, median (relative to N$_2$ = {int(n[np.isfinite(ms)][0])})")
    ax_t.set_yscale("log")
    ax_t.set_ylabel("time per update (ms, log)")
    ax_t.set_title("compute time against hidden neurons N$_2$")
    ax_t.legend(loc="upper left")
    ax_r.set_yscale("log")
    ax_r.set_ylabel("time / time at smallest N$_2$ (log)")
    ax_r.set_title("growth of the compute time")
    ax_r.legend(loc="upper left")
    ax_r.set_xscale("log")
    ax_r.set_xlabel("hidden neurons N$_2$ (log)")
    ticks = sorted(set(int(v) for v in (paper["value"] if paper else []))
                   | set(int(k) for k in data))
    ax_r.set_xticks(ticks)
    ax_r.set_xticklabels([str(t) for t in ticks])
    ax_r.minorticks_off()
    if paper:
        title = f"{paper_title}: ours ({os.path.basename(sweep_path)}) beside the paper's"
    else:
        title = (f"Sweep of {key} ({os.path.basename(sweep_path)}); the paper has no values "
                 "for this key")
    fig.suptitle(title)
    fig.tight_layout()
    return save(fig, out_dir, name)


# ----------------------------------------------------------------------------- main

def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--series", required=True, help="folder of the run CSVs (and JSONs)")
    ap.add_argument("--scenario", required=True, help="scenario name, e.g. zigzag_line")
    ap.add_argument("--out", required=True, help="output folder of the PNGs")
    ap.add_argument("--seed", type=int, default=None, help="seed (default: the lowest present)")
    ap.add_argument("--sweep", default=None, help="Table I sweep: its .csv or .md")
    args = ap.parse_args(argv)

    found = find_csvs(args.series, args.scenario)
    if not found:
        print(f"error: no run CSVs of scenario '{args.scenario}' under {args.series} "
              f"(expected <controller>_seed<N>.csv)", file=sys.stderr)
        return 1
    try:
        manifest = series_manifest(args.series, args.scenario)
        sweep_mf = sweep_manifest(args.sweep, manifest) if args.sweep else None
    except manifest_mod.ManifestError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    runs = find_runs(args.series, args.scenario, args.seed, manifest, found)
    if not runs:
        seeds = f" with seed {args.seed}" if args.seed is not None else ""
        print(f"error: no run CSVs{seeds} of a controller of {manifest.path} under "
              f"{args.series} (found {', '.join(sorted(found))})", file=sys.stderr)
        return 1
    print("runs: " + ", ".join(f"{r.controller} seed {r.seed}" for r in runs))
    os.makedirs(args.out, exist_ok=True)
    for fig in (fig5_trajectory_3d, fig6_top_view, fig6_tracking_error, fig7_speed_accel,
                ann_internals, environment):
        fig(runs, args.scenario, args.out)
    if args.sweep:
        table1_neurons(args.sweep, args.out, sweep_mf)
    return 0


if __name__ == "__main__":
    sys.exit(main())
