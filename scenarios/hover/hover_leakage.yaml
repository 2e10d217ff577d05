# The final-hover variant with leakage, ann.nu: 2 s (docs/ann.md): d alpha/dt = gamma (|u_PD| - nu
# alpha), so alpha relaxes toward |u_PD| / nu with the time constant 1 / (nu gamma) = 10 s at
# gamma = 0.05 instead of only growing (nu = 0, the paper's law). Why 2 s: the value of the
# leakage test in tests/test_ann.cpp, whose 10 s time constant is about the length of the final
# hover; chosen before flying it, not tuned on this flight. ann_pd only.
include:
  - hover_zigzag_line.yaml
name: hover_leakage
description: hover_zigzag_line, ann_pd with leakage nu = 2 s
controllers: [ann_pd]
ann_pd:
  ann:
    nu: 2.0
