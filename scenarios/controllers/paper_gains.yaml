# Gains of the three position controllers and of the shared inner loop, used by every scenario.
# Tuned only on the tuning set of tests/test_tuning.cpp (hover 20 s, 5 m steps on x, y and z, a
# slow 10 m x 5 m figure-eight; ideal sensors and no wind, and again with 5 m/s wind + Dryden, RTK
# GPS and the Kalman estimator), never on the paper scenarios (docs/controllers.md section 4, tuning protocol).
# docs/controllers.md has the candidates tried, their figures and the rationale.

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
  MPC_XY_VEL_MAX: 20.0       # inferred (PX4 default 12): neither the paper nor the controller code
                             # (andriyukr/controllers) gives it; the authors' Gazebo start-up file
                             # for their Y6 sets 20 (andriyukr/uav_model af4e818,
                             # Gazebo/posix-configs/SITL/init/lpe/y6 line 41), and Table III's
                             # 17.8 m/s for PID_FCU is above PX4's 12: we assume the real vehicle
                             # flew the simulation's value
  MPC_Z_VEL_MAX_UP: 3.0
  MPC_Z_VEL_MAX_DN: 1.5
  MPC_TILTMAX_AIR_deg: 50.0  # inferred (PX4 default 45), as MPC_XY_VEL_MAX: the same Gazebo start-up
                             # file sets 50 (line 42), and their Y6 interface clips roll and pitch
                             # at 5 pi / 18 = 50 deg (andriyukr/controllers 8b1cac0,
                             # src/safeY6.cpp lines 516-517); the real vehicle's value is not published
  MPC_VELD_LP: 5.0
  feedforward: none

pid_pos:                    # a_des = kp e + ki int(e) + kd de/dt, de/dt = v_ref - v
  kp_xy: 2.0                 # 1/s^2 (starting point, kept; shared with ann_pd)
  kd_xy: 2.2                 # 1/s   (starting point, kept; shared with ann_pd)
  ki_xy: 1.0                 # 1/s^3; starting point 0.3 left a slow integral mode (real pole
                             # -0.18 1/s): 15.5 s to settle a 5 m step; 1.0 settles it in 5.9 s
  kp_z: 4.0                  # 1/s^2 (starting point, kept)
  kd_z: 3.0                  # 1/s   (starting point, kept)
  ki_z: 1.0                  # 1/s^3 (starting point, kept)
  integral_limit_xy_m_s2: 1.5  # 5 m/s wind needs about 1.2 m/s^2 (body 0.92 N + rotor drag 1.7 N
                               # on 2.2 kg), plus 25 % margin; 2.0 only added step overshoot
  integral_limit_z_m_s2: 1.0   # about 10 % of g, for thrust-model and mass errors; with 2.0 a
                               # 5 m climb overshot 0.61 m instead of 0.37 m
  tilt_max_deg: 50.0

ann_pd:                     # k_p, k_d, tilt limit: pid_pos's (no pd: block): only the ANN differs
  ann:
    hidden_neurons: 3
    alpha0: 0.1              # m/s^3; with the starting point 0.01 the ANN learns the wind slowly
                             # (hover in wind: 0.32 m off after 6 s, 0.14 m with 0.1;
                             # RMS 0.26 m vs 0.21 m)
    gamma: 0.05              # s^-2 (starting point, kept): alpha 0.72 after the 60 s figure-eight
                             # in wind; 0.2 drove alpha to 8.8 and the tilt to 30 deg (chattering)
    alpha_max: 10.0          # m/s^3 (starting point, kept)
    weight_bound: 10.0       # m/s^2 (starting point, kept; never reached on the tuning set)
    e_scale_m: 1.0           # m (starting point, kept; with v_i = (1, 1) the inputs only gate
                             # the update)
    de_scale_m_s: 1.0        # m/s (starting point, kept)

se3:                        # geometric SE(3) tracking (Lee et al. 2010), thrust + torques at 250 Hz
  kp_xy: 2.0                 # 1/s^2 (pid_pos's starting point, kept)
  kd_xy: 2.2                 # 1/s   (starting point, kept)
  ki_xy: 1.0                 # 1/s^3; with 0.3 a 5 m step took 14.7 s to settle (slow integral
                             # mode, as pid_pos's); 1.0 settles it in 5.8 s (tuning set, ideal)
  kp_z: 4.0                  # 1/s^2 (starting point, kept)
  kd_z: 3.0                  # 1/s   (starting point, kept)
  ki_z: 1.0                  # 1/s^3 (starting point, kept)
  integral_limit_xy_m_s2: 1.5  # as pid_pos: 5 m/s wind needs about 1.2 m/s^2
  integral_limit_z_m_s2: 1.0
  k_R: [144, 144, 25]        # 1/s^2 per unit inertia: attitude natural frequency 12 rad/s
                             # (roll, pitch), 5 rad/s (yaw)
  k_omega: [19, 19, 8]       # 1/s: damping ratio about 0.8
  tilt_max_deg: 50.0
