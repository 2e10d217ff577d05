# The paper's published numbers (Patel, Sarabakha, Kircali, Loianno, Kayacan: "An ANN-Assisted
# Controller for Fast and Agile UAV Flight", Tables I-III and the text on Fig. 6), and the metric
# of ours each of its columns is compared with (docs/metrics.md, "The paper's columns"). This file
# is compiled into y6sim, which prints these numbers beside ours in tables.md and copies the whole
# file into every manifest.json, so the scripts read it without a source tree. Controller keys are
# registry names; a controller the paper did not fly has no entry (shown as "-").
source: "Patel et al., An ANN-Assisted Controller for Fast and Agile UAV Flight, Tables I-III"
tables:
  - id: table2_zigzag
    title: "Table II (zig-zag)"
    scenario: zigzag
    label: Zig-zag
    columns:
      - title: "Euc. error (m)"
        metric: contour
        higher_is_better: false
        note: "paper: 'Euclidean error'; ours: contour = mean distance to the reference path"
        paper: {pid_fcu: 1.331, pid_pos: 1.022, ann_pd: 0.861}
      - title: "MAE (m)"
        metric: mae
        higher_is_better: false
        note: "mean over t of |e_x| + |e_y| + |e_z|, e = p - p_ref(t)"
        paper: {pid_fcu: 5.378, pid_pos: 4.942, ann_pd: 4.550}
      - title: "sigma (m)"
        metric: std
        higher_is_better: false
        note: "standard deviation over t of |e(t)|"
        paper: {pid_fcu: 2.178, pid_pos: 1.834, ann_pd: 1.721}
      - title: "time-based Euc. (m)"
        metric: euclidean
        higher_is_better: false
        note: "ours only: mean over t of |p - p_ref(t)| (no paper value)"
        paper: {}
  - id: table2_circle
    title: "Table II (circle)"
    scenario: circle
    label: Circle
    columns:
      - title: "Euc. error (m)"
        metric: contour
        higher_is_better: false
        note: "paper: 'Euclidean error'; ours: contour = mean distance to the reference path"
        paper: {pid_fcu: 1.147, pid_pos: 1.042, ann_pd: 0.511}
      - title: "MAE (m)"
        metric: mae
        higher_is_better: false
        note: "mean over t of |e_x| + |e_y| + |e_z|, e = p - p_ref(t)"
        paper: {pid_fcu: 1.776, pid_pos: 1.617, ann_pd: 0.757}
      - title: "sigma (m)"
        metric: std
        higher_is_better: false
        note: "standard deviation over t of |e(t)|"
        paper: {pid_fcu: 0.396, pid_pos: 0.542, ann_pd: 0.299}
      - title: "time-based Euc. (m)"
        metric: euclidean
        higher_is_better: false
        note: "ours only: mean over t of |p - p_ref(t)| (no paper value)"
        paper: {}
  - id: table3
    title: "Table III (zig-zag + straight line)"
    scenario: zigzag_line
    label: "Zig-zag + line"
    columns:
      - title: "MAE (m)"
        metric: mae
        higher_is_better: false
        note: "mean over t of |e_x| + |e_y| + |e_z|"
        paper: {pid_fcu: 3.749, pid_pos: 3.429, ann_pd: 1.356}
      - title: "Max. speed (m/s)"
        metric: max_speed
        higher_is_better: true
        note: "max over t of |v|"
        paper: {pid_fcu: 17.8, pid_pos: 20.0, ann_pd: 18.3}
      - title: "Max. acceleration (m/s^2)"
        metric: max_accel
        higher_is_better: true
        note: "max over t of |dv/dt|"
        paper: {pid_fcu: 5.222, pid_pos: 5.373, ann_pd: 8.065}
      - title: "Euc. error (m)"
        metric: contour
        higher_is_better: false
        note: "ours only: mean distance to the reference path"
        paper: {}
sweeps:
  - id: table1
    title: "Table I"
    key: ann_pd.ann.hidden_neurons
    scenario: circle_5m
    controller: ann_pd
    note: "Gazebo, circle r = 5 m at 1 m/s; time per ANN loop on an Odroid XU4 (ms); Euclidean error (m)"
    rows:
      - {value: 3, time_ms: 0.092, error_m: 1.55}
      - {value: 9, time_ms: 0.127, error_m: 1.52}
      - {value: 20, time_ms: 0.143, error_m: 1.56}
      - {value: 50, time_ms: 0.245, error_m: 1.55}
      - {value: 100, time_ms: 0.427, error_m: 1.58}
      - {value: 500, time_ms: 2.57, error_m: 1.69}
# The paper's text on Fig. 6: maximum deviation from the trajectory (m), per segment of
# zigzag_line, read off the figure.
max_deviation:
  scenario: zigzag_line
  segments:
    zigzag: {pid_fcu: 2.5, pid_pos: 2.0, ann_pd: 1.0}
    line: {pid_fcu: 13.0, pid_pos: 9.0, ann_pd: 5.0}
# The paper's central claims (its abstract, Section V and conclusion), each checked by
# scripts/report.py in both pipelines (REPORT.md, section 4, "The paper's central claims"). A
# claim's number comes from the tables above, never from its text.
#   relative_difference: controller a against b on the column `metric` of table `table`
#                        (the paper's (a - b) / b from that table; ours from the paired comparison)
#   final_hover:         the controller's motion in segment `segment` of `scenario`, after the
#                        reference has stopped, against the other controllers'
#   flat_sweep:          the error column of sweep `sweep` is flat in the swept value
claims:
  - id: mae_zigzag_line
    kind: relative_difference
    text: "ANN-PD's MAE on the zig-zag + straight line is far below PID_pos's (Table III; the headline improvement)"
    table: table3
    metric: mae
    a: ann_pd
    b: pid_pos
  - id: final_hover
    kind: final_hover
    text: "after the 15 m/s line the ANN-assisted controller overshoots, then converges to hover (Section V, Figs. 5-7)"
    scenario: hover_zigzag_line     # zigzag_line with its final hover continued 20 s (scenarios/hover/)
    segment: hover_hold
    controller: ann_pd
  - id: table1_flat
    kind: flat_sweep
    text: "no significant change in tracking with the number of hidden neurons, while the time per loop multiplies (Table I)"
    sweep: table1
# The paper's statements on Figures 5-7 (Section V), each checked by scripts/report.py on the
# plotted flight of `scenario` (one seed per controller: an illustration, not statistics) with the
# check its `check` names:
#   fastest_on_segment  mean |v| over `segment`, highest first
#   first_near_end      first time within `radius_m` of the end point, from the start of `segment` on
#   overshoot_past_end  largest distance past the end point along the direction of `segment`
#   max_abs_e_z_from    largest |e_z| from the start of `segment` on
figure_statements:
  scenario: zigzag_line
  statements:
    - {check: fastest_on_segment, segment: zigzag, text: "highest average speeds are observed for the ANN during the zig-zag path"}
    - {check: first_near_end, segment: line, radius_m: 1.0, text: "the ANN is the fastest to ... complete the trajectory"}
    - {check: overshoot_past_end, segment: line, text: "an overshoot at the end of the 15 m/s line, then hover"}
    - {check: max_abs_e_z_from, segment: line, text: "slight deviation in z towards the end of the trajectory"}
