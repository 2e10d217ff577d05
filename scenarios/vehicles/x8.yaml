# Coaxial X8 (four arms of quad X, an upper and a lower rotor on each) of the Y6's mass class
# (2.13 kg against 2.2 kg), docs/models.md ("Airframe vehicles of scenarios/airframes/"). No
# public simulator vehicle file of a coaxial X8 with per-rotor constants was found (RotorS,
# PX4's Gazebo models classic and gz, RotorPy have none), so this one is a documented
# construction, not a sourced vehicle: the X500 of quad_x.yaml (its arms, rotor and motor
# constants, speed limits, rotor drag; sources and conversions there, GitHub
# PX4/PX4-gazebo-models models/x500/model.sdf and models/x500_base/model.sdf) with a second rotor
# under each of its four, as the y6 preset adds one under each of three arms (docs/models.md,
# "Airframe presets"). Its own choices:
#   lower_efficiency 0.75   the Y6's eta (published coaxial losses 25-35 %, docs/models.md)
#   mass                    base_link 2.0 kg + 8 rotor links of the X500's 0.016077 kg = 2.128615
#                           kg (motors are in the X500's base_link: no motor mass is added)
#   inertia                 base_link's plus the 8 rotor links as point masses at the X500's
#                           hubs (+-0.174, +-0.174, 0.06) m (+ 0.004357 on Ixx and Iyy, + 0.007788
#                           on Izz)
#   body C_d A, rho         the Y6 file's, as for every airframe
# Derived (y6sim vehicle-info): hover 552.5 rad/s (upper) and 638.0 rad/s (lower, upper /
# sqrt(eta), 64 % of Omega_max); thrust/weight 2.46 (the lower rotors reach Omega_max first).
vehicle:
  mass_kg: 2.128615
  inertia_kg_m2: [0.026024, 0.026024, 0.047788]   # principal moments Ixx, Iyy, Izz
  gravity_m_s2: 9.80665
  k_f: 8.54858e-6                        # K_F, N/(rad/s)^2 (the X500's motorConstant)
  k_tau: 1.367773e-7                     # K_tau = 0.016 K_F, N m/(rad/s)^2 (momentConstant 0.016)
  airframe:                              # docs/models.md, "Airframe presets"
    preset: x8
    arm_length_m: 0.24607                # the X500's |(0.174, 0.174)| m
    lower_efficiency: 0.75               # the Y6's eta
  motor:
    tau_up_s: 0.0125                     # the X500's timeConstantUp
    tau_down_s: 0.025                    # the X500's timeConstantDown
    omega_min_rad_s: 150                 # the X500's SIM_GZ_EC_MIN
    omega_max_rad_s: 1000                # the X500's maxRotVelocity
  drag:
    rotor_drag: 8.06428e-5               # the X500's rotorDragCoefficient, N per (m/s) per (rad/s)
    body_cd_area_m2: 0.06                # the Y6 file's (no source gives one)
    air_density_kg_m3: 1.225
