// The scalar PID block: known answers for each term, the integral clamp, conditional
// integration while saturated, both derivative sources, reset, and one closed loop on a double
// integrator where the integral must cancel a constant disturbance (or leave a known residue).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "y6sim/control/pid.hpp"

namespace y6sim {
namespace {

PidGains gains(double kp, double ki, double kd) {
  PidGains g;
  g.kp = kp;
  g.ki = ki;
  g.kd = kd;
  return g;
}

TEST(PidKnownAnswer, ProportionalOnly) {
  Pid pid(gains(2.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(pid.update(0.5, 7.0, 0.1, false), 1.0);
  EXPECT_DOUBLE_EQ(pid.update(-0.25, 7.0, 0.3, true), -0.5);
  EXPECT_DOUBLE_EQ(pid.output(), -0.5);
}

TEST(PidKnownAnswer, IntegralAccumulatesKiErrorDtAfterTheOutput) {
  // Given ki = 0.5 and a constant error 2: I += ki e dt after each output (explicit Euler)
  Pid pid(gains(0.0, 0.5, 0.0));
  EXPECT_DOUBLE_EQ(pid.update(2.0, 0.0, 0.1, false), 0.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.1);
  EXPECT_DOUBLE_EQ(pid.update(2.0, 0.0, 0.1, false), 0.1);
  EXPECT_DOUBLE_EQ(pid.update(2.0, 0.0, 0.3, false), 0.2);  // dt is per step
  EXPECT_DOUBLE_EQ(pid.integral(), 0.5);
  // A non-positive dt integrates nothing
  pid.update(2.0, 0.0, 0.0, false);
  pid.update(2.0, 0.0, -0.1, false);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.5);
}

TEST(PidKnownAnswer, IntegralTermIsClampedAndUnwindsAtOnce) {
  PidGains g = gains(0.0, 1.0, 0.0);
  g.integral_limit = 0.25;
  Pid pid(g);
  for (int k = 0; k < 10; ++k) pid.update(1.0, 0.0, 0.1, false);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.25);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0, 0.1, false), 0.25);
  // No stored excess: one step of opposite error moves it off the limit at once
  pid.update(-1.0, 0.0, 0.1, false);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.15);
}

TEST(PidKnownAnswer, FreezeRejectsIncrementsIntoSaturationButAcceptsUnwinding) {
  // Given I = 0.5 built up without saturation
  Pid pid(gains(1.0, 1.0, 0.0));
  for (int k = 0; k < 5; ++k) pid.update(1.0, 0.0, 0.1, false);
  ASSERT_DOUBLE_EQ(pid.integral(), 0.5);
  // When saturated and the error pushes the same way as the output (u = 0.8 > 0, e > 0): frozen
  EXPECT_DOUBLE_EQ(pid.update(0.3, 0.0, 0.1, true), 0.8);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.5);
  // When saturated and the error unwinds (u = 0.3 > 0, e < 0): integrates
  EXPECT_DOUBLE_EQ(pid.update(-0.2, 0.0, 0.1, true), 0.3);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.48);
  // When not saturated: integrates as usual
  pid.update(0.3, 0.0, 0.1, false);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.51);
}

TEST(PidKnownAnswer, OutputLimitClampsAndFreezesTheIntegralItself) {
  PidGains g = gains(10.0, 1.0, 0.0);
  g.output_limit = 1.0;
  Pid pid(g);
  EXPECT_DOUBLE_EQ(pid.update(1.0, 0.0, 0.1, false), 1.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);  // clipped output, increment into saturation: frozen
  EXPECT_DOUBLE_EQ(pid.update(-0.5, 0.0, 0.1, false), -1.0);
  EXPECT_DOUBLE_EQ(pid.integral(), 0.0);
  EXPECT_DOUBLE_EQ(pid.update(0.05, 0.0, 0.1, false), 0.5);  // inside the limit: integrates
  EXPECT_DOUBLE_EQ(pid.integral(), 0.005);
}

TEST(PidKnownAnswer, DerivativeFromSuppliedRate) {
  Pid pid(gains(1.0, 0.0, 0.5));
  // de/dt = v_ref - v supplied by the caller: u = kp e + kd de/dt
  EXPECT_DOUBLE_EQ(pid.update(0.2, -3.0, 0.1, false), 0.2 - 1.5);
}

TEST(PidKnownAnswer, DerivativeFromMeasurementHasNoSetpointKick) {
  Pid pid(gains(0.0, 0.0, 2.0));
  // First sample: no previous measurement, de/dt = 0
  EXPECT_DOUBLE_EQ(pid.updateFromMeasurement(1.0, 0.0, 0.05, false), 0.0);
  // Measurement rises 0.1 in 0.05 s: de/dt = -2, u = kd de/dt = -4
  EXPECT_DOUBLE_EQ(pid.updateFromMeasurement(0.9, 0.1, 0.05, false), -4.0);
  // A setpoint step changes e but not y: no derivative kick
  EXPECT_DOUBLE_EQ(pid.updateFromMeasurement(5.0, 0.1, 0.05, false), 0.0);
}

TEST(PidKnownAnswer, ResetClearsStateAndClampsTheStartIntegral) {
  PidGains g = gains(0.0, 1.0, 1.0);
  g.integral_limit = 0.5;
  Pid pid(g);
  pid.updateFromMeasurement(1.0, 0.0, 0.1, false);
  pid.updateFromMeasurement(1.0, 0.2, 0.1, false);
  ASSERT_NE(pid.integral(), 0.0);
  pid.reset();
  EXPECT_EQ(pid.integral(), 0.0);
  EXPECT_EQ(pid.output(), 0.0);
  EXPECT_DOUBLE_EQ(pid.updateFromMeasurement(0.0, 0.2, 0.1, false), 0.0);  // no stale previous sample
  pid.reset(0.7);
  EXPECT_EQ(pid.integral(), 0.5);
}

TEST(PidKnownAnswer, RejectsNegativeGainsAndNonPositiveLimits) {
  EXPECT_THROW(Pid(gains(-1.0, 0.0, 0.0)), std::invalid_argument);
  EXPECT_THROW(Pid(gains(1.0, std::nan(""), 0.0)), std::invalid_argument);
  PidGains g = gains(1.0, 1.0, 0.0);
  g.integral_limit = 0.0;
  EXPECT_THROW(Pid{g}, std::invalid_argument);
  g.integral_limit = 1.0;
  g.output_limit = -1.0;
  EXPECT_THROW(Pid{g}, std::invalid_argument);
}

/// Double integrator x'' = u + d at 30 Hz (exact under zero-order hold), r = 1 m from x = 0.
double settleError(Pid& pid, double d, double duration) {
  const double dt = 1.0 / 30.0;
  double x = 0.0;
  double v = 0.0;
  double e = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(duration / dt)); ++k) {
    e = 1.0 - x;
    const double a = pid.update(e, -v, dt, false) + d;
    x += v * dt + 0.5 * a * dt * dt;
    v += a * dt;
  }
  return e;
}

TEST(PidClosedLoop, IntegralCancelsAConstantDisturbance) {
  // Given the xy starting gains kp 2, ki 0.3, kd 2.2 (docs/controllers.md section 4) and d = -2 m/s^2
  Pid pid(gains(2.0, 0.3, 2.2));
  // When flying 80 s (slowest closed-loop pole about 0.16 1/s: about 13 time constants)
  const double e = settleError(pid, -2.0, 80.0);
  // Then the error is gone and the integral term carries the disturbance
  EXPECT_LT(std::abs(e), 1e-4);
  EXPECT_NEAR(pid.integral(), 2.0, 1e-3);
}

TEST(PidClosedLoop, ClampedIntegralLeavesTheKnownResidue) {
  // Given |I| <= 1.5 m/s^2 against d = -2 m/s^2: the PD must carry 0.5, e = 0.5 / kp = 0.25 m
  PidGains g = gains(2.0, 0.3, 2.2);
  g.integral_limit = 1.5;
  Pid pid(g);
  const double e = settleError(pid, -2.0, 80.0);
  EXPECT_NEAR(e, 0.25, 1e-6);
  EXPECT_EQ(pid.integral(), 1.5);
}

}  // namespace
}  // namespace y6sim
