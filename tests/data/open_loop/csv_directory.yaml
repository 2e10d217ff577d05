# open_loop with a folder as its CSV: refused.
include:
  - ../../../scenarios/vehicles/y6_default.yaml
name: csv_directory
controllers: [open_loop]
gps: {preset: ideal}
estimator: {mode: truth}
open_loop:
  commands_csv: .
trajectory:
  kind: hover
  point_m: [0.0, 0.0, 5.0]
  duration_s: 5.0
