// Integration checks: free fall, torque-free spin invariants, CVODE against RK4, error flags.
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/integrator.hpp"
#include "y6sim/model/mixer.hpp"

namespace y6sim {
namespace {

VehicleParams silentVehicle() {
  VehicleParams p = test::defaultVehicle();
  for (Rotor& r : p.rotors) r.omega_min_rad_s = 0.0;
  p.rotor_drag = 0.0;
  p.body_cd_area_m2 = 0.0;
  return p;
}

/// Integrates the truth model with a command held over each `tick`, stopping at every tick and
/// re-initialising (after re-normalising q) only where the command jumps, as the simulation does.
StateVector fly(const VehicleParams& p, StateVector x, const IntegratorOptions& o, double duration, double tick,
                const std::function<RotorArray(double)>& command, IntegratorStats* stats = nullptr) {
  const RotorGeometry g = makeGeometry(p);
  RotorArray cmd = command(0.0);
  auto integ = makeIntegrator(o, sx::size(p.rotorCount()), [&](double, const double* s, double* sdot) {
    stateDerivative(p, g, s, cmd, Eigen::Vector3d::Zero(), sdot);
  });
  const long n = std::lround(duration / tick);
  for (long k = 0; k < n; ++k) {
    const double t0 = k * tick;
    const RotorArray next = command(t0);
    if (k == 0 || next != cmd) {
      cmd = next;
      normalizeQuaternion(x);
      integ->reset(t0, x.data());
    }
    integ->advanceTo((k + 1) * tick);
    std::copy(integ->state(), integ->state() + sx::size(p.rotorCount()), x.data());
  }
  if (stats) *stats = integ->stats();
  return x;
}

TEST(Integrator, DropFromRestMatchesFreeFall) {
  // Given silent rotors (Omega_min = 0, speeds and commands zero) and no drag
  const VehicleParams p = silentVehicle();
  StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 100));
  x.segment(sx::kRotor, 6).setZero();
  IntegratorOptions o;
  o.rel_tol = 1e-8;  // z is 100 m: rtol 1e-8 allows 1e-6 m per step
  o.abs_tol = 1e-9;
  // When it falls for 2 s under CVODE, stopped at 250 Hz ticks
  const StateVector end = fly(p, x, o, 2.0, 0.004, [](double) { return RotorArray::Zero(6).eval(); });
  // Then z = z0 - g t^2 / 2 within 1e-6 m, and v_z = -g t
  EXPECT_NEAR(end[sx::kP + 2], 100.0 - 0.5 * p.gravity_m_s2 * 4.0, 1e-6);
  EXPECT_NEAR(end[sx::kV + 2], -p.gravity_m_s2 * 2.0, 1e-6);
  EXPECT_NEAR(end[sx::kP], 0.0, 1e-12);
}

TEST(Integrator, TorqueFreeSpinConservesEnergyAndMomentum) {
  // Given unequal inertia, rotors off and an initial tumble about all three axes
  const VehicleParams p = silentVehicle();
  StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 1000));
  x.segment(sx::kRotor, 6).setZero();
  const Eigen::Vector3d w0(1.5, -2.0, 3.0);  // rad/s, near the intermediate-axis instability
  x.segment<3>(sx::kOmega) = w0;
  const Eigen::Vector3d I = p.inertia_kg_m2;
  auto energy = [&](const StateVector& s) {
    return 0.5 * (I.array() * s.segment<3>(sx::kOmega).array().square()).sum();
  };
  auto momentum_W = [&](const StateVector& s) {
    const Eigen::Vector3d L_B = I.cwiseProduct(s.segment<3>(sx::kOmega));
    return (quaternionOf(s).normalized() * L_B).eval();
  };
  IntegratorOptions o;
  o.rel_tol = 1e-10;
  o.abs_tol = 1e-12;
  // When it spins freely for 10 s
  const StateVector end = fly(p, x, o, 10.0, 0.004, [](double) { return RotorArray::Zero(6).eval(); });
  // Then kinetic energy and world-frame angular momentum are conserved to 1e-6 relative
  EXPECT_NEAR(energy(end) / energy(x), 1.0, 1e-6);
  EXPECT_LT((momentum_W(end) - momentum_W(x)).norm() / momentum_W(x).norm(), 1e-6);
  // And the quaternion norm stays within 1e-9 of 1 over an un-normalised 10 s run too
  const RotorGeometry g = makeGeometry(p);
  auto integ = makeIntegrator(o, sx::size(p.rotorCount()), [&](double, const double* s, double* sdot) {
    stateDerivative(p, g, s, RotorArray::Zero(6), Eigen::Vector3d::Zero(), sdot);
  });
  integ->reset(0.0, x.data());
  double worst = 0.0;
  for (int k = 1; k <= 100; ++k) {
    integ->advanceTo(0.1 * k);
    worst = std::max(worst, std::abs(Eigen::Map<const Eigen::Vector4d>(integ->state() + sx::kQ).norm() - 1.0));
  }
  EXPECT_LT(worst, 1e-9);
}

TEST(Integrator, CvodeAgreesWithSmallStepRk4OnOpenLoopManoeuvre) {
  // A 10 s open-loop manoeuvre: hover trim plus 250 Hz zero-order-hold roll, pitch and yaw
  // doublets and a collective pulse, fed to both integrators.
  const VehicleParams p = test::defaultVehicle();
  const Mixer mixer(p);
  auto command = [&](double t) {
    Wrench w;
    w.thrust_N = p.mass_kg * p.gravity_m_s2 * (1.0 + 0.15 * std::sin(0.9 * t));
    w.torque_B = Eigen::Vector3d(0.02 * std::sin(2.1 * t), 0.015 * std::sin(1.3 * t + 0.4), 0.05 * std::sin(0.7 * t));
    return mixer.allocate(w).omega_cmd_rad_s;
  };
  const StateVector x0 = hoverState(p, Eigen::Vector3d(0, 0, 50));
  IntegratorOptions cv;
  cv.rel_tol = 1e-10;
  cv.abs_tol = 1e-10;
  IntegratorOptions rk;
  rk.method = IntegratorMethod::kRk4;
  rk.rk4_step_s = 2.5e-4;  // 16 steps per tick, 20x below the fastest motor time constant
  IntegratorStats cv_stats, rk_stats;
  const StateVector a = fly(p, x0, cv, 10.0, 0.004, command, &cv_stats);
  const StateVector b = fly(p, x0, rk, 10.0, 0.004, command, &rk_stats);
  // Tolerance: RK4's global error scales as h^4; with h = 0.25 ms against the 12.5 ms motor lag
  // its per-tick error is ~(h/tau)^4 ~ 1e-7 relative, and CVODE at rtol 1e-10 is well below.
  // The vehicle drifts tens of metres in 10 s, so position agreement of 1e-5 m (1e-6 relative)
  // and velocity of 1e-5 m/s test both integrators without being at rounding level.
  EXPECT_GT(a.segment<3>(sx::kP).norm(), 5.0);  // the manoeuvre really moves the vehicle
  EXPECT_LT((a.segment<3>(sx::kP) - b.segment<3>(sx::kP)).norm(), 1e-5);
  EXPECT_LT((a.segment<3>(sx::kV) - b.segment<3>(sx::kV)).norm(), 1e-5);
  EXPECT_LT((a.segment<4>(sx::kQ) - b.segment<4>(sx::kQ)).norm(), 1e-6);
  EXPECT_LT((a.segment<6>(sx::kRotor) - b.segment<6>(sx::kRotor)).norm(), 1e-6);
  EXPECT_EQ(cv_stats.resets, 2500);
  EXPECT_GT(cv_stats.steps, 2500);
  EXPECT_EQ(rk_stats.steps, 2500 * 16);
  EXPECT_EQ(rk_stats.rhs_evals, 4 * rk_stats.steps);
}

TEST(Integrator, NegativeCvodeFlagNamesTheFlagAndTime) {
  IntegratorOptions o;
  o.max_steps = 5;  // far too few for a fast decay: CV_TOO_MUCH_WORK
  auto integ = makeIntegrator(o, 1, [](double, const double* x, double* xdot) { xdot[0] = -1e4 * x[0]; });
  const double x0 = 1.0;
  integ->reset(0.0, &x0);
  try {
    integ->advanceTo(10.0);
    FAIL() << "expected an IntegratorError";
  } catch (const IntegratorError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("CV_TOO_MUCH_WORK"), std::string::npos) << msg;
    EXPECT_NE(msg.find("at t = "), std::string::npos) << msg;
  }
}

TEST(Integrator, ParsesMethodNames) {
  EXPECT_EQ(parseIntegratorMethod("cvode"), IntegratorMethod::kCvode);
  EXPECT_EQ(parseIntegratorMethod("rk4"), IntegratorMethod::kRk4);
  EXPECT_THROW(parseIntegratorMethod("euler"), std::invalid_argument);
}

}  // namespace
}  // namespace y6sim
