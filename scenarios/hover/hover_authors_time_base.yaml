# The final-hover variant with the authors' ANN time base, and only that: the ann keys of
# scenarios/authors/authors_zigzag_line.yaml, copied (not included: that file also changes the
# speed profile, the feed-forward and the mapping, which would not isolate the learning law).
# time_base per_update with dt_s 0.001: their ANN node integrates with a fixed 1 ms per call at
# about 30 calls per second, so its effective rates are 0.03 alpha and 0.03 gamma; their rate law
# alpha_d = 2 gamma |u_c| (alpha_rate_factor 2); their GUI alpha 0.1, gamma 1.0, which only mean
# something under that time base and are set with it (docs/ann.md, "Time base"; the citations of
# their code, andriyukr/controllers at commit 8b1cac0, are in the authors' file). ann_pd only.
include:
  - hover_zigzag_line.yaml
name: hover_authors_time_base
description: hover_zigzag_line, ann_pd with the authors' ANN time base (1 ms per update, their alpha, gamma and factor 2)
controllers: [ann_pd]
ann_pd:
  ann:
    time_base: per_update
    dt_s: 0.001
    alpha_rate_factor: 2
    alpha0: 0.1
    gamma: 1.0
