#!/usr/bin/env python3
"""A tiny learning loop end to end: cross-entropy tuning of the horizontal PD gains (k_p, k_d)
on the circle, every candidate flown as one environment of a VecSim (docs/python.md).

  PYTHONPATH=build/python /usr/bin/python3 examples/python_api/cem_tuning.py
"""
import numpy as np

import y6sim

sc = y6sim.load("scenarios/circle.yaml", set={"integrator.method": "rk4"})
n = 16
vec = y6sim.VecSim(sc, n, seed=1, action="acceleration", threads=2)
KZ = np.array([4.0, 3.0])  # the vertical k_p, k_d stay fixed


def evaluate(gains):
    """Mean tracking error (m) of each candidate's flight: minus the mean reward."""
    obs, _ = vec.reset(seed=1)
    total, steps = np.zeros(n), np.zeros(n)
    alive = np.ones(n, dtype=bool)
    while alive.any():
        kp = np.column_stack([gains[:, 0], gains[:, 0], np.full(n, KZ[0])])
        kd = np.column_stack([gains[:, 1], gains[:, 1], np.full(n, KZ[1])])
        obs, rew, term, trunc, info = vec.step(kp * obs[:, 0:3] + kd * obs[:, 3:6])
        total += np.where(alive, -rew, 0.0)
        steps += alive
        ended = term | trunc
        total[ended & term] += 100.0  # a crash is a bad flight
        alive &= ~ended
    return total / steps


rng = np.random.default_rng(1)
mean, std = np.array([0.6, 0.6]), np.array([0.5, 0.5])  # a poor start: soft gains
start = evaluate(np.tile(mean, (n, 1)))[0]
print("start  k_p %.2f k_d %.2f: mean error %.3f m" % (mean[0], mean[1], start))
for it in range(6):
    cand = np.clip(mean + std * rng.standard_normal((n, 2)), 0.1, 8.0)
    err = evaluate(cand)
    elite = cand[np.argsort(err)[:4]]
    mean, std = elite.mean(axis=0), elite.std(axis=0) + 0.05
    print("iter %d k_p %.2f k_d %.2f: best %.3f m, median %.3f m" % (it, mean[0], mean[1], err.min(), np.median(err)))
final = evaluate(np.tile(mean, (n, 1)))[0]
print("tuned  k_p %.2f k_d %.2f: mean error %.3f m (start %.3f m)" % (mean[0], mean[1], final, start))
assert final < start, "the tuning did not improve the error"
