# The final-hover variant with ann.freeze_on_saturation: true (docs/ann.md, "Time base"): no
# learning step after an update whose mapping saturated the tilt or the thrust. Why: the turns and
# the 15 m/s line saturate the tilt, and every saturated update with the law on adds gamma |u_PD| dt
# to alpha and winds the weights up; freezing there leaves the hover a smaller alpha. ann_pd only
# (the other controllers fly hover_zigzag_line.yaml).
include:
  - hover_zigzag_line.yaml
name: hover_freeze
description: hover_zigzag_line, ann_pd with ann.freeze_on_saturation true
controllers: [ann_pd]
ann_pd:
  ann:
    freeze_on_saturation: true
