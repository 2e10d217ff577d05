# Default Y6 (coaxial hexacopter), docs/models.md ("Default vehicle").
# Inertia and K_F: the paper authors' public Y6 Gazebo model (GitHub andriyukr/uav_model, commit
# ee7e5a5, Gazebo/models/y6/y6.sdf lines 12-17 and 593); mass: the 2.206 kg of their Y6 interface
# (andriyukr/controllers 8b1cac0, src/safeY6.cpp line 391; the model's links sum to 1.85 kg);
# the other rotor constants: the RotorS motor model. Units are in the key names or stated per line.
vehicle:
  mass_kg: 2.2
  inertia_kg_m2: [0.018, 0.025, 0.033]   # principal moments Ixx, Iyy, Izz
  gravity_m_s2: 9.80665
  k_f: 8.54858e-6                        # K_F, N/(rad/s)^2
  k_tau: 1.367773e-7                     # K_tau = 0.016 K_F, N m/(rad/s)^2
  airframe:                              # docs/models.md, "Airframe presets"
    preset: y6
    arm_length_m: 0.28                   # l: centre to rotor axis
    lower_efficiency: 0.75               # eta of the lower rotors (published losses 25-35 %)
  motor:
    tau_up_s: 0.0125                     # first-order lag spinning up
    tau_down_s: 0.025                    # first-order lag spinning down
    omega_min_rad_s: 100
    omega_max_rad_s: 1100
  drag:
    # lambda, N per (m/s) per (rad/s) of summed rotor speed. Inferred: the authors' Y6 file has ten
    # times this (rotorDragCoefficient 0.000806428, andriyukr/uav_model ee7e5a5,
    # Gazebo/models/y6/y6.sdf line 597 and each rotor's block after it); with it rotor drag alone
    # caps the speed at 45 deg tilt near 7.7 m/s, so the paper's 15-20 m/s flights would be
    # impossible. scenarios/variants/ flies the authors' value (results/REPORT.md).
    rotor_drag: 8.06428e-5
    body_cd_area_m2: 0.06                # C_d A: about 20 m/s at 45 deg tilt
    air_density_kg_m3: 1.225
