# Hexarotor X of the Y6's mass class (2.69 kg against 2.2 kg): RotorS' AscTec Neo 9, docs/models.md
# ("Airframe vehicles of scenarios/airframes/"). Facts and where they are: GitHub
# ethz-asl/rotors_simulator, commit e4ab415a0e1c456c39eee937558367d8d0a3f1e8,
# rotors_description/urdf/neo9.xacro: mass 2.662 kg (body), mass_rotor 0.005 kg (x 6),
# arm_length 0.2495 m, rotor_offset_top 0.028 m, body inertia ixx 0.0331, iyy 0.0350, izz 0.0605
# kg m^2, motor_constant 6.8e-06, moment_constant 0.016754, time_constant_up = time_constant_down
# = 0.0182 s, max_rot_velocity 1047.2 rad/s, rotor_drag_coefficient 2.0673e-04; hubs at
# (0.213, +-0.12988), (-0.00067, +-0.24939), (-0.21561, +-0.12535) m: radius 0.2494-0.2495 m at
# bearings +-31.4, +-90.2, +-149.8 deg, a hexa X within 1.4 deg.
# Approximations of the preset (hex_x: arm 0.2495 m at +-30, +-90, +-150 deg, upright rotors):
#   each rotor of the Neo 9 is canted by 5 deg (the roll or pitch of its origin's rpy); the
#   preset's are upright: 0.4 % of the thrust (1 - cos 5 deg) and the yaw torque the tilted
#   thrusts add are left out (a rotor table could carry them, but a fragment replacing the Y6's
#   `airframe:` block cannot give `rotors:` instead);
#   its spins are PX4's hexa X with every rotor reversed (front_left ccw where PX4 has cw); the
#   preset keeps PX4's: reversing every spin mirrors each rotor's yaw torque, same authority.
# Conversions (RotorS' motor model): thrust = motor_constant Omega^2, so K_F = 6.8e-6; reaction
# torque = moment_constant thrust, so K_tau = 0.016754 K_F = 1.139272e-7; rotor drag =
# -rotor_drag_coefficient Omega v_perp per rotor, so lambda = 2.0673e-4 (2.6 times the Y6's and
# the X500's). Mass: body + 6 rotors = 2.692 kg. Inertia about the body origin: body's plus the
# rotors as point masses at their hubs, 0.028 m up (parallel axes: + 0.000971, + 0.000942,
# + 0.001866); their own box inertia (the file's, under 0.6 %) left out.
# Not in the source: RotorS has no lowest rotor speed, Omega_min 100 rad/s and body C_d A 0.06 m^2
# are the Y6 file's (scenarios/vehicles/y6_default.yaml), the same for every airframe.
# (RotorS' Firefly, the 1.5 kg hexa X of the same folder, was not taken: its body inertia
# 0.0347563, 0.0458929, 0.0977 violates the triangle inequality, which the loader refuses.)
# Derived (y6sim vehicle-info): hover 804.4 rad/s (77 % of Omega_max), thrust/weight 1.69.
vehicle:
  mass_kg: 2.692
  inertia_kg_m2: [0.034071, 0.035942, 0.062366]   # principal moments Ixx, Iyy, Izz
  gravity_m_s2: 9.80665
  k_f: 6.8e-6                            # K_F, N/(rad/s)^2 (motor_constant)
  k_tau: 1.139272e-7                     # K_tau = 0.016754 K_F, N m/(rad/s)^2 (moment_constant)
  airframe:                              # docs/models.md, "Airframe presets"
    preset: hex_x
    arm_length_m: 0.2495                 # arm_length
  motor:
    tau_up_s: 0.0182                     # time_constant_up
    tau_down_s: 0.0182                   # time_constant_down
    omega_min_rad_s: 100                 # the Y6 file's (RotorS has none)
    omega_max_rad_s: 1047.2              # max_rot_velocity
  drag:
    rotor_drag: 2.0673e-4                # rotor_drag_coefficient, N per (m/s) per (rad/s)
    body_cd_area_m2: 0.06                # the Y6 file's (no source gives one)
    air_density_kg_m3: 1.225
