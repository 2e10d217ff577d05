# The paper's zig-zag + 15 m/s straight line of Table III (scenarios/zigzag_line.yaml: trajectory,
# wind, GPS, gains, metrics) flown by a hexarotor X (RotorS' Neo 9, scenarios/vehicles/hex_x.yaml)
# instead of the Y6; docs/models.md, "Airframe vehicles of scenarios/airframes/". Nothing else
# changes: the controllers keep the paper gains (no tuning to the airframe) and are built for this
# vehicle.
include:
  - ../zigzag_line.yaml
  - ../vehicles/hex_x.yaml
name: hex_x_zigzag_line
description: zig-zag (55 m, +/-5 m, 5 m/s) then a straight 70 m line at 15 m/s, hex_x airframe
