#!/usr/bin/python3
"""PlotsSmoke: a short flight of each controller, a two-value sweep and a two-seed comparison
of tests/data/plot_smoke.yaml, then scripts/plot.py and scripts/report.py on them.

Checks that every figure exists, has its pixel size (figure size in inches times 200 dpi), is not
blank (grey-level spread above a floor) and shows what it must (each controller's colour in the
trajectory, error and speed figures; our points beside the paper's in Table I), that no
temporary file is left behind, that plot.py fails cleanly on a folder without runs, and that the
report has its sections, its computed reading and only links that resolve.

Usage (ctest runs it from tests/plots.cmake):
  /usr/bin/python3 tests/test_plots.py --y6sim build/y6sim --source . --work /tmp/plots_smoke
Exit status 0 when every check passes; each failure is printed with the value and the bound.
"""

import argparse
import glob
import os
import re
import shutil
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import numpy as np  # noqa: E402

CONTROLLERS = ("pid_fcu", "pid_pos", "ann_pd")
# scripts/plot.py draws each controller in one colour in every figure.
COLOURS = {"pid_fcu": (0xd6, 0x27, 0x28), "pid_pos": (0x1f, 0x77, 0xb4),
           "ann_pd": (0x2c, 0xa0, 0x2c)}
RED = (0xd6, 0x27, 0x28)
BLACK = (0, 0, 0)

# (width, height) in pixels: the figure sizes of scripts/plot.py (inches) at 200 dpi.
EXPECTED = {
    "fig5_trajectory_3d.png": (2000, 1400),
    "fig6_top_view.png": (2400, 1000),
    "fig6_tracking_error.png": (2400, 1800),
    "fig7_speed_accel.png": (2400, 1400),
    "table1_neurons.png": (1600, 2000),
    "ann_internals.png": (2400, 1800),
    "environment.png": (2400, 1400),
}
# Colours that must appear (at least MIN_PIXELS pixels within COLOUR_TOL of each).
MUST_SHOW = {
    "fig5_trajectory_3d.png": [COLOURS[c] for c in CONTROLLERS],
    "fig6_top_view.png": [COLOURS[c] for c in CONTROLLERS],
    "fig6_tracking_error.png": [COLOURS[c] for c in CONTROLLERS],
    "fig7_speed_accel.png": [COLOURS[c] for c in CONTROLLERS],
    "table1_neurons.png": [BLACK, RED],
    "ann_internals.png": [(0x1f, 0x77, 0xb4), (0xff, 0x7f, 0x0e), (0x94, 0x67, 0xbd)],
    "environment.png": [(0x1f, 0x77, 0xb4), (0xff, 0x7f, 0x0e), (0x2c, 0xa0, 0x2c)],
}
# An empty white figure has spread 0; axes, ticks and labels alone give about 0.1 on these
# figure sizes, and drawn curves push it higher; the floor only rejects blank or near-blank
# images. MIN_DARK: fraction of pixels darker than 0.8 (text, axes, curves).
MIN_STD = 0.05
MIN_DARK = 0.005
MIN_PIXELS = 150
COLOUR_TOL = 40  # per channel, 0..255: antialiasing blends line edges with the white background


class Checks:
    def __init__(self):
        self.failures = []
        self.passed = 0

    def check(self, ok, what):
        if ok:
            self.passed += 1
        else:
            self.failures.append(what)
            print(f"FAIL: {what}")


def run(cmd, cwd=None, expect_ok=True):
    t0 = time.time()
    proc = subprocess.run(cmd, cwd=cwd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if expect_ok and proc.returncode != 0:
        sys.stderr.write(proc.stdout + proc.stderr)
        raise SystemExit(f"command failed ({proc.returncode}): {' '.join(cmd)}")
    shown = [os.path.basename(cmd[0])] + list(cmd[1:])
    print(f"[{time.time() - t0:5.1f} s] {' '.join(shown)}")
    return proc


def load_rgb(path):
    img = mpimg.imread(path)  # PNG: float in [0, 1], shape (h, w, 3 or 4)
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    return img[..., :3]


def check_figure(c, path, name):
    c.check(os.path.exists(path), f"{name}: exists at {path}")
    if not os.path.exists(path):
        return
    rgb = load_rgb(path)
    h, w = rgb.shape[:2]
    ew, eh = EXPECTED[name]
    c.check((w, h) == (ew, eh), f"{name}: size {w}x{h} px, expected {ew}x{eh}")
    grey = rgb.mean(axis=2)
    std = float(grey.std())
    dark = float((grey < 0.8).mean())
    c.check(std > MIN_STD, f"{name}: grey-level std {std:.4f}, expected > {MIN_STD}")
    c.check(dark > MIN_DARK, f"{name}: dark-pixel fraction {dark:.4f}, expected > {MIN_DARK}")
    pix = np.rint(rgb * 255.0)
    for colour in MUST_SHOW[name]:
        near = np.all(np.abs(pix - np.array(colour)) <= COLOUR_TOL, axis=2).sum()
        c.check(near >= MIN_PIXELS, f"{name}: {int(near)} pixels of colour #{colour[0]:02x}"
                f"{colour[1]:02x}{colour[2]:02x}, expected >= {MIN_PIXELS}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--y6sim", required=True, help="the y6sim executable")
    ap.add_argument("--source", required=True, help="the source tree (scripts/, tests/data/)")
    ap.add_argument("--work", required=True, help="scratch folder (emptied first)")
    args = ap.parse_args()
    t_start = time.time()
    src = os.path.abspath(args.source)
    work = os.path.abspath(args.work)
    y6sim = os.path.abspath(args.y6sim)
    scenario = os.path.join(src, "tests", "data", "plot_smoke.yaml")
    py = sys.executable
    if os.path.isdir(work):
        shutil.rmtree(work)
    results = os.path.join(work, "results")
    series = os.path.join(results, "series")
    figures = os.path.join(results, "figures")
    os.makedirs(results)

    # Given: the smoke flight under the name of the paper's key experiment, so that the report's
    # Table III reading and its checks of Figures 5-7 have data to work on.
    name = ["--set", "name=zigzag_line"]
    for ctrl in CONTROLLERS:
        run([y6sim, "run", scenario, "--controller", ctrl, "--seed", "1", "--out", series] + name)
    run([y6sim, "compare", scenario, "--seeds", "1-2", "--out", results] + name)
    run([y6sim, "sweep", scenario, "--set", "ann_pd.ann.hidden_neurons=3,20",
         "--controllers", "ann_pd", "--seeds", "1", "--out", results])
    sweep_csv = os.path.join(results, "sweep_plot_smoke.csv")

    c = Checks()
    # When: the figures are drawn.
    run([py, os.path.join(src, "scripts", "plot.py"), "--series", series,
         "--scenario", "zigzag_line", "--out", figures, "--sweep", sweep_csv])
    # Then: every figure is there, at its size, not blank, showing what it must.
    for fig in EXPECTED:
        check_figure(c, os.path.join(figures, fig), fig)
    leftovers = (glob.glob(os.path.join(figures, ".*tmp"))
                 + glob.glob(os.path.join(figures, "*.tmp")))
    c.check(not leftovers, f"no temporary files left in figures/, found {leftovers}")

    # The sweep's .md alone is enough for Table I (time per update parsed from the table).
    md_only = os.path.join(work, "md_only")
    os.makedirs(md_only)
    shutil.copy(os.path.join(results, "sweep_plot_smoke.md"), md_only)
    run([py, os.path.join(src, "scripts", "plot.py"), "--series", series,
         "--scenario", "zigzag_line", "--out", os.path.join(md_only, "figures"),
         "--sweep", os.path.join(md_only, "sweep_plot_smoke.md")])
    check_figure(c, os.path.join(md_only, "figures", "table1_neurons.png"), "table1_neurons.png")

    # A folder without runs is an error with a message, not a traceback.
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    proc = run([py, os.path.join(src, "scripts", "plot.py"), "--series", empty,
                "--scenario", "zigzag_line", "--out", os.path.join(work, "none")], expect_ok=False)
    c.check(proc.returncode != 0 and "no run CSVs" in proc.stderr
            and "Traceback" not in proc.stderr,
            f"plot.py on an empty folder: exit {proc.returncode}, stderr {proc.stderr.strip()!r}")

    # When: the report is generated.
    run([py, os.path.join(src, "scripts", "report.py"), "--results", results,
         "--scenarios", os.path.join(src, "scenarios")])
    report = os.path.join(results, "REPORT.md")
    c.check(os.path.exists(report), f"REPORT.md written at {report}")
    text = open(report).read() if os.path.exists(report) else ""
    for heading in ("## 1. Scenarios and their assumptions",
                    "## 2. Tables: the paper's numbers beside ours", "## 3. Figures",
                    "## 4. Reading: agreement and disagreement",
                    "### Modelling assumptions that plausibly explain differences"):
        c.check(heading in text, f"REPORT.md has the heading {heading!r}")
    for scen in ("zigzag_line", "zigzag", "circle", "circle_5m"):
        c.check(f"### `{scen}` (scenarios/{scen}.yaml)" in text,
                f"REPORT.md has the assumptions of scenario {scen}")
    # The reading is computed: a Table III MAE row naming our metric and both orderings.
    row = re.search(r"^\| Table III [^|]*\| MAE \(m\) \| `mae` \| lower \| ANN-PD 1\.36, PID_pos "
                    r"3\.43, PID_FCU 3\.75 \| (.+?) \|", text, re.M)
    c.check(row is not None, "REPORT.md reading has the Table III MAE row with the paper's order")
    if row:
        names = re.findall(r"(PID_FCU|PID_pos|ANN-PD) [-+0-9.e]+", row.group(1))
        c.check(sorted(names) == ["ANN-PD", "PID_FCU", "PID_pos"],
                f"Table III MAE row orders our three controllers, got {row.group(1)!r}")
    c.check(re.search(r"Of \d+ paper columns, our ordering", text) is not None,
            "REPORT.md reading has the agreement tally")
    c.check("### Table I (hidden neurons)" in text and "fold from N2 = 3 to 20" in text,
            "REPORT.md reading has the Table I time growth from the sweep")
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    c.check(len(links) == len(EXPECTED), f"REPORT.md links {len(links)} figures, expected "
            f"{len(EXPECTED)}")
    for link in links:
        c.check(not os.path.isabs(link) and os.path.exists(os.path.join(results, link)),
                f"REPORT.md link {link} is relative and resolves")
    c.check(not glob.glob(os.path.join(results, ".report.*")), "no temporary report left")

    elapsed = time.time() - t_start
    print(f"{c.passed} checks passed, {len(c.failures)} failed, {elapsed:.1f} s")
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
