// Truth-model checks: hover trim, eq. (2) term by term, Y6 symmetry.
#include <gtest/gtest.h>

#include <cmath>

#include "test_helpers.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/random.hpp"

namespace y6sim {
namespace {

StateVector derivativeOf(const VehicleParams& p, const StateVector& x, const RotorArray& cmd,
                         const Eigen::Vector3d& wind = Eigen::Vector3d::Zero()) {
  StateVector xdot(x.size());
  stateDerivative(p, makeGeometry(p), x.data(), cmd, wind, xdot.data());
  return xdot;
}

TEST(Dynamics, TrimHoldsHoverIncludingYaw) {
  // Given the default Y6 level at rest with rotors at the computed trim speeds
  const VehicleParams p = test::defaultVehicle();
  const RotorArray trim = trimRotorSpeeds(p);
  EXPECT_NEAR(trim[0], 648.558, 1e-3);
  EXPECT_NEAR(trim[1], trim[0] / std::sqrt(p.rotors[1].efficiency), 1e-12);
  for (double yaw_deg : {0.0, 37.0, -120.0}) {
    const StateVector x = hoverState(p, Eigen::Vector3d(1, 2, 10), yaw_deg * M_PI / 180.0);
    // When the command equals the trim speeds, without wind
    const StateVector xdot = derivativeOf(p, x, trim);
    // Then linear and angular accelerations vanish, and so do the motor and attitude rates
    EXPECT_LT(xdot.segment<3>(sx::kV).norm(), 1e-12) << "yaw " << yaw_deg;
    EXPECT_LT(xdot.segment<3>(sx::kOmega).norm(), 1e-12) << "yaw " << yaw_deg;
    EXPECT_LT(std::abs(xdot[sx::kOmega + 2]), 1e-12);
    EXPECT_LT(xdot.segment(sx::kRotor, 6).norm(), 1e-12);
    EXPECT_LT(xdot.segment<4>(sx::kQ).norm(), 1e-14);
  }
}

TEST(Dynamics, TorquesMatchPaperEquation2TermByTerm) {
  const VehicleParams p = test::defaultVehicle();
  const RotorGeometry g = makeGeometry(p);
  const double l = p.rotors[2].position_B_m.norm(), c = p.rotors[0].k_tau / p.rotors[0].k_f;
  Rng rng(42);
  for (int trial = 0; trial < 200; ++trial) {
    RotorArray F(6);
    for (int i = 0; i < 6; ++i) F[i] = rng.uniform(0.0, 12.0);
    const Wrench w = wrenchFromRotorForces(p, g, F);
    // Eq. (1): T = sum F_i.  Eq. (2) with tau_i = (K_tau/K_F) F_i (eq. 6, efficiency in F_i).
    const double T = F.sum();
    const double tau_p = (F[4] + F[5] - F[0] - F[1]) * std::sqrt(3.0) / 2.0 * l;
    const double tau_q = (F[2] + F[3]) * l - (F[0] + F[1] + F[4] + F[5]) * 0.5 * l;
    const double tau_r = c * (F[0] + F[2] + F[4] - F[1] - F[3] - F[5]);
    EXPECT_NEAR(w.thrust_N, T, 1e-12);
    EXPECT_NEAR(w.torque_B.x(), tau_p, 1e-12);
    EXPECT_NEAR(w.torque_B.y(), tau_q, 1e-12);
    EXPECT_NEAR(w.torque_B.z(), tau_r, 1e-14);
  }
}

TEST(Dynamics, ModelAccelerationsFollowTheWrench) {
  // The derivative's angular acceleration at omega = 0 equals I^-1 tau of eq. (2), and the
  // vertical acceleration at level attitude equals T/m - g, for random rotor speeds.
  const VehicleParams p = test::defaultVehicle();
  const Mixer mixer(p);
  Rng rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 5));
    RotorArray w(6);
    for (int i = 0; i < 6; ++i) w[i] = rng.uniform(p.rotors[i].omega_min_rad_s, p.rotors[i].omega_max_rad_s);
    x.segment(sx::kRotor, 6) = w;
    const StateVector xdot = derivativeOf(p, x, w);
    const Wrench wr = mixer.forward(w);
    EXPECT_NEAR(xdot[sx::kV + 2], wr.thrust_N / p.mass_kg - p.gravity_m_s2, 1e-12);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(xdot[sx::kOmega + k], wr.torque_B[k] / p.inertia_kg_m2[k], 1e-10);
    }
  }
}

TEST(Dynamics, MirroredRotorCommandsGiveMirroredRoll) {
  // Mirroring about the body x-z plane swaps arms A and C (rotors 1<->5, 2<->6) and must flip
  // the roll torque and leave thrust and pitch unchanged.
  const VehicleParams p = test::defaultVehicle();
  const Mixer mixer(p);
  Rng rng(3);
  for (int trial = 0; trial < 50; ++trial) {
    RotorArray w(6);
    for (int i = 0; i < 6; ++i) w[i] = rng.uniform(200.0, 1000.0);
    RotorArray m = w;
    std::swap(m[0], m[4]);
    std::swap(m[1], m[5]);
    const Wrench a = mixer.forward(w), b = mixer.forward(m);
    EXPECT_NEAR(a.thrust_N, b.thrust_N, 1e-12);
    EXPECT_NEAR(a.torque_B.x(), -b.torque_B.x(), 1e-12);
    EXPECT_NEAR(a.torque_B.y(), b.torque_B.y(), 1e-12);
  }
}

TEST(Dynamics, ArmsAre120DegreesApartWithEqualLeverArms) {
  const VehicleParams p = test::defaultVehicle();
  const RotorGeometry g = makeGeometry(p);
  for (int arm = 0; arm < 3; ++arm) {
    const Eigen::Vector3d r = g.position_B.col(2 * arm);
    EXPECT_NEAR(r.norm(), 0.28, 1e-15);
    EXPECT_EQ(g.position_B.col(2 * arm), g.position_B.col(2 * arm + 1));  // coaxial pair
    const Eigen::Vector3d next = g.position_B.col((2 * arm + 2) % 6);
    EXPECT_NEAR(std::acos(r.dot(next) / (r.norm() * next.norm())), 2.0 * M_PI / 3.0, 1e-12);
  }
}

TEST(Dynamics, DragOpposesAirRelativeVelocity) {
  // Given a level vehicle moving at 10 m/s along x into a 5 m/s headwind (wind along -x)
  const VehicleParams p = test::defaultVehicle();
  const Eigen::Vector3d v_rel(15.0, 0.0, 0.0);
  const double rotor_sum = trimRotorSpeeds(p).sum();
  const Eigen::Vector3d f = dragForce(p, v_rel, Eigen::Vector3d::UnitZ(), rotor_sum);
  const double expected = -p.rotor_drag * rotor_sum * 15.0 - 0.5 * p.air_density_kg_m3 * p.body_cd_area_m2 * 225.0;
  EXPECT_NEAR(f.x(), expected, 1e-12);
  EXPECT_NEAR(f.y(), 0.0, 1e-15);
  // Rotor drag acts only in the rotor plane: a vertical air-relative velocity sees body drag only.
  const Eigen::Vector3d fz = dragForce(p, Eigen::Vector3d(0, 0, -3), Eigen::Vector3d::UnitZ(), rotor_sum);
  EXPECT_NEAR(fz.z(), 0.5 * p.air_density_kg_m3 * p.body_cd_area_m2 * 9.0, 1e-12);
}

TEST(Dynamics, MotorLagUsesSeparateUpAndDownTimeConstants) {
  const VehicleParams p = test::defaultVehicle();
  StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 5));
  x.segment(sx::kRotor, 6).setConstant(600.0);
  RotorArray cmd(6);
  cmd << 700, 500, 2000, 0, 600, 650;  // 2000 and 0 are clamped to the speed limits
  const StateVector xdot = derivativeOf(p, x, cmd);
  EXPECT_NEAR(xdot[sx::kRotor + 0], 100.0 / p.rotors[0].tau_up_s, 1e-9);
  EXPECT_NEAR(xdot[sx::kRotor + 1], -100.0 / p.rotors[0].tau_down_s, 1e-9);
  EXPECT_NEAR(xdot[sx::kRotor + 2], (p.rotors[0].omega_max_rad_s - 600.0) / p.rotors[0].tau_up_s, 1e-9);
  EXPECT_NEAR(xdot[sx::kRotor + 3], (p.rotors[0].omega_min_rad_s - 600.0) / p.rotors[0].tau_down_s, 1e-9);
  EXPECT_NEAR(xdot[sx::kRotor + 4], 0.0, 1e-12);
}

// vehicle-info's speed cap: with body drag only the balance has a closed form,
// T cos(tilt) = m g and T sin(tilt) = rho C_d A v^2 / 2, so v = sqrt(2 m g tan(tilt) / (rho C_d A)).
TEST(Dynamics, LevelFlightSpeedMatchesTheClosedFormWithBodyDragOnly) {
  VehicleParams p = test::defaultVehicle();
  p.rotor_drag = 0.0;
  const double tilt = 45.0 * 3.14159265358979323846 / 180.0;
  const double expected =
      std::sqrt(2.0 * p.mass_kg * p.gravity_m_s2 * std::tan(tilt) / (p.air_density_kg_m3 * p.body_cd_area_m2));
  EXPECT_NEAR(levelFlightSpeed(p, tilt), expected, 1e-6 * expected);
}

// Rotor drag lowers the cap, more drag lowers it more, a larger tilt raises it; no drag: no cap.
TEST(Dynamics, LevelFlightSpeedFallsWithRotorDragAndRisesWithTilt) {
  const VehicleParams p = test::defaultVehicle();
  const double deg = 3.14159265358979323846 / 180.0;
  VehicleParams ten = p;
  ten.rotor_drag *= 10.0;
  VehicleParams body_only = p;
  body_only.rotor_drag = 0.0;
  EXPECT_LT(levelFlightSpeed(p, 45 * deg), levelFlightSpeed(body_only, 45 * deg));
  EXPECT_LT(levelFlightSpeed(ten, 45 * deg), levelFlightSpeed(p, 45 * deg));
  EXPECT_LT(levelFlightSpeed(p, 45 * deg), levelFlightSpeed(p, 50 * deg));
  VehicleParams none = p;
  none.rotor_drag = 0.0;
  none.body_cd_area_m2 = 0.0;
  EXPECT_TRUE(std::isinf(levelFlightSpeed(none, 45 * deg)));
  EXPECT_EQ(levelFlightSpeed(p, 0.0), 0.0);
}

// The level flight found is an equilibrium of the model itself: thrust along z_B plus
// dragForce at that speed and rotor speed cancel the weight, for both drags and rotor drag alone.
TEST(Dynamics, LevelFlightIsAnEquilibriumOfTheDragModel) {
  const double deg = 3.14159265358979323846 / 180.0;
  VehicleParams ten = test::defaultVehicle();
  ten.rotor_drag *= 10.0;
  VehicleParams rotor_only = ten;
  rotor_only.body_cd_area_m2 = 0.0;
  for (const VehicleParams& p : {test::defaultVehicle(), ten, rotor_only}) {
    for (double tilt : {30 * deg, 45 * deg, 50 * deg}) {
      const LevelFlight f = levelFlight(p, tilt);
      ASSERT_TRUE(std::isfinite(f.speed_m_s));
      const Eigen::Vector3d z_B(std::sin(tilt), 0.0, std::cos(tilt));
      const Eigen::Vector3d net = f.thrust_N * z_B +
                                  dragForce(p, Eigen::Vector3d(f.speed_m_s, 0.0, 0.0), z_B, f.rotor_speed_sum_rad_s) -
                                  Eigen::Vector3d(0.0, 0.0, p.mass_kg * p.gravity_m_s2);
      EXPECT_LT(net.norm(), 1e-6) << "tilt " << tilt / deg << " deg, speed " << f.speed_m_s;
    }
  }
}

}  // namespace
}  // namespace y6sim
