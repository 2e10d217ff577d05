# Quadrotor X of the Y6's mass class (2.06 kg against 2.2 kg): PX4's Holybro X500 Gazebo model,
# docs/models.md ("Airframe vehicles of scenarios/airframes/"). Facts and where they are, GitHub
# PX4/PX4-gazebo-models, commit 4551be41146e450a824b59e36a4c8700baba8745:
#   models/x500_base/model.sdf  base_link mass 2.0 kg, inertia Ixx = Iyy = 0.021667, Izz = 0.04
#                               kg m^2; rotor_0..3 links of 0.016077 kg at (+-0.174, +-0.174,
#                               0.06) m
#   models/x500/model.sdf       per rotor: motorConstant 8.54858e-06, momentConstant 0.016,
#                               timeConstantUp 0.0125 s, timeConstantDown 0.025 s,
#                               maxRotVelocity 1000 rad/s, rotorDragCoefficient 8.06428e-05;
#                               rotor_0 (front right) and rotor_1 (back left) ccw, rotor_2 (front
#                               left) and rotor_3 (back right) cw: PX4's quad X, the quad_x preset
# and GitHub PX4/PX4-Autopilot ROMFS/px4fmu_common/init.d-posix/airframes/4001_gz_x500: the
# lowest ESC output SIM_GZ_EC_MIN 150 (rad/s; SIM_GZ_EC_MAX 1000, the maxRotVelocity).
# Conversions (the Gazebo motor model is RotorS'): thrust = motorConstant Omega^2, so K_F =
# motorConstant; reaction torque = momentConstant thrust, so K_tau = 0.016 K_F = 1.367773e-7;
# rotor drag = -rotorDragCoefficient Omega v_perp per rotor, so lambda = rotorDragCoefficient;
# arm = |(0.174, 0.174)| = 0.24607 m. Mass: base_link + 4 rotor links = 2.064308 kg. Inertia about
# the base_link origin: base_link's plus the rotor links as point masses at their hubs (parallel
# axes: + 0.002178 on Ixx and Iyy, + 0.003894 on Izz); their own inertia (under 0.5 %) left out.
# Not in the sources, the Y6 file's (scenarios/vehicles/y6_default.yaml): body C_d A 0.06 m^2
# and air density, the same for every airframe so that only the airframe changes.
# Derived (y6sim vehicle-info): hover 769.4 rad/s (77 % of Omega_max), thrust/weight 1.69.
vehicle:
  mass_kg: 2.064308
  inertia_kg_m2: [0.023845, 0.023845, 0.043894]   # principal moments Ixx, Iyy, Izz
  gravity_m_s2: 9.80665
  k_f: 8.54858e-6                        # K_F, N/(rad/s)^2 (motorConstant)
  k_tau: 1.367773e-7                     # K_tau = 0.016 K_F, N m/(rad/s)^2 (momentConstant 0.016)
  airframe:                              # docs/models.md, "Airframe presets"
    preset: quad_x
    arm_length_m: 0.24607                # |(0.174, 0.174)| m
  motor:
    tau_up_s: 0.0125                     # timeConstantUp
    tau_down_s: 0.025                    # timeConstantDown
    omega_min_rad_s: 150                 # SIM_GZ_EC_MIN
    omega_max_rad_s: 1000                # maxRotVelocity
  drag:
    rotor_drag: 8.06428e-5               # rotorDragCoefficient, N per (m/s) per (rad/s)
    body_cd_area_m2: 0.06                # the Y6 file's (no source gives one)
    air_density_kg_m3: 1.225
