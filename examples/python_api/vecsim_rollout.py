#!/usr/bin/env python3
"""A random-action rollout of vectorised environments (docs/python.md, "VecSim"): n flights on
C++ threads, auto-reset with Gymnasium's vector semantics.

  PYTHONPATH=build/python /usr/bin/python3 examples/python_api/vecsim_rollout.py [--envs 32]
"""
import argparse
import time

import numpy as np

import y6sim

p = argparse.ArgumentParser()
p.add_argument("--envs", type=int, default=32)
p.add_argument("--steps", type=int, default=3000)
a = p.parse_args()

sc = y6sim.load("scenarios/circle.yaml", set={"integrator.method": "rk4"})
vec = y6sim.VecSim(sc, a.envs, seed=1, action="acceleration", control_hz=50, threads=2)
obs, info = vec.reset()
rng = np.random.default_rng(0)
episodes, t0 = 0, time.perf_counter()
for _ in range(a.steps):
    # A PD that keeps the vehicle near the reference, plus random exploration.
    act = 2.0 * obs[:, 0:3] + 2.2 * obs[:, 3:6] + rng.normal(0.0, 1.0, (a.envs, 3))
    obs, reward, terminated, truncated, info = vec.step(act)
    if "final_observation" in info:
        for i in np.flatnonzero(info["_final_observation"]):
            episodes += 1
            fi = info["final_info"][i]
            print("env %2d: seed %d %s at t = %.1f s, rmse %.3f m" % (i, fi["seed"], fi["status"], fi["t"],
                                                                   fi["metrics"]["whole"]["rmse"]))
wall = time.perf_counter() - t0
print("%d envs x %d steps in %.2f s: %.0f env steps/s (%d episodes ended)"
      % (a.envs, a.steps, wall, a.envs * a.steps / wall, episodes))
