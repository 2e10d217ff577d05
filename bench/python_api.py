#!/usr/bin/env python3
"""Benchmark of the Python module (docs/python.md, "Performance"): medians of --repeat runs.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_api.py [--envs 128] [--duration 20] [--threads 2]

1. VecSim against the C++ batch on the same flights: scenarios/circle.yaml (its first --duration
   seconds) with RK4, pid_pos at
   k_i = 0 updated at 250 Hz (rates.position_hz = 250) for seeds 1..N in the C++ batch
   (y6sim.compare: runBatch, the CLI's code, on --threads threads), and VecSim(N) on the same
   threads flying the same PD from NumPy at 250 Hz (the same flights, tick for tick). Environment
   steps per second = inner ticks flown / wall time. Gate: VecSim >= 70 % of the batch's rate.
   Goal: 1,000,000 environment steps per second aggregated.
2. Sim.step's overhead per call: the wall time of Sim.step at 250 Hz with a fixed action, minus
   the C++ loop's own time per tick (the batch on one thread).
3. An in-process Python controller (y6sim.run(controller=obj)) against the process route
   (examples/python_pd, the same PD): the measured wall time per controller update.
"""
import argparse
import json
import os
import platform
import statistics
import sys
import time

import numpy as np

import y6sim

SETS = {"integrator.method": "rk4", "rates.position_hz": 250, "pid_pos.ki_xy": 0.0, "pid_pos.ki_z": 0.0,
        "pid_pos.kp_xy": 2.0, "pid_pos.kp_z": 4.0, "pid_pos.kd_xy": 2.2, "pid_pos.kd_z": 3.0}
KP = np.array([2.0, 2.0, 4.0])
KD = np.array([2.2, 2.2, 3.0])


class PythonPd:
    level = "acceleration"
    rate = "position"
    name = "inproc_pd"

    def update(self, inp):
        return KP * (inp.p_ref - inp.p) + KD * (inp.v_ref - inp.v)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--envs", type=int, default=128)
    p.add_argument("--duration", type=float, default=20.0, help="flight time of each flight (s): duration_s")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--scenario", default="scenarios/circle.yaml")
    p.add_argument("--json", help="also write the figures here")
    a = p.parse_args()

    sc = y6sim.load(a.scenario, set=dict(SETS, duration_s=a.duration))
    n = a.envs
    seeds = list(range(1, n + 1))
    inner_hz = sc.inner_hz
    ticks_per_flight = round(sc.duration_s * inner_hz) + 1

    batch_rates, vec_rates = [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        recs = [json.loads(j) for j in y6sim._core._compare([sc], ["pid_pos"], seeds, a.threads)]
        wall = time.perf_counter() - t0
        assert all(r["status"] == "completed" for r in recs), "a batch flight did not complete"
        ticks = sum(round(r["end_time_s"] * inner_hz) + 1 for r in recs)
        batch_rates.append(ticks / wall)

        vec = y6sim.VecSim(sc, n, seed=1, action="acceleration", control_hz=250, threads=a.threads)
        obs, _ = vec.reset()
        t0 = time.perf_counter()
        steps = 0
        while True:
            obs_next, rew, term, trunc, info = vec.step(KP * obs[:, 0:3] + 0.0 + KD * obs[:, 3:6])
            steps += 1
            if "final_observation" in info:  # every flight has the same length: all end together
                assert info["_final_observation"].all() and trunc.all()
                break
            obs = obs_next
        wall = time.perf_counter() - t0
        vec_rates.append(n * steps / wall)
        del vec

    # Sim.step overhead: fixed action at 250 Hz; C++ time per tick from the batch on one thread.
    one_rates, step_us = [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        recs = [json.loads(j) for j in y6sim._core._compare([sc], ["pid_pos"], seeds[:8], 1)]
        wall = time.perf_counter() - t0
        one_rates.append(sum(round(r["end_time_s"] * inner_hz) + 1 for r in recs) / wall)
        sim = y6sim.Sim(sc, seed=1, action="acceleration", control_hz=250)
        sim.reset()
        hover = np.zeros(3)
        step = sim.step
        k = 0
        t0 = time.perf_counter()
        while True:
            _, _, term, trunc, _ = step(hover)
            k += 1
            if term or trunc:
                break
        step_us.append((time.perf_counter() - t0) / k * 1e6)
    cxx_tick_us = 1e6 / statistics.median(one_rates)

    # In-process Python controller vs the process route (same PD), per update.
    sc30 = y6sim.load(a.scenario, set={"integrator.method": "rk4"},
                      include=["examples/python_pd/controller.yaml"])
    inproc, process = [], []
    for _ in range(a.repeat):
        inproc.append(y6sim.run(sc30, controller=PythonPd(), seed=1, series=False).controller_ms_per_update * 1e3)
        process.append(y6sim.run(sc30, controller="python_pd", seed=1, series=False).controller_ms_per_update * 1e3)

    med = statistics.median
    ratio = med(vec_rates) / med(batch_rates)
    out = {
        "machine": "%s, %d cores, Python %s" % (platform.processor() or platform.machine(), os.cpu_count(),
                                                platform.python_version()),
        "load_before": os.getloadavg(),
        "envs": n, "threads": a.threads, "ticks_per_flight": ticks_per_flight, "repeat": a.repeat,
        "batch_steps_per_s": med(batch_rates), "vecsim_steps_per_s": med(vec_rates), "vecsim_over_batch": ratio,
        "sim_step_us": med(step_us), "cxx_tick_us_one_thread": cxx_tick_us,
        "sim_step_overhead_us": med(step_us) - cxx_tick_us,
        "inproc_controller_us_per_update": med(inproc), "process_controller_us_per_update": med(process),
    }
    print("machine: %s; load average %.2f %.2f %.2f" % ((out["machine"],) + tuple(out["load_before"])))
    print("VecSim vs C++ batch, %d flights of %d ticks (RK4, 250 Hz control), %d threads, medians of %d:"
          % (n, ticks_per_flight, a.threads, a.repeat))
    print("  C++ batch  %10.0f env steps/s" % out["batch_steps_per_s"])
    print("  VecSim     %10.0f env steps/s  (%.1f %% of the batch; gate >= 70 %%; goal 1,000,000/s)"
          % (out["vecsim_steps_per_s"], 100 * ratio))
    print("Sim.step: %.2f us per call at 250 Hz; the C++ loop alone %.2f us per tick: overhead %.2f us (goal < 2 us)"
          % (out["sim_step_us"], cxx_tick_us, out["sim_step_overhead_us"]))
    print("controller per update: in-process Python %.1f us, process route %.1f us"
          % (out["inproc_controller_us_per_update"], out["process_controller_us_per_update"]))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(out, f, indent=2)
    if ratio < 0.7:
        print("GATE FAILED: VecSim below 70 % of the C++ batch", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
