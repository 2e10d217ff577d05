# Circle of Table I (the paper's Gazebo study of the hidden-neuron count): radius 5 m at 1 m/s.
# Assumptions: no wind and ideal GPS (a simulation study; the paper does not say which sensor
# noise Gazebo had), the Kalman estimator with its default accelerometer noise, one turn,
# counter-clockwise, 10 m altitude, 3 s of hover before and 5 s after. Table I sweeps
# ann_pd.ann.hidden_neurons over 3, 9, 20, 50, 100, 500:
#   y6sim sweep scenarios/circle_5m.yaml --set ann_pd.ann.hidden_neurons=3,9,20,50,100,500 --controllers ann_pd
include:
  - vehicles/y6_default.yaml
  - controllers/paper_gains.yaml
name: circle_5m
description: circle r = 5 m, one turn at 1 m/s, no wind (Table I)
seed: 1
gps:
  preset: ideal
rates:
  inner_hz: 250
  position_hz: 30
  log_hz: 50
trajectory:
  kind: sequence
  elements:
    - kind: hover
      name: hover_start
      point_m: [5.0, 0.0, 10.0]
      duration_s: 3.0
    - kind: circle
      name: circle
      centre_m: [0.0, 0.0, 10.0]
      radius_m: 5.0
      speed_m_s: 1.0
      turns: 1
    - kind: hover
      name: hover_end
      duration_s: 5.0
