# A race through 8 gates: a minimum-snap polynomial (docs/trajectories.md, "waypoints") from a
# hover through 8 gate centres on a 60 m x 30 m course, with climbs and descents of 3 m, back to
# the start; piece times chosen from the limits (times: from_limits, 8 m/s and 6 m/s^2: the
# binding limit met within 1 %), yaw along the velocity. A controller study reference, not one of
# the paper's: 10 s of hover first (not measured), the paper's outdoor wind and RTK GPS.
include:
  - ../vehicles/y6_default.yaml
  - ../controllers/paper_gains.yaml
  - ../common/paper_environment.yaml
name: race
description: minimum-snap race through 8 gates at up to 8 m/s (trajectories from data)
seed: 1
metrics:
  start_s: 10.0
trajectory:
  kind: sequence
  elements:
    # Facing the first leg (its heading at the start, -22.49 deg), so the yaw does not step at 10 s.
    - {kind: hover, name: hover_start, point_m: [0.0, 0.0, 10.0], duration_s: 10.0, yaw_deg: -22.49}
    - kind: waypoints
      name: race
      file: data/race_gates.csv
      order: snap
      times: from_limits
      max_speed_m_s: 8.0
      max_accel_m_s2: 6.0
      yaw: tangent
    - {kind: hover, name: hover_end, duration_s: 5.0}
