# The authors' pipeline on the zig-zag + 15 m/s straight line (Table III): their public controller
# code, GitHub andriyukr/controllers at commit 8b1cac0 (2020-07-28; docs/controllers.md, "The
# authors' pipeline", says why that commit), with their gains and odometry
# (../controllers/authors_gains.yaml, included last). The vehicle, wind, sensing, pid_fcu and se3
# are zigzag_line's. Overrides and the fact behind each (files and lines at 8b1cac0):
#   trajectory.speed_profile: step      the zig-zag + straight-line mode of their trajectory
#                                       generator (src/trajectory.cpp lines 411-446, case 14, run at
#                                       100 Hz, line 227) moves the setpoint at constant speed
#                                       (t += speed dt, line 233; t_straight += straight_speed dt,
#                                       line 428) and changes speed instantly at each waypoint
#   pid_pos.feedforward, ann_pd.feedforward: none
#                                       that mode publishes a velocity reference of zero
#                                       (src/trajectory.cpp line 445), and their PID and ANN nodes
#                                       take e_d = velocity_d - velocity from it (src/PID.cpp
#                                       line 147, src/ANN.cpp line 131)
#   pid_pos/ann_pd controller_model.mapping: authors
#                                       their Y6 interface in attitude mode (src/safeY6.cpp lines
#                                       516-517: roll/pitch = u / pi rotated by yaw, clipped at
#                                       5 pi / 18; lines 543-544: throttle (1 / thrust_multiplier +
#                                       u_z / 7)(1 / cos roll + 1 / cos pitch - 1), bounded to
#                                       [0, 1]); thrust_multiplier's GUI default is 4
#                                       (cfg/setSafeY6.cfg line 20); pid_fcu flies PX4's own
#                                       position mode there, so it keeps the shared mapping
#   ann_pd.ann.time_base: per_update, dt_s: 0.001
#                                       their ANN node runs a 1000 Hz loop with a fixed dt = 1/1000 s
#                                       (src/ANN.cpp lines 116-117) and updates only when a new
#                                       odometry message has arrived (line 129)
#   ann_pd.ann.alpha_rate_factor: 2     their rate law is alpha_d = 2 gamma |u_c| (src/ANN.cpp
#                                       line 195)
include:
  - ../zigzag_line.yaml
  - ../controllers/authors_gains.yaml
name: authors_zigzag_line
description: zigzag_line through the authors' pipeline (step speeds, no v_ref, their Y6 mapping, ANN time base, gains and odometry)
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
