# The scenario 'hover_freeze' as this folder's batch flew it: its includes, --include and --set applied (y6sim rerun reads it;
# paths in it resolve against the files recorded in ../manifest.json).
name: hover_freeze
description: hover_zigzag_line, ann_pd with ann.freeze_on_saturation true
controllers: [ann_pd]
ann_pd:
  ann:
    freeze_on_saturation: true
    hidden_neurons: 3
    alpha0: 0.1
    gamma: 0.05
    alpha_max: 10.0
    weight_bound: 10.0
    e_scale_m: 1.0
    de_scale_m_s: 1.0
trajectory:
  kind: sequence
  accel_limit_m_s2: 4.0
  elements:
    - kind: hover
      name: hover_start
      point_m: [0.0, -5.0, 10.0]
      duration_s: 10.0
    - kind: zigzag
      name: zigzag
      length_m: 55.0
      amplitude_m: 5.0
      legs: 6
      speed_m_s: 5.0
    - kind: line
      name: line
      to_m: [125.0, -5.0, 10.0]
      speed_m_s: 15.0
    - kind: hover
      name: hover_end
      duration_s: 8.0
    - kind: hover
      name: hover_hold
      duration_s: 20.0
seed: 1
metrics:
  start_s: 10.0
  sample_rate_hz: 50
wind:
  speed_m_s: 5.0
  direction_from_deg: 90.0
  turbulence: dryden
  turbulence_w20_m_s: 5.0
gps:
  preset: rtk
estimator:
  mode: kalman
rates:
  inner_hz: 250
  position_hz: 30
  log_hz: 50
integrator:
  method: cvode
  rel_tol: 1.0e-5
  abs_tol: 1.0e-6
inner_loop:
  attitude_p: [6.5, 6.5, 2.8]
  rate_p: [0.15, 0.15, 0.2]
  rate_i: [0.2, 0.2, 0.1]
  rate_d: [0.003, 0.003, 0.0]
  rate_max_deg_s: [220, 220, 200]
  integral_limit: [0.3, 0.3, 0.3]
  d_term_cutoff_hz: 30
pid_fcu:
  MPC_XY_P: 0.95
  MPC_Z_P: 1.0
  MPC_XY_VEL_P_ACC: 1.8
  MPC_XY_VEL_I_ACC: 0.4
  MPC_XY_VEL_D_ACC: 0.2
  MPC_Z_VEL_P_ACC: 4.0
  MPC_Z_VEL_I_ACC: 2.0
  MPC_Z_VEL_D_ACC: 0.0
  MPC_XY_VEL_MAX: 20.0
  MPC_Z_VEL_MAX_UP: 3.0
  MPC_Z_VEL_MAX_DN: 1.5
  MPC_TILTMAX_AIR_deg: 50.0
  MPC_VELD_LP: 5.0
  feedforward: none
pid_pos:
  kp_xy: 2.0
  kd_xy: 2.2
  ki_xy: 1.0
  kp_z: 4.0
  kd_z: 3.0
  ki_z: 1.0
  integral_limit_xy_m_s2: 1.5
  integral_limit_z_m_s2: 1.0
  tilt_max_deg: 50.0
se3:
  kp_xy: 2.0
  kd_xy: 2.2
  ki_xy: 1.0
  kp_z: 4.0
  kd_z: 3.0
  ki_z: 1.0
  integral_limit_xy_m_s2: 1.5
  integral_limit_z_m_s2: 1.0
  k_R: [144, 144, 25]
  k_omega: [19, 19, 8]
  tilt_max_deg: 50.0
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
    omega_min_rad_s: 100
    omega_max_rad_s: 1100
  drag:
    rotor_drag: 8.06428e-5
    body_cd_area_m2: 0.06
    air_density_kg_m3: 1.225
