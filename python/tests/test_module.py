#!/usr/bin/env python3
"""Tests of the Python module y6sim (python/; docs/python.md), run by ctest (PythonModule) with
/usr/bin/python3 and PYTHONPATH=<build>/python:

- a bad scenario raises y6sim.ConfigError with the CLI's file:line:col message;
- y6sim.run gives the metrics JSON of `y6sim run`, byte for byte;
- a Python PD in Sim.step reproduces the built-in pid_pos at k_i = 0 within 1e-9 (and so does
  the same PD as an in-process controller of y6sim.run, and in compare);
- VecSim is byte-identical on 1 and 2 threads, through auto-resets, and follows Gymnasium's
  vector semantics (final observation in info);
- Sim's terminated / truncated; y6sim.gym.Y6Env: gymnasium's check_env when gymnasium is
  importable (skipped, with the reason, without it) and a gymnasium-free conformance test of
  the same shape (spaces, dtypes, the tuples of reset and step, seeding determinism).
"""
import argparse
import json
import math
import os
import subprocess
import sys
import unittest

import numpy as np

import y6sim
import y6sim.gym

ARGS = None
SMOKE = "tests/data/plot_smoke.yaml"
# pid_pos at k_i = 0 with its gains written out, so the Python PD uses the same numbers.
GAINS = {"kp_xy": 2.0, "kp_z": 4.0, "kd_xy": 2.2, "kd_z": 3.0}
PID_SETS = dict({"pid_pos." + k: v for k, v in GAINS.items()}, **{"pid_pos.ki_xy": 0.0, "pid_pos.ki_z": 0.0,
                                                                  "integrator.method": "rk4"})
KP = np.array([GAINS["kp_xy"], GAINS["kp_xy"], GAINS["kp_z"]])
KD = np.array([GAINS["kd_xy"], GAINS["kd_xy"], GAINS["kd_z"]])


def pd(e, ev):
    # pid_pos's arithmetic: k_p e + integral (0) + k_d de/dt, per axis.
    return KP * e + 0.0 + KD * ev


class PythonPd:
    """An in-process controller: pid_pos at k_i = 0."""
    level = "acceleration"
    rate = "position"
    name = "python_pd"

    def update(self, inp):
        return pd(inp.p_ref - inp.p, inp.v_ref - inp.v)


class Module(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.sc = y6sim.load(SMOKE, set=PID_SETS)

    def assertMetricsEqual(self, got, want, tol):
        """Every metric of every segment within tol (relative, NaN equal to NaN)."""
        self.assertEqual(sorted(got), sorted(want))
        for seg, m in want.items():
            self.assertEqual(sorted(got[seg]), sorted(m))
            for k, v in m.items():
                g = got[seg][k]
                if isinstance(v, float) and math.isnan(v):
                    self.assertTrue(math.isnan(g), (seg, k))
                else:
                    self.assertLessEqual(abs(g - v), tol * max(1.0, abs(v)), (seg, k, g, v))

    def test_config_error(self):
        bad = os.path.join(ARGS.work, "bad.yaml")
        with open(bad, "w") as f:
            f.write("include:\n  - %s\nname: bad\nbogus_key: 3\n" % os.path.abspath(SMOKE))
        with self.assertRaises(y6sim.ConfigError) as ctx:
            y6sim.load(bad)
        msg = str(ctx.exception)
        self.assertRegex(msg, r"bad\.yaml:4:\d+: bogus_key")
        # The CLI's message is the same.
        cli = subprocess.run([ARGS.y6sim, "validate", bad], capture_output=True, text=True)
        self.assertNotEqual(cli.returncode, 0)
        self.assertIn(msg, cli.stderr + cli.stdout)
        self.assertTrue(issubclass(y6sim.ConfigError, ValueError))

    def test_run_equals_cli(self):
        out = os.path.join(ARGS.work, "cli")
        for controller, seed in (("ann_pd", 1), ("pid_pos", 3)):
            subprocess.run([ARGS.y6sim, "run", SMOKE, "--controller", controller, "--seed", str(seed), "--out", out]
                           + sum((["--set", "%s=%r" % (k, v)] for k, v in PID_SETS.items()), []),
                           check=True, capture_output=True)
            with open(os.path.join(out, "plot_smoke", "%s_seed%d.json" % (controller, seed))) as f:
                cli_json = f.read()
            r = y6sim.run(self.sc, controller=controller, seed=seed)
            self.assertEqual(r.json, cli_json)
            self.assertEqual(r.status, "completed")
            self.assertEqual(r.metrics["whole"]["rmse"], json.loads(cli_json)["segments"][0]["rmse"])
            self.assertEqual(r.final_internals, json.loads(cli_json).get("final_internals", {}))
            if controller == "ann_pd":
                self.assertIn("alpha_x", r.final_internals)
            # The time series: the CSV's columns, as arrays.
            self.assertEqual(r.array.shape, (len(r.series["t"]), len(r.columns)))
            self.assertAlmostEqual(r.series["t"][-1], r.end_time_s, places=9)

    def test_sim_pd_reproduces_pid_pos(self):
        ref = y6sim.run(self.sc, controller="pid_pos", seed=2, series=False)
        sim = y6sim.Sim(self.sc, seed=2, action="acceleration")
        self.assertEqual(sim.control_hz, self.sc.position_hz)
        names = list(sim.observation_names)
        ie, iev = names.index("e_x"), names.index("ev_x")
        obs, info = sim.reset()
        steps = 0
        while True:
            obs, reward, terminated, truncated, info = sim.step(pd(obs[ie:ie + 3], obs[iev:iev + 3]))
            steps += 1
            self.assertLessEqual(reward, 0.0)
            if terminated or truncated:
                break
        self.assertTrue(truncated and not terminated)
        self.assertEqual(info["status"], "completed")
        self.assertGreater(steps, 200)
        self.assertMetricsEqual(info["metrics"], ref.metrics, 1e-9)
        with self.assertRaises(RuntimeError):
            sim.step(np.zeros(3))

    def test_sim_draws_the_scenario_for_each_seed(self):
        # A random scenario: each reset draws its distributions for the seed, as `run --seed` does.
        sets = dict(PID_SETS, **{"vehicle.mass_kg": "{scale_normal: 0.1, truncate: [1.7, 2.7]}",
                                 "wind.speed_m_s": "{uniform: [0, 8]}"})
        sc = y6sim.load(SMOKE, set=sets)
        self.assertTrue(sc.random)
        sim = y6sim.Sim(sc, action="acceleration")
        ends = {}
        for seed in (5, 6, 5):
            obs, info = sim.reset(seed=seed)
            while True:
                obs, reward, terminated, truncated, info = sim.step(pd(obs[0:3], obs[3:6]))
                if terminated or truncated:
                    break
            if seed in ends:
                self.assertMetricsEqual(info["metrics"], ends[seed], 0.0)  # the same draw again
            ends[seed] = info["metrics"]
            ref = y6sim.run(sc, controller="pid_pos", seed=seed, series=False)
            self.assertMetricsEqual(info["metrics"], ref.metrics, 1e-9)
            self.assertEqual(sim.json().split('"segments"')[1], ref.json.split('"segments"')[1])
        self.assertNotEqual(ends[5]["whole"]["rmse"], ends[6]["whole"]["rmse"])

    def test_python_controller_in_run_and_compare(self):
        ref = y6sim.run(self.sc, controller="pid_pos", seed=1, series=False)
        r = y6sim.run(self.sc, controller=PythonPd(), seed=1, series=False)
        self.assertEqual(r.status, "completed")
        self.assertMetricsEqual(r.metrics, ref.metrics, 0.0)
        self.assertEqual(r.record["controller"], "python_pd")
        rows = y6sim.compare(self.sc, controllers=["pid_pos", PythonPd()], seeds=[1, 2], jobs=2, frame=False)
        whole = {(x["controller"], x["seed"]): x["rmse"] for x in rows if x["segment"] == "whole"}
        self.assertEqual(len(whole), 4)
        self.assertEqual(whole[("pid_pos", 1)], whole[("python_pd", 1)])
        self.assertEqual(whole[("pid_pos", 2)], whole[("python_pd", 2)])
        self.assertEqual(whole[("pid_pos", 1)], ref.metrics["whole"]["rmse"])

        class Raises(PythonPd):
            def update(self, inp):
                raise RuntimeError("boom")
        r = y6sim.run(self.sc, controller=Raises(), seed=1, series=False)
        self.assertEqual(r.status, "controller_error")
        self.assertIn("boom", r.message)

    def test_sim_terminates_on_crash(self):
        sim = y6sim.Sim(self.sc, seed=1, action="acceleration", control_hz=250)
        sim.reset()
        for _ in range(5000):
            obs, reward, terminated, truncated, info = sim.step(np.array([0.0, 0.0, -15.0]))
            if terminated or truncated:
                break
        self.assertTrue(terminated and not truncated)
        self.assertEqual(info["status"], "crashed")

    def test_vecsim_deterministic_across_threads(self):
        def rollout(threads):
            vec = y6sim.VecSim(self.sc, 5, seed=10, action="acceleration", control_hz=50, threads=threads)
            self.assertEqual(vec.threads, threads)
            rng = np.random.default_rng(7)
            obs, info = vec.reset()
            chunks = [obs.tobytes(), info["seed"].tobytes()]
            finals = 0
            ie, iev = 0, 3
            for step in range(700):  # 14 s at 50 Hz: every env ends (10 s flight) and restarts
                a = pd(obs[:, ie:ie + 3], obs[:, iev:iev + 3]) + rng.normal(0.0, 0.5, (5, 3))
                obs, rew, term, trunc, info = vec.step(a)
                chunks += [obs.tobytes(), rew.tobytes(), term.tobytes(), trunc.tobytes()]
                if "final_observation" in info:
                    mask = info["_final_observation"]
                    for i in np.flatnonzero(mask):
                        self.assertTrue(term[i] or trunc[i])
                        chunks.append(info["final_observation"][i].tobytes())
                        chunks.append(json.dumps(info["final_info"][i], sort_keys=True).encode())
                        finals += 1
            return b"".join(chunks), finals

        one, finals_one = rollout(1)
        two, finals_two = rollout(2)
        self.assertGreaterEqual(finals_one, 5)
        self.assertEqual(finals_one, finals_two)
        self.assertEqual(one, two)

    def test_gym_env(self):
        env = y6sim.gym.Y6Env(self.sc, seed=1, action="rates_thrust")
        obs, info = env.reset(seed=4)
        self.assertEqual(obs.shape, (len(y6sim.observation_names),))
        hover = [0.0, 0.0, 0.0, 0.5 * (env.action_low[3] + env.action_high[3])]
        obs, reward, terminated, truncated, info = env.step(hover)
        self.assertFalse(terminated or truncated)
        try:
            import gymnasium
        except ImportError:
            self.assertEqual(y6sim.gym.Y6Env.__mro__[1], object)  # a plain class without gymnasium
            return
        self.assertTrue(issubclass(y6sim.gym.Y6Env, gymnasium.Env))

    def test_gym_check_env(self):
        """gymnasium's own checker, when gymnasium is importable (Debian does not package it)."""
        try:
            from gymnasium.utils.env_checker import check_env
        except ImportError:
            self.skipTest("gymnasium not importable: check_env not run (test_env_api_conformance "
                          "checks the same shape without it)")
        for action in ("acceleration", "rates_thrust", "rotor_speeds"):
            check_env(y6sim.gym.Y6Env(self.sc, seed=1, action=action), skip_render_check=True)

    def test_env_api_conformance(self):
        """What gymnasium's check_env checks, without gymnasium: the spaces' bounds and dtypes,
        reset's and step's tuples and their types, observations inside the space, random actions
        of the action space accepted, and seeding determinism (reset(seed=s) twice flies the same
        flight; another seed of a random scenario another one)."""
        sets = dict(PID_SETS, **{"wind.speed_m_s": "{uniform: [0, 8]}"})
        sc = y6sim.load(SMOKE, set=sets)
        n_obs = len(y6sim.observation_names)
        for action in ("acceleration", "attitude_thrust", "rates_thrust", "thrust_torques", "rotor_speeds"):
            env = y6sim.gym.Y6Env(sc, seed=1, action=action)
            k = env.sim.action_size
            self.assertEqual(len(env.sim.action_names), k)
            for b in (env.action_low, env.action_high):
                self.assertIsInstance(b, np.ndarray)
                self.assertEqual((b.shape, b.dtype), ((k,), np.float64))
                self.assertTrue(np.all(np.isfinite(b)))
            self.assertTrue(np.all(env.action_low < env.action_high), action)
            self.assertEqual(len(env.observation_names), n_obs)

            def rollout(seed, steps=60):
                ret = env.reset(seed=seed, options={})
                self.assertIsInstance(ret, tuple)
                self.assertEqual(len(ret), 2)
                obs, info = ret
                self.assertIsInstance(info, dict)
                self.assertIsInstance(obs, np.ndarray)
                self.assertEqual((obs.shape, obs.dtype), ((n_obs,), np.float64))
                self.assertTrue(np.all(np.isfinite(obs)))
                rng = np.random.default_rng(123)  # action_space.sample() of a Box seeded with 123
                trace = [obs.tobytes()]
                for _ in range(steps):
                    a = rng.uniform(env.action_low, env.action_high)
                    ret = env.step(a)
                    self.assertIsInstance(ret, tuple)
                    self.assertEqual(len(ret), 5)
                    obs, reward, terminated, truncated, info = ret
                    self.assertEqual((obs.shape, obs.dtype), ((n_obs,), np.float64))
                    self.assertTrue(np.all(np.isfinite(obs)))
                    self.assertIsInstance(reward, float)
                    self.assertIsInstance(terminated, bool)
                    self.assertIsInstance(truncated, bool)
                    self.assertIsInstance(info, dict)
                    trace.append(obs.tobytes() + np.float64(reward).tobytes() + bytes([terminated, truncated]))
                    if terminated or truncated:
                        self.assertIn("status", info)
                        break
                return b"".join(trace)

            first = rollout(123)
            self.assertEqual(first, rollout(123), action)  # reset(seed) then the same actions: the same flight
            self.assertNotEqual(first, rollout(124), action)  # another seed draws another wind

        # VecSim: the vector API's shapes and dtypes, and reset(seed) determinism.
        for copy in (True, False):
            vec = y6sim.VecSim(sc, 3, seed=1, action="acceleration", control_hz=50, threads=2, copy=copy)
            runs = []
            for _ in range(2):
                obs, info = vec.reset(seed=7)
                self.assertEqual((obs.shape, obs.dtype), ((3, n_obs), np.float64))
                self.assertEqual(list(info["seed"]), [7, 8, 9])
                chunks = [obs.tobytes()]
                for _ in range(20):
                    obs, rew, term, trunc, info = vec.step(pd(obs[:, 0:3], obs[:, 3:6]))
                    self.assertEqual((obs.shape, obs.dtype), ((3, n_obs), np.float64))
                    self.assertEqual((rew.shape, rew.dtype), ((3,), np.float64))
                    self.assertEqual((term.shape, term.dtype, trunc.shape, trunc.dtype),
                                     ((3,), np.bool_, (3,), np.bool_))
                    self.assertIsInstance(info, dict)
                    chunks.append(obs.tobytes() + rew.tobytes() + term.tobytes() + trunc.tobytes())
                runs.append(b"".join(chunks))
            self.assertEqual(runs[0], runs[1])
            # copy=False: the same arrays, overwritten by each call (Gymnasium's vector `copy`).
            again = vec.step(np.zeros((3, 3)))
            for a, b in zip((obs, rew, term, trunc), again[:4]):
                self.assertEqual(a is b, not copy)
            self.assertEqual(vec.copy, copy)

if __name__ == "__main__":
    p = argparse.ArgumentParser()
    p.add_argument("--y6sim", required=True)
    p.add_argument("--work", required=True)
    ARGS, rest = p.parse_known_args()
    os.makedirs(ARGS.work, exist_ok=True)
    unittest.main(argv=[sys.argv[0]] + rest, verbosity=2)
