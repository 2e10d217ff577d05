# A wind fragment with a bad gust (its duration is negative).
wind:
  speed_m_s: 3.0
  gusts:
    - amplitude_m_s: 2.0
      start_s: 1.0
      duration_s: -2
