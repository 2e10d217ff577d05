"""A rotor_speeds-level external controller that checks the inputs INDI-style controllers need
(docs/external_controllers.md, "Airframes and versions"), for tests/test_external.cpp.

At init: the vehicle's rotor_count and a rotors list of that length. At every tick: rotor_speeds_rad_s
has rotor_count values and specific_force_B three; at the first tick, in hover, the rotor speeds
are positive and the specific force is close to (0, 0, g) (the accelerometer's noise is 0.05 m/s^2;
the paper's 5 m/s crosswind drags the vehicle at rest by about 1.5 m/s^2 across).
Any failed check is an error reply (a controller_error run). It commands the measured rotor
speeds back (the trim holds for a short flight) and logs the accelerometer's z.
"""

import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..",
                                "examples", "python_pd"))
import y6sim_controller  # noqa: E402


class IndiInputs:
    internals = ("f_z", "rotors")

    def __init__(self, init):
        v = init["vehicle"]
        self.n = v["rotor_count"]
        self.g = v["gravity_m_s2"]
        if len(v["rotors"]) != self.n or self.n != init["config"]["expect_rotors"]:
            raise ValueError(f"rotor_count {self.n}, {len(v['rotors'])} rotors listed")
        for r in v["rotors"]:
            if len(r["position_m"]) != 3 or len(r["axis"]) != 3 or r["spin"] not in (1, -1, 1.0, -1.0):
                raise ValueError(f"malformed rotor {r}")
        self.first = True

    def update(self, x):
        if len(x.rotor_speeds_rad_s) != self.n or len(x.specific_force_B) != 3:
            raise ValueError(f"{len(x.rotor_speeds_rad_s)} rotor speeds for {self.n} rotors")
        if self.first:
            self.first = False
            f = x.specific_force_B
            if abs(f[0]) > 3.0 or abs(f[1]) > 3.0 or abs(f[2] - self.g) > 0.5 or min(x.rotor_speeds_rad_s) <= 0:
                raise ValueError(f"hover inputs: specific force {f}, rotor speeds {x.rotor_speeds_rad_s}")
        return list(x.rotor_speeds_rad_s) + [x.specific_force_B[2], float(self.n)]


if __name__ == "__main__":
    y6sim_controller.serve(IndiInputs)
