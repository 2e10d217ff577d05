# python_pd: the PD of pd.py as an external process (docs/external_controllers.md). Add it to a
# scenario with --include:
#   y6sim compare scenarios/circle.yaml --include examples/python_pd/controller.yaml \
#       --controllers pid_pos,python_pd
# Paths are relative to this file, and the process runs in this folder.
python_pd:
  process: [/usr/bin/python3, pd.py]
  level: acceleration
  rate: position
  tilt_max_deg: 50          # pid_pos's tilt limit of the shared mapping (deg)
  config:                   # pid_pos's k_p and k_d of scenarios/controllers/paper_gains.yaml
    kp_xy: 2.0              # 1/s^2
    kp_z: 4.0               # 1/s^2
    kd_xy: 2.2              # 1/s
    kd_z: 3.0               # 1/s
