# Sensitivity rows beside authors_circle: the authors' pipeline with the velocity as measured
# (authors_odometry: as_measured) instead of their doubled odometry; everything else, the authors'
# gains included, is authors_circle's. It measures what the doubled velocity of their safeY6 node
# (../controllers/authors_gains.yaml) changes. Only the controllers it changes fly.
include:
  - authors_circle.yaml
name: authors_circle_as_measured
description: authors_circle with the velocity as measured (not doubled)
controllers: [pid_pos, ann_pd]
pid_pos:
  authors_odometry: as_measured
ann_pd:
  authors_odometry: as_measured
