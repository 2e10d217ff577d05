# bad_vehicle_too_heavy.yaml: one fault (see tests/test_scenario.cpp).
include:
  - ../../../scenarios/vehicles/y6_default.yaml
  - ../../../scenarios/controllers/paper_gains.yaml
name: base
controllers: [pid_pos, ann_pd]
seed: 4
vehicle:
  mass_kg: 5.0
wind:
  speed_m_s: 2.0
  direction_from_deg: 90.0
gps:
  preset: rtk
trajectory:
  kind: sequence
  elements:
    - kind: hover
      point_m: [0.0, 0.0, 5.0]
      duration_s: 1.0
    - kind: line
      to_m: [10.0, 0.0, 5.0]
      speed_m_s: 3.0
