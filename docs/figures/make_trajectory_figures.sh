#!/usr/bin/env bash
# Draws the figures of docs/trajectories.md ("Curves"): one top view per curve kind, from the
# reference as `y6sim trajectory sample` writes it. Usage: bash docs/figures/make_trajectory_figures.sh
# (after a build into ${BUILD_DIR:-build}); needs /usr/bin/python3 with matplotlib (Debian's python3-matplotlib).
set -euo pipefail
cd "$(dirname "$0")/../.."
y6sim=${BUILD_DIR:-build}/y6sim
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$y6sim" trajectory sample scenarios/trajectories/race.yaml --rate 100 --out "$tmp/waypoints.csv"
"$y6sim" trajectory sample scenarios/trajectories/cf_figure8.yaml --rate 100 --out "$tmp/polynomial.csv"
"$y6sim" trajectory sample scenarios/trajectories/figure8.yaml --rate 100 --out "$tmp/lissajous.csv"
# samples: the race sampled at 1 Hz, positions only, read back through the natural cubic spline.
/usr/bin/python3 - "$tmp" <<'PY'
import csv, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(f"{d}/waypoints.csv")))
with open(f"{d}/coarse.csv", "w") as f:
    f.write("t,x,y,z\n")
    for r in rows[::100]:
        f.write(f"{r['t']},{r['x']},{r['y']},{r['z']}\n")
PY
printf 'kind: samples\nfile: coarse.csv\n' > "$tmp/samples.yaml"
"$y6sim" trajectory sample "$tmp/samples.yaml" --rate 100 --out "$tmp/samples.csv"
/usr/bin/python3 - "$tmp" docs/figures <<'PY'
import csv, sys
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt
d, out = sys.argv[1], sys.argv[2]
def read(name):
    rows = list(csv.DictReader(open(f"{d}/{name}.csv")))
    return {k: [float(r[k]) for r in rows] for k in rows[0]}
titles = {"waypoints": "waypoints: minimum snap through 8 gates (race.yaml)",
          "samples": "samples: the race sampled at 1 Hz, natural cubic spline",
          "polynomial": "polynomial: Crazyflie-format figure-8 (cf_figure8.yaml)",
          "lissajous": "lissajous: figure-8 with ramps (figure8.yaml)"}
for kind, title in titles.items():
    s = read(kind)
    fig, ax = plt.subplots(figsize=(6, 4))
    speed = [(a * a + b * b + c * c) ** 0.5 for a, b, c in zip(s["vx"], s["vy"], s["vz"])]
    sc = ax.scatter(s["x"], s["y"], c=speed, s=2, cmap="viridis")
    fig.colorbar(sc, ax=ax, label="speed (m/s)")
    if kind == "samples":
        c = read("coarse")
        ax.plot(c["x"], c["y"], "k.", label="samples")
        ax.legend(loc="best")
    if kind == "waypoints":
        g = list(csv.DictReader(open("scenarios/trajectories/data/race_gates.csv")))
        ax.plot([float(r["x"]) for r in g], [float(r["y"]) for r in g], "rs", ms=5, label="gates")
        ax.legend(loc="best")
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_title(title, fontsize=9)
    fig.tight_layout()
    fig.savefig(f"{out}/trajectory_{kind}.png", dpi=90)
    plt.close(fig)
    print(f"wrote {out}/trajectory_{kind}.png")
PY
