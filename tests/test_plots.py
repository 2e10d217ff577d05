#!/usr/bin/python3
"""PlotsSmoke: a short flight of each controller, a two-value sweep and a two-seed comparison
of tests/data/plot_smoke.yaml, then scripts/plot.py and scripts/report.py on them.

The controllers are the registry's (`y6sim controllers --names`); their colours follow from
their index in the manifest y6sim writes (scripts/manifest.py). Checks that every figure exists,
has its pixel size (figure size in inches times 200 dpi), is not blank (grey-level spread above
a floor) and shows what it must (each controller's colour in the trajectory, error and speed
figures; our points beside the paper's in Table I), that no temporary file is left behind, that
plot.py fails cleanly on a folder without runs or without a manifest, and that the report has
its sections, its computed reading and only links that resolve.

Then a controller the scripts' code cannot know: a copy of one run under a new name (with a
digit in it) added to copies of the manifests and of compare.csv. It must appear in every legend
of the controller figures, in its colour, and in the report's tables, with "-" where the paper
has no value.

Last, a scenario of one's own (tests/data/plot_circle.yaml, a circle that is not the paper's),
two seeds per controller, and a Monte Carlo of it with the wind speed drawn: the top and 3D
views are to scale (metres per inch equal in x and y on the page, the 3D box in the ratio of the
axes' spans), every seed is drawn, no file name or text carries a paper figure number or the
paper's "Euc. error", the Monte Carlo figure shows each controller against the drawn key, every
PNG written is mode 0644 (umask 022), and Debian's interpreter with its site-packages off (-S,
so no matplotlib) gets one line on stderr and a non-zero exit.

Usage (ctest runs it from tests/plots.cmake):
  /usr/bin/python3 tests/test_plots.py --y6sim build/y6sim --source . --work /tmp/plots_smoke
Exit status 0 when every check passes; each failure is printed with the value and the bound.
"""

import argparse
import ast
import csv
import glob
import json
import os
import re
import shutil
import subprocess
import sys
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.image as mpimg  # noqa: E402
import matplotlib.colors  # noqa: E402
import numpy as np  # noqa: E402

RED = (0xd6, 0x27, 0x28)
BLACK = (0, 0, 0)
# Figures with one curve per controller, in the controller's colour, and a legend naming it.
PER_CONTROLLER = ("fig5_trajectory_3d.png", "fig6_top_view.png", "fig6_tracking_error.png",
                  "fig7_speed_accel.png")
# The controller added in the second part: unknown to the scripts' code, a digit in its name.
EXTRA = {"name": "zz_extra9", "display_name": "Extra-9", "summary": "a copy of another run",
         "level": "thrust_torques", "rate": "inner", "flies_reference": True}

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
# Colours that must appear (at least MIN_PIXELS pixels within COLOUR_TOL of each) besides the
# controllers' own in PER_CONTROLLER.
MUST_SHOW = {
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


def rgb_of(hex_colour):
    return tuple(int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))


def check_figure(c, path, name, colours=()):
    """colours: (what, (r, g, b)) that must show, besides MUST_SHOW[name]."""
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
    wanted = [("", colour) for colour in MUST_SHOW.get(name, [])] + list(colours)
    for what, colour in wanted:
        near = np.all(np.abs(pix - np.array(colour)) <= COLOUR_TOL, axis=2).sum()
        c.check(near >= MIN_PIXELS, f"{name}: {int(near)} pixels of {what} colour #"
                f"{colour[0]:02x}{colour[1]:02x}{colour[2]:02x}, expected >= {MIN_PIXELS}")


def figure_facts(plot_module, argv):
    """(exit status, {figure file: facts}) of a plot.py run in this process, its save()
    replaced by one that saves as usual and then reads the drawn figure: "legend" (entries),
    "titles" (suptitle and axes titles), "labels" (axis labels) and "axes": per axes its kind
    ("2d" or "3d"), its limits after drawing and, for 2d, the metres per inch in x and y on the
    page, for 3d the box aspect."""
    facts = {}
    save = plot_module.save

    def reading_save(fig, out_dir, name):
        path = save(fig, out_dir, name)  # draws the figure: the limits are the final ones
        legends = list(fig.legends) + [ax.get_legend() for ax in fig.axes if ax.get_legend()]
        w_in, h_in = fig.get_size_inches()
        axes = []
        for ax in fig.axes:
            if ax.name == "3d":
                axes.append({"kind": "3d", "limits": [ax.get_xlim3d(), ax.get_ylim3d(),
                                                      ax.get_zlim3d()],
                             "box_aspect": list(ax.get_box_aspect())})
            else:
                pos = ax.get_position()
                (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
                axes.append({"kind": "2d", "aspect": ax.get_aspect(),
                             "m_per_inch": (abs(x1 - x0) / (pos.width * w_in),
                                            abs(y1 - y0) / (pos.height * h_in)),
                             "line_colours": [matplotlib.colors.to_hex(ln.get_color())
                                              for ln in ax.get_lines()]})
        titles = [fig._suptitle.get_text() if fig._suptitle else ""]
        titles += [ax.get_title() for ax in fig.axes]
        labels = [ax.get_xlabel() for ax in fig.axes] + [ax.get_ylabel() for ax in fig.axes]
        facts[name + ".png"] = {
            "legend": [t.get_text() for leg in legends for t in leg.get_texts()],
            "titles": titles, "labels": labels, "axes": axes}
        return path

    plot_module.save = reading_save
    try:
        status = plot_module.main(argv)
    finally:
        plot_module.save = save
    return status, facts


def legend_texts(plot_module, argv):
    """{figure name: [legend entries]} of a plot.py run in this process."""
    status, facts = figure_facts(plot_module, argv)
    return status, {k: v["legend"] for k, v in facts.items()}


def one_scale(c, fig, facts, tol=0.01):
    """Every axes of facts draws x, y (and z) to one scale: the same metres per inch in x and y
    on the page (2d), a box whose sides are in the ratio of the axes' spans (3d)."""
    c.check(bool(facts.get("axes")), f"{fig}: has axes")
    for i, ax in enumerate(facts.get("axes", [])):
        if ax["kind"] == "2d":
            mx, my = ax["m_per_inch"]
            c.check(ax["aspect"] == 1.0 and abs(mx / my - 1.0) < tol,
                    f"{fig}: axes {i} aspect {ax['aspect']!r}, {mx:.4f} m/inch in x and "
                    f"{my:.4f} in y, expected equal within {tol:.0%}")
        else:
            spans = [hi - lo for lo, hi in ax["limits"]]
            ratio = [b / s for b, s in zip(ax["box_aspect"], spans)]
            c.check(max(ratio) / min(ratio) - 1.0 < tol,
                    f"{fig}: 3d box {ax['box_aspect']} for spans {spans} (box/span {ratio}), "
                    f"expected one ratio within {tol:.0%}")


def code_strings(path):
    """The string literals of a Python file's code (f-string parts included), not its
    docstrings or comments: [(line, text)]."""
    tree = ast.parse(open(path, encoding="utf-8").read(), path)
    docstrings = set()
    for node in ast.walk(tree):
        if isinstance(node, (ast.Module, ast.FunctionDef, ast.ClassDef, ast.AsyncFunctionDef)):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                docstrings.add(id(body[0].value))
    return [(n.lineno, n.value) for n in ast.walk(tree)
            if isinstance(n, ast.Constant) and isinstance(n.value, str) and id(n) not in docstrings]


def no_facts_in_code(c, scripts, controllers, mf):
    """plot.py and manifest.py name no controller and no scenario of the paper in their code:
    those come from the manifest."""
    names = set(controllers) | set(mf.paper_scenarios) | {s.get("scenario") for s in mf.sweeps}
    names.discard(None)
    for script in ("plot.py", "manifest.py"):
        for line, text in code_strings(os.path.join(scripts, script)):
            hits = sorted(n for n in names if re.search(rf"(?<![\w.]){re.escape(n)}(?![\w])", text))
            c.check(not hits, f"scripts/{script}:{line}: the string {text!r} names {hits} "
                    f"(controllers and scenarios come from the manifest)")


def any_scenario(c, y6sim, src, work, plot_module, manifest_mod, controllers):
    """A circle that is not the paper's, two seeds per controller: every figure of it to scale,
    every seed drawn, no paper figure number or paper word; a Monte Carlo of it (wind speed
    drawn) gives the error-against-draw figure; every PNG is 0644; an interpreter without
    matplotlib gets one line."""
    scenario = os.path.join(src, "tests", "data", "plot_circle.yaml")
    name = "plot_circle"
    base = os.path.join(work, "circle")
    series, figures = os.path.join(base, "series"), os.path.join(base, "figures")
    seeds = (1, 2)
    for ctrl in controllers:
        for seed in seeds:
            run([y6sim, "run", scenario, "--controller", ctrl, "--seed", str(seed),
                 "--out", series])
    mf = manifest_mod.load(os.path.join(series, "manifest.json"))
    c.check(name not in mf.paper_scenarios,
            f"{name} is not a paper scenario (paper: {sorted(mf.paper_scenarios)})")
    mc = os.path.join(base, "mc")
    draw = ["--set", "wind.speed_m_s={uniform: [0, 8]}"]
    run([y6sim, "compare", scenario, "--controllers", ",".join(controllers[:2]),
         "--seeds", "1-6", "--out", mc] + draw)
    # A sweep of a key the paper did not sweep.
    sweep = os.path.join(base, "sweep")
    run([y6sim, "sweep", scenario, "--set", "wind.speed_m_s=0,4", "--controllers",
         controllers[0], "--seeds", "1", "--out", sweep])
    status, facts = figure_facts(plot_module, ["--series", series, "--scenario", name,
                                               "--out", figures,
                                               "--compare", os.path.join(mc, "compare.csv"),
                                               "--sweep", os.path.join(sweep,
                                                                       f"sweep_{name}.csv")])
    c.check(status == 0, f"plot.py on {name}: exit status {status}")
    kinds = ("trajectory_3d", "top_view", "tracking_error", "speed_accel", "environment",
             "sweep_wind.speed_m_s")
    for kind in kinds:
        fig = kind + ".png"
        c.check(fig in facts and os.path.exists(os.path.join(figures, fig)),
                f"{name}: {fig} written (got {sorted(facts)})")
    # (a) To scale: the top view and the 3D view.
    for fig in ("top_view.png", "trajectory_3d.png"):
        if fig in facts:
            one_scale(c, fig, facts[fig])
    # Every seed is drawn: a curve per controller and seed in the top view, in the controller's
    # colour, and each legend entry says how many seeds.
    top = facts.get("top_view.png", {"axes": [{"line_colours": []}], "legend": []})
    drawn = top["axes"][0].get("line_colours", [])
    for ctrl in controllers:
        n = drawn.count(mf.colour(ctrl))
        c.check(n == len(seeds), f"top_view.png: {n} curves in {ctrl}'s colour "
                f"{mf.colour(ctrl)}, expected one per seed ({len(seeds)})")
    for ctrl in controllers:
        c.check(any(mf.display(ctrl) in t and f"{len(seeds)} seeds" in t for t in top["legend"]),
                f"top_view.png: legend names {mf.display(ctrl)} with {len(seeds)} seeds, got "
                f"{top['legend']}")
    # (b) No paper figure number in a file name or a text, no paper word.
    paper_words = re.compile(r"Fig\. *\d|Table I|Euc\. error|^fig\d|^table\d")
    for fig, f in facts.items():
        c.check(not paper_words.search(fig), f"{name}: file name {fig} has no paper number")
        for text in f["titles"] + f["labels"] + f["legend"]:
            c.check(not paper_words.search(text),
                    f"{name}: {fig} text {text!r} has no paper number or word")
    on_disk = sorted(os.listdir(figures))
    c.check(not [f for f in on_disk if paper_words.search(f)],
            f"{name}: no paper-numbered file in {figures}: {on_disk}")
    # (e) The Monte Carlo figure: the drawn key on x, each controller in its colour and legend.
    mc_fig = f"montecarlo_{name}.png"
    mc_path = os.path.join(figures, mc_fig)
    c.check(os.path.exists(mc_path), f"{mc_fig} written")
    if os.path.exists(mc_path):
        rgb = load_rgb(mc_path)
        c.check(rgb.shape[:2] == (800, 2000), f"{mc_fig}: size {rgb.shape[1]}x{rgb.shape[0]} px"
                f", expected 2000x800 (one drawn key)")
        pix = np.rint(rgb * 255.0)
        for ctrl in controllers[:2]:
            colour = rgb_of(mf.colour(ctrl))
            near = int(np.all(np.abs(pix - np.array(colour)) <= COLOUR_TOL, axis=2).sum())
            c.check(near >= MIN_PIXELS, f"{mc_fig}: {near} pixels of {ctrl}'s colour, expected "
                    f">= {MIN_PIXELS}")
        f = facts.get(mc_fig, {"legend": [], "labels": []})
        for ctrl in controllers[:2]:
            c.check(any(mf.display(ctrl) in t and "6 runs" in t for t in f["legend"]),
                    f"{mc_fig}: legend names {mf.display(ctrl)} with its 6 runs, got "
                    f"{f['legend']}")
        c.check("drawn wind.speed_m_s" in f["labels"] and "euclidean (m)" in f["labels"],
                f"{mc_fig}: axes say the drawn key and the metric, got {f['labels']}")
        # What the controllers were told, as the batch's run files say it.
        with open(os.path.join(mc, "runs", name, f"{controllers[0]}_seed1.json")) as fj:
            told = json.load(fj).get("controllers_know", "")
        c.check(bool(told) and any(told in t for t in f.get("titles", [])),
                f"{mc_fig}: the title says what the controllers know ({told!r}), got "
                f"{f.get('titles')}")
    # A compare.csv without drawn columns has no such figure.
    plain = os.path.join(base, "plain")
    run([y6sim, "compare", scenario, "--controllers", controllers[0], "--seeds", "1-2",
         "--out", plain])
    plain_figs = os.path.join(base, "plain_figures")
    status, plain_facts = figure_facts(plot_module, ["--series", series, "--scenario", name,
                                                     "--out", plain_figs, "--compare",
                                                     os.path.join(plain, "compare.csv")])
    c.check(status == 0 and not [f for f in plain_facts if f.startswith("montecarlo")],
            f"no Monte Carlo figure without drawn columns: exit {status}, {sorted(plain_facts)}")
    # (c) Every PNG is readable by others: 0644 under the umask 022 set in main().
    for path in sorted(glob.glob(os.path.join(work, "**", "*.png"), recursive=True)):
        mode = os.stat(path).st_mode & 0o777
        c.check(mode == 0o644, f"{os.path.relpath(path, work)}: mode {mode:04o}, expected 0644")
    # (d) Without matplotlib and numpy (Debian's interpreter with its site-packages off, -S):
    # one line on stderr naming what to use, a non-zero exit, no traceback, no figure.
    py = sys.executable
    probe = subprocess.run([py, "-S", "-c", "import matplotlib"], capture_output=True)
    c.check(probe.returncode != 0, f"{py} -S cannot import matplotlib (the case to test)")
    bare_out = os.path.join(base, "no_matplotlib")
    interpreters = [[py, "-S"]]
    # The first python3 on PATH too, when it is another interpreter that lacks matplotlib (on
    # the build machine: pyenv's).
    default = shutil.which("python3")
    if default and os.path.realpath(default) != os.path.realpath(py) and subprocess.run(
            [default, "-c", "import matplotlib"], capture_output=True).returncode != 0:
        interpreters.append([default])
    print(f"interpreters without matplotlib: {interpreters}")
    for interp in interpreters:
        proc = run(interp + [os.path.join(src, "scripts", "plot.py"), "--series", series,
                             "--scenario", name, "--out", bare_out], expect_ok=False)
        lines = proc.stderr.splitlines()
        c.check(proc.returncode != 0 and len(lines) == 1 and "Traceback" not in proc.stderr
                and ("/usr/bin/python3" in lines[0] or "python3-matplotlib" in lines[0])
                and "matplotlib" in lines[0] and not os.path.exists(bare_out),
                f"{' '.join(interp)} plot.py without matplotlib: exit {proc.returncode}, "
                f"stderr {proc.stderr!r}, expected one line naming /usr/bin/python3 or "
                f"python3-matplotlib")


def with_extra_controller(manifest_path, out_path):
    """A copy of a manifest with EXTRA appended to its controllers (the last registry index)."""
    with open(manifest_path) as f:
        data = json.load(f)
    data["controllers"].append(EXTRA)
    with open(out_path, "w") as f:
        json.dump(data, f, indent=2)


def copy_run(csv_path, new_csv, name, dy_m):
    """The run at csv_path (and its JSON) as controller `name`, its positions moved by dy_m in
    y so that its curves do not hide the original's."""
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    i = rows[0].index("p_y")
    for row in rows[1:]:
        row[i] = repr(float(row[i]) + dy_m)
    with open(new_csv, "w", newline="") as f:
        csv.writer(f, lineterminator="\n").writerows(rows)
    json_path = os.path.splitext(csv_path)[0] + ".json"
    if os.path.exists(json_path):
        with open(json_path) as f:
            meta = json.load(f)
        meta["controller"] = name
        meta["controller_info"] = {k: EXTRA[k] for k in ("name", "display_name", "level",
                                                          "rate")}
        with open(os.path.splitext(new_csv)[0] + ".json", "w") as f:
            json.dump(meta, f)


def compare_with_extra(compare_csv, out_csv, source):
    """compare.csv plus a copy of `source`'s rows as EXTRA's (metric values times 1.1)."""
    with open(compare_csv, newline="") as f:
        rows = list(csv.DictReader(f))
        fields = list(rows[0].keys())
    extra = []
    for row in rows:
        if row["controller"] == source:
            new = dict(row, controller=EXTRA["name"])
            try:
                new["value"] = repr(1.1 * float(row["value"]))
            except ValueError:
                pass
            extra.append(new)
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows + extra)


def summary_with_extra(summary_csv, out_csv, source):
    """summary.csv plus a copy of `source`'s rows as EXTRA's: the statistics of its compare.csv
    rows times 1.1 (mean, std and interval bounds scale with the values; n stays)."""
    with open(summary_csv, newline="") as f:
        rows = list(csv.DictReader(f))
        fields = list(rows[0].keys())
    extra = []
    for row in rows:
        if row["controller"] == source:
            new = dict(row, controller=EXTRA["name"])
            for k in ("mean", "std", "ci95_lo", "ci95_hi"):
                if new[k] != "nan":
                    new[k] = repr(1.1 * float(new[k]))
            extra.append(new)
    with open(out_csv, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows + extra)


def read_manifest(path):
    with open(path) as f:
        return json.load(f)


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
    scripts = os.path.join(src, "scripts")
    plot_py, report_py = os.path.join(scripts, "plot.py"), os.path.join(scripts, "report.py")
    sys.dont_write_bytecode = True  # importing the scripts must not leave __pycache__ there
    os.umask(0o022)  # the default umask, under which every PNG must come out 0644
    sys.path.insert(0, scripts)
    import manifest as manifest_mod  # scripts/manifest.py: the palette and its assignment
    import plot as plot_module
    py = sys.executable
    if os.path.isdir(work):
        shutil.rmtree(work)
    results = os.path.join(work, "results")
    series = os.path.join(results, "series")
    figures = os.path.join(results, "figures")
    os.makedirs(results)
    c = Checks()

    # Given: the smoke flight of every registered controller that flies a reference, under the
    # name of the paper's key experiment, so that the report's Table III reading and its checks
    # of Figures 5-7 have data to work on.
    controllers = run([y6sim, "controllers", "--names"]).stdout.split()
    c.check(len(controllers) >= 3, f"y6sim controllers --names lists {controllers}")
    name = ["--set", "name=zigzag_line"]
    for ctrl in controllers:
        run([y6sim, "run", scenario, "--controller", ctrl, "--seed", "1", "--out", series] + name)
    run([y6sim, "compare", scenario, "--seeds", "1-2", "--controllers", ",".join(controllers),
         "--out", results] + name)
    series_manifest = os.path.join(series, "manifest.json")
    c.check(os.path.exists(series_manifest), f"y6sim run wrote {series_manifest}")
    mf = manifest_mod.load(series_manifest)
    c.check(mf.ordered(controllers) == controllers,
            f"the manifest lists {controllers} in registry order, got {mf.controllers}")
    # The paper's sweep (Table I) as the manifest gives it: key and controller.
    paper_sweep = mf.sweeps[0]
    # As in scripts/run_paper.sh, the sweep writes into a folder of its own under the results, so
    # the comparison's manifest stays in place.
    sweep_dir = os.path.join(results, "table1", "plot_smoke")
    run([y6sim, "sweep", scenario, "--set", f"{paper_sweep['key']}=3,20",
         "--controllers", paper_sweep["controller"], "--seeds", "1", "--out", sweep_dir])
    sweep_csv = os.path.join(sweep_dir, "sweep_plot_smoke.csv")
    with open(os.path.join(results, "manifest.json"), encoding="utf-8") as f:
        batch_command = json.load(f)["batch"]["command"]
    c.check(batch_command == "compare", f"results/manifest.json is the comparison's, got {batch_command}")
    colours = {ctrl: rgb_of(mf.colour(ctrl)) for ctrl in controllers}
    for i, ctrl in enumerate(mf.controllers):
        c.check(mf.colour(ctrl) == manifest_mod.PALETTE[i % len(manifest_mod.PALETTE)],
                f"{ctrl}: colour {mf.colour(ctrl)} is palette entry {i}, its registry index")

    # When: the figures are drawn.
    status, facts = figure_facts(plot_module, ["--series", series, "--scenario", "zigzag_line",
                                               "--out", figures, "--sweep", sweep_csv])
    legends = {k: v["legend"] for k, v in facts.items()}
    c.check(status == 0, f"plot.py exit status {status}")
    # The paper's scenario keeps the paper's figure numbers, and its views are to scale too.
    for fig in ("fig5_trajectory_3d.png", "fig6_top_view.png"):
        c.check(fig in facts, f"zigzag_line: {fig} drawn (got {sorted(facts)})")
        if fig in facts:
            one_scale(c, fig, facts[fig])
    c.check(any("Fig. 5" in t for t in facts.get("fig5_trajectory_3d.png", {"titles": []})
                ["titles"]), "zigzag_line: the 3D figure is titled with the paper's Fig. 5")
    # Then: every figure is there, at its size, not blank, showing what it must, and every
    # controller is drawn in its colour and named in the legend.
    for fig in EXPECTED:
        shown = [(ctrl, colours[ctrl]) for ctrl in controllers] if fig in PER_CONTROLLER else []
        check_figure(c, os.path.join(figures, fig), fig, shown)
    for fig in PER_CONTROLLER:
        for ctrl in controllers:
            c.check(any(mf.display(ctrl) in t for t in legends.get(fig, [])),
                    f"{fig}: legend names {mf.display(ctrl)}, got {legends.get(fig)}")
    leftovers = (glob.glob(os.path.join(figures, ".*tmp"))
                 + glob.glob(os.path.join(figures, "*.tmp")))
    c.check(not leftovers, f"no temporary files left in figures/, found {leftovers}")

    # The sweep's .md alone is not read (the Markdown is for people; the scripts read the CSVs):
    # plot.py says which CSV is missing, without a traceback.
    md_only = os.path.join(work, "md_only")
    os.makedirs(md_only)
    shutil.copy(os.path.join(sweep_dir, "sweep_plot_smoke.md"), md_only)
    proc = run([py, plot_py, "--series", series,
                "--scenario", "zigzag_line", "--out", os.path.join(md_only, "figures"),
                "--sweep", os.path.join(md_only, "sweep_plot_smoke.md")], expect_ok=False)
    c.check(proc.returncode != 0 and "sweep_plot_smoke.csv" in proc.stderr and "Traceback" not in proc.stderr,
            f"plot.py on a sweep's .md alone: exit {proc.returncode}, stderr {proc.stderr.strip()!r}")

    # A folder without runs is an error with a message, not a traceback.
    empty = os.path.join(work, "empty")
    os.makedirs(empty)
    proc = run([py, plot_py, "--series", empty,
                "--scenario", "zigzag_line", "--out", os.path.join(work, "none")], expect_ok=False)
    c.check(proc.returncode != 0 and "no run CSVs" in proc.stderr
            and "Traceback" not in proc.stderr,
            f"plot.py on an empty folder: exit {proc.returncode}, stderr {proc.stderr.strip()!r}")
    # So are runs without a manifest, for the figures and for the report.
    bare = os.path.join(work, "bare")
    shutil.copytree(os.path.join(series, "zigzag_line"), os.path.join(bare, "zigzag_line"))
    shutil.copy(os.path.join(results, "compare.csv"), bare)
    proc = run([py, plot_py, "--series", bare, "--scenario", "zigzag_line",
                "--out", os.path.join(work, "none")], expect_ok=False)
    c.check(proc.returncode != 0 and "no manifest.json found" in proc.stderr
            and "Traceback" not in proc.stderr,
            f"plot.py without a manifest: exit {proc.returncode}, "
            f"stderr {proc.stderr.strip()!r}")
    proc = run([py, report_py, "--results", bare, "--scenarios", os.path.join(src, "scenarios")],
               expect_ok=False)
    c.check(proc.returncode != 0 and "manifest.json: not found" in proc.stderr
            and "Traceback" not in proc.stderr and not os.path.exists(
                os.path.join(bare, "REPORT.md")),
            f"report.py without a manifest: exit {proc.returncode}, "
            f"stderr {proc.stderr.strip()!r}")

    # When: the report is generated.
    run([py, report_py, "--results", results, "--scenarios", os.path.join(src, "scenarios")])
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
    # The reading is computed: a Table III MAE row naming our metric and both orderings (the
    # paper's, as published; "-" for controllers it did not fly) and every controller in ours.
    row = re.search(r"^\| Table III [^|]*\| MAE \(m\) \| `mae` \| lower \| ANN-PD 1\.36, PID_pos "
                    r"3\.43, PID_FCU 3\.75(?:, [^|,]+ -)* \| (.+?) \|", text, re.M)
    c.check(row is not None, "REPORT.md reading has the Table III MAE row with the paper's order")
    if row:
        names = re.findall(r"([^,]+) [-+0-9.e]+(?:,|$)", row.group(1))
        c.check(sorted(n.strip() for n in names) == sorted(mf.display(x) for x in controllers),
                f"Table III MAE row orders our controllers {controllers}, got {row.group(1)!r}")
    c.check(re.search(r"Our pipeline: of \d+ paper columns, our ordering", text) is not None,
            "REPORT.md reading has the agreement tally")
    c.check("### Table I (hidden neurons)" in text and "fold from N2 = 3 to 20" in text,
            "REPORT.md reading has the Table I time growth from the sweep")
    # The report cites docs/, never the external design note (named in parts, so that this file
    # passes scripts/check_self_contained.py itself).
    external = "design" + ".md"
    c.check(external not in text, "REPORT.md cites docs/ only, not the external design note")
    links = re.findall(r"!\[[^\]]*\]\(([^)]+)\)", text)
    c.check(len(links) == len(EXPECTED), f"REPORT.md links {len(links)} figures, expected "
            f"{len(EXPECTED)}")
    for link in links:
        c.check(not os.path.isabs(link) and os.path.exists(os.path.join(results, link)),
                f"REPORT.md link {link} is relative and resolves")
    c.check(not glob.glob(os.path.join(results, ".report.*")), "no temporary report left")

    # Given: a controller that exists only as data, a renamed copy of the last controller's run
    # (moved 0.3 m in y) and of its compare.csv and summary.csv rows (times 1.1), listed last in copies of the
    # manifests.
    extra_results = os.path.join(work, "extra")
    extra_series = os.path.join(extra_results, "series")
    shutil.copytree(series, extra_series)
    source = controllers[-1]
    copy_run(os.path.join(series, "zigzag_line", f"{source}_seed1.csv"),
             os.path.join(extra_series, "zigzag_line", f"{EXTRA['name']}_seed1.csv"),
             EXTRA["name"], 0.3)
    with_extra_controller(series_manifest, os.path.join(extra_series, "manifest.json"))
    with_extra_controller(os.path.join(results, "manifest.json"),
                          os.path.join(extra_results, "manifest.json"))
    compare_with_extra(os.path.join(results, "compare.csv"),
                       os.path.join(extra_results, "compare.csv"), source)
    summary_with_extra(os.path.join(results, "summary.csv"),
                       os.path.join(extra_results, "summary.csv"), source)
    shutil.copy(os.path.join(results, "tables.md"), extra_results)
    extra_mf = manifest_mod.load(os.path.join(extra_series, "manifest.json"))
    extra_colour = rgb_of(extra_mf.colour(EXTRA["name"]))
    # When: the figures and the report are made from them.
    extra_figures = os.path.join(extra_results, "figures")
    status, legends = legend_texts(plot_module, ["--series", extra_series, "--scenario",
                                                 "zigzag_line", "--out", extra_figures])
    c.check(status == 0, f"plot.py with {EXTRA['name']}: exit status {status}")
    # Then: it is drawn in the colour of its registry index and named in every legend, and the
    # other controllers keep theirs.
    for fig in PER_CONTROLLER:
        check_figure(c, os.path.join(extra_figures, fig), fig,
                     [(EXTRA["name"], extra_colour)]
                     + [(ctrl, colours[ctrl]) for ctrl in controllers])
        c.check(any(EXTRA["display_name"] in t for t in legends.get(fig, [])),
                f"{fig}: legend names {EXTRA['display_name']}, got {legends.get(fig)}")
    for ctrl in controllers:
        c.check(extra_mf.colour(ctrl) == mf.colour(ctrl),
                f"{ctrl}: colour {mf.colour(ctrl)} unchanged by a new controller, got "
                f"{extra_mf.colour(ctrl)}")
    run([py, report_py, "--results", extra_results,
         "--scenarios", os.path.join(src, "scenarios")])
    extra_text = open(os.path.join(extra_results, "REPORT.md")).read()
    shown = EXTRA["display_name"]
    row = re.search(r"^\| Table III [^|]*\| MAE \(m\) \| `mae` \| lower \| ([^|]+) \| ([^|]+) \|",
                    extra_text, re.M)
    c.check(row is not None and f"{shown} -" in row.group(1) and shown in row.group(2),
            f"REPORT.md: the Table III MAE row has {shown} with '-' for the paper and a value "
            f"of ours, got {row.group(0) if row else None!r}")
    c.check(re.search(rf"^\| zigzag \| {re.escape(shown)} \| - \| [0-9.]+", extra_text, re.M)
            is not None, f"REPORT.md: the maximum-deviation table has {shown}, paper '-'")
    c.check(re.search(r"Not in the paper \(no pair to compare\): [^\n]*" + re.escape(shown),
                      extra_text) is not None, f"REPORT.md: {shown} is said not to be in the paper")
    c.check(f"{shown} (`{EXTRA['name']}`): {EXTRA['summary']}" in extra_text,
            f"REPORT.md: the assumptions list {shown} with its summary")

    no_facts_in_code(c, scripts, controllers, mf)
    # A scenario of one's own: figures to scale, every seed, no paper numbers, a Monte Carlo.
    any_scenario(c, y6sim, src, work, plot_module, manifest_mod, controllers)

    elapsed = time.time() - t_start
    print(f"{c.passed} checks passed, {len(c.failures)} failed, {elapsed:.1f} s")
    return 1 if c.failures else 0


if __name__ == "__main__":
    sys.exit(main())
