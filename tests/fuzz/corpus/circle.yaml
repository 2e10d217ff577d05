# Circle of Table II: "a circle of 2 m radius circling three times" at "nominal speed".
# Assumptions (docs/trajectories.md, "The paper scenarios"): 1 m/s, counter-clockwise, 10 m
# altitude, speed ramped at 4 m/s^2, 10 s of hover before (not measured: the vehicle starts in trim
# and settles into the wind) and 5 s after, the paper's outdoor wind and RTK GPS.
include:
  - vehicles/y6_default.yaml
  - controllers/paper_gains.yaml
  - common/paper_environment.yaml
name: circle
description: circle r = 2 m, three turns at 1 m/s (Table II)
seed: 1
metrics:
  start_s: 10.0                   # after the start hover: settling into the wind is not measured
trajectory:
  kind: sequence
  elements:
    - kind: hover
      name: hover_start
      point_m: [2.0, 0.0, 10.0]
      duration_s: 10.0
    - kind: circle
      name: circle
      centre_m: [0.0, 0.0, 10.0]
      radius_m: 2.0
      speed_m_s: 1.0
      turns: 3
    - kind: hover
      name: hover_end
      duration_s: 5.0
