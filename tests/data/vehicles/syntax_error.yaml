vehicle:
  mass_kg: 2.2
  inertia_kg_m2: [0.018, 0.025
  arm_length_m: 0.28
