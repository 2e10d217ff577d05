#!/usr/bin/python3
"""Figures of any scenario's flights from y6sim's outputs (the paper's Figures 5-7 and Table I
on the paper's scenarios).

Reads the 50 Hz time-series CSVs and run JSONs that `y6sim run` writes for one scenario, one
file per controller and seed, optionally a sweep (`y6sim sweep`, its tidy .csv) and a Monte
Carlo's compare.csv (`y6sim compare` with drawn parameters). The controllers, their order,
display names and colours come from the manifest.json that y6sim writes beside its outputs
(scripts/manifest.py): every controller of the registry (or external one) that has a run is
drawn, in registry order. Writes PNGs at print resolution, mode 0644:

  trajectory_3d.png    3D trajectory of each controller against the reference, x, y, z to scale
  top_view.png         top view (x-y), x and y to one scale (a circle is a circle)
  tracking_error.png   tracking error p - p_ref(t) in x, y, z and its norm over time
  speed_accel.png      ground speed |v| and acceleration |dv/dt| (central difference)
  ann_internals.png    u_PD, u_ANN and alpha per axis, of the first run that logs them
  environment.png      wind and GPS error over time: what the controllers faced (one seed)
  sweep_<key>.png      error and time per update against the swept value (--sweep)
  montecarlo_<scenario>.png  euclidean error of the whole flight against each drawn value, a dot
                       per run, one colour per controller, means over quartile bins (--compare)

On a scenario of the paper's tables (the manifest's paper.tables[].scenario) the first four are
named as the paper's figures (fig5_trajectory_3d, fig6_top_view, fig6_tracking_error,
fig7_speed_accel) and titled with its figure numbers; a sweep of the paper's key is
table1_neurons.png, with the paper's points. Nowhere else does a paper number appear.

Usage:
  /usr/bin/python3 scripts/plot.py --series DIR --scenario NAME --out FIGURES \
      [--seed N] [--sweep SWEEP.csv] [--compare MC/compare.csv]

DIR holds `<scenario>/<controller>_seed<N>.csv` (the layout of `y6sim run --out DIR`) or the
CSVs directly, and manifest.json (in DIR or beside the CSVs). Every seed found is drawn: the
chosen one (--seed, default the lowest) in full, the others thin and faint, so the figures show
the spread over seeds. `y6sim compare` writes no time series; fly the seeds into one folder:

  for c in pid_pos ann_pd; do for s in 1 2 3 4 5; do
    build/y6sim run my.yaml --controller $c --seed $s --out mine/series; done; done
  /usr/bin/python3 scripts/plot.py --series mine/series --scenario my --out mine/figures

The sweep's and compare.csv's manifest.json is the one beside them (else DIR's). Without a
manifest plot.py stops with a message. Units: SI (m, m/s, m/s^2), angles in degrees. Every PNG
is written whole or not at all (temporary file, then os.replace). Needs the standard library,
numpy and matplotlib (Debian's /usr/bin/python3 with python3-matplotlib); an interpreter
without them gets one line saying so and exit status 1.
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


def missing_module_exit(error):
    """One line on stderr naming the interpreter (or the package) that has the module, exit 1."""
    name = getattr(error, "name", None) or str(error)
    debian = "/usr/bin/python3"
    use = (f"run it with {debian} (Debian: apt-get install python3-matplotlib)"
           if os.path.realpath(sys.executable or "") != os.path.realpath(debian)
           else "install them: apt-get install python3-matplotlib python3-numpy")
    print(f"error: {os.path.basename(sys.argv[0] or 'plot.py')} needs numpy and matplotlib; "
          f"{sys.executable} cannot import {name}: {use}", file=sys.stderr)
    raise SystemExit(1)


try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # the backend must be chosen first
    import matplotlib.ticker
    import numpy as np
except ImportError as _e:
    missing_module_exit(_e)

import manifest as manifest_mod  # noqa: E402
from results_io import (AXES, COMPARE_FIXED, Run, find_batch, find_csvs, find_runs,  # noqa: E402,F401
                        metrics_start, paper_sweep_columns, read_sweep, segments_of,
                        series_manifest, sweep_manifest, swept_value)

DPI = 200  # print resolution; every figure has a fixed size in inches, so a fixed pixel size

REF_STYLE = {"color": "black", "linestyle": "--", "linewidth": 1.2, "label": "reference"}

# Pixel sizes follow from these (inches * DPI); tests/test_plots.py checks them.
# Pixel sizes follow from these (inches * DPI); tests/test_plots.py checks them. The Monte
# Carlo figure's height is per drawn key.
FIGSIZE = {
    "trajectory_3d": (10.0, 7.0),
    "top_view": (12.0, 5.0),
    "tracking_error": (12.0, 9.0),
    "speed_accel": (12.0, 7.0),
    "sweep": (8.0, 10.0),
    "ann_internals": (12.0, 9.0),
    "environment": (12.0, 7.0),
    "montecarlo": (10.0, 4.0),
}
# The figures that reproduce one of the paper's, on its scenarios only: (file name, title
# prefix). Elsewhere a figure is named by its kind and has no paper number.
PAPER_FIGURES = {
    "trajectory_3d": ("fig5_trajectory_3d", "Fig. 5: "),
    "top_view": ("fig6_top_view", "Fig. 6 (top view): "),
    "tracking_error": ("fig6_tracking_error", "Fig. 6 (tracking error): "),
    "speed_accel": ("fig7_speed_accel", "Fig. 7: "),
    "sweep": ("table1_neurons", ""),
}
FAINT_ALPHA = 0.3  # the other seeds' curves
# The metric of the Monte Carlo figure: the first of the error metrics (the one tables.md bins
# by the draws), and its words on a figure (docs/metrics.md).
MC_METRIC = "euclidean"
MC_LABEL = "euclidean (mean |p - p_ref(t)|)"
CONTOUR_LABEL = "contour (mean distance to the path)"

plt.rcParams.update({
    "font.size": 11, "axes.titlesize": 12, "axes.labelsize": 11, "legend.fontsize": 9,
    "figure.titlesize": 13, "axes.grid": True, "grid.alpha": 0.3, "lines.linewidth": 1.3,
})


# ----------------------------------------------------------------------------- loading

def tracking_error(run):
    return run.vec("p") - run.vec("p_ref")


def acceleration(run):
    """|dv/dt| by central differences of the truth velocity (one-sided at the two ends)."""
    v = run.vec("v")
    return np.linalg.norm(np.gradient(v, run.t, axis=0), axis=1)


# ----------------------------------------------------------------------------- decoration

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
    """Write fig to out_dir/name.png atomically (temporary file in the same folder), readable by
    others (0644 under the default umask 022: mkstemp's 0600 is widened before the rename)."""
    path = os.path.join(out_dir, name + ".png")
    fd, tmp = tempfile.mkstemp(prefix="." + name + ".", suffix=".png.tmp", dir=out_dir)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=DPI, format="png")
        os.chmod(tmp, 0o666 & ~UMASK)
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.remove(tmp)
        raise
    finally:
        plt.close(fig)
    print(f"wrote {path}")
    return path


def current_umask():
    mask = os.umask(0)
    os.umask(mask)
    return mask


UMASK = current_umask()


def new_figure(kind, **kw):
    return plt.figure(figsize=FIGSIZE[kind], dpi=DPI, **kw)


def seeds_text(seeds):
    """"1-5" for a run of consecutive seeds, else "1, 3, 7"."""
    seeds = sorted(seeds)
    if len(seeds) > 2 and seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ", ".join(map(str, seeds))


class Job:
    """What every figure of one scenario draws: the run of each controller at the chosen seed
    (`runs`, in full), its other seeds (`spread`, drawn faint), and whether the scenario is one
    of the paper's (the manifest's paper.tables[].scenario), which alone earns the paper's
    figure numbers."""

    def __init__(self, runs, spread, scenario, manifest, out_dir):
        self.runs = runs
        self.spread = spread or {}
        self.scenario = scenario
        self.manifest = manifest
        self.out_dir = out_dir
        self.paper = scenario in manifest.paper_scenarios

    def name(self, kind):
        """The file name (no .png) of a figure kind: the paper's on a paper scenario."""
        return PAPER_FIGURES[kind][0] if self.paper and kind in PAPER_FIGURES else kind

    def title(self, kind, text):
        """text, after the paper's figure number on a paper scenario."""
        return (PAPER_FIGURES[kind][1] + text) if self.paper and kind in PAPER_FIGURES else text

    def label(self, r):
        n = 1 + len(self.spread.get(r.controller, []))
        return r.label + (f", {n} seeds" if n > 1 else "")

    def style(self, r, **kw):
        return dict(color=r.colour, linestyle=r.linestyle, label=self.label(r), **kw)

    def faint(self, r, draw):
        """draw(run, line keywords) for each other seed of r's controller, thin and faint."""
        for o in self.spread.get(r.controller, []):
            draw(o, dict(color=r.colour, linestyle=r.linestyle, linewidth=0.6,
                         alpha=FAINT_ALPHA))

    @property
    def seeded(self):
        return any(self.spread.values())

    def run_title(self, runs=None):
        runs = self.runs if runs is None else runs
        chosen = sorted({r.seed for r in runs})
        text = f"scenario {self.scenario}, seed {', '.join(map(str, chosen))}"
        if runs is self.runs and self.seeded:
            faint = {o.seed for v in self.spread.values() for o in v}
            text += f" in full, seed{'s' if len(faint) > 1 else ''} {seeds_text(faint)} faint"
        return text


def equal_axes_3d(ax, points, floor_m=1.0):
    """x, y and z to one scale: each axis spans its data range (at least floor_m, and at least
    a tenth of the largest, so that a level flight keeps a visible height) and the box's sides
    are in the ratio of the spans, so a circle is drawn as a circle."""
    lo, hi = np.nanmin(points, axis=0), np.nanmax(points, axis=0)
    mid = 0.5 * (lo + hi)
    half = np.maximum(0.5 * (hi - lo) * 1.05, 0.5 * floor_m)
    half = np.maximum(half, 0.1 * half.max())
    ax.set_xlim3d(mid[0] - half[0], mid[0] + half[0])
    ax.set_ylim3d(mid[1] - half[1], mid[1] + half[1])
    ax.set_zlim3d(mid[2] - half[2], mid[2] + half[2])
    ax.set_box_aspect(tuple(2.0 * half), zoom=1.25)
    # Fewer ticks on the short sides, so that their labels do not run into each other.
    for axis, h in zip((ax.xaxis, ax.yaxis, ax.zaxis), half):
        axis.set_major_locator(matplotlib.ticker.MaxNLocator(max(2, round(8 * h / half.max()))))
    return half


# ----------------------------------------------------------------------------- figures

def trajectory_3d(job):
    kind = "trajectory_3d"
    runs = job.runs
    fig = new_figure(kind)
    ax = fig.add_axes((0.02, 0.08, 0.93, 0.82), projection="3d")
    ref = runs[0].vec("p_ref")
    ax.plot(ref[:, 0], ref[:, 1], ref[:, 2], **REF_STYLE)
    for r in runs:
        job.faint(r, lambda o, kw: ax.plot(*o.vec("p").T, **kw))
        ax.plot(*r.vec("p").T, **job.style(r, linewidth=1.2))
    allp = np.vstack([ref] + [r.vec("p") for r in runs]
                     + [o.vec("p") for v in job.spread.values() for o in v])
    half = equal_axes_3d(ax, allp)
    for seg_name, pt in segment_points(runs[0], segments_of(runs)):
        ax.scatter(*pt, color="black", s=18, depthshade=False)
        ax.text(pt[0], pt[1], pt[2] + 0.25 * half[2], seg_name, fontsize=8, color="0.25")
    ax.set_xlabel("x (m)", labelpad=16)
    ax.set_ylabel("y (m)", labelpad=8)
    ax.set_zlabel("z (m)", labelpad=6)
    ax.view_init(elev=28, azim=-62)
    fig.legend(*ax.get_legend_handles_labels(), loc="lower center", ncol=min(len(runs) + 1, 4),
               frameon=False)
    fig.suptitle(job.title(kind, f"trajectory tracking in 3D, {job.run_title()}\n"
                                 "(x, y, z to one scale; dots: segment starts)"))
    return save(fig, job.out_dir, job.name(kind))


def top_view(job):
    kind = "top_view"
    runs = job.runs
    fig = new_figure(kind)
    ax = fig.add_subplot()
    ref = runs[0].vec("p_ref")
    ax.plot(ref[:, 0], ref[:, 1], **REF_STYLE)
    for r in runs:
        job.faint(r, lambda o, kw: ax.plot(o.vec("p")[:, 0], o.vec("p")[:, 1], **kw))
        p = r.vec("p")
        ax.plot(p[:, 0], p[:, 1], **job.style(r))
    points = segment_points(runs[0], segments_of(runs))
    for i, (seg_name, pt) in enumerate(points):
        last = i == len(points) - 1
        ax.plot(pt[0], pt[1], "ko", markersize=4)
        ax.annotate(seg_name, (pt[0], pt[1]), textcoords="offset points",
                    xytext=(-4 if last else 4, 6), ha="right" if last else "left",
                    fontsize=8, color="0.25")
    # One metre is as long in x as in y: the limits grow to fill the axes, the data keeps scale.
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(job.title(kind, f"{job.run_title()}; x and y to one scale; "
                                 "dots: segment starts"))
    ax.legend(loc="best")
    fig.tight_layout()
    return save(fig, job.out_dir, job.name(kind))


def tracking_error_figure(job):
    kind = "tracking_error"
    runs = job.runs
    fig = new_figure(kind)
    axs = fig.subplots(4, 1, sharex=True)
    segs, t_m = segments_of(runs), metrics_start(runs)

    def draw(o, kw):
        e = tracking_error(o)
        for k in range(3):
            axs[k].plot(o.t, e[:, k], **kw)
        axs[3].plot(o.t, np.linalg.norm(e, axis=1), **kw)

    for r in runs:
        job.faint(r, draw)
        draw(r, job.style(r))
    for k, a in enumerate(AXES):
        axs[k].set_ylabel(f"$e_{a}$ (m)")
        axs[k].axhline(0.0, color="0.5", linewidth=0.8)
    axs[3].set_ylabel("|e| (m)")
    axs[3].set_xlabel("time t (s)")
    axs[0].set_xlim(runs[0].t[0], max(r.t[-1] for r in runs))
    for i, ax in enumerate(axs):
        mark_segments(ax, segs, t_m, names=(i == 0))
    # One legend entry per controller (the faint seeds have no label).
    axs[3].legend(loc="upper left", ncol=3)
    fig.suptitle(job.title(kind, f"e = p - p_ref(t), {job.run_title()}; grey: not measured"))
    fig.tight_layout()
    return save(fig, job.out_dir, job.name(kind))


def speed_accel(job):
    kind = "speed_accel"
    runs = job.runs
    fig = new_figure(kind)
    axs = fig.subplots(2, 1, sharex=True)
    segs, t_m = segments_of(runs), metrics_start(runs)
    ref = runs[0]
    axs[0].plot(ref.t, np.linalg.norm(ref.vec("v_ref"), axis=1), **REF_STYLE)

    def draw(o, kw):
        axs[0].plot(o.t, np.linalg.norm(o.vec("v"), axis=1), **kw)
        axs[1].plot(o.t, acceleration(o), **kw)

    for r in runs:
        job.faint(r, draw)
        draw(r, job.style(r))
    axs[0].set_ylabel("ground speed |v| (m/s)")
    axs[1].set_ylabel("acceleration |dv/dt| (m/s$^2$)")
    axs[1].set_xlabel("time t (s)")
    axs[0].set_xlim(runs[0].t[0], max(r.t[-1] for r in runs))
    for i, ax in enumerate(axs):
        ax.set_ylim(bottom=0.0)
        mark_segments(ax, segs, t_m, names=(i == 0))
    axs[0].legend(loc="upper left")
    fig.suptitle(job.title(kind, f"ground speed and acceleration, {job.run_title()} "
                                 "(|dv/dt|: central difference at the log rate)"))
    fig.tight_layout()
    return save(fig, job.out_dir, job.name(kind))


def ann_internals(job):
    kind = "ann_internals"
    # Keyed on the columns, not on a controller's name: any controller that logs them is drawn.
    ann = [r for r in job.runs if r.has("u_pd_x", "u_ann_x", "alpha_x")]
    if not ann:
        print("skipped ann_internals.png: no run with u_pd/u_ann/alpha columns")
        return None
    r = ann[0]
    fig = new_figure(kind)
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
    fig.suptitle(f"{r.label}: ANN internals per axis, {job.run_title([r])}")
    fig.tight_layout()
    return save(fig, job.out_dir, job.name(kind))


def environment(job):
    """Wind and GPS error of the chosen seed; drawn once when identical for every controller
    (common random numbers for one seed), else once per controller."""
    kind = "environment"
    runs = job.runs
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
    fig = new_figure(kind)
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
                 f"{job.run_title(list(runs))}, {which}")  # a copy: the chosen seed only
    fig.tight_layout()
    return save(fig, job.out_dir, job.name(kind))


# ----------------------------------------------------------------------------- Monte Carlo

# compare.csv's fixed columns; a Monte Carlo adds one column per drawn key between seed and
# status.


def read_draws(compare_csv, scenario, metric):
    """(drawn keys, {controller: [(seed, {key: draw}, value)]}) of the whole flight's metric of
    scenario's completed runs in compare.csv; no keys when nothing was drawn."""
    with open(compare_csv, newline="") as f:
        reader = csv.DictReader(f)
        fields = reader.fieldnames or []
        missing = [c for c in COMPARE_FIXED if c not in fields]
        if missing:
            raise ValueError(f"{compare_csv}: not a compare.csv (no column {', '.join(missing)})")
        keys = fields[fields.index("seed") + 1:fields.index("status")]
        points = {}
        for row in reader:
            if (row["scenario"] != scenario or row["segment"] != "whole"
                    or row["metric"] != metric or row["status"] != "completed"):
                continue
            try:
                draw = {k: float(row[k]) for k in keys if row[k] not in ("", None)}
                value = float(row["value"])
            except ValueError:
                continue  # a drawn choice that is not a number (e.g. a name) is not plotted
            points.setdefault(row["controller"], []).append((int(row["seed"]), draw, value))
    return keys, points


def controllers_know(compare_csv, scenario):
    """What the controllers were told (a run JSON's controllers_know, the same for every run of
    a scenario) from the batch's runs/<scenario>/ beside compare.csv; "" when there is none."""
    folder = os.path.join(os.path.dirname(os.path.abspath(compare_csv)), "runs", scenario)
    for path in sorted(glob.glob(os.path.join(folder, "*.json"))):
        try:
            with open(path) as f:
                text = json.load(f).get("controllers_know")
        except (OSError, ValueError, AttributeError):
            continue
        if text:
            return str(text)
    return ""


def montecarlo(compare_csv, scenario, out_dir, manifest):
    """The whole flight's first error metric (MC_METRIC) of each completed run against each
    drawn key, one colour per controller, with the mean of each quartile bin of the draws."""
    kind = "montecarlo"
    keys, points = read_draws(compare_csv, scenario, MC_METRIC)
    if not keys:
        print(f"skipped {kind}_{scenario}.png: {compare_csv} has no drawn-parameter columns")
        return None
    for ctrl in manifest.unknown(points):
        print(f"warning: {ctrl}: not a controller of {manifest.path}; its runs are not drawn",
              file=sys.stderr)
    ctrls = manifest.ordered(points)
    if not ctrls:
        print(f"skipped {kind}_{scenario}.png: no completed run of scenario {scenario} in "
              f"{compare_csv}", file=sys.stderr)
        return None
    w, h = FIGSIZE[kind]
    fig = plt.figure(figsize=(w, h * len(keys)), dpi=DPI)
    axs = np.atleast_1d(fig.subplots(len(keys), 1, squeeze=False)[:, 0])
    for ax, key in zip(axs, keys):
        for ctrl in ctrls:
            xy = np.array([(d[key], v) for _, d, v in points[ctrl] if key in d])
            if not len(xy):
                continue
            colour, style = manifest.colour(ctrl), manifest.linestyle(ctrl)
            ax.scatter(xy[:, 0], xy[:, 1], s=14, color=colour, alpha=0.7, linewidths=0,
                       zorder=3,
                       label=f"{manifest.label(ctrl)}, {len(xy)} runs")
            # Means over the quartile bins of this controller's draws (fewer bins for few runs).
            nbins = min(4, len(np.unique(xy[:, 0])))
            if nbins >= 2:
                edges = np.quantile(xy[:, 0], np.linspace(0.0, 1.0, nbins + 1))
                idx = np.clip(np.searchsorted(edges, xy[:, 0], side="right") - 1, 0, nbins - 1)
                mids = [xy[idx == b, 0].mean() for b in range(nbins) if (idx == b).any()]
                means = [xy[idx == b, 1].mean() for b in range(nbins) if (idx == b).any()]
                ax.plot(mids, means, color=colour, linestyle=style, marker="o", markersize=7,
                        markerfacecolor="none", linewidth=1.5, zorder=2)
        ax.set_xlabel(f"drawn {key}")
        ax.set_ylabel(f"{MC_METRIC} (m)")
        ax.set_ylim(bottom=0.0)
        ax.legend(loc="best")
    told = controllers_know(compare_csv, scenario)
    fig.suptitle(f"{MC_LABEL} of the whole flight against each drawn value, scenario "
                 f"{scenario}\n(dots: completed runs; lines: means over quartile bins of the "
                 f"draws; {os.path.basename(compare_csv)})" + (f"\n{told}" if told else ""),
                 fontsize=11)
    fig.tight_layout()
    return save(fig, out_dir, f"{kind}_{scenario}")


# ----------------------------------------------------------------------------- Table I

def sweep_figure(sweep_path, out_dir, manifest):
    """Error and time per update against the swept value; the paper's points beside ours (and
    the paper's file name) when the manifest's paper.sweeps has the swept key."""
    key, data = read_sweep(sweep_path)
    paper, paper_title = paper_sweep_columns(manifest, key)
    name = PAPER_FIGURES["sweep"][0] if paper else "sweep_" + re.sub(r"[^A-Za-z0-9_.-]", "_", key)
    n = np.array(list(data.keys()), dtype=float)
    # The key's words: the paper's table names it; otherwise the key itself.
    what = "hidden neurons N$_2$" if paper else key
    logx = bool(paper) or (n.min() > 0 and n.max() / n.min() >= 10.0)
    fig = new_figure("sweep")
    ax_e, ax_t, ax_r = fig.subplots(3, 1, sharex=True)
    if paper:
        ax_e.plot(paper["value"], paper["error_m"], "ks--", label="paper: Euc. error")
    for metric, colour, marker, text in (("contour", "#2ca02c", "o", "ours: " + CONTOUR_LABEL),
                                         ("euclidean", "#1f77b4", "^", "ours: " + MC_LABEL)):
        vals = [data[k][metric] for k in data]
        if not all(vals):
            continue
        mean = np.array([np.mean(v) for v in vals])
        std = np.array([np.std(v, ddof=1) if len(v) > 1 else 0.0 for v in vals])
        seeds = min(len(v) for v in vals)
        spread = f"mean ± std over {seeds} seeds" if seeds > 1 else "one value per point"
        ax_e.errorbar(n, mean, yerr=std, color=colour, marker=marker, capsize=3,
                      label=f"{text}\n({spread})")
    ax_e.set_yscale("log")
    ax_e.set_ylabel("tracking error (m, log)")
    ax_e.set_title(f"error against {what}")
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
        spread = f"median, min-max over {seeds} seeds" if seeds > 1 else "one value per point"
        ax_t.errorbar(n, ms, yerr=[ms - lo, hi - ms], fmt="o-", color="#d62728", capsize=3,
                      label=f"ours: one position-controller update,\nthis machine ({spread})")
        first = ms[np.isfinite(ms)][0]
        ax_r.plot(n, ms / first, "o-", color="#d62728",
                  label=f"ours, median (relative to {what} = "
                        f"{list(data)[int(np.argmax(np.isfinite(ms)))]})")
    ax_t.set_yscale("log")
    ax_t.set_ylabel("time per update (ms, log)")
    ax_t.set_title(f"compute time against {what}")
    ax_t.legend(loc="upper left")
    ax_r.set_yscale("log")
    ax_r.set_ylabel("time / time at the first value (log)")
    ax_r.set_title("growth of the compute time")
    ax_r.legend(loc="upper left")
    if logx:
        ax_r.set_xscale("log")
    ax_r.set_xlabel(what + (" (log)" if logx else ""))
    ticks = sorted(set(swept_value(v) for v in (paper["value"] if paper else []))
                   | set(data))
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
    ap.add_argument("--scenario", required=True, help="the scenario's name (its name: key)")
    ap.add_argument("--out", required=True, help="output folder of the PNGs")
    ap.add_argument("--seed", type=int, default=None, help="seed (default: the lowest present)")
    ap.add_argument("--sweep", default=None, help="a sweep (Table I's): its tidy .csv (the _timing.csv beside it is read too)")
    ap.add_argument("--compare", default=None,
                    help="a Monte Carlo's compare.csv: the error against each drawn key")
    args = ap.parse_args(argv)

    found = find_csvs(args.series, args.scenario)
    if not found:
        print(f"error: no run CSVs of scenario '{args.scenario}' under {args.series} "
              f"(expected <controller>_seed<N>.csv)", file=sys.stderr)
        return 1
    try:
        manifest = series_manifest(args.series, args.scenario)
        sweep_mf = sweep_manifest(args.sweep, manifest) if args.sweep else None
        compare_mf = sweep_manifest(args.compare, manifest) if args.compare else None
    except manifest_mod.ManifestError as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    runs, spread = find_batch(args.series, args.scenario, args.seed, manifest, found)
    if not runs:
        seeds = f" with seed {args.seed}" if args.seed is not None else ""
        print(f"error: no run CSVs{seeds} of a controller of {manifest.path} under "
              f"{args.series} (found {', '.join(sorted(found))})", file=sys.stderr)
        return 1
    print("runs: " + ", ".join(
        f"{r.controller} seed {seeds_text([r.seed] + [o.seed for o in spread[r.controller]])}"
        for r in runs))
    os.makedirs(args.out, exist_ok=True)
    job = Job(runs, spread, args.scenario, manifest, args.out)
    for fig in FIGURES:
        fig(job)
    if args.sweep:
        try:
            sweep_figure(args.sweep, args.out, sweep_mf)
        except (OSError, ValueError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 1
    if args.compare:
        try:
            montecarlo(args.compare, args.scenario, args.out, compare_mf)
        except (OSError, ValueError) as e:
            print(f"error: {e}", file=sys.stderr)
            return 1
    return 0


# The figures of one scenario's runs, in order.
FIGURES = (trajectory_3d, top_view, tracking_error_figure, speed_accel, ann_internals,
           environment)


if __name__ == "__main__":
    sys.exit(main())
