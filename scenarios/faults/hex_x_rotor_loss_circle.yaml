# The hex_x of scenarios/airframes/hex_x_circle.yaml (the paper circle) losing the propeller of
# rotor 1 15 s into the flight, detected after 0.1 s (docs/faults.md). A hexarotor with
# alternating spins cannot keep full yaw authority after losing a rotor with every other rotor
# within its range: whatever happens is the result.
include:
  - ../airframes/hex_x_circle.yaml
name: hex_x_rotor_loss_circle
description: circle, hex_x rotor 1 lost at 15 s, detected after 0.1 s
faults:
  - {t_s: 15, rotor: 1, mode: loss, effectiveness: 0.0, detected: true, detection_delay_s: 0.1}
