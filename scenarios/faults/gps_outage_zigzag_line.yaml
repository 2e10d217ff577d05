# The paper's zig-zag + 15 m/s line (scenarios/zigzag_line.yaml) with a 3 s GPS outage starting
# 20 s into the flight: no fixes, the estimator predicts from the accelerometer (docs/faults.md).
include:
  - ../zigzag_line.yaml
name: gps_outage_zigzag_line
description: zig-zag + line, GPS off for 3 s at 20 s
faults:
  - {t_s: 20, sensor: gps, mode: off, duration_s: 3}
