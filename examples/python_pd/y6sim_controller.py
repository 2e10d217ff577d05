"""The external-process side of y6sim's controller protocol (docs/external_controllers.md).

y6sim starts the process with a Unix stream socket on file descriptor 3 (the environment says
Y6SIM_CONTROLLER_FD=3 and Y6SIM_FRAMING=binary or json); stdout goes to y6sim's stderr, so
print() is free for diagnostics. Per run y6sim sends one `init` (scenario, seed, config, vehicle,
protocol version) and the process answers `ready` with the names of its internal signals; then
one `tick` per controller update, each answered before y6sim goes on (lockstep).

Use: write a class with `__init__(self, init)` (init: the init message as a dict), a list
attribute `internals` (names) and `update(self, x)` returning the output values of the level
followed by the internal signals, then call `serve(MyController)`. `x` is a Tick (below).
Standard library only.
"""

import json
import os
import socket
import struct
import sys

PROTOCOL = 4  # docs/external_controllers.md, "Versions"

# The tick request's values, in order (31 + 2N float64, N the vehicle's rotors: the init's
# vehicle.rotor_count); rotor_speeds_rad_s and rotor_health share the rest, N each.
TICK_FIELDS = ("t_s", "dt_s", "p_W", "v_W", "q_WB", "omega_B", "p_ref_W", "v_ref_W", "a_ref_W",
               "j_ref_W", "yaw_ref_rad", "specific_force_B", "rotor_speeds_rad_s", "rotor_health")
_SIZES = {"p_W": 3, "v_W": 3, "q_WB": 4, "omega_B": 3, "p_ref_W": 3, "v_ref_W": 3, "a_ref_W": 3,
          "j_ref_W": 3, "specific_force_B": 3}


class Tick:
    """One controller input: t_s, dt_s, p_W, v_W, q_WB (w, x, y, z), omega_B, p_ref_W, v_ref_W,
    a_ref_W, j_ref_W (the reference jerk, m/s^3) (tuples), yaw_ref_rad, specific_force_B (the accelerometer, body frame FLU, m/s^2)
    rotor_speeds_rad_s (N values) and rotor_health (N values in [0, 1]: each rotor's effectiveness as
    the flight controller knows it, 1 healthy; docs/faults.md) (SI units, world frame ENU)."""

    __slots__ = TICK_FIELDS

    def __init__(self, values):
        k = 0
        for name in TICK_FIELDS:
            if name == "rotor_speeds_rad_s":
                n = (len(values) - k) // 2
                self.rotor_speeds_rad_s = tuple(values[k:k + n])
                self.rotor_health = tuple(values[k + n:k + 2 * n])
                break
            n = _SIZES.get(name, 1)
            setattr(self, name, values[k] if n == 1 else tuple(values[k:k + n]))
            k += n


class _Channel:
    def __init__(self):
        fd = int(os.environ.get("Y6SIM_CONTROLLER_FD", "3"))
        self.sock = socket.socket(fileno=fd)
        self.json = os.environ.get("Y6SIM_FRAMING", "binary") == "json"
        self.reader = self.sock.makefile("rb")

    def _exact(self, n):
        data = self.reader.read(n)
        if data is None or len(data) < n:
            raise EOFError
        return data

    def receive(self):
        """('init', dict) or ('tick', list of 31 + 2N floats); EOFError when y6sim closed the channel."""
        if self.json:
            line = self.reader.readline()
            if not line:
                raise EOFError
            m = json.loads(line)
            return ("tick", m["x"]) if m.get("type") == "tick" else ("init", m)
        (length,) = struct.unpack("<I", self._exact(4))
        body = self._exact(length)
        kind, body = body[:1], body[1:]
        if kind == b"T":
            return "tick", struct.unpack("<%dd" % (len(body) // 8), body)
        return "init", json.loads(body.decode("utf-8"))

    def send_json(self, obj):
        text = json.dumps(obj, separators=(",", ":"))
        if self.json:
            self.sock.sendall(text.encode("utf-8") + b"\n")
        else:
            body = b"J" + text.encode("utf-8")
            self.sock.sendall(struct.pack("<I", len(body)) + body)

    def send_values(self, values):
        if self.json:
            self.sock.sendall(b'{"u":' + json.dumps(list(values)).encode("ascii") + b"}\n")
        else:
            body = b"U" + struct.pack(f"<{len(values)}d", *values)
            self.sock.sendall(struct.pack("<I", len(body)) + body)

    def send_error(self, message):
        if self.json:
            self.send_json({"type": "error", "message": message})
        else:
            body = b"E" + message.encode("utf-8")
            self.sock.sendall(struct.pack("<I", len(body)) + body)


def serve(make_controller):
    """Serves runs until y6sim closes the channel: a fresh controller per `init`."""
    channel = _Channel()
    controller = None
    while True:
        try:
            kind, message = channel.receive()
        except EOFError:
            return
        if kind == "init":
            if message.get("protocol") != PROTOCOL:
                channel.send_error(f"protocol {message.get('protocol')} not supported "
                                   f"(this client speaks {PROTOCOL})")
                continue
            try:
                controller = make_controller(message)
            except Exception as e:  # a bad config is the run's error, not the process's end
                controller = None
                channel.send_error(f"{type(e).__name__}: {e}")
                continue
            channel.send_json({"type": "ready", "protocol": PROTOCOL,
                               "internals": list(getattr(controller, "internals", []))})
        else:
            if controller is None:
                channel.send_error("tick before a successful init")
                continue
            try:
                channel.send_values(controller.update(Tick(message)))
            except Exception as e:
                channel.send_error(f"{type(e).__name__}: {e}")


if __name__ == "__main__":
    sys.exit("y6sim_controller.py is a module: import it and call serve() (see pd.py)")
