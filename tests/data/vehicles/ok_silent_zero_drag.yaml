vehicle:
  mass_kg: 2.2
  inertia_kg_m2: [0.018, 0.025, 0.033]
  gravity_m_s2: 9.80665
  k_f: 8.54858e-6
  k_tau: 1.367773e-7
  airframe:
    preset: y6
    arm_length_m: 0.28
    lower_efficiency: 0.75
  motor:
    tau_up_s: 0.0125
    tau_down_s: 0.025
    omega_min_rad_s: 0
    omega_max_rad_s: 1100
  drag:
    rotor_drag: 0
    body_cd_area_m2: 0
    air_density_kg_m3: 1.225
