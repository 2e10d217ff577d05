# Gains of the three position controllers and of the shared inner loop, used by every scenario.
# Tuned only on scenarios/tuning (hover, 5 m steps per axis, slow figure-eight), never on the
# paper scenarios (design.md section 6, tuning protocol; docs/controllers.md has the figures).

inner_loop:                 # PX4 multicopter defaults (mc_att_control, mc_rate_control)
  attitude_p: [6.5, 6.5, 2.8]          # MC_ROLL_P, MC_PITCH_P, MC_YAW_P (1/s)
  rate_p: [0.15, 0.15, 0.2]            # MC_*RATE_P (normalised torque per rad/s)
  rate_i: [0.2, 0.2, 0.1]              # MC_*RATE_I
  rate_d: [0.003, 0.003, 0.0]          # MC_*RATE_D
  rate_max_deg_s: [220, 220, 200]      # MC_*RATE_MAX
  integral_limit: [0.3, 0.3, 0.3]      # MC_*R_INT_LIM (normalised)
  d_term_cutoff_hz: 30

pid_fcu:                    # PX4 mc_pos_control, offboard position setpoints only
  MPC_XY_P: 0.95
  MPC_Z_P: 1.0
  MPC_XY_VEL_P_ACC: 1.8
  MPC_XY_VEL_I_ACC: 0.4
  MPC_XY_VEL_D_ACC: 0.2
  MPC_Z_VEL_P_ACC: 4.0
  MPC_Z_VEL_I_ACC: 2.0
  MPC_Z_VEL_D_ACC: 0.0
  MPC_XY_VEL_MAX: 20.0       # the authors' Y6 setting (Table III shows 17.8 m/s); PX4 default 12
  MPC_Z_VEL_MAX_UP: 3.0
  MPC_Z_VEL_MAX_DN: 1.5
  MPC_TILTMAX_AIR_deg: 50.0  # the authors' Y6 setting; PX4 default 45
  MPC_VELD_LP: 5.0
  velocity_feedforward: false

pid_pos:                    # a_des = kp e + ki int(e) + kd de/dt, de/dt = v_ref - v
  kp_xy: 2.0                 # 1/s^2
  kd_xy: 2.2                 # 1/s
  ki_xy: 0.3                 # 1/s^3
  kp_z: 4.0
  kd_z: 3.0
  ki_z: 1.0
  integral_limit_xy_m_s2: 2.0
  integral_limit_z_m_s2: 2.0
  tilt_max_deg: 50.0

ann_pd:                     # k_p, k_d and tilt limit are pid_pos's (no pd: block), so only the ANN differs
  ann:
    hidden_neurons: 3
    alpha0: 0.01
    gamma: 0.05
    alpha_max: 10.0
    weight_bound: 10.0
    e_scale_m: 1.0
    de_scale_m_s: 1.0
