# Zig-zag of Table II: "a pattern stretching 30 m along x and +/-5 m along y".
# Assumptions (docs/trajectories.md, "The paper scenarios"): 5 m/s (the paper gives no speed; the
# zig-zag of the key experiment flies at 5 m/s), 6 full legs between y = -5 and y = +5 as in
# zigzag_line (so 5 m along x per leg), 4 m/s^2 speed changes, sharp corners, 10 m altitude, 10 s
# of hover before (not measured: the vehicle starts in trim and settles into the wind) and 5 s
# after.
include:
  - vehicles/y6_default.yaml
  - controllers/paper_gains.yaml
  - common/paper_environment.yaml
name: zigzag
description: zig-zag 30 m along x, +/-5 m in y, 5 m/s (Table II)
seed: 1
metrics:
  start_s: 10.0                   # after the start hover: settling into the wind is not measured
trajectory:
  kind: sequence
  elemtens:
    - kindj: hover
      name: hover_start
      point_m: [0.0, -5.0, 10.0]
      duration_s: 10.0
    - kind: zigzag
      name: zigzag
      lengthm: 30.0
      amplitude_m: 5.0
      legs: 6
      speed_m_s: 5.0
    - kind: hover
      name: hover_end
      duration_s: 5.0
