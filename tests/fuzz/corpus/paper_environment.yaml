# The paper's outdoor conditions (docs/environment.md), included by the flight scenarios.
# "Average wind gusts of 5 m/s": a 5 m/s mean crosswind from +y (across the main direction of
# travel, +x), plus Dryden turbulence for W20 = 5 m/s (sigma_u ~ 0.94 m/s, sigma_w = 0.5 m/s at
# 10 m). Assumption: the paper gives no gust shape, profile or direction.
# RTK GPS at 10 Hz with 0.1 s latency, 2/4 cm white noise and 5/10 cm Gauss-Markov bias (errors of
# 5-20 cm, as in the paper), through the Kalman estimator; the position controller runs at 30 Hz
# (the paper's local position estimator rate), the inner loop at 250 Hz.
wind:
  speed_m_s: 5.0
  direction_from_deg: 90.0        # from +y, blowing toward -y
  turbulence: dryden
  turbulence_w20_m_s: 5.0
gps:
  preset: rtk
estimator:
  mode: kalman
rates:
  inner_hz: 250
  position_hz: 30
  log_hz: 50
integrator:
  method: cvode
  rel_tol: 1.0e-5
  abs_tol: 1.0e-6
metrics:
  sample_rate_hz: 50
