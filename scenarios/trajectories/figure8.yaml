# Figure-8 (a Lissajous curve, the lemniscate of Gerono: x = A sin(w t), y = A/2 sin(2 w t)) at
# 10 m altitude: A = 6 m, a 10 s period (peak speed 5.3 m/s, at the crossing), two laps, the rate
# ramped from rest over 4 s at each end (docs/trajectories.md, "lissajous"). A controller study
# reference, not one of the paper's: 10 s of hover first (not measured), the paper's outdoor wind
# and RTK GPS.
include:
  - ../vehicles/y6_default.yaml
  - ../controllers/paper_gains.yaml
  - ../common/paper_environment.yaml
name: figure8
description: Lissajous figure-8, 12 m x 6 m, 10 s period, two laps (trajectories from data)
seed: 1
metrics:
  start_s: 10.0
trajectory:
  kind: sequence
  elements:
    - {kind: hover, name: hover_start, point_m: [0.0, 0.0, 10.0], duration_s: 10.0}
    - kind: lissajous
      name: figure8
      amplitude_m: [6.0, 3.0, 0.0]
      frequency_hz: [0.1, 0.2, 0.0]
      duration_s: 20.0
      ramp_s: 4.0
    - {kind: hover, name: hover_end, duration_s: 5.0}
