// Closed loop: every registered controller that flies a reference, on the stages of the shared
// cascade below its level, flying the truth model.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <optional>

#include "test_helpers.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/study/simulation.hpp"

namespace y6sim {
namespace {

SimulationSetup idealSetup(const std::string& controller, const std::vector<ConfigOverride>& overrides = {}) {
  SimulationSetup s;
  s.vehicle = test::defaultVehicle();
  const ControllerSet set = test::paperControllers(overrides);
  s.inner_loop = set.inner_loop;
  s.controller = set.get(controller);
  s.gps = gpsPreset("ideal");
  s.estimator.mode = EstimatorMode::kTruth;
  s.estimator.gyro_noise_std_rad_s = 0.0;
  s.integrator.rel_tol = 1e-6;
  s.integrator.abs_tol = 1e-8;
  s.rates.log_hz = 0.0;
  s.record_truth = true;  // the tests read the per-tick truth
  return s;
}

double rmsError(const RunResult& r, double from_s = 0.0) {
  double sum = 0.0;
  long n = 0;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    if (r.t_s[i] < from_s) continue;
    sum += (r.p_W[i] - r.p_ref_W[i]).squaredNorm();
    ++n;
  }
  return std::sqrt(sum / std::max(1L, n));
}

struct StepBound {
  double settle_s;     ///< 10 cm settling time after the step (s)
  double overshoot_m;  ///< overshoot beyond 5 m (m)
};

// Stated bounds, from the measured responses with the tuned paper gains (docs/controllers.md) plus
// margin: pid_fcu 4.48 s / 0.48 m; pid_pos 5.87 s / 0.67 m (k_i 1.0 1/s^3, the integral wound up
// during the step and capped at 1.5 m/s^2; with the starting point k_i 0.3 it was 15.5 s / 0.81 m);
// ann_pd 2.98 s / 0.02 m; se3 5.80 s / 0.68 m.
std::optional<StepBound> stepBound(const std::string& c) {
  static const std::map<std::string, StepBound> bounds{
      {"pid_fcu", {6.0, 0.6}}, {"pid_pos", {7.5, 0.85}}, {"ann_pd", {4.5, 0.2}}, {"se3", {7.5, 0.85}}};
  const auto it = bounds.find(c);
  if (it == bounds.end()) return std::nullopt;
  return it->second;
}

class ClosedLoopEach : public ::testing::TestWithParam<std::string> {};

TEST_P(ClosedLoopEach, HoldsHoverWithin5cmRms) {
  SimulationSetup s = idealSetup(GetParam());
  s.trajectory = makeHover(Eigen::Vector3d(0, 0, 10), 20.0);
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  EXPECT_LT(rmsError(r), 0.05);
  EXPECT_LT(r.max_tilt_deg, 5.0);
}

TEST_P(ClosedLoopEach, SettlesA5mLateralStep) {
  // Given hover at the origin and a 5 m step in x at t = 1 s
  SimulationSetup s = idealSetup(GetParam());
  s.trajectory = makeFunctionTrajectory(
      [](double t) {
        ReferenceSample ref;
        ref.p_W = Eigen::Vector3d(t >= 1.0 ? 5.0 : 0.0, 0.0, 10.0);
        return ref;
      },
      20.0);
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  double overshoot = 0.0, settle = 0.0;
  for (std::size_t i = 0; i < r.t_s.size(); ++i) {
    overshoot = std::max(overshoot, r.p_W[i].x() - 5.0);
    if ((r.p_W[i] - Eigen::Vector3d(5, 0, 10)).norm() > 0.10) settle = r.t_s[i];
  }
  RecordProperty("settling_s", std::to_string(settle - 1.0));
  RecordProperty("overshoot_m", std::to_string(overshoot));
  std::printf("%s: 5 m step settles (10 cm) in %.2f s, overshoot %.3f m, max tilt %.1f deg\n",
              GetParam().c_str(), settle - 1.0, overshoot, r.max_tilt_deg);
  const std::optional<StepBound> bound = stepBound(GetParam());
  ASSERT_TRUE(bound) << GetParam() << " has no stated step bounds: measure them and add them to stepBound()";
  EXPECT_LT(settle - 1.0, bound->settle_s);
  EXPECT_LT(overshoot, bound->overshoot_m);
  EXPECT_LE(r.max_tilt_deg, 50.0 + 1.0);  // the tilt limit, plus the inner loop's transient
}

INSTANTIATE_TEST_SUITE_P(Controllers, ClosedLoopEach, ::testing::ValuesIn(referenceControllerNames()),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(ClosedLoop, PidFcuRespectsHorizontalSpeedLimit) {
  // Given MPC_XY_VEL_MAX = 6 m/s and a 60 m leg flown at 10 m/s by the reference
  SimulationSetup s = idealSetup("pid_fcu", {{"pid_fcu.MPC_XY_VEL_MAX", "6"}});
  s.trajectory = makeFunctionTrajectory(
      [](double t) {
        ReferenceSample ref;
        const double x = std::clamp(10.0 * (t - 1.0), 0.0, 60.0);
        ref.p_W = Eigen::Vector3d(x, 0.0, 10.0);
        ref.v_W = Eigen::Vector3d((t > 1.0 && t < 7.0) ? 10.0 : 0.0, 0.0, 0.0);
        return ref;
      },
      20.0);
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.message;
  double vmax = 0.0;
  for (const auto& v : r.v_W) vmax = std::max(vmax, v.head<2>().norm());
  // Then the ground speed stays within 5 % of the limit, and the limit is actually reached
  EXPECT_LT(vmax, 6.0 * 1.05);
  EXPECT_GT(vmax, 6.0 * 0.9);
}

TEST(ClosedLoop, InnerLoopReachesCommanded30DegRoll) {
  // Given hover, when the inner loop is asked for 30 deg of roll at hover thrust
  const VehicleParams p = test::defaultVehicle();
  const Mixer mixer(p);
  InnerLoop inner(test::paperControllers().inner_loop, mixer);
  const RotorGeometry g = makeGeometry(p);
  StateVector x = hoverState(p, Eigen::Vector3d(0, 0, 50));
  RotorArray cmd = trimRotorSpeeds(p);
  IntegratorOptions o;
  auto integ = makeIntegrator(o, sx::size(p.rotorCount()), [&](double, const double* xs, double* xdot) {
    stateDerivative(p, g, xs, cmd, Eigen::Vector3d::Zero(), xdot);
  });
  const Eigen::Quaterniond q_sp(Eigen::AngleAxisd(30.0 * M_PI / 180.0, Eigen::Vector3d::UnitX()));
  const double dt = 1.0 / 250.0;
  double t90 = -1.0, peak = 0.0;
  bool saturated_rp = false;
  for (int k = 0; k < 250; ++k) {
    const Eigen::Quaterniond q = quaternionOf(x).normalized();
    const MixerOutput& out = inner.update(q_sp, p.mass_kg * p.gravity_m_s2 / std::cos(M_PI / 6.0), q,
                                          x.segment<3>(sx::kOmega), dt);
    saturated_rp = saturated_rp || out.roll_pitch_saturated;
    cmd = out.omega_cmd_rad_s;
    integ->reset(k * dt, x.data());
    integ->advanceTo((k + 1) * dt);
    std::copy(integ->state(), integ->state() + sx::size(p.rotorCount()), x.data());
    const Eigen::Vector3d z_B = quaternionOf(x).normalized() * Eigen::Vector3d::UnitZ();
    const double roll = std::atan2(-z_B.y(), z_B.z()) * 180.0 / M_PI;
    peak = std::max(peak, roll);
    if (t90 < 0.0 && roll >= 27.0) t90 = (k + 1) * dt;
  }
  // Then 90 % of the roll is reached within 0.35 s (attitude P 6.5/s: time constant 0.15 s,
  // rate-limited at 220 deg/s, plus the rate loop and motor lags), with under 10 % overshoot.
  std::printf("30 deg roll: 90 %% at %.3f s, peak %.2f deg\n", t90, peak);
  EXPECT_GT(t90, 0.0);
  EXPECT_LT(t90, 0.35);
  EXPECT_LT(peak, 33.0);
  EXPECT_FALSE(saturated_rp);
}

TEST(ClosedLoop, MixerSaturationKeepsRollPitchAuthorityAtFullThrust) {
  // Given the inner loop asked for full thrust and a roll correction at the same time
  const VehicleParams p = test::defaultVehicle();
  const Mixer mixer(p);
  InnerLoop inner(InnerLoopParams{}, mixer);
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond q_sp(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()));
  const MixerOutput out = inner.update(q_sp, 2.0 * mixer.thrustLimit(), q, Eigen::Vector3d::Zero(), 0.004);
  // Then the roll torque the rate loop asks for is delivered and the thrust gives way
  EXPECT_TRUE(out.thrust_saturated);
  EXPECT_FALSE(out.roll_pitch_saturated);
  EXPECT_NEAR(out.achieved.torque_B.x(), inner.torqueNormalised().x() * mixer.maxTorque().x(), 1e-9);
  EXPECT_GT(out.achieved.torque_B.x(), 0.1);
}

TEST(ClosedLoop, AllControllersFinishA30sCircleInDrydenWindWithRtkGps) {
  // The paper's environment (5 m/s crosswind, Dryden for W20 = 5 m/s, RTK GPS, Kalman estimator)
  // from its scenario file, on a 30 s circle of 2 m at 1 m/s.
  const Scenario sc = loadScenario(test::sourcePath("scenarios/circle.yaml"));
  for (const std::string name : {"pid_fcu", "pid_pos", "ann_pd"}) {
    SimulationSetup s = setupFor(sc, name, 3);
    s.record_truth = true;  // the tests read the per-tick truth
    s.rates.log_hz = 0.0;
    s.trajectory = makeCircle(Eigen::Vector3d(0, 0, 10), 2.0, 1.0, 30.0 / (4.0 * M_PI), 0.0);
    const RunResult r = runSimulation(s);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << name << ": " << r.message;
    EXPECT_NEAR(r.end_time_s, 30.0, 1e-9) << name;
    std::printf("%s: circle in wind, RMS error %.3f m, max tilt %.1f deg\n", name.c_str(), rmsError(r), r.max_tilt_deg);
    // Measured RMS: pid_fcu 1.13 m (position setpoints only: it trails), pid_pos 0.36 m,
    // ann_pd 0.20 m; bounds about 25 % above.
    const double bound = name == "pid_fcu" ? 1.4 : (name == "pid_pos" ? 0.45 : 0.25);
    EXPECT_LT(rmsError(r), bound) << name;
  }
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(ClosedLoop, YawStepClosesAtTheYawGain) {
  // Given hover with heading 0, when the reference heading steps to 10 deg at t = 1 s
  SimulationSetup s = idealSetup("pid_pos");
  s.rates.log_hz = 250.0;
  s.trajectory = makeFunctionTrajectory(
      [](double t) {
        ReferenceSample ref;
        ref.p_W = Eigen::Vector3d(0, 0, 10);
        ref.yaw_rad = t >= 1.0 ? 10.0 * M_PI / 180.0 : 0.0;
        return ref;
      },
      6.0);
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  const int yaw = r.series.column("yaw_deg");
  double t63 = -1.0;
  for (const auto& row : r.series.rows) {
    if (t63 < 0.0 && row[yaw] >= 6.32) t63 = row[0] - 1.0;
  }
  // Then the heading reaches 63 % in 1 / MC_YAW_P = 0.36 s plus the lag of the slow yaw rate
  // loop (rate P 0.2 normalised on a 0.337 N m yaw authority): measured 0.59 s. With the yaw
  // gain applied at only yaw_w = 0.43 of MC_YAW_P (PX4's compensation missing) it took 0.99 s.
  std::printf("yaw step: 63 %% after %.2f s, final %.2f deg\n", t63, r.series.rows.back()[yaw]);
  EXPECT_GT(t63, 0.2);
  EXPECT_LT(t63, 0.8);
  EXPECT_NEAR(r.series.rows.back()[yaw], 10.0, 0.5);
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

/// The mapping's figures: 2.2 kg, standard g, thrust in [2, 46.5] N.
ControllerContext mappingContext() {
  ControllerContext ctx;
  ctx.mass_kg = 2.2;
  ctx.gravity_m_s2 = 9.80665;
  ctx.thrust_min_N = 2.0;
  ctx.thrust_max_N = 46.5;
  return ctx;
}

TEST(AccelerationMapping, LevelDemandGivesLevelHoverThrust) {
  const ControllerContext ctx = mappingContext();
  const AttitudeThrustSetpoint sp = accelerationToAttitude(Eigen::Vector3d::Zero(), 0.3, ctx, {50.0 * M_PI / 180.0});
  EXPECT_NEAR(sp.thrust_N, 2.2 * 9.80665, 1e-12);
  EXPECT_LT((sp.q_sp_WB * Eigen::Vector3d::UnitZ() - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_NEAR(sp.q_sp_WB.toRotationMatrix().eulerAngles(2, 1, 0)[0], 0.3, 1e-9);
  EXPECT_LT(sp.a_produced_W.norm(), 1e-12);
}

TEST(AccelerationMapping, TiltLimitKeepsTheVerticalAndTheDirection) {
  // Given 20 m/s^2 along +y: beyond the 50 deg tilt limit (tan 50 deg * g = 11.7 m/s^2)
  const ControllerContext ctx = mappingContext();
  const AttitudeThrustSetpoint sp = accelerationToAttitude(Eigen::Vector3d(0, 20, 0), 0.0, ctx, {50.0 * M_PI / 180.0});
  EXPECT_TRUE(sp.tilt_limited);
  const Eigen::Vector3d z_B = sp.q_sp_WB * Eigen::Vector3d::UnitZ();
  EXPECT_NEAR(std::acos(z_B.z()), 50.0 * M_PI / 180.0, 1e-9);
  EXPECT_NEAR(sp.a_produced_W.z(), 0.0, 1e-9);                          // altitude held
  EXPECT_NEAR(sp.a_produced_W.y(), 9.80665 * std::tan(50.0 * M_PI / 180.0), 1e-9);
  EXPECT_NEAR(sp.a_produced_W.x(), 0.0, 1e-12);
}

TEST(AccelerationMapping, ThrustLimitGivesVerticalPriority) {
  // Given a climb of 8 m/s^2 with 10 m/s^2 sideways: the direction normalize(10, 0, g) tilts
  // 45.6 deg, so T wanted = m (g + 8) / cos 45.6 deg = 56 N, over a 40 N limit
  ControllerContext ctx = mappingContext();
  ctx.thrust_max_N = 40.0;
  const AttitudeThrustSetpoint sp = accelerationToAttitude(Eigen::Vector3d(10, 0, 8), 0.0, ctx, {50.0 * M_PI / 180.0});
  EXPECT_TRUE(sp.thrust_limited);
  EXPECT_NEAR(sp.thrust_N, 40.0, 1e-9);
  // Then the vertical demand is met in full and the horizontal part shrinks
  EXPECT_NEAR(sp.a_produced_W.z(), 8.0, 1e-9);
  EXPECT_NEAR(sp.a_produced_W.x(), std::sqrt(40.0 * 40.0 - std::pow(2.2 * 17.80665, 2)) / 2.2, 1e-9);
  EXPECT_LT(sp.a_produced_W.x(), 10.0);
}

}  // namespace
}  // namespace y6sim
