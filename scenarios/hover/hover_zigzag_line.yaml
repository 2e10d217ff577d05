# The final hover of the zig-zag + line (issue 26, "the limit cycle"): zigzag_line as it is, every
# controller, ann_pd with the paper's law (nu = 0), and the final hover continued by a second
# hover element, hover_hold (20 s more at the same point). Why: zigzag_line's 8 s hover_end starts
# when the line's reference stops (t = 34.3 s), so it holds the catch-up of the stop (the lag at
# 15 m/s) as much as the hover; hover_hold is the hover alone, long enough (about 10 cycles of the
# ANN's 1.9 s limit cycle) to say whether a controller comes to rest. The flight up to the end of
# hover_end is zigzag_line's (the continuation comes after it), so hover_end's numbers are
# zigzag_line's; tests/test_scenario.cpp checks that the elements are zigzag_line's plus hover_hold
# (a list replaces, it does not merge: README, "Scenario files", so they are repeated here).
# The variants beside this file include it and fly ann_pd alone with one change each to the
# learning law. What is measured: mean_speed, ptp_x/y/z and period per segment (docs/metrics.md,
# "The motion of a hover") and the run JSONs' final_internals (ann_pd's alpha_x/y/z at the end);
# scripts/report_hover.py tabulates them.
# The mechanism (docs/ann.md, "The limit cycle in the final hover"): with nu = 0 alpha only grows
# (d alpha/dt = gamma |u_PD| >= 0), and with the default hidden weights du_ANN/dt = -alpha sign(u_PD)
# is a relay integrator whose slope alpha is what the flight has accumulated.
include:
  - ../zigzag_line.yaml
name: hover_zigzag_line
description: zigzag_line with its final hover continued 20 s (hover_hold), every controller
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
    - kind: hover
      name: hover_hold
      duration_s: 20.0
