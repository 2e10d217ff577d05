# The authors' pipeline on the zig-zag of Table II, built from their public
# controller code (GitHub andriyukr/controllers, first upload 2020; docs/controllers.md, "The
# authors' pipeline"). Everything else, gains included, is zigzag's (the tuning protocol's).
# Overrides and the fact behind each:
#   trajectory.speed_profile: step      (the zig-zag is flown as their zig-zag + straight-line mode,
#                                       assumed for the zig-zag alone too) that mode of their trajectory
#                                       generator (src/trajectory.cpp, case 14) moves the setpoint at
#                                       constant speed and changes speed instantly at each waypoint
#   pid_pos.feedforward, ann_pd.feedforward: none
#                                       that mode publishes a velocity reference of zero, and both
#                                       their PID (src/PID.cpp) and their ANN node (src/ANN.cpp)
#                                       take e_d = velocity_d - velocity from it
#   pid_pos/ann_pd controller_model.mapping: authors
#                                       their Y6 interface (src/safeY6.cpp, attitude mode) turns u
#                                       into roll/pitch = u / pi rotated by yaw, clipped at 5 pi / 18,
#                                       and throttle (1 / thrust_multiplier + u_z / 7)
#                                       (1 / cos roll + 1 / cos pitch - 1); thrust_multiplier's GUI
#                                       default is 4 (cfg/setSafeY6.cfg); pid_fcu flies PX4's own
#                                       position mode there, so it keeps the shared mapping
#   ann_pd.ann.time_base: per_update, dt_s: 0.001
#                                       their ANN node integrates with a fixed dt = 1/1000 s per call
#                                       and is called once per odometry message
#   ann_pd.ann.alpha_rate_factor: 2     their rate law is alpha_d = 2 gamma |u_c|
#   ann_pd.ann.alpha0: 0.1, gamma: 1.0  their GUI defaults (cfg/setANN.cfg); they only mean
#                                       something under their time base, hence set together
include:
  - ../zigzag.yaml
name: authors_zigzag
description: zigzag through the authors' pipeline (step speeds, no v_ref, their Y6 mapping and ANN time base)
trajectory:
  speed_profile: step
pid_pos:
  feedforward: none
  controller_model: {mapping: authors}
ann_pd:
  feedforward: none
  controller_model: {mapping: authors}
  ann:
    time_base: per_update
    dt_s: 0.001
    alpha_rate_factor: 2
    alpha0: 0.1
    gamma: 1.0
