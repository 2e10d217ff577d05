# The paper's circle (scenarios/circle.yaml) with rotor 1 of the Y6 (the upper rotor of arm 1)
# losing its propeller 15 s into the flight, 5 s into the measured circle. The fault is detected
# after 0.1 s: the allocation is then re-solved without the rotor (docs/faults.md).
include:
  - ../circle.yaml
name: y6_rotor_loss_circle
description: circle, Y6 rotor 1 lost at 15 s, detected after 0.1 s
faults:
  - {t_s: 15, rotor: 1, mode: loss, effectiveness: 0.0, detected: true, detection_delay_s: 0.1}
