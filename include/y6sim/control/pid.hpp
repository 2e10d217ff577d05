// Scalar PID block, used once per axis by the position controllers (pid_pos, the PD part of
// ann_pd) and by anything else that needs a clamped, anti-windup PID.
//
// Input: the error e (setpoint minus measurement, so positive gains give negative feedback), its
// rate de/dt (supplied by the caller when it is known, e.g. v_ref - v, or differenced from the
// measurement), the step dt (s) and whether the actuator downstream is saturated. Output:
// u = kp e + I + kd de/dt, optionally clamped to +-output_limit. Units follow the caller (for a
// position axis: e in m, de/dt in m/s, u in m/s^2).
//
// Choices, fixed here so every controller behaves the same:
// - The integral state I is the integral *term* (already multiplied by ki, PX4 style): I += ki e dt,
//   clamped to +-integral_limit in output units. Changing ki at run time does not make the output jump.
// - Order within a step (explicit Euler, as AnnAxis): the output uses I accumulated up to the
//   previous sample, then I integrates the current error. The first output of a fresh block is
//   therefore kp e + kd de/dt.
// - Anti-windup by conditional integration: when the caller reports saturation (or the output
//   limit clips), an increment ki e dt with the sign of the unclamped output is rejected (it would
//   push further into saturation); an increment that unwinds is accepted.
// - Non-finite or non-positive dt: no integration and no differencing (controllers do not throw
//   inside the loop).
#pragma once

#include <limits>
#include <optional>

namespace y6sim {

struct PidGains {
  // Gains
  double kp = 0.0;  ///< proportional gain (output units per error unit), >= 0
  double ki = 0.0;  ///< integral gain (output units per error unit per s), >= 0
  double kd = 0.0;  ///< derivative gain (output units per error-rate unit), >= 0
  // Limits
  double integral_limit = std::numeric_limits<double>::infinity();  ///< |I| bound (output units), > 0
  std::optional<double> output_limit;  ///< |u| bound (output units), > 0; absent: output not clamped
};

class Pid final {
 public:
  /// Throws std::invalid_argument for negative or non-finite gains or non-positive limits.
  explicit Pid(const PidGains& gains);

  /// One step with the error rate supplied by the caller. `freeze_integral`: the actuator after
  /// this block is saturated (see the header comment for what is then frozen).
  double update(double e, double de_dt, double dt, bool freeze_integral);

  /// One step with de/dt = -(y_k - y_{k-1}) / dt from the measurement y (derivative on
  /// measurement: no kick when the setpoint steps). The first step after construction or reset
  /// has no previous sample and uses de/dt = 0.
  double updateFromMeasurement(double e, double measurement, double dt, bool freeze_integral);

  /// Clears the state; the integral term restarts at `integral` (clamped to the limit).
  void reset(double integral = 0.0);

  const PidGains& gains() const { return gains_; }
  double integral() const { return integral_; }  ///< integral term I (output units)
  double output() const { return output_; }      ///< last output u (output units)

 private:
  // Gains and limits
  PidGains gains_;
  // States
  double integral_ = 0.0;         ///< integral term I (output units)
  double output_ = 0.0;           ///< last output (output units)
  double prev_measurement_ = 0.0;  ///< y of the previous updateFromMeasurement call
  bool has_prev_measurement_ = false;
};

}  // namespace y6sim
