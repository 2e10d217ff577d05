# A trajectory fragment whose second element has zero speed.
trajectory:
  kind: sequence
  elements:
    - kind: hover
      point_m: [0.0, 0.0, 5.0]
      duration_s: 1.0
    - kind: line
      to_m: [10.0, 0.0, 5.0]
      speed_m_s: 0
