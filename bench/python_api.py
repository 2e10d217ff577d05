#!/usr/bin/env python3
"""Benchmark of the Python module (docs/python.md, "Performance"): medians of --repeat runs.

  PYTHONPATH=build/python /usr/bin/python3 bench/python_api.py [--envs 128] [--duration 20] [--threads 2]

1. VecSim against the C++ batch on the same flights: scenarios/circle.yaml (its first --duration
   seconds) with RK4, pid_pos at k_i = 0 updated at 250 Hz (rates.position_hz = 250) for seeds
   1..N in the C++ batch (y6sim.compare's runBatch, the CLI's code, on --threads threads), and
   VecSim(N) on the same threads flying the same law from NumPy at 250 Hz (VectorPd: a few array
   operations on the whole (N, 3) batch), with copy=True (the default: new arrays each step) and
   copy=False. The bench checks that the flights are the same (tick counts, and every metric of
   every segment of each episode against the batch's flight of its seed). Environment steps per
   second = inner ticks flown / wall time; docs/python.md ("Performance") lists what each side's
   timing includes. Gate: VecSim (copy=True) >= 70 % of the batch's rate. Goal: 1,000,000
   environment steps per second aggregated.
2. Sim.step's overhead per call: the wall time of Sim.step at 250 Hz with a fixed action, minus
   the C++ loop's own time per tick (the batch on one thread).
3. An in-process Python controller (y6sim.run(controller=obj)) against the process route
   (examples/python_pd, the same PD): the measured wall time per controller update.
"""
import argparse
import json
import math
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


class VectorPd:
    """pid_pos at k_i = 0 on the whole batch, from the observation's reference errors (e: columns
    0-2, ev: 3-5): k_p e + 0 + k_d ev, pid_pos's arithmetic in its order, so that VecSim flies the
    batch's flights bit for bit. Four NumPy operations on (n, 3) arrays per step, written into
    buffers allocated once (NumPy's `out=`): no Python per environment."""

    def __init__(self, n):
        self.act = np.empty((n, 3))
        self.tmp = np.empty((n, 3))

    def __call__(self, obs):
        np.multiply(obs[:, 0:3], KP, out=self.act)
        self.act += 0.0  # the integral term (k_i = 0)
        np.multiply(obs[:, 3:6], KD, out=self.tmp)
        self.act += self.tmp
        return self.act


def same_flights(recs, final_info):
    """VecSim's ended episodes are the batch's flights: every metric of every segment equal."""
    by_seed = {r["seed"]: r for r in recs}
    for fi in final_info:
        want = {s["segment"]: s for s in by_seed[fi["seed"]]["segments"]}
        for seg, m in fi["metrics"].items():
            for k, v in m.items():
                w = want[seg].get(k)
                if w is None or isinstance(v, float) and math.isnan(v):
                    continue
                assert abs(v - w) <= 1e-9 * max(1.0, abs(w)), ("not the batch's flight", fi["seed"], seg, k, v, w)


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

    load_before = os.getloadavg()
    batch_rates, vec_rates, vec_nocopy_rates = [], [], []
    for _ in range(a.repeat):
        t0 = time.perf_counter()
        recs = [json.loads(j) for j in y6sim._core._compare([sc], ["pid_pos"], seeds, a.threads)]
        wall = time.perf_counter() - t0
        assert all(r["status"] == "completed" for r in recs), "a batch flight did not complete"
        ticks = sum(round(r["end_time_s"] * inner_hz) + 1 for r in recs)
        batch_rates.append(ticks / wall)

        for copy, rates in ((True, vec_rates), (False, vec_nocopy_rates)):
            vec = y6sim.VecSim(sc, n, seed=1, action="acceleration", control_hz=250, threads=a.threads, copy=copy)
            obs, _ = vec.reset()
            policy = VectorPd(n)
            t0 = time.perf_counter()
            steps = 0
            while True:
                obs, rew, term, trunc, info = vec.step(policy(obs))
                steps += 1
                if "final_observation" in info:  # every flight has the same length: all end together
                    break
            wall = time.perf_counter() - t0
            rates.append(n * steps / wall)
            # The batch counts every tick of a flight, tick 0 included; a step is one 250 Hz update.
            assert abs(steps - ticks / n) <= 1, ("VecSim flew another number of ticks than the batch", steps, ticks / n)
            assert info["_final_observation"].all() and trunc.all(), "a VecSim flight did not complete"
            same_flights(recs, info["final_info"])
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
    ratio_nocopy = med(vec_nocopy_rates) / med(batch_rates)
    out = {
        "machine": "%s, %d cores, Python %s" % (platform.processor() or platform.machine(), os.cpu_count(),
                                                platform.python_version()),
        "load_before": load_before, "load_after": os.getloadavg(),
        "envs": n, "threads": a.threads, "ticks_per_flight": ticks_per_flight, "repeat": a.repeat,
        "batch_steps_per_s": med(batch_rates), "vecsim_steps_per_s": med(vec_rates), "vecsim_over_batch": ratio,
        "vecsim_nocopy_steps_per_s": med(vec_nocopy_rates), "vecsim_nocopy_over_batch": ratio_nocopy,
        "sim_step_us": med(step_us), "cxx_tick_us_one_thread": cxx_tick_us,
        "sim_step_overhead_us": med(step_us) - cxx_tick_us,
        "inproc_controller_us_per_update": med(inproc), "process_controller_us_per_update": med(process),
    }
    print("machine: %s; load average before %.2f %.2f %.2f, after %.2f %.2f %.2f"
          % ((out["machine"],) + tuple(out["load_before"]) + tuple(out["load_after"])))
    print("VecSim vs C++ batch, %d flights of %d ticks (RK4, 250 Hz control), %d threads, medians of %d:"
          % (n, ticks_per_flight, a.threads, a.repeat))
    print("  C++ batch  %10.0f env steps/s" % out["batch_steps_per_s"])
    print("  VecSim     %10.0f env steps/s  (%.1f %% of the batch; gate >= 70 %%; goal 1,000,000/s)"
          % (out["vecsim_steps_per_s"], 100 * ratio))
    print("  VecSim, copy=False %10.0f env steps/s  (%.1f %% of the batch)"
          % (out["vecsim_nocopy_steps_per_s"], 100 * ratio_nocopy))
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
