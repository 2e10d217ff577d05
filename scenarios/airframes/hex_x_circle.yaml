# The paper's circle of Table II (scenarios/circle.yaml: trajectory, wind, GPS, gains, metrics)
# flown by a hexarotor X (RotorS' Neo 9, scenarios/vehicles/hex_x.yaml) instead of the Y6;
# docs/models.md, "Airframe vehicles of scenarios/airframes/". Nothing else changes: the controllers
# keep the paper gains (no tuning to the airframe) and are built for this vehicle (mass, inertia,
# mixer).
include:
  - ../circle.yaml
  - ../vehicles/hex_x.yaml
name: hex_x_circle
description: circle r = 2 m, three turns at 1 m/s (Table II), hex_x airframe
