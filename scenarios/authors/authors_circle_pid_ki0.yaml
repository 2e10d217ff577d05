# Sensitivity row beside authors_circle: pid_pos with k_i = 0, the default of the authors' PID GUI
# (cfg/setPID.cfg: k_i_xy = k_i_z = 0.0, GitHub andriyukr/controllers). Everything else is
# authors_circle's; k_p and k_d stay ours (the tuning protocol's). Overrides and the fact:
#   pid_pos.ki_xy: 0, pid_pos.ki_z: 0   the GUI default of their PID node
#   controllers: [pid_pos]              the other controllers do not change
include:
  - authors_circle.yaml
name: authors_circle_pid_ki0
description: authors_circle with pid_pos at k_i = 0 (the authors' GUI default)
controllers: [pid_pos]
pid_pos:
  ki_xy: 0.0
  ki_z: 0.0
