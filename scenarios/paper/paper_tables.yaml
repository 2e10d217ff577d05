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
