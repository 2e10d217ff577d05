"""A PD position controller at the acceleration level, flown by y6sim as an external process.

a_des = k_p (p_ref - p) + k_d (v_ref - v), per axis, with k_p, k_d from the `config:` block of
controller.yaml (kp_xy, kp_z in 1/s^2; kd_xy, kd_z in 1/s). It is pid_pos without the integral
(scenarios/controllers/paper_gains.yaml), computed in the same order, so that
tests/test_external.cpp can compare the two flights. Logs e_x, e_y, e_z (m) as internals.
"""

from y6sim_controller import serve

KEYS = ("kp_xy", "kp_z", "kd_xy", "kd_z")


class PositionPd:
    internals = ("e_x", "e_y", "e_z")

    def __init__(self, init):
        config = init["config"]
        unknown = sorted(set(config) - set(KEYS))
        if unknown:
            raise ValueError(f"unknown config keys {unknown} (expected {list(KEYS)})")
        self.kp = (config["kp_xy"], config["kp_xy"], config["kp_z"])
        self.kd = (config["kd_xy"], config["kd_xy"], config["kd_z"])

    def update(self, x):
        e = [x.p_ref_W[i] - x.p_W[i] for i in range(3)]
        de = [x.v_ref_W[i] - x.v_W[i] for i in range(3)]
        # pid_pos's Pid::update: k_p e + integral (0 here) + k_d de, in this order.
        a = [self.kp[i] * e[i] + 0.0 + self.kd[i] * de[i] for i in range(3)]
        return a + e


if __name__ == "__main__":
    serve(PositionPd)
