# open_loop with a CSV that has no header line: refused (its first row would be lost).
include:
  - ../../../scenarios/vehicles/y6_default.yaml
name: no_header
controllers: [open_loop]
gps: {preset: ideal}
estimator: {mode: truth}
open_loop:
  commands_csv: no_header.csv
trajectory:
  kind: hover
  point_m: [0.0, 0.0, 5.0]
  duration_s: 5.0
