# Figures of a scenario that is not the paper's (tests/test_plots.py): a circle of 2 m radius at
# 2 m/s, one turn (about 6.3 s), between two 1.5 s hovers, with the paper's wind and RTK GPS so
# that the seeds differ. Its top view must be a circle (x and y to one scale), its figures carry
# no paper figure number.
include:
  - ../../scenarios/vehicles/y6_default.yaml
  - ../../scenarios/controllers/paper_gains.yaml
  - ../../scenarios/common/paper_environment.yaml
name: plot_circle
description: plot test (hover, one turn of a 2 m circle at 2 m/s, hover)
seed: 1
metrics:
  start_s: 1.5
trajectory:
  kind: sequence
  elements:
    - kind: hover
      name: hover_start
      point_m: [2.0, 0.0, 10.0]
      duration_s: 1.5
    - kind: circle
      name: circle
      centre_m: [0.0, 0.0, 10.0]
      radius_m: 2.0
      speed_m_s: 2.0
      turns: 1
    - kind: hover
      name: hover_end
      duration_s: 1.5
