# As y6_rotor_loss_circle.yaml, with the loss never detected: only the truth changes, the flight
# controller keeps allocating to the lost rotor (docs/faults.md).
include:
  - ../circle.yaml
name: y6_rotor_loss_undetected_circle
description: circle, Y6 rotor 1 lost at 15 s, undetected
faults:
  - {t_s: 15, rotor: 1, mode: loss, effectiveness: 0.0, detected: false}
