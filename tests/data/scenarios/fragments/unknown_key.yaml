# A fragment with an unknown top-level key (merged into the scenario).
wind:
  speed_m_s: 1.0
colour: red
