# Sensitivity row beside authors_zigzag_line: pid_pos with k_i = 0, the default of the authors' PID GUI
# (cfg/setPID.cfg: k_i_xy = k_i_z = 0.0, GitHub andriyukr/controllers). Everything else is
# authors_zigzag_line's; k_p and k_d stay ours (the tuning protocol's). Overrides and the fact:
#   pid_pos.ki_xy: 0, pid_pos.ki_z: 0   the GUI default of their PID node
#   controllers: [pid_pos]              the other controllers do not change
include:
  - authors_zigzag_line.yaml
name: authors_zigzag_line_pid_ki0
description: authors_zigzag_line with pid_pos at k_i = 0 (the authors' GUI default)
controllers: [pid_pos]
pid_pos:
  ki_xy: 0.0
  ki_z: 0.0
