"""An external controller that misbehaves on purpose, for tests/test_external.cpp.

A PD on position (k_p 2, k_d 2.2 per axis) that, after `after` ticks, does what config `fault`
says: none, die (exits with status 3), hang (sleeps for an hour), garbage (a reply of the wrong
length), print (prints to stdout at every tick, which must not disturb the channel),
refuse (init fails) or bad_internals (names that cannot be time-series columns). The run count goes to stderr so that tests can see processes reused.
"""

import os
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "examples", "python_pd"))
import y6sim_controller  # noqa: E402


class Faulty:
    internals = ("ticks", "pid")  # the pid shows whether runs share a process

    def __init__(self, init):
        self.fault = init["config"].get("fault", "none")
        self.after = init["config"].get("after", 0)
        if self.fault == "refuse":
            raise ValueError("refused on purpose")
        if self.fault == "bad_internals":
            self.internals = ("a,b", "pid")  # a comma would split a column of the series CSV
        self.ticks = 0

    def update(self, x):
        self.ticks += 1
        late = self.ticks > self.after
        if late and self.fault == "die":
            os._exit(3)
        if late and self.fault == "hang":
            time.sleep(3600)
        if self.fault == "print":
            print("a stray print", self.ticks, flush=True)
        a = [2.0 * (x.p_ref_W[i] - x.p_W[i]) + 2.2 * (x.v_ref_W[i] - x.v_W[i]) for i in range(3)]
        if late and self.fault == "garbage":
            return a  # the internal signals are missing: two float64 short
        return a + [float(self.ticks), float(os.getpid())]


y6sim_controller.serve(Faulty)
