# The x8 of scenarios/airframes/x8_circle.yaml (the paper circle) losing the propeller of rotor 1
# (the preset's first rotor: upper rotor of arm 1, docs/models.md) 15 s into the flight, detected
# after 0.1 s (docs/faults.md).
include:
  - ../airframes/x8_circle.yaml
name: x8_rotor_loss_circle
description: circle, x8 rotor 1 lost at 15 s, detected after 0.1 s
faults:
  - {t_s: 15, rotor: 1, mode: loss, effectiveness: 0.0, detected: true, detection_delay_s: 0.1}
