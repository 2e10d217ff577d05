# The authors' pipeline on the circle of Table I (the hidden-neuron sweep): their public controller
# code, GitHub andriyukr/controllers at commit 8b1cac0 (2020-07-28; docs/controllers.md, "The
# authors' pipeline", says why that commit), with their gains and odometry
# (../controllers/authors_gains.yaml, included last). The vehicle, wind, sensing, pid_fcu and se3
# are circle_5m's. Overrides and the fact behind each (files and lines at 8b1cac0):
#   trajectory.speed_profile: step      their circle mode (src/trajectory.cpp lines 291-294, case 5)
#                                       advances the angle at the set speed from the first step on
#                                       (t += speed dt, line 233): the speed steps from 0 to its value
#                                       and back
#   (feedforward kept: reference)       that mode publishes the analytic velocity of the circle
#                                       (src/trajectory.cpp line 293), which their PID and ANN nodes
#                                       read into e_d = velocity_d - velocity (src/PID.cpp line 147,
#                                       src/ANN.cpp line 131)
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
  - ../circle_5m.yaml
  - ../controllers/authors_gains.yaml
name: authors_circle_5m
description: circle_5m through the authors' pipeline (speed steps, their Y6 mapping, ANN time base, gains and odometry)
trajectory:
  speed_profile: step
pid_pos:
  controller_model: {mapping: authors}
ann_pd:
  controller_model: {mapping: authors}
  ann:
    time_base: per_update
    dt_s: 0.001
    alpha_rate_factor: 2
