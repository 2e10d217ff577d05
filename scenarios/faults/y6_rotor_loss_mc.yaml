# Monte Carlo of a Y6 rotor loss on the paper's circle: the rotor drawn from the six, the onset
# drawn over the measured circle, detected after 0.1 s (docs/faults.md). Run with >= 20 seeds.
include:
  - ../circle.yaml
name: y6_rotor_loss_mc
description: circle, one Y6 rotor (drawn) lost at a drawn time, detected after 0.1 s
faults:
  - t_s: {uniform: [12.0, 25.0]}
    rotor: {choice: [1, 2, 3, 4, 5, 6]}
    mode: loss
    effectiveness: 0.0
    detected: true
    detection_delay_s: 0.1
