# The authors' gains and odometry (issue 26): what their public controller code flies, for the
# authors' pipeline of scenarios/authors/ (included by authors_<scenario>.yaml after their pipeline
# file, so these keys win). Every value is read at commit 8b1cac0 (2020-07-28) of GitHub
# andriyukr/controllers, the version the authors' scenarios follow (docs/controllers.md, "The
# authors' pipeline": why that commit). No value here was tuned in y6sim.
#
#   pid_pos kp/ki/kd          the GUI defaults of their PID node, cfg/setPID.cfg lines 13-18:
#                             k_p_xy 2.0, k_i_xy 0.0, k_d_xy 0.6, k_p_z 2.0, k_i_z 0.0, k_d_z 0.5;
#                             read by src/PID.cpp lines 48-53 (the dynamic-reconfigure callback,
#                             which runs once at start-up, so these win over the launch file's
#                             arguments and the constructor's fallback, src/PID.cpp lines 77-92);
#                             u = k_p e + k_i int(e) + k_d e_d, src/PID.cpp lines 144-153.
#                             k_d_z became 0.3 later (commit d4ac56e, 2020-08-26), after the
#                             version followed.
#   ann_pd (no pd: block)     its PD is pid_pos's: their ANN node subtracts its output from the PID
#                             node's command (src/ANN.cpp lines 150-154 publish u_c - u_f, u_c read
#                             from /uav/command_velocity_pd, line 67), and launch/ann.launch lines
#                             13-14 wire the PID node's output (src/PID.cpp line 70) to that topic,
#                             so k_p and k_d are the PID GUI's. (From commit a73f4db on, the PID
#                             node publishes geometry_msgs/TwistStamped there while the ANN node
#                             still subscribes geometry_msgs/Quaternion, src/ANN.cpp line 42, a
#                             pairing ROS refuses; the first upload e09dfee had Quaternion on both
#                             sides. We fly the intended wiring.)
#   ann_pd.ann.alpha0, gamma  the GUI defaults of their ANN node, cfg/setANN.cfg lines 13-14:
#                             alpha 0.1, gamma 1.0 (read by src/ANN.cpp lines 50-55, over the code's
#                             ALPHA 0.001 and GAMMA 1.5 of lines 29-30)
#   authors_odometry: doubled_velocity (pid_pos, ann_pd)
#                             their safeY6 node adds the velocity to itself (src/safeY6.cpp lines
#                             103-105) before publishing /y6/odometry (line 294), which
#                             launch/y6_simulation.launch and y6_real.launch remap the controllers'
#                             /uav/odometry to (src/PID.cpp line 65, src/ANN.cpp line 64): their
#                             derivative error is e_d = v_d - 2 v
# pid_fcu (PX4's own position controller, fed by PX4's estimator, not /y6/odometry) and se3 (not
# the authors') keep scenarios/controllers/paper_gains.yaml.
pid_pos:
  kp_xy: 2.0
  ki_xy: 0.0
  kd_xy: 0.6
  kp_z: 2.0
  ki_z: 0.0
  kd_z: 0.5
  authors_odometry: doubled_velocity
ann_pd:
  authors_odometry: doubled_velocity
  ann:
    alpha0: 0.1
    gamma: 1.0
