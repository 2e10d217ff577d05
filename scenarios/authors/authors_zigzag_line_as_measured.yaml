# Sensitivity rows beside authors_zigzag_line: the authors' pipeline with the velocity as measured
# (authors_odometry: as_measured) instead of their doubled odometry; everything else, the authors'
# gains included, is authors_zigzag_line's. It measures what the doubled velocity of their safeY6 node
# (../controllers/authors_gains.yaml) changes. Only the controllers it changes fly.
include:
  - authors_zigzag_line.yaml
name: authors_zigzag_line_as_measured
description: authors_zigzag_line with the velocity as measured (not doubled)
controllers: [pid_pos, ann_pd]
pid_pos:
  authors_odometry: as_measured
ann_pd:
  authors_odometry: as_measured
