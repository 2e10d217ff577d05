# Zig-zag + 15 m/s straight line: the paper's key experiment (Figures 5-7, Table III).
# Assumptions (docs/trajectories.md, "The paper scenarios"): the zig-zag has 6 full legs between
# y = -5 and y = +5 m over 55 m along x at 5 m/s (path 81.4 m; with the line the whole path is
# 151.4 m, within 3 % of the paper's 155 m); speed changes are limited to 4 m/s^2 (3.04 m/s^2 is
# the least that fits 5 -> 15 -> 0 m/s in the 70 m line); corners of the zig-zag are flown
# through at constant speed (the velocity reference jumps: the paper's "sharp turns"); 10 m
# altitude; 10 s of hover before (not measured: the vehicle starts in trim and settles into the
# wind) and 8 s after, so the overshoot at the end (the paper's second crest) is inside the flight.
include:
  - vehicles/y6_default.yaml
  - controllers/paper_gains.yaml
  - common/paper_environment.yaml
name: zigzag_line
description: zig-zag (55 m, +/-5 m, 5 m/s) then a straight 70 m line at 15 m/s
seed: 1
metrics:
  start_s: 10.0                   # after the start hover: settling into the wind is not measured
trajectory:
  kind: sequence
  accel_limit_m_s2: 4.0
  elements:
    - kind: hover
      name: hover_start
      point_m: [0.0, -5.0, 10.0]
      duration_s: 10.0
    - kind: zigzag
      name: zigzag
      length_m: 55.0
      amplitude_m: 5.0
      legs: 6
      speed_m_s: 5.0
    - kind: line
      name: line
      to_m: [125.0, -5.0, 10.0]
      speed_m_s: 15.0
    - kind: hover
      name: hover_end
      duration_s: 8.0
