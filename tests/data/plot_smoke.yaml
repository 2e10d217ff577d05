# Smoke flight of tests/test_plots.py: short enough for ctest (about 10 s of flight), with the
# paper's wind and RTK GPS so every figure has something to draw. Hover 2 s at (0, -2, 10 m), a
# zig-zag of 2 legs over 10 m along x between y = -2 and y = +2 at 3 m/s, hover 2 s.
include:
  - ../../scenarios/vehicles/y6_default.yaml
  - ../../scenarios/controllers/paper_gains.yaml
  - ../../scenarios/common/paper_environment.yaml
name: plot_smoke
description: plot smoke test (hover, 2-leg zig-zag at 3 m/s, hover)
controllers: [pid_fcu, pid_pos, ann_pd]
seed: 1
metrics:
  start_s: 2.0
trajectory:
  kind: sequence
  elements:
    - kind: hover
      name: hover_start
      point_m: [0.0, -2.0, 10.0]
      duration_s: 2.0
    - kind: zigzag
      name: zigzag
      length_m: 10.0
      amplitude_m: 2.0
      legs: 2
      speed_m_s: 3.0
    - kind: hover
      name: hover_end
      duration_s: 2.0
