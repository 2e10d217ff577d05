# Sensitivity rows beside authors_circle: the authors' pipeline (trajectory mode, mapping, ANN time
# base) flown with y6sim's gains file (../controllers/paper_gains.yaml, included after it, so its
# gains win: pid_pos's and ann_pd's k_p, k_i, k_d and ANN alpha0, gamma) and the velocity as
# measured. With authors_circle_as_measured it separates the two changes: the gains (this file
# against _as_measured) and the doubled velocity (_as_measured against authors_circle). Only the
# controllers it changes fly.
include:
  - authors_circle.yaml
  - ../controllers/paper_gains.yaml
name: authors_circle_y6sim_gains
description: authors_circle with y6sim's gains and the velocity as measured
controllers: [pid_pos, ann_pd]
pid_pos:
  authors_odometry: as_measured
ann_pd:
  authors_odometry: as_measured
