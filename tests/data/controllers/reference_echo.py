"""A process controller that shows what it is given of the reference, for tests/test_external.cpp:
a PD on position (k_p 2, k_d 2.2 per axis, acceleration level) that logs, as internal signals,
the time of its last tick, the reference jerk j_ref_W it received then (protocol 3) and the known
health of rotor 1 (protocol 4).
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "examples", "python_pd"))
import y6sim_controller  # noqa: E402


class ReferenceEcho:
    internals = ("t_in", "j_ref_x", "j_ref_y", "j_ref_z", "health_1")

    def __init__(self, init):
        pass

    def update(self, x):
        a = [2.0 * (x.p_ref_W[i] - x.p_W[i]) + 2.2 * (x.v_ref_W[i] - x.v_W[i]) for i in range(3)]
        return a + [x.t_s] + list(x.j_ref_W) + [x.rotor_health[0]]


if __name__ == "__main__":
    y6sim_controller.serve(ReferenceEcho)
