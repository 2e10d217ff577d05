# A study of one's own (README, "Your own study"): a 10 x 10 m box at 5 m altitude flown at 4 m/s,
# with the default Y6 and the paper's gains, in a 3 m/s wind with Dryden turbulence.
include:
  - ../../scenarios/vehicles/y6_default.yaml
  - ../../scenarios/controllers/paper_gains.yaml
name: box
description: 10 x 10 m box at 4 m/s, 3 m/s wind
wind:
  speed_m_s: 3.0             # mean wind (m/s)
  direction_from_deg: 45.0   # blowing from the north-east (deg)
  turbulence: dryden
gps:
  preset: rtk
metrics:
  start_s: 3.0               # after the start hover's settling (s)
trajectory:
  kind: sequence
  elements:
    - {kind: hover, name: start, point_m: [0.0, 0.0, 5.0], duration_s: 3.0}
    - kind: polyline
      name: box
      waypoints_m: [[0, 0, 5], [10, 0, 5], [10, 10, 5], [0, 10, 5], [0, 0, 5]]
      speed_m_s: 4.0
    - {kind: hover, name: end, duration_s: 2.0}
