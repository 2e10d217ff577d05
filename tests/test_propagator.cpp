// TruthPropagator and its pieces: the closed-form motor lag, the rigid-body derivative, the wind
// ramp, and the continued integration against the 19-state model re-initialised at every tick.
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/propagator.hpp"

namespace y6sim {
namespace {

/// The open-loop manoeuvre of test_integrator.cpp: hover trim plus 250 Hz zero-order-hold
/// doublets and a collective pulse.
RotorArray manoeuvre(const VehicleParams& p, const Mixer& mixer, double t) {
  Wrench w;
  w.thrust_N = p.mass_kg * p.gravity_m_s2 * (1.0 + 0.15 * std::sin(0.9 * t));
  w.torque_B = Eigen::Vector3d(0.02 * std::sin(2.1 * t), 0.015 * std::sin(1.3 * t + 0.4), 0.05 * std::sin(0.7 * t));
  return mixer.allocate(w).omega_cmd_rad_s;
}

TEST(RotorLag, MatchesTheLagEquationIntegratedFinely) {
  // Given rotors spinning up, down, into both clamps and holding still
  const VehicleParams p = test::defaultVehicle();
  RotorArray omega0(6), cmd(6);
  omega0 << 500.0, 700.0, 600.0, 600.0, 650.0, 650.0;
  cmd << 620.0, 560.0, p.rotors[2].omega_max_rad_s + 300.0, p.rotors[3].omega_min_rad_s - 300.0, 650.0, 700.0;
  const RotorGeometry g = makeGeometry(p);
  const RotorLag lag(g, omega0, cmd);
  // When the lag equation dOmega/dt = (clamp(cmd) - Omega) / tau is integrated by RK4 at 1 us
  StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 10));
  x.segment(sx::kRotor, 6) = omega0;
  auto rotorRate = [&](const StateVector& s) {
    StateVector d(s.size());
    stateDerivative(p, g, s.data(), cmd, Eigen::Vector3d::Zero(), d.data());
    StateVector r = StateVector::Zero(s.size());
    r.segment(sx::kRotor, 6) = d.segment(sx::kRotor, 6);
    return r;
  };
  const double h = 1e-6;
  for (int k = 0; k < 4000; ++k) {
    const StateVector k1 = rotorRate(x), k2 = rotorRate(x + 0.5 * h * k1), k3 = rotorRate(x + 0.5 * h * k2),
                      k4 = rotorRate(x + h * k3);
    x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  // Then the closed form after 4 ms agrees to 1e-9 rad/s (RK4's error at h/tau ~ 1e-4 is ~1e-16
  // relative per step), and the rotor already at its target stays exactly there
  const RotorArray closed = lag.speedsAfter(4e-3);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(closed[i], x[sx::kRotor + i], 1e-9) << "rotor " << i + 1;
  EXPECT_EQ(closed[4], 650.0);
  EXPECT_EQ(lag.speedsAfter(0.0), omega0);
}

TEST(RigidBodyDerivative, IsTheTruthModelWithoutTheMotorLag) {
  const VehicleParams p = test::defaultVehicle();
  const RotorGeometry g = makeGeometry(p);
  StateVector x = hoverState(p, Eigen::Vector3d(1, 2, 10), 0.4);
  x.segment<3>(sx::kV) << 3.0, -1.0, 0.5;
  x.segment<3>(sx::kOmega) << 0.2, -0.1, 0.05;
  x.segment(sx::kRotor, 6) << 600, 640, 660, 700, 610, 690;
  const Eigen::Vector3d wind(0.5, -5.0, 0.3);
  StateVector full(x.size());
  stateDerivative(p, g, x.data(), trimRotorSpeeds(p), wind, full.data());
  double rigid[sx::kRigidSize];
  rigidBodyDerivative(p, g, x.data(), x.segment(sx::kRotor, 6), wind, rigid);
  for (int i = 0; i < sx::kRigidSize; ++i) EXPECT_EQ(rigid[i], full[i]) << "component " << i;
}

TEST(WindRamp, IsLinearInTimeBetweenItsEnds) {
  const WindRamp w{1.0, 1.004, Eigen::Vector3d(0, -5, 0), Eigen::Vector3d(0.4, -4.6, 0.2)};
  EXPECT_EQ(w.at(1.0), w.start_W);
  EXPECT_LT((w.at(1.004) - w.end_W).norm(), 1e-15);
  EXPECT_LT((w.at(1.001) - Eigen::Vector3d(0.1, -4.9, 0.05)).norm(), 1e-12);
  EXPECT_EQ(WindRamp::constant(0.0, 1.0, w.end_W).at(0.7), w.end_W);
}

TEST(TruthPropagator, AgreesWithTheRestartedNineteenStateModelAtTightTolerance) {
  // Given the 10 s open-loop manoeuvre in a 5 m/s wind
  const VehicleParams p = test::defaultVehicle();
  const RotorGeometry g = makeGeometry(p);
  const Mixer mixer(p);
  const Eigen::Vector3d wind(0.0, -5.0, 0.0);
  const StateVector x0 = hoverState(p, Eigen::Vector3d(0, 0, 50));
  IntegratorOptions tight;
  tight.rel_tol = 1e-11;
  tight.abs_tol = 1e-12;
  const double tick = 0.004;
  // When the propagator (closed-form rotors, CVODE continued) and the 19-state model
  // (re-initialised at every tick) fly it
  TruthPropagator prop(p, tight, 0.0, x0);
  StateVector x = x0;
  RotorArray cmd;
  auto integ = makeIntegrator(tight, sx::size(p.rotorCount()), [&](double, const double* s, double* sdot) {
    stateDerivative(p, g, s, cmd, wind, sdot);
  });
  for (int k = 0; k < 2500; ++k) {
    cmd = manoeuvre(p, mixer, k * tick);
    prop.advance(cmd, WindRamp::constant(k * tick, (k + 1) * tick, wind));
    integ->reset(k * tick, x.data());
    integ->advanceTo((k + 1) * tick);
    std::copy(integ->state(), integ->state() + sx::size(p.rotorCount()), x.data());
  }
  // Then both give the same flight: the closed form is the exact lag solution, and both
  // integrations are at 1e-11; 1e-6 m over tens of metres leaves room for their error growth
  const StateVector& y = prop.state();
  EXPECT_GT(y.segment<3>(sx::kP).norm(), 5.0);
  EXPECT_LT((y.segment<3>(sx::kP) - x.segment<3>(sx::kP)).norm(), 1e-6);
  EXPECT_LT((y.segment<3>(sx::kV) - x.segment<3>(sx::kV)).norm(), 1e-6);
  // Attitude within 1e-7 (about 1e-7 rad; measured 3.6e-8)
  EXPECT_LT((quaternionOf(y).normalized().coeffs() - quaternionOf(x).normalized().coeffs()).norm(), 1e-7);
  EXPECT_LT((y.segment<6>(sx::kRotor) - x.segment(sx::kRotor, 6)).norm(), 1e-6);
  EXPECT_NEAR(prop.time(), 10.0, 1e-12);
  // And the integration was never restarted
  EXPECT_EQ(prop.stats().resets, 1);
}

TEST(TruthPropagator, RejectsARampThatDoesNotStartNow) {
  const VehicleParams p = test::defaultVehicle();
  TruthPropagator prop(p, IntegratorOptions{}, 0.0, hoverState(p, Eigen::Vector3d(0, 0, 10)));
  try {
    prop.advance(trimRotorSpeeds(p), WindRamp::constant(0.004, 0.008, Eigen::Vector3d::Zero()));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("must start at the current time 0 s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace y6sim
