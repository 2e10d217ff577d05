#include "y6sim/control/pid.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace y6sim {

namespace {
void requireGain(double value, const char* name) {
  if (!std::isfinite(value) || value < 0.0) {
    std::ostringstream msg;
    msg << "PID gain " << name << " must be a finite number >= 0, got " << value;
    throw std::invalid_argument(msg.str());
  }
}
}  // namespace

Pid::Pid(const PidGains& gains) : gains_(gains) {
  requireGain(gains.kp, "kp");
  requireGain(gains.ki, "ki");
  requireGain(gains.kd, "kd");
  if (!(gains.integral_limit > 0.0)) {
    std::ostringstream msg;
    msg << "PID integral_limit must be positive, got " << gains.integral_limit;
    throw std::invalid_argument(msg.str());
  }
  if (gains.output_limit && !(*gains.output_limit > 0.0 && std::isfinite(*gains.output_limit))) {
    std::ostringstream msg;
    msg << "PID output_limit must be a finite positive number, got " << *gains.output_limit;
    throw std::invalid_argument(msg.str());
  }
}

double Pid::update(double e, double de_dt, double dt, bool freeze_integral) {
  // Output from the integral accumulated up to the previous sample (explicit Euler).
  const double unclamped = gains_.kp * e + integral_ + gains_.kd * de_dt;
  const bool clipped = gains_.output_limit && std::abs(unclamped) > *gains_.output_limit;
  output_ = gains_.output_limit ? std::clamp(unclamped, -*gains_.output_limit, *gains_.output_limit) : unclamped;

  if (std::isfinite(dt) && dt > 0.0) {
    const double increment = gains_.ki * e * dt;
    // Conditional integration: while saturated, only increments that unwind are accepted.
    const bool into_saturation = increment * unclamped > 0.0;
    if (!((freeze_integral || clipped) && into_saturation)) {
      integral_ = std::clamp(integral_ + increment, -gains_.integral_limit, gains_.integral_limit);
    }
  }
  return output_;
}

double Pid::updateFromMeasurement(double e, double measurement, double dt, bool freeze_integral) {
  double de_dt = 0.0;
  if (has_prev_measurement_ && std::isfinite(dt) && dt > 0.0) de_dt = -(measurement - prev_measurement_) / dt;
  prev_measurement_ = measurement;
  has_prev_measurement_ = true;
  return update(e, de_dt, dt, freeze_integral);
}

void Pid::reset(double integral) {
  integral_ = std::clamp(integral, -gains_.integral_limit, gains_.integral_limit);
  output_ = 0.0;
  prev_measurement_ = 0.0;
  has_prev_measurement_ = false;
}

}  // namespace y6sim
