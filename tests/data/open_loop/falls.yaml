# open_loop: rotors commanded off from hover at 5 m; the run must end with status crashed.
include:
  - ../../../scenarios/vehicles/y6_default.yaml
name: falls
controllers: [open_loop]
gps: {preset: ideal}
estimator: {mode: truth}
open_loop:
  commands_csv: all_off.csv
trajectory:
  kind: hover
  point_m: [0.0, 0.0, 5.0]
  duration_s: 5.0
