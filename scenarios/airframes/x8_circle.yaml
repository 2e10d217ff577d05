# The paper's circle of Table II (scenarios/circle.yaml: trajectory, wind, GPS, gains, metrics)
# flown by a coaxial X8 (the X500's arms with a lower rotor on each, scenarios/vehicles/x8.yaml)
# instead of the Y6; docs/models.md, "Airframe vehicles of scenarios/airframes/". Nothing else
# changes: the controllers keep the paper gains (no tuning to the airframe) and are built for this
# vehicle (mass, inertia, mixer).
include:
  - ../circle.yaml
  - ../vehicles/x8.yaml
name: x8_circle
description: circle r = 2 m, three turns at 1 m/s (Table II), x8 airframe
