# A figure-8 in the Crazyflie / crazyswarm piecewise-polynomial format (docs/trajectories.md,
# "polynomial"): data/figure8_polynomial.csv is our own file of that shape (Duration, then 8
# coefficients each of x, y, z and yaw in the piece's time), written by
# data/make_figure8_polynomial.py: degree-7 pieces of 1 s matching p, v, a and jerk of a
# figure-8 with a smooth start and stop (8 m x 4 m, 8 s period, one lap), so the pieces join with
# continuous jerk. Positions are relative: the element starts where the start hover is.
# A controller study reference, not one of the paper's: 10 s of hover first (not measured), the
# paper's outdoor wind and RTK GPS.
include:
  - ../vehicles/y6_default.yaml
  - ../controllers/paper_gains.yaml
  - ../common/paper_environment.yaml
name: cf_figure8
description: Crazyflie-format polynomial figure-8, 8 m x 4 m (trajectories from data)
seed: 1
metrics:
  start_s: 10.0
trajectory:
  kind: sequence
  elements:
    - {kind: hover, name: hover_start, point_m: [0.0, 0.0, 10.0], duration_s: 10.0}
    - {kind: polynomial, name: cf_figure8, file: data/figure8_polynomial.csv}
    - {kind: hover, name: hover_end, duration_s: 5.0}
