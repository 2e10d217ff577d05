# The final-hover variant with a dead zone, ann.dead_zone_m: 0.1 (docs/ann.md): no learning step
# (weights and alpha held) at an update where the axis's error |e| is below 0.1 m. Why: the classic
# dead-zone modification of adaptive laws, which stops the law from integrating noise where the
# error is already small. 0.1 m is 5 times the RTK fix's horizontal white noise (2 cm) and 2.5 times
# its vertical (4 cm; src/sensing/gps.hpp, GpsParams), so noise alone rarely leaves the zone;
# chosen from the sensor, not from this flight's results. ann_pd only.
include:
  - hover_zigzag_line.yaml
name: hover_dead_zone
description: hover_zigzag_line, ann_pd with a 0.1 m learning dead zone
controllers: [ann_pd]
ann_pd:
  ann:
    dead_zone_m: 0.1
