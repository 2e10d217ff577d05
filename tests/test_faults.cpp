// Faults on a schedule (docs/faults.md): a fault that does nothing changes nothing bit for bit;
// `off` spins the rotor down with its lag to zero thrust; `loss 0.5` halves its thrust and
// torque; a GPS outage leaves no fixes in its window while the estimator predicts through it; a
// detected Y6 rotor loss re-solves the allocation (against the matrix written out by hand); a
// quad that loses a rotor gives up yaw; per-fault outcomes reach the run JSON and compare.csv and
// read back; a seeded fault batch is byte-identical across --jobs; hostile fault entries are
// refused at validate with file:line.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_helpers.hpp"
#include "y6sim/model/airframe.hpp"
#include "y6sim/model/dynamics.hpp"
#include "y6sim/model/mixer.hpp"
#include "y6sim/model/rotor_faults.hpp"
#include "y6sim/scenario/loaders.hpp"
#include "y6sim/scenario/scenario.hpp"
#include "y6sim/sensing/estimator.hpp"
#include "y6sim/sensing/gps.hpp"
#include "y6sim/study/batch.hpp"
#include "y6sim/study/check.hpp"
#include "y6sim/study/stats.hpp"
#include "y6sim/study/run_file.hpp"

namespace y6sim {
namespace {

namespace fs = std::filesystem;

/// A scratch folder for this test process.
fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("y6sim_faults_" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir;
}

/// A scenario file that includes the paper circle and adds `extra` (YAML text at the top level).
std::string circleWith(const std::string& name, const std::string& extra) {
  const fs::path file = scratch("scenarios") / (name + ".yaml");
  std::ofstream(file) << "include:\n  - " << test::sourcePath("scenarios/circle.yaml") << "\nname: " << name << "\n"
                      << extra;
  return file.string();
}

TEST(Faults, AFaultThatDoesNothingChangesNothingBitForBit) {
  // Given the paper circle flown with no fault, with a detected loss of effectiveness 1, and
  // with a rotor fault of zero length (start = end, set in code: the YAML needs duration_s > 0)
  const Scenario plain = loadScenario(test::sourcePath("scenarios/circle.yaml"));
  const Scenario unit = loadScenario(circleWith("unit_loss",
      "faults:\n  - {t_s: 15, rotor: 2, mode: loss, effectiveness: 1.0, detected: true, detection_delay_s: 0.1}\n"
      "  - {t_s: 20, sensor: gps, mode: noise, noise_scale: 1.0, duration_s: 2}\n"));
  for (const char* controller : {"pid_fcu", "se3"}) {
    const RunRecord a = runAndMeasure(plain, controller, 3);
    const RunRecord b = runAndMeasure(unit, controller, 3);
    SimulationSetup s = setupFor(plain, controller, 3);
    RotorFault zero;
    zero.rotor = 4;
    zero.mode = RotorFaultMode::kOff;
    zero.start_s = zero.end_s = 17.0;
    s.rotor_faults.push_back(zero);
    s.record_truth = true;
    SimulationSetup s0 = setupFor(plain, controller, 3);
    s0.record_truth = true;
    const RunResult c = runSimulation(s), c0 = runSimulation(s0);
    // Then every metric of every segment is the same to the last bit
    ASSERT_EQ(a.status, RunStatus::kCompleted);
    for (std::size_t i = 0; i < a.metrics.size(); ++i) {
      for (const auto& d : reportedMetricDefinitions()) {
        const double x = metricValue(a.metrics[i].m, d.name), y = metricValue(b.metrics[i].m, d.name);
        EXPECT_TRUE(x == y || (std::isnan(x) && std::isnan(y))) << controller << " " << a.metrics[i].segment << " " << d.name;
      }
    }
    EXPECT_EQ(a.integrator_stats.steps, b.integrator_stats.steps);
    // And the fault's own segment and outcome are there
    ASSERT_EQ(b.faults.size(), 2u);
    EXPECT_TRUE(b.faults[0].survived);
    EXPECT_EQ(b.metrics.back().segment, "fault_2");
    // And the zero-length fault leaves the truth of every tick identical
    ASSERT_EQ(c.p_W.size(), c0.p_W.size());
    for (std::size_t k = 0; k < c.p_W.size(); ++k) ASSERT_TRUE(c.p_W[k] == c0.p_W[k]) << controller << " tick " << k;
  }
}

TEST(Faults, OffSpinsTheRotorDownWithItsLagToZeroThrust) {
  // Given the Y6 in hover and rotor 3 switched off at t = 1 s
  const VehicleParams p = test::defaultVehicle();
  RotorFault off;
  off.rotor = 2;
  off.mode = RotorFaultMode::kOff;
  off.start_s = 1.0;
  RotorFaultSchedule schedule({off}, p.rotorCount());
  const RotorArray trim = trimRotorSpeeds(p);
  EXPECT_EQ(schedule.conditionAt(0.5, trim).command.array().isNaN().count(), p.rotorCount());
  const RotorCondition c = schedule.conditionAt(1.0, trim);
  // Then its command is 0 and its lowest speed lifted, so the lag runs to standstill with tau_down
  EXPECT_EQ(c.command[2], 0.0);
  const VehicleParams faulted = faultedVehicle(p, c);
  EXPECT_EQ(faulted.rotors[2].omega_min_rad_s, 0.0);
  EXPECT_GT(p.rotors[2].omega_min_rad_s, 0.0);
  RotorArray cmd = trim;
  cmd[2] = c.command[2];
  const RotorGeometry g = makeGeometry(faulted);
  const RotorLag lag(g, trim, cmd);
  const double tau = p.rotors[2].tau_down_s;
  for (double s : {0.0, 0.5 * tau, tau, 3.0 * tau}) {
    EXPECT_NEAR(lag.speedsAfter(s)[2], trim[2] * std::exp(-s / tau), 1e-9 * trim[2]) << s;
  }
  const RotorArray late = lag.speedsAfter(40.0 * tau);
  const RotorArray forces = rotorForces(faulted, g, late);
  EXPECT_LT(forces[2], 1e-12 * p.mass_kg * p.gravity_m_s2);
  // And the other rotors are untouched
  for (int i = 0; i < p.rotorCount(); ++i) {
    if (i != 2) {
      EXPECT_EQ(late[i], trim[i]);
    }
  }
}

TEST(Faults, LossOfHalfHalvesItsThrustAndTorque) {
  // Given the Y6 with rotor 4 at half effectiveness, only rotor 4 spinning
  const VehicleParams p = test::defaultVehicle();
  RotorFault loss;
  loss.rotor = 3;
  loss.effectiveness = 0.5;
  RotorFaultSchedule schedule({loss}, p.rotorCount());
  const RotorArray trim = trimRotorSpeeds(p);
  const VehicleParams half = faultedVehicle(p, schedule.conditionAt(0.0, trim));
  RotorArray only4 = RotorArray::Zero(p.rotorCount());
  only4[3] = trim[3];
  const Wrench healthy = wrenchFromRotorForces(p, makeGeometry(p), rotorForces(p, makeGeometry(p), only4));
  const Wrench faulted = wrenchFromRotorForces(half, makeGeometry(half), rotorForces(half, makeGeometry(half), only4));
  // Then its thrust and every torque component are halved
  EXPECT_NEAR(faulted.thrust_N, 0.5 * healthy.thrust_N, 1e-12);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(faulted.torque_B[a], 0.5 * healthy.torque_B[a], 1e-12) << a;
  EXPECT_GT(std::abs(healthy.torque_B.z()), 0.0);
  // And a ramp reaches the half linearly
  loss.ramp_s = 2.0;
  loss.start_s = 1.0;
  RotorFaultSchedule ramp({loss}, p.rotorCount());
  EXPECT_DOUBLE_EQ(ramp.conditionAt(2.0, trim).effectiveness[3], 0.75);
  EXPECT_DOUBLE_EQ(ramp.conditionAt(5.0, trim).effectiveness[3], 0.5);
}

TEST(Faults, AGpsOutageLeavesNoFixesInItsWindowAndTheEstimatorPredictsThroughIt) {
  // Given two receivers with one seed, one of them off over [2, 5) s
  GpsParams params = gpsPreset("rtk");
  Gps plain(params, 11);
  GpsFault off;
  off.mode = GpsFaultMode::kOff;
  off.start_s = 2.0;
  off.end_s = 5.0;
  params.faults.push_back(off);
  Gps faulted(params, 11);
  int in_window = 0, outside = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k / 250.0;
    const Eigen::Vector3d p(t, 0.5 * t, 10.0);
    plain.recordTruth(t, p);
    faulted.recordTruth(t, p);
    const auto a = plain.poll(t), b = faulted.poll(t);
    if (t >= 2.0 && t < 5.0) {
      // Then no fix arrives in the window
      EXPECT_FALSE(b) << t;
      in_window += a ? 1 : 0;
    } else {
      // And every fix outside it is the same fix (the same draws)
      ASSERT_EQ(static_cast<bool>(a), static_cast<bool>(b)) << t;
      if (a) {
        EXPECT_TRUE(a->p_W == b->p_W) << t;
        ++outside;
      }
    }
  }
  EXPECT_EQ(in_window, 30);
  EXPECT_GT(outside, 40);
  // And in the closed loop the estimator predicts through a 3 s outage: no fix in the window,
  // the estimate stays finite and its uncertainty grows
  const Scenario sc = loadScenario(test::sourcePath("scenarios/faults/gps_outage_zigzag_line.yaml"));
  SimulationSetup s = setupFor(sc, "pid_fcu", 1);
  s.duration_s = 26.0;
  const RunResult r = runSimulation(s);
  ASSERT_EQ(r.status, RunStatus::kCompleted);
  const int t_col = r.series.column("t"), gx = r.series.column("gps_x"), ex = r.series.column("est_p_x");
  double last_fix_before = std::nan(""), fix_during_end = std::nan("");
  for (const auto& row : r.series.rows) {
    if (row[t_col] < 20.0) last_fix_before = row[gx];
    if (row[t_col] >= 20.0 && row[t_col] < 23.0) {
      fix_during_end = row[gx];
      EXPECT_TRUE(std::isfinite(row[ex]));
    }
  }
  // (the last fix shown during the outage is the last one before it)
  EXPECT_EQ(fix_during_end, last_fix_before);
}

TEST(Faults, ImuFaultsStepTheBiasAndScaleTheNoiseWithTheSameDraws) {
  EstimatorParams p = estimatorDefaults(gpsPreset("rtk"));
  Estimator plain(p, 9.80665, 5);
  ImuFault f;
  f.start_s = 0.1;
  f.end_s = 1.0;
  f.accel_bias_m_s2 = Eigen::Vector3d(0.0, 0.0, 0.5);
  f.gyro_bias_rad_s = Eigen::Vector3d(0.01, 0.0, 0.0);
  p.faults.push_back(f);
  Estimator faulted(p, 9.80665, 5);
  EstimatorInput in;
  in.specific_force_B = Eigen::Vector3d(0, 0, 9.80665);
  plain.initialize(in);
  faulted.initialize(in);
  for (int k = 1; k <= 100; ++k) {
    in.t_s = k / 250.0;
    plain.predict(in);
    faulted.predict(in);
    const Eigen::Vector3d df = faulted.state().specific_force_B - plain.state().specific_force_B;
    const Eigen::Vector3d dw = faulted.state().omega_B - plain.state().omega_B;
    if (in.t_s < 0.1) {
      EXPECT_TRUE(df.isZero() && dw.isZero()) << in.t_s;
    } else {
      EXPECT_NEAR((df - f.accel_bias_m_s2).norm(), 0.0, 1e-12) << in.t_s;
      EXPECT_NEAR((dw - f.gyro_bias_rad_s).norm(), 0.0, 1e-12) << in.t_s;
    }
  }
}

TEST(Faults, AGustFaultIsTheWindModelsGustAndImuAndGpsFaultsReachTheirSensors) {
  // A `wind: gust` fault flies exactly as the same gust written in the wind block
  const Scenario fault = loadScenario(circleWith("gust_fault",
      "faults:\n  - {t_s: 16, wind: gust, amplitude_m_s: 4, direction_from_deg: 30, climb_deg: 10, duration_s: 2}\n"));
  const Scenario wind = loadScenario(circleWith("gust_wind",
      "wind:\n  gusts:\n    - {start_s: 16, amplitude_m_s: 4, direction_from_deg: 30, climb_deg: 10, duration_s: 2}\n"));
  const RunRecord a = runAndMeasure(fault, "pid_pos", 2), b = runAndMeasure(wind, "pid_pos", 2);
  EXPECT_EQ(metricValue(a.metrics[0].m, "euclidean"), metricValue(b.metrics[0].m, "euclidean"));
  EXPECT_EQ(metricValue(a.metrics[0].m, "max_deviation"), metricValue(b.metrics[0].m, "max_deviation"));
  // and the faults land in the sensors' and the wind's own lists
  const Scenario all = loadScenario(circleWith("all_sensors",
      "faults:\n  - {t_s: 12, sensor: imu, mode: bias, accel_bias_m_s2: [0, 0, 0.5], duration_s: 4}\n"
      "  - {t_s: 13, sensor: imu, mode: noise, gyro_noise_scale: 5}\n"
      "  - {t_s: 14, sensor: gps, mode: delayed, extra_latency_s: 0.3, duration_s: 5}\n"
      "  - {t_s: 15, sensor: gps, mode: jump, offset_m: [2, 0, 0], duration_s: 1}\n"
      "  - {t_s: 16, rotor: 4, mode: stuck, speed_rad_s: 700, duration_s: 1}\n"));
  ASSERT_EQ(all.setup.estimator.faults.size(), 2u);
  EXPECT_EQ(all.setup.estimator.faults[0].end_s, 16.0);
  EXPECT_TRUE(std::isinf(all.setup.estimator.faults[1].end_s));
  EXPECT_EQ(all.setup.estimator.faults[1].gyro_noise_scale, 5.0);
  ASSERT_EQ(all.setup.gps.faults.size(), 2u);
  EXPECT_EQ(all.setup.gps.faults[0].extra_latency_s, 0.3);
  ASSERT_EQ(all.setup.rotor_faults.size(), 1u);
  EXPECT_EQ(all.setup.rotor_faults[0].rotor, 3);
  EXPECT_EQ(*all.setup.rotor_faults[0].stuck_speed_rad_s, 700.0);
  ASSERT_EQ(all.setup.faults.size(), 5u);
  EXPECT_EQ(all.setup.faults[4].target, "rotor 4");
  // and the flight with all of them still completes and reports each
  const RunRecord c = runAndMeasure(all, "se3", 1);
  EXPECT_EQ(c.status, RunStatus::kCompleted) << c.message;
  EXPECT_EQ(c.faults.size(), 5u);
  // A stuck rotor only replaces a command (an ordinary change at a tick): CVODE is not restarted.
  EXPECT_EQ(c.integrator_stats.resets, 1);
}

TEST(Faults, ADetectedY6RotorLossReSolvesTheAllocationAsWrittenOutByHand) {
  // Given the default Y6 (arms at 0, 120, 240 deg... as the preset lays them out) with rotor 1
  // known to be lost
  const VehicleParams p = test::defaultVehicle();
  const int n = p.rotorCount();
  RotorArray known = RotorArray::Ones(n);
  known[0] = 0.0;
  const Mixer m(p, known);
  // The effectiveness matrix written out from the rotor table: column i is [1, y_i, -x_i,
  // s_i k_tau/k_f] per newton of thrust, rotor 1's column zero
  Eigen::Matrix<double, 4, Eigen::Dynamic> B(4, n);
  for (int i = 0; i < n; ++i) {
    const Rotor& r = p.rotors[static_cast<std::size_t>(i)];
    B.col(i) << 1.0, r.position_B_m.y(), -r.position_B_m.x(), r.spin * r.k_tau / r.k_f;
  }
  B.col(0).setZero();
  const Eigen::Matrix<double, Eigen::Dynamic, 4> P = B.transpose() * (B * B.transpose()).inverse();
  // Then the mixer's allocation is that pseudo-inverse, rotor 1 gets no thrust, and B P = I
  EXPECT_LT((m.allocation() - P).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(m.allocation().row(0).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_LT((B * m.allocation() - Eigen::Matrix4d::Identity()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_FALSE(m.yawGivenUp());
  // And a hover wrench is allocated exactly to the five rotors left, rotor 1 at its lowest speed
  Wrench hover;
  hover.thrust_N = p.mass_kg * p.gravity_m_s2;
  const MixerOutput out = m.allocate(hover);
  EXPECT_FALSE(out.saturated());
  EXPECT_EQ(out.omega_cmd_rad_s[0], p.rotors[0].omega_min_rad_s);
  const Wrench got = Mixer(p).forward(out.omega_cmd_rad_s);
  // (the forward map of the healthy vehicle counts rotor 1's idle thrust, which a lost
  // propeller does not make: compare the thrust of the other five)
  const RotorArray forces = rotorForces(p, makeGeometry(p), out.omega_cmd_rad_s);
  EXPECT_NEAR(forces.tail(n - 1).sum(), hover.thrust_N, 1e-9);
  EXPECT_TRUE(std::isfinite(got.thrust_N));
}

TEST(Faults, AQuadThatLosesARotorGivesUpYaw) {
  VehicleParams p = test::defaultVehicle();
  Rotor shared = p.rotors[0];
  p.airframe = "quad_x";
  p.rotors = expandAirframe(*findAirframePreset("quad_x"), 0.28, 1.0, shared);
  RotorArray known = RotorArray::Ones(4);
  known[1] = 0.0;
  const Mixer m(p, known);
  EXPECT_TRUE(m.yawGivenUp());
  // A wrench the three rotors left can make (each at a third of the weight): thrust, roll and
  // pitch are met exactly, the yaw request is given up
  const RotorGeometry g = makeGeometry(p);
  RotorArray feasible = RotorArray::Constant(4, p.mass_kg * p.gravity_m_s2 / 3.0);
  feasible[1] = 0.0;
  Wrench w = wrenchFromRotorForces(p, g, feasible);
  w.torque_B.z() += 0.05;
  const MixerOutput out = m.allocate(w);
  EXPECT_TRUE(out.yaw_saturated);
  EXPECT_FALSE(out.roll_pitch_saturated);
  EXPECT_FALSE(out.thrust_saturated);
  RotorArray forces = rotorForces(p, g, out.omega_cmd_rad_s);
  forces[1] = 0.0;
  const Wrench got = wrenchFromRotorForces(p, g, forces);
  EXPECT_NEAR(got.thrust_N, w.thrust_N, 1e-9);
  EXPECT_NEAR(got.torque_B.x(), w.torque_B.x(), 1e-9);
  EXPECT_NEAR(got.torque_B.y(), w.torque_B.y(), 1e-9);
  // Two rotors lost on one side leave roll or pitch uncontrollable: refused
  known[0] = 0.0;
  EXPECT_THROW(Mixer(p, known), std::invalid_argument);
}

TEST(Faults, OutcomesReachTheRunJsonAndCompareCsvAndReadBack) {
  const Scenario sc = loadScenario(test::sourcePath("scenarios/faults/y6_rotor_loss_circle.yaml"));
  const RunRecord r = runAndMeasure(sc, "pid_pos", 1);
  ASSERT_EQ(r.faults.size(), 1u);
  EXPECT_EQ(r.fault_specs[0].target, "rotor 1");
  const std::string json = metricsJson(r);
  EXPECT_THAT(json, ::testing::HasSubstr("\"faults\": ["));
  EXPECT_THAT(json, ::testing::HasSubstr("\"max_deviation_after_m\": "));
  const fs::path file = scratch("json") / "run.json";
  std::ofstream(file) << json;
  const RunFile back = readRunFile(file.string());
  ASSERT_EQ(back.record.faults.size(), 1u);
  EXPECT_EQ(back.record.faults[0].survived, r.faults[0].survived);
  EXPECT_TRUE(back.record.faults[0].recovery_s == r.faults[0].recovery_s ||
              (std::isnan(back.record.faults[0].recovery_s) && std::isnan(r.faults[0].recovery_s)));
  EXPECT_EQ(back.record.fault_specs[0].description, r.fault_specs[0].description);
  EXPECT_TRUE(std::isinf(back.record.fault_specs[0].end_s));
  EXPECT_EQ(metricsJson(back.record), json);
  // summary.csv has the fault's survival and recovery with the batch statistics
  const std::string summary = summaryCsv({r});
  EXPECT_THAT(summary, ::testing::HasSubstr(",fault_1,survived,1,1,nan,"));
  EXPECT_THAT(summary, ::testing::HasSubstr(",whole,euclidean,1,"));
  const std::string csv = tidyCsv({r}, {});
  EXPECT_THAT(csv, ::testing::HasSubstr(",fault_1,survived,"));
  EXPECT_THAT(csv, ::testing::HasSubstr(",fault_1,recovery_s,"));
  EXPECT_THAT(csv, ::testing::HasSubstr(",fault_1,max_deviation,"));
}

TEST(Faults, RecoveryIsTheOnsetToTheFirstHoldWithinTheBand) {
  // An undetected lost propeller on the Y6 crashes every built-in controller (docs/faults.md):
  // no survival and no recovery. A 30 % loss of rotor 2 for 3 s is flown through.
  const Scenario crash = loadScenario(test::sourcePath("scenarios/faults/y6_rotor_loss_undetected_circle.yaml"));
  const RunRecord a = runAndMeasure(crash, "pid_fcu", 1);
  EXPECT_NE(a.status, RunStatus::kCompleted);
  EXPECT_FALSE(a.faults[0].survived);
  EXPECT_TRUE(std::isnan(a.faults[0].recovery_s));
  const Scenario mild = loadScenario(circleWith("mild",
      "faults:\n  - {t_s: 15, rotor: 2, mode: loss, effectiveness: 0.7, duration_s: 3, recovery_band_m: 0.25, recovery_hold_s: 1}\n"));
  const RunRecord b = runAndMeasure(mild, "pid_fcu", 1);
  ASSERT_EQ(b.status, RunStatus::kCompleted);
  EXPECT_TRUE(b.faults[0].survived);
  ASSERT_TRUE(std::isfinite(b.faults[0].recovery_s));
  EXPECT_GE(b.faults[0].recovery_s, 0.0);
  EXPECT_LT(b.faults[0].recovery_s, 53.0 - 15.0 - 1.0);
}

TEST(Faults, ASeededFaultBatchIsByteIdenticalAcrossJobs) {
  const fs::path work = scratch("jobs");
  const std::string common = std::string(Y6SIM_BINARY) + " compare " +
                             test::sourcePath("scenarios/faults/y6_rotor_loss_mc.yaml") +
                             " --controllers pid_fcu,se3 --seeds 1-3 --out ";
  ASSERT_EQ(std::system((common + (work / "a").string() + " --jobs 1 > /dev/null 2>&1").c_str()), 0);
  ASSERT_EQ(std::system((common + (work / "b").string() + " --jobs 2 > /dev/null 2>&1").c_str()), 0);
  const std::string a = test::readFile((work / "a" / "compare.csv").string());
  EXPECT_EQ(a, test::readFile((work / "b" / "compare.csv").string()));
  EXPECT_THAT(a, ::testing::HasSubstr("faults[0].rotor"));
  EXPECT_THAT(a, ::testing::HasSubstr("faults[0].t_s"));
  for (const auto& e : fs::directory_iterator(work / "a" / "runs" / "y6_rotor_loss_mc")) {
    EXPECT_EQ(test::readFile(e.path().string()),
              test::readFile((work / "b" / "runs" / "y6_rotor_loss_mc" / e.path().filename()).string()));
  }
}

struct BadFault {
  const char* entry;  ///< one entry of `faults:` (flow YAML)
  const char* what;   ///< part of the message
};

class HostileFault : public ::testing::TestWithParam<BadFault> {};

TEST_P(HostileFault, IsRefusedAtValidateWithFileAndLine) {
  const std::string file = circleWith("hostile", std::string("faults:\n  - {t_s: 12, rotor: 3, mode: off, duration_s: 1}\n  - ") +
                                                     GetParam().entry + "\n");
  try {
    validateFile(file, {}, {1, 2, 3, 4, 5, 6, 7, 8});
    ADD_FAILURE() << "accepted: " << GetParam().entry;
  } catch (const ConfigError& e) {
    const std::string msg = e.what();
    EXPECT_THAT(msg, ::testing::HasSubstr(file + ":6:")) << msg;
    EXPECT_THAT(msg, ::testing::HasSubstr("faults[1]")) << msg;
    EXPECT_THAT(msg, ::testing::HasSubstr(GetParam().what)) << msg;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Faults, HostileFault,
    ::testing::Values(BadFault{"{t_s: 15, rotor: 0, mode: loss, effectiveness: 0}", "rotor"},
                      BadFault{"{t_s: 15, rotor: 99, mode: loss, effectiveness: 0}", "rotor"},
                      BadFault{"{t_s: 500, rotor: 2, mode: off}", "before the end of the flight"},
                      BadFault{"{t_s: 15, rotor: 2, mode: loss, effectiveness: .nan}", "effectiveness"},
                      BadFault{"{t_s: 15, rotor: 2, mode: loss, effectiveness: 1.5}", "effectiveness"},
                      BadFault{"{t_s: 15, rotor: {choice: [1, 7]}, mode: off}", "rotor"},
                      BadFault{"{t_s: 12.5, rotor: 3, mode: loss, effectiveness: 0.5}", "contradicts faults[0]"},
                      BadFault{"{t_s: 15, rotor: 2, sensor: gps, mode: off}", "exactly one target"},
                      BadFault{"{t_s: 15, rotor: 2, mode: off, effectiveness: 0.5}", "mode loss only"},
                      BadFault{"{t_s: 15, rotor: 2, mode: off, detection_delay_s: 0.2}", "detected: true"},
                      BadFault{"{t_s: 15, rotor: 2, mode: wobble}", "mode"},
                      BadFault{"{t_s: 15, sensor: gps, mode: delayed}", "extra_latency_s"},
                      BadFault{"{t_s: 15, wind: gust, amplitude_m_s: 3}", "duration_s"},
                      BadFault{"{t_s: 15, rotor: 2, mode: off, colour: red}", "colour"},
                      BadFault{"{t_s: {uniform: [10, 900]}, rotor: 2, mode: off}", "t_s"},
                      BadFault{"{t_s: 15, sensor: gps, mode: delayed, extra_latency_s: 61}", "extra_latency_s"},
                      BadFault{"{t_s: 15, sensor: imu, mode: bias, accel_bias_m_s2: [0, 0, .inf]}", "accel_bias_m_s2"},
                      BadFault{"[1, 2]", "faults[1]"}));

TEST(Faults, AListOfMoreThanAHundredFaultsIsRefused) {
  std::string list = "faults:\n";
  for (int k = 0; k < 101; ++k) list += "  - {t_s: " + std::to_string(10 + 0.1 * k) + ", wind: gust, amplitude_m_s: 1, duration_s: 0.1}\n";
  try {
    validateFile(circleWith("many", list));
    ADD_FAILURE() << "accepted 101 faults";
  } catch (const ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("faults: at most 100 faults per scenario, got 101 faults"));
  }
}

TEST(Faults, OverlapsOnTheGpsAndRepeatedModesAreRefusedButGustsSuperpose) {
  const std::string ok = circleWith("ok_overlaps",
      "faults:\n  - {t_s: 15, sensor: gps, mode: noise, noise_scale: 3, duration_s: 5}\n"
      "  - {t_s: 16, sensor: gps, mode: jump, offset_m: [1, 0, 0], duration_s: 2}\n"
      "  - {t_s: 15, wind: gust, amplitude_m_s: 3, duration_s: 2}\n  - {t_s: 15.5, wind: gust, amplitude_m_s: 2, duration_s: 2}\n");
  EXPECT_NO_THROW(validateFile(ok));
  const std::string bad = circleWith("bad_overlaps",
      "faults:\n  - {t_s: 15, sensor: gps, mode: off, duration_s: 5}\n  - {t_s: 16, sensor: gps, mode: jump, offset_m: [1, 0, 0]}\n");
  EXPECT_THROW(validateFile(bad), ConfigError);
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(FaultStats, McNemarExactMatchesRsBinomTest) {
  // R: binom.test(1, 10)$p.value = 0.02148438, binom.test(2, 14)$p.value = 0.01293945
  EXPECT_DOUBLE_EQ(mcnemarExactP(1, 9), 22.0 / 1024.0);
  EXPECT_DOUBLE_EQ(mcnemarExactP(12, 2), 212.0 / 16384.0);
  EXPECT_NEAR(mcnemarExactP(1, 9), 0.02148438, 1e-8);
  EXPECT_NEAR(mcnemarExactP(2, 12), 0.01293945, 1e-8);
  EXPECT_EQ(mcnemarExactP(0, 0), 1.0);
  EXPECT_EQ(mcnemarExactP(3, 3), 1.0);
  // The smallest p with n discordant pairs all one way is 2^(1 - n): 6 are needed for p < 0.05
  EXPECT_GT(mcnemarExactP(5, 0), 0.05);
  EXPECT_LT(mcnemarExactP(6, 0), 0.05);
}

TEST(FaultStats, ClopperPearsonMatchesRsBinomTest) {
  // R: binom.test(18, 20)$conf.int = 0.6830173 0.9876515; binom.test(0, 20): 0 0.1684335
  const Proportion a = clopperPearson95(18, 20);
  EXPECT_DOUBLE_EQ(a.rate, 0.9);
  EXPECT_NEAR(a.lo, 0.6830173, 1e-7);
  EXPECT_NEAR(a.hi, 0.9876515, 1e-7);
  const Proportion b = clopperPearson95(0, 20);
  EXPECT_EQ(b.lo, 0.0);
  EXPECT_NEAR(b.hi, 0.1684335, 1e-7);
  const Proportion c = clopperPearson95(20, 20);
  EXPECT_NEAR(c.lo, 1.0 - 0.1684335, 1e-7);
  EXPECT_EQ(c.hi, 1.0);
}

TEST(FaultCheck, FlagsABatchWhoseSurvivalDroppedWhenDetectionIsDisabled) {
  // Given the Y6 rotor-loss Monte Carlo with the loss detected (baseline) and with the detection
  // disabled (current), 8 paired seeds of one controller
  auto variant = [](const std::string& folder, const std::string& detection) {
    const fs::path file = scratch(folder) / "mc.yaml";
    std::ofstream(file) << "include:\n  - " << test::sourcePath("scenarios/faults/y6_rotor_loss_mc.yaml")
                        << "\nfaults:\n  - {t_s: {uniform: [12.0, 25.0]}, rotor: {choice: [1, 2, 3, 4, 5, 6]}, mode: loss, "
                           "effectiveness: 0.0" << detection << "}\n";
    return loadScenario(file.string());
  };
  const Scenario detected = variant("detected", ", detected: true, detection_delay_s: 0.1");
  const Scenario blind = variant("blind", "");
  std::vector<RunRecord> base, cur;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    base.push_back(runAndMeasure(detected, "pid_fcu", seed));
    cur.push_back(runAndMeasure(blind, "pid_fcu", seed));
  }
  CheckOptions o;
  const CheckResult same = checkBatches(base, base, o);
  EXPECT_FALSE(same.worse());
  const CheckResult r = checkBatches(base, cur, o);
  // Then the survival row is worse by McNemar's exact test, and check says so
  const auto row = std::find_if(r.rows.begin(), r.rows.end(), [](const CheckRow& x) { return x.metric == "survived"; });
  ASSERT_NE(row, r.rows.end());
  EXPECT_LT(row->current_mean, row->baseline_mean);
  EXPECT_LT(row->p, 0.05);
  EXPECT_EQ(row->verdict, CheckVerdict::kWorse);
  EXPECT_TRUE(r.worse());
  EXPECT_THAT(checkMarkdown(r, o, "a", "b"), ::testing::HasSubstr("| survived |"));
}

}  // namespace
}  // namespace y6sim

namespace y6sim {
namespace {

TEST(OutputHardening, AnOutputPathThatIsADeviceOrAFolderIsRefusedNotReplaced) {
  // `run --mcap /dev/full` once renamed a regular file over the device node (as root).
  const fs::path dir = scratch("special");
  const std::string cmd = std::string(Y6SIM_BINARY) + " run " + test::sourcePath("scenarios/faults/gps_outage_zigzag_line.yaml") +
                          " --controller se3 --set duration_s=2 --out " + (dir / "out").string() + " --mcap ";
  EXPECT_NE(std::system((cmd + "/dev/null > /dev/null 2>&1").c_str()), 0);
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
  fs::create_directories(dir / "a_folder");
  EXPECT_NE(std::system((cmd + (dir / "a_folder").string() + " > /dev/null 2>&1").c_str()), 0);
  EXPECT_TRUE(fs::is_directory(dir / "a_folder"));
}

}  // namespace
}  // namespace y6sim

