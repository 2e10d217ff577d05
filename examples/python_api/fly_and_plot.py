#!/usr/bin/env python3
"""Fly one scenario in-process and plot it (docs/python.md).

  PYTHONPATH=build/python /usr/bin/python3 examples/python_api/fly_and_plot.py [--out circle.png]
"""
import argparse

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

import y6sim

p = argparse.ArgumentParser()
p.add_argument("--scenario", default="scenarios/circle.yaml")
p.add_argument("--controller", default="ann_pd")
p.add_argument("--out", default="y6sim-out/python_api_circle.png")
a = p.parse_args()

sc = y6sim.load(a.scenario)
r = y6sim.run(sc, controller=a.controller, seed=1)
w = r.metrics["whole"]
print("%s / %s: %s at t = %.2f s, rmse %.3f m, max deviation %.3f m"
      % (sc.name, a.controller, r.status, r.end_time_s, w["rmse"], w["max_deviation"]))
s = r.series  # NumPy views of one (rows x columns) array
fig, ax = plt.subplots(figsize=(5, 5))
ax.plot(s["p_ref_x"], s["p_ref_y"], "k--", lw=1, label="reference")
ax.plot(s["p_x"], s["p_y"], lw=1.2, label=a.controller)
ax.set_xlabel("x (m)")
ax.set_ylabel("y (m)")
ax.set_aspect("equal")
ax.legend()
import os
os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
fig.savefig(a.out, dpi=120, bbox_inches="tight")
print("wrote", a.out)
