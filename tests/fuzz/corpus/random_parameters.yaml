include: [vehicles/y6_default.yaml, controllers/paper_gains.yaml]
name: random_parameters
vehicle:
  mass_kg: {scale_normal: 0.1, truncate: [1.8, 2.6]}
  inertia_kg_m2: [{normal: [0.018, 0.001]}, 0.025, {uniform: [0.03, 0.036]}]
wind:
  speed_m_s: {uniform: [0, 6]}
  direction_from_deg: {choice: [0, 90, 180]}
ann_pd:
  ann:
    hidden_neurons: {choice: [3, 9]}
trajectory:
  kind: sequence
  elements:
    - kind: hover
      point_m: [0.0, 0.0, {lognormal: [2.3, 0.05]}]
      duration_s: {uniform: [1, 2]}
