#!/usr/bin/env python3
"""A Python controller flown in-process (no subprocess): a PD at the acceleration level, beside
the built-in pid_pos, in one compare batch (docs/python.md, "In-process controllers").

  PYTHONPATH=build/python /usr/bin/python3 examples/python_api/inprocess_controller.py
"""
import numpy as np

import y6sim


class MyPd:
    level = "acceleration"   # acceleration, attitude_thrust, rates_thrust, thrust_torques or rotor_speeds
    rate = "position"        # position (rates.position_hz) or inner (every tick)
    tilt_max_deg = 50.0      # tilt limit of the shared acceleration-to-attitude mapping
    name = "my_pd"

    def __init__(self, kp=(2.0, 2.0, 4.0), kd=(2.2, 2.2, 3.0)):
        self.kp, self.kd = np.array(kp), np.array(kd)

    def reset(self, ctx):    # optional: called for each flight with the controller's context
        self.mass = ctx["mass_kg"]

    def update(self, inp):   # inp: t, dt, p, v, q, omega, p_ref, v_ref, a_ref, j_ref, yaw_ref, ...
        return self.kp * (inp.p_ref - inp.p) + self.kd * (inp.v_ref - inp.v)   # a_des (m/s^2)


sc = y6sim.load("scenarios/circle.yaml")
r = y6sim.run(sc, controller=MyPd(), seed=1, series=False)
print("my_pd alone: %s, rmse %.3f m, %.1f us per update" % (r.status, r.metrics["whole"]["rmse"],
                                                             r.controller_ms_per_update * 1e3))
rows = y6sim.compare(sc, controllers=["pid_pos", MyPd()], seeds=range(1, 5), jobs=2, frame=False)
for row in rows:
    if row["segment"] == "whole":
        print("%-8s seed %d  %-10s rmse %.3f m  max_dev %.3f m" % (row["controller"], row["seed"], row["status"],
                                                                   row["rmse"], row["max_deviation"]))
