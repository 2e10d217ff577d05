# zigzag_line with the rotor drag of the authors' Y6 Gazebo model (issue 26): lambda 8.06428e-4
# N per (m/s) per (rad/s) of summed rotor speed, the rotorDragCoefficient of GitHub
# andriyukr/uav_model at commit ee7e5a5, Gazebo/models/y6/y6.sdf line 597 (every rotor's block
# has the same value), ten times y6sim's default (scenarios/vehicles/y6_default.yaml says why the
# default is a tenth). Everything else is zigzag_line's. results/REPORT.md reports it beside
# zigzag_line: the speed the vehicle reaches with it (the paper's 15 m/s line needs more than rotor
# drag lets it fly at the tilt limit) and what that does to the errors.
include:
  - ../zigzag_line.yaml
name: zigzag_line_authors_drag
description: zigzag_line with the authors' rotor drag (ten times the default)
vehicle:
  drag:
    rotor_drag: 8.06428e-4
